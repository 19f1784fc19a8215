//! Inputs and outputs shared by all lighting models: the shaded point, the viewer, the global
//! switches of S3.8 and the `(nonspec, spec)` result split of S3.9.

use glam::DVec3;

/// A point to shade.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SurfacePoint {
    /// Position (same space as the lights and the viewer).
    pub position: DVec3,
    /// Shading normal as stored/interpolated (renormalised by the models; not yet flipped).
    pub normal: DVec3,
    /// Whether the primitive is front-facing (WGSL `@builtin(front_facing)`).
    pub front_facing: bool,
}

/// How the view vector `v` is obtained (S3.1, S3.6).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Viewer {
    /// Local viewer at `eye`: `v = normalize(eye − p)` (in view space `eye = 0`).
    Local {
        /// Eye position.
        eye: DVec3,
    },
    /// Non-local viewer: constant unit `v` (view-space `(0,0,1)`).
    Infinite {
        /// Unit vector toward the viewer.
        toward_viewer: DVec3,
    },
}

impl Viewer {
    /// Local viewer at the view-space origin (the reference setting of docs/equations.md S3.10).
    pub fn view_space_local() -> Self {
        Self::Local { eye: DVec3::ZERO }
    }

    /// Non-local viewer along view-space `+z`.
    pub fn view_space_infinite() -> Self {
        Self::Infinite {
            toward_viewer: DVec3::Z,
        }
    }

    /// `v` at point `p` (zero vector if `p` is at the eye).
    pub fn v(&self, p: DVec3) -> DVec3 {
        match *self {
            Viewer::Local { eye } => (eye - p).normalize_or_zero(),
            Viewer::Infinite { toward_viewer } => toward_viewer.normalize_or_zero(),
        }
    }
}

/// Which Phong specular form is used (S3.2, S3.8 "use halfway vector").
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum SpecularForm {
    /// `(max(r·v, 0))^f` (IV.4): the default.
    #[default]
    Reflection,
    /// `(max(h·n, 0))^f` (IV.5); the exponent is used as given (no `4·f` conversion).
    Halfway,
}

/// Global lighting switches (S3.8 "Global" table).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Globals {
    /// `I_a^{in,global}`.
    pub global_ambient: DVec3,
    /// `e_E`.
    pub enable_emissive: bool,
    /// `e_A`.
    pub enable_ambient: bool,
    /// `e_D`.
    pub enable_diffuse: bool,
    /// `e_S`.
    pub enable_specular: bool,
    /// Two-sided lighting: flip `n` on back-facing fragments (S3.7).
    pub two_sided: bool,
    /// Phong specular form.
    pub specular_form: SpecularForm,
}

impl Default for Globals {
    /// S3.8 defaults: ambient `(0.2,0.2,0.2)`, all terms on, two-sided, reflection form.
    fn default() -> Self {
        Self {
            global_ambient: DVec3::splat(0.2),
            enable_emissive: true,
            enable_ambient: true,
            enable_diffuse: true,
            enable_specular: true,
            two_sided: true,
            specular_form: SpecularForm::Reflection,
        }
    }
}

impl Globals {
    /// `e_x` as 0.0/1.0.
    pub(crate) fn flag(on: bool) -> f64 {
        if on {
            1.0
        } else {
            0.0
        }
    }
}

/// Lighting result split as in S3.9: `final = nonspec ∗ texture + spec`.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Shaded {
    /// Emissive + all ambient + all diffuse.
    pub nonspec: DVec3,
    /// All specular.
    pub spec: DVec3,
}

impl Shaded {
    /// `nonspec + spec` (untextured radiance, linear HDR).
    pub fn total(&self) -> DVec3 {
        self.nonspec + self.spec
    }

    /// `nonspec ∗ texture + spec` (S3.9 texture rule).
    pub fn textured(&self, texture: DVec3) -> DVec3 {
        self.nonspec * texture + self.spec
    }

    /// Component-wise weighted sum of three results (Gouraud interpolation).
    pub fn blend(values: &[Shaded; 3], weights: [f64; 3]) -> Shaded {
        let mut out = Shaded::default();
        for (v, w) in values.iter().zip(weights) {
            out.nonspec += v.nonspec * w;
            out.spec += v.spec * w;
        }
        out
    }
}

/// The shading normal of S3.7/S3.9: `normalize(n)`, negated when `two_sided && !front_facing`.
/// A normal shorter than 1e-6 yields the zero vector (the caller should substitute the
/// geometric normal; with a zero normal only emissive and ambient terms survive).
pub fn shading_normal(normal: DVec3, front_facing: bool, two_sided: bool) -> DVec3 {
    let len = normal.length();
    if len < 1e-6 || !len.is_finite() {
        return DVec3::ZERO;
    }
    let n = normal / len;
    if two_sided && !front_facing {
        -n
    } else {
        n
    }
}

/// `pow(x, f)` with the robust rules of S3.9: 1 when `f = 0`, 0 when `x ≤ 0`.
pub fn guarded_pow(x: f64, f: f64) -> f64 {
    if f == 0.0 {
        1.0
    } else if x > 0.0 {
        x.powf(f)
    } else {
        0.0
    }
}

/// Visibility callback for unshadowed evaluation: every light fully visible.
pub fn fully_lit(_light_index: usize) -> f64 {
    1.0
}
