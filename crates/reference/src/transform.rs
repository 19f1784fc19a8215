//! Transforms of docs/equations.md S1: rotation, LookAt, the OpenGL projections of the book, their
//! Vulkan form `P_vk = F·Dz·P_gl` (S1.6), NDC → framebuffer mapping, normal matrices (S1.7)
//! and perspective-correct interpolation weights (S1.8). All in f64.

use glam::{DMat3, DMat4, DVec3, DVec4};

use crate::error::ReferenceError;

/// Builds a matrix from rows written as in docs/equations.md (`rows[r][c]` = row `r`, column `c`).
pub fn from_rows(rows: [[f64; 4]; 4]) -> DMat4 {
    DMat4::from_cols_array_2d(&rows).transpose()
}

/// The element in row `r`, column `c` of `m` (`P[r][c]` in docs/equations.md).
pub fn element(m: &DMat4, r: usize, c: usize) -> f64 {
    m.col(c)[r]
}

/// `R(θ, u)` of S1.2 (eq. II.10): rotation by `angle` radians about `axis` (normalised here;
/// a zero axis is an error).
pub fn rotation(axis: DVec3, angle: f64) -> Result<DMat3, ReferenceError> {
    let u = unit(axis, "rotation axis")?;
    let (s, c) = angle.sin_cos();
    let t = 1.0 - c;
    Ok(DMat3::from_cols(
        DVec3::new(
            t * u.x * u.x + c,
            t * u.x * u.y + s * u.z,
            t * u.x * u.z - s * u.y,
        ),
        DVec3::new(
            t * u.x * u.y - s * u.z,
            t * u.y * u.y + c,
            t * u.y * u.z + s * u.x,
        ),
        DVec3::new(
            t * u.x * u.z + s * u.y,
            t * u.y * u.z - s * u.x,
            t * u.z * u.z + c,
        ),
    ))
}

/// Normalises `v`, rejecting zero-length and non-finite vectors.
pub(crate) fn unit(v: DVec3, what: &'static str) -> Result<DVec3, ReferenceError> {
    let len = v.length();
    if !len.is_finite() || len < 1e-300 {
        return Err(ReferenceError::ZeroVector(what));
    }
    Ok(v / len)
}

/// The `gluLookAt` view matrix of S1.3, including its \[ASHLIGHT\] edge case: when `up` is
/// parallel to the view direction (`‖f × up‖ < 1e-6·‖up‖`) it is replaced by `(0,0,−1)` if
/// `|f.y| > 0.999`, else by `(0,1,0)`. `up` need not be unit or orthogonal to `target − eye`.
pub fn look_at(eye: DVec3, target: DVec3, up: DVec3) -> Result<DMat4, ReferenceError> {
    let f = unit(target - eye, "look-at direction (target - eye)")
        .map_err(|_| ReferenceError::InvalidLookAt("eye and target must differ"))?;
    let up_len = up.length();
    if !up_len.is_finite() || up_len < 1e-300 {
        return Err(ReferenceError::ZeroVector("look-at up"));
    }
    let mut up = up;
    if f.cross(up).length() < 1e-6 * up_len {
        up = if f.y.abs() > 0.999 {
            DVec3::new(0.0, 0.0, -1.0)
        } else {
            DVec3::Y
        };
    }
    let s = unit(f.cross(up), "look-at right vector")?;
    let u = s.cross(f);
    Ok(from_rows([
        [s.x, s.y, s.z, -s.dot(eye)],
        [u.x, u.y, u.z, -u.dot(eye)],
        [-f.x, -f.y, -f.z, f.dot(eye)],
        [0.0, 0.0, 0.0, 1.0],
    ]))
}

fn check_box(l: f64, r: f64, b: f64, t: f64, n: f64, f: f64) -> Result<(), ReferenceError> {
    let all = [l, r, b, t, n, f];
    if all.iter().any(|x| !x.is_finite()) {
        return Err(ReferenceError::InvalidProjection("non-finite bound"));
    }
    if r == l || t == b {
        return Err(ReferenceError::InvalidProjection("zero width or height"));
    }
    if n >= f {
        return Err(ReferenceError::InvalidProjection("near must be < far"));
    }
    Ok(())
}

/// The OpenGL orthographic matrix `O_gl` of S1.4 (the corrected `Set_glOrtho` form).
pub fn ortho_gl(l: f64, r: f64, b: f64, t: f64, n: f64, f: f64) -> Result<DMat4, ReferenceError> {
    check_box(l, r, b, t, n, f)?;
    Ok(from_rows([
        [2.0 / (r - l), 0.0, 0.0, -(r + l) / (r - l)],
        [0.0, 2.0 / (t - b), 0.0, -(t + b) / (t - b)],
        [0.0, 0.0, -2.0 / (f - n), -(f + n) / (f - n)],
        [0.0, 0.0, 0.0, 1.0],
    ]))
}

/// The OpenGL `Frustum(ℓ,r,b,t,n,f)` of S1.5 (eq. II.31); requires `0 < n < f`.
pub fn frustum_gl(l: f64, r: f64, b: f64, t: f64, n: f64, f: f64) -> Result<DMat4, ReferenceError> {
    check_box(l, r, b, t, n, f)?;
    if n <= 0.0 {
        return Err(ReferenceError::InvalidProjection(
            "perspective near must be > 0",
        ));
    }
    Ok(from_rows([
        [2.0 * n / (r - l), 0.0, (r + l) / (r - l), 0.0],
        [0.0, 2.0 * n / (t - b), (t + b) / (t - b), 0.0],
        [0.0, 0.0, -(f + n) / (f - n), -2.0 * f * n / (f - n)],
        [0.0, 0.0, -1.0, 0.0],
    ]))
}

/// The OpenGL `Perspective(θ, aspect, n, f)` of S1.5: vertical field of view `fovy` (radians),
/// `aspect = width/height`.
pub fn perspective_gl(fovy: f64, aspect: f64, n: f64, f: f64) -> Result<DMat4, ReferenceError> {
    if !fovy.is_finite()
        || fovy <= 0.0
        || fovy >= std::f64::consts::PI
        || aspect <= 0.0
        || !aspect.is_finite()
    {
        return Err(ReferenceError::InvalidProjection(
            "fovy must be in (0, pi) and aspect > 0",
        ));
    }
    let t = n * (fovy / 2.0).tan();
    let r = aspect * t;
    frustum_gl(-r, r, -t, t, n, f)
}

/// `Dz` of S1.6: replaces `z_ndc` by `(z_ndc + 1)/2` (OpenGL depth −1..1 → Vulkan 0..1).
pub fn depth_remap() -> DMat4 {
    from_rows([
        [1.0, 0.0, 0.0, 0.0],
        [0.0, 1.0, 0.0, 0.0],
        [0.0, 0.0, 0.5, 0.5],
        [0.0, 0.0, 0.0, 1.0],
    ])
}

/// `F` of S1.6: negates clip-space `y` (upright image with positive-height viewports).
pub fn y_flip() -> DMat4 {
    DMat4::from_diagonal(DVec4::new(1.0, -1.0, 1.0, 1.0))
}

/// `P_vk = F·Dz·P_gl` (S1.6).
pub fn to_vulkan(p_gl: DMat4) -> DMat4 {
    y_flip() * depth_remap() * p_gl
}

/// `Ortho_vk(ℓ,r,b,t,n,f) = F·Dz·O_gl` (S1.6); correct for off-centre boxes.
pub fn ortho_vk(l: f64, r: f64, b: f64, t: f64, n: f64, f: f64) -> Result<DMat4, ReferenceError> {
    Ok(to_vulkan(ortho_gl(l, r, b, t, n, f)?))
}

/// `Frustum_vk(ℓ,r,b,t,n,f) = F·Dz·P_gl` (S1.6).
pub fn frustum_vk(l: f64, r: f64, b: f64, t: f64, n: f64, f: f64) -> Result<DMat4, ReferenceError> {
    Ok(to_vulkan(frustum_gl(l, r, b, t, n, f)?))
}

/// `Perspective_vk(θ, a, n, f) = F·Dz·Perspective_gl` (S1.6).
pub fn perspective_vk(fovy: f64, aspect: f64, n: f64, f: f64) -> Result<DMat4, ReferenceError> {
    Ok(to_vulkan(perspective_gl(fovy, aspect, n, f)?))
}

/// `m · ⟨p, 1⟩` (clip coordinates when `m` is a projection).
pub fn to_clip(m: &DMat4, p: DVec3) -> DVec4 {
    *m * p.extend(1.0)
}

/// Applies `m` to the point `p` and divides by `w`; `None` when `w` is zero or not finite.
pub fn transform_point(m: &DMat4, p: DVec3) -> Option<DVec3> {
    let c = to_clip(m, p);
    if c.w == 0.0 || !c.w.is_finite() {
        return None;
    }
    Some(c.truncate() / c.w)
}

/// Framebuffer coordinates `(x_f, y_f, z_f)` of an NDC point for a positive-height `W×H`
/// viewport at the origin (S1.6): `x_f = (x+1)/2·W`, `y_f = (y+1)/2·H` (row 0 = top), `z_f = z`.
pub fn ndc_to_framebuffer(ndc: DVec3, width: f64, height: f64) -> DVec3 {
    DVec3::new(
        (ndc.x + 1.0) * 0.5 * width,
        (ndc.y + 1.0) * 0.5 * height,
        ndc.z,
    )
}

/// Inverse of [`ndc_to_framebuffer`] for the `x, y` part (`z` passes through).
pub fn framebuffer_to_ndc(fb: DVec3, width: f64, height: f64) -> DVec3 {
    DVec3::new(2.0 * fb.x / width - 1.0, 2.0 * fb.y / height - 1.0, fb.z)
}

/// The framebuffer coordinates of the centre of pixel `(px, py)`: `(px + ½, py + ½)`.
pub fn pixel_centre(px: u32, py: u32) -> (f64, f64) {
    (f64::from(px) + 0.5, f64::from(py) + 0.5)
}

/// Depth written under `Perspective_vk`/`Frustum_vk` for eye distance `d = −z_eye` (S1.6):
/// `f·(d − n) / (d·(f − n))`.
pub fn perspective_depth(d: f64, n: f64, f: f64) -> f64 {
    f * (d - n) / (d * (f - n))
}

/// Depth written under `Ortho_vk` for eye distance `d` (S1.6): `(d − n)/(f − n)`.
pub fn ortho_depth(d: f64, n: f64, f: f64) -> f64 {
    (d - n) / (f - n)
}

/// The normal matrix of S1.7: `(A⁻¹)ᵀ`, or `sign(det A)·cof(A)` when `|det A| < 1e-12`.
pub fn normal_matrix(a: DMat3) -> DMat3 {
    let det = a.determinant();
    if det.abs() >= 1e-12 {
        a.inverse().transpose()
    } else {
        // cof(A) = det(A)·(A⁻¹)ᵀ, computed from cross products of A's columns so that it is
        // defined for singular A; multiplied by sign(det A) (zero det: leave as is).
        let (c0, c1, c2) = (a.x_axis, a.y_axis, a.z_axis);
        let cof = DMat3::from_cols(c1.cross(c2), c2.cross(c0), c0.cross(c1));
        if det < 0.0 {
            -cof
        } else {
            cof
        }
    }
}

/// Transforms a normal with [`normal_matrix`] and renormalises; `None` for a zero result.
pub fn transform_normal(a: DMat3, n: DVec3) -> Option<DVec3> {
    let m = normal_matrix(a) * n;
    let len = m.length();
    (len > 1e-300 && len.is_finite()).then(|| m / len)
}

/// Perspective-correct attribute weights of S1.8: `βᵢ = (αᵢ/wᵢ) / Σⱼ(αⱼ/wⱼ)` from screen-space
/// barycentrics `alpha` and clip `w` of the three vertices. Returns `alpha` unchanged if the
/// denominator vanishes.
pub fn perspective_weights(alpha: [f64; 3], w: [f64; 3]) -> [f64; 3] {
    let q = [alpha[0] / w[0], alpha[1] / w[1], alpha[2] / w[2]];
    let sum = q[0] + q[1] + q[2];
    if sum == 0.0 || !sum.is_finite() {
        return alpha;
    }
    [q[0] / sum, q[1] / sum, q[2] / sum]
}

/// The two-point form of S1.8 (eq. V.30): 3-D fraction `β` for screen fraction `alpha`.
pub fn hyperbolic_fraction(alpha: f64, w1: f64, w2: f64) -> f64 {
    alpha * w1 / ((1.0 - alpha) * w2 + alpha * w1)
}
