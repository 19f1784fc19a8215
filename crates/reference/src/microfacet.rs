//! Microfacet terms of the book's Cook–Torrance model: the Beckmann distribution `D` (S4.3)
//! and the V-groove geometric term `G` with the non-coplanar fix (`ComputeG`, S4.4).

use glam::DVec3;

/// Smallest roughness accepted by [`beckmann_d`] (S4.3: clamp `m ≥ 1e-3`).
pub const MIN_ROUGHNESS: f64 = 1e-3;

/// Beckmann `D = exp(−tan²ψ/m²) / (π·m²·cos⁴ψ)` with `cos ψ = n·h` (S4.3; includes `1/π`).
/// `m` is clamped to `≥ 1e-3`; `cos ψ < 1e-4` gives 0.
pub fn beckmann_d(cos_psi: f64, m: f64) -> f64 {
    if cos_psi < 1e-4 {
        return 0.0;
    }
    let m2 = m.max(MIN_ROUGHNESS).powi(2);
    let c2 = cos_psi * cos_psi;
    let tan2 = (1.0 - c2) / c2;
    (-tan2 / m2).exp() / (std::f64::consts::PI * m2 * c2 * c2)
}

/// `ComputeG(n, ℓ, v)` of S4.4: the book's `G` (not the classic `min(1, G_m, G_s)`) with
/// `n` replaced by `m`, the unit projection of `n` onto the plane of `ℓ` and `v` (IV.24).
pub fn compute_g(n: DVec3, l: DVec3, v: DVec3) -> f64 {
    let hh = l + v;
    let len = hh.length();
    if len == 0.0 {
        return 1.0;
    }
    let h = hh / len;
    let m = projected_normal(n, l, v).unwrap_or(h);
    let hp = 2.0 * m.dot(h) * m - h;
    if v.dot(hp) >= 0.0 || m.dot(v) >= m.dot(l) {
        return 1.0;
    }
    if l.dot(hp) >= 0.0 {
        return 2.0 * m.dot(h) * m.dot(v) / h.dot(v);
    }
    m.dot(v) / m.dot(l)
}

/// `m = n₀/‖n₀‖` with `n₀` the ComputeG form of (IV.24) (denominator omitted); `None` when
/// `‖n₀‖ ≤ 1e-12` (e.g. `v = ℓ`).
pub fn projected_normal(n: DVec3, l: DVec3, v: DVec3) -> Option<DVec3> {
    let vl = v.dot(l);
    let n0 = n.dot(l) * l + n.dot(v) * v - vl * v.dot(n) * l - vl * l.dot(n) * v;
    let len = n0.length();
    (len > 1e-12).then(|| n0 / len)
}

/// The robust closed form of `G/(n·v)` (S4.4 "Robust product"): `1/(n·v)` (no masking),
/// `2(m·h)/((h·v)(n·m))` (masking only), `1/(n·ℓ)` (masking + shadowing); 0 when
/// `n·v ≤ 1e-6` or `n·ℓ ≤ 1e-6`. With the fallback `m = h`, `G/(n·v)` is computed directly.
pub fn g_over_n_dot_v(n: DVec3, l: DVec3, v: DVec3) -> f64 {
    let nv = n.dot(v);
    let nl = n.dot(l);
    if nv <= 1e-6 || nl <= 1e-6 {
        return 0.0;
    }
    let hh = l + v;
    let len = hh.length();
    if len == 0.0 {
        return 1.0 / nv;
    }
    let h = hh / len;
    let Some(m) = projected_normal(n, l, v) else {
        return compute_g(n, l, v) / nv;
    };
    let hp = 2.0 * m.dot(h) * m - h;
    if v.dot(hp) >= 0.0 || m.dot(v) >= m.dot(l) {
        return 1.0 / nv;
    }
    if l.dot(hp) >= 0.0 {
        return 2.0 * m.dot(h) / (h.dot(v) * n.dot(m));
    }
    1.0 / nl
}
