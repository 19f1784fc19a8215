//! Lights of S3.1, S3.5 and S3.8: directional and positional (optionally spot) lights with
//! separate ambient/diffuse/specular colours, distance attenuation (IV.13) and the hard
//! spotlight cut-off with exponent (IV.14); plus the glTF `KHR_lights_punctual` mapping of S3.8.

use glam::DVec3;

use crate::error::ReferenceError;
use crate::transform::unit;

/// Where a light is.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum LightKind {
    /// A light at infinity; `direction` is the unit direction the light **travels**
    /// (so `ℓ = −direction`, S3.1 / S7 #6).
    Directional {
        /// Unit travel direction.
        direction: DVec3,
    },
    /// A positional (point or spot) light.
    Positional {
        /// Position (same space as the surface points).
        position: DVec3,
    },
}

/// Distance attenuation `δ = 1 / max(k_c + k_l·d + k_q·d², 1e-8)` (IV.13, S3.5).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Attenuation {
    /// `k_c`.
    pub constant: f64,
    /// `k_l`.
    pub linear: f64,
    /// `k_q`.
    pub quadratic: f64,
}

impl Attenuation {
    /// Validated coefficients: all finite, `≥ 0`, not all zero (S3.5).
    pub fn new(constant: f64, linear: f64, quadratic: f64) -> Result<Self, ReferenceError> {
        let k = [constant, linear, quadratic];
        if k.iter().any(|x| !x.is_finite() || *x < 0.0) || k.iter().all(|x| *x == 0.0) {
            return Err(ReferenceError::InvalidAttenuation(
                constant, linear, quadratic,
            ));
        }
        Ok(Self {
            constant,
            linear,
            quadratic,
        })
    }

    /// The physical inverse-square law `(0, 0, 1)` used for glTF lights (S3.8).
    pub fn inverse_square() -> Self {
        Self {
            constant: 0.0,
            linear: 0.0,
            quadratic: 1.0,
        }
    }

    /// `δ(d)`.
    pub fn factor(&self, d: f64) -> f64 {
        1.0 / (self.constant + self.linear * d + self.quadratic * d * d).max(1e-8)
    }
}

/// A spotlight cone (IV.14): hard cut-off at `cos θ_c`, then `(−ℓ·s)^c` inside.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Spotlight {
    /// Unit spot axis `s` (the direction the cone points).
    pub axis: DVec3,
    /// `cos θ_c`.
    pub cos_cutoff: f64,
    /// Spot exponent `c ≥ 0`.
    pub exponent: f64,
}

impl Spotlight {
    /// A cone with cut-off angle `cutoff` (radians, in `[0, π]`) and exponent `≥ 0`.
    pub fn new(axis: DVec3, cutoff: f64, exponent: f64) -> Result<Self, ReferenceError> {
        if !(0.0..=std::f64::consts::PI).contains(&cutoff) {
            return Err(ReferenceError::InvalidSpot(
                "cut-off angle must be in [0, pi]",
            ));
        }
        Self::from_cos_cutoff(axis, cutoff.cos(), exponent)
    }

    /// A cone given `cos θ_c` directly (in `[−1, 1]`).
    pub fn from_cos_cutoff(
        axis: DVec3,
        cos_cutoff: f64,
        exponent: f64,
    ) -> Result<Self, ReferenceError> {
        if !(-1.0..=1.0).contains(&cos_cutoff) {
            return Err(ReferenceError::InvalidSpot(
                "cos cut-off must be in [-1, 1]",
            ));
        }
        if !(exponent >= 0.0 && exponent.is_finite()) {
            return Err(ReferenceError::InvalidSpot(
                "exponent must be finite and >= 0",
            ));
        }
        Ok(Self {
            axis: unit(axis, "spot axis")?,
            cos_cutoff,
            exponent,
        })
    }

    /// `δ'` for unit light vector `l` (surface → light): `pow(max(−ℓ·s, 0), c)` if
    /// `−ℓ·s ≥ cos θ_c` (note `≥`, S7 #5), else 0; exactly 1 inside the cone when `c = 0`.
    pub fn factor(&self, l: DVec3) -> f64 {
        let cos_phi = (-l).dot(self.axis);
        if cos_phi >= self.cos_cutoff {
            if self.exponent == 0.0 {
                1.0
            } else {
                cos_phi.max(0.0).powf(self.exponent)
            }
        } else {
            0.0
        }
    }
}

/// One light (S3.8 parameter table).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Light {
    /// Directional or positional.
    pub kind: LightKind,
    /// `I_a^{in,i}` (linear RGB).
    pub ambient: DVec3,
    /// `I_d^{in,i}`.
    pub diffuse: DVec3,
    /// `I_s^{in,i}`.
    pub specular: DVec3,
    /// Distance attenuation; `None` = not attenuated. Ignored for directional lights (S7 #7).
    pub attenuation: Option<Attenuation>,
    /// Spotlight cone; `None` = not a spotlight.
    pub spot: Option<Spotlight>,
    /// Whether the light casts shadows (analytic occlusion in [`crate::scene`]).
    pub casts_shadows: bool,
    /// Disabled lights contribute nothing.
    pub enabled: bool,
}

/// A light evaluated at one surface point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LightSample {
    /// Unit vector `ℓ` from the surface point toward the light.
    pub l: DVec3,
    /// Distance to a positional light; `None` for a directional light (infinitely far).
    pub distance: Option<f64>,
    /// `δ` (1 for directional or unattenuated lights).
    pub attenuation: f64,
    /// `δ'` (1 when not a spotlight).
    pub spot: f64,
    /// `δ·δ'·I_a^{in,i}`.
    pub ambient: DVec3,
    /// `δ·δ'·I_d^{in,i}` (the irradiance factor used by diffuse terms).
    pub diffuse: DVec3,
    /// `δ·δ'·I_s^{in,i}`.
    pub specular: DVec3,
}

impl LightSample {
    /// `δ·δ'`.
    pub fn factor(&self) -> f64 {
        self.attenuation * self.spot
    }
}

impl Light {
    fn with_kind(kind: LightKind, colour: DVec3) -> Self {
        Self {
            kind,
            ambient: DVec3::ZERO,
            diffuse: colour,
            specular: colour,
            attenuation: None,
            spot: None,
            casts_shadows: false,
            enabled: true,
        }
    }

    /// A directional light travelling along `direction`, diffuse = specular = `colour`,
    /// ambient 0.
    pub fn directional(direction: DVec3, colour: DVec3) -> Result<Self, ReferenceError> {
        Ok(Self::with_kind(
            LightKind::Directional {
                direction: unit(direction, "light direction")?,
            },
            colour,
        ))
    }

    /// An unattenuated point light, diffuse = specular = `colour`, ambient 0.
    pub fn point(position: DVec3, colour: DVec3) -> Self {
        Self::with_kind(LightKind::Positional { position }, colour)
    }

    /// A point light with a spot cone (`cutoff` in radians).
    pub fn spot(
        position: DVec3,
        axis: DVec3,
        cutoff: f64,
        exponent: f64,
        colour: DVec3,
    ) -> Result<Self, ReferenceError> {
        Ok(Self::point(position, colour).with_spot(Spotlight::new(axis, cutoff, exponent)?))
    }

    /// Sets the light's ambient colour.
    pub fn with_ambient(mut self, ambient: DVec3) -> Self {
        self.ambient = ambient;
        self
    }

    /// Enables distance attenuation.
    pub fn with_attenuation(mut self, attenuation: Attenuation) -> Self {
        self.attenuation = Some(attenuation);
        self
    }

    /// Sets the spot cone.
    pub fn with_spot(mut self, spot: Spotlight) -> Self {
        self.spot = Some(spot);
        self
    }

    /// Sets whether the light casts shadows.
    pub fn with_shadows(mut self, casts_shadows: bool) -> Self {
        self.casts_shadows = casts_shadows;
        self
    }

    /// glTF directional light (S3.8 mapping): `I_d = I_s = colour·intensity`, `I_a = 0`.
    pub fn gltf_directional(
        direction: DVec3,
        colour: DVec3,
        intensity: f64,
    ) -> Result<Self, ReferenceError> {
        Self::directional(direction, colour * intensity)
    }

    /// glTF point light (S3.8 mapping): `colour·intensity`, attenuation `(0,0,1)`.
    pub fn gltf_point(position: DVec3, colour: DVec3, intensity: f64) -> Self {
        Self::point(position, colour * intensity).with_attenuation(Attenuation::inverse_square())
    }

    /// glTF spot light (S3.8 mapping): as [`Light::gltf_point`] with a **hard** cut-off
    /// `cos θ_c = cos(outer_cone_angle)` and exponent 0 (the inner cone angle is ignored).
    pub fn gltf_spot(
        position: DVec3,
        axis: DVec3,
        colour: DVec3,
        intensity: f64,
        outer_cone_angle: f64,
    ) -> Result<Self, ReferenceError> {
        Ok(
            Self::gltf_point(position, colour, intensity).with_spot(Spotlight::new(
                axis,
                outer_cone_angle,
                0.0,
            )?),
        )
    }

    /// Evaluates the light at surface point `p`. `None` when the light is disabled or `p`
    /// coincides with a positional light (`ℓ` undefined; the light then contributes nothing).
    pub fn sample(&self, p: DVec3) -> Option<LightSample> {
        if !self.enabled {
            return None;
        }
        let (l, distance, attenuation) = match self.kind {
            LightKind::Directional { direction } => (-direction, None, 1.0),
            LightKind::Positional { position } => {
                let to_light = position - p;
                let d = to_light.length();
                if d <= 0.0 || !d.is_finite() {
                    return None;
                }
                let att = self.attenuation.map_or(1.0, |a| a.factor(d));
                (to_light / d, Some(d), att)
            }
        };
        let spot = self.spot.map_or(1.0, |s| s.factor(l));
        let k = attenuation * spot;
        Some(LightSample {
            l,
            distance,
            attenuation,
            spot,
            ambient: self.ambient * k,
            diffuse: self.diffuse * k,
            specular: self.specular * k,
        })
    }
}
