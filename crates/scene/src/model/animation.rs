//! Skins and keyframe animations, parsed into plain data (no evaluation here).

use glam::{Mat4, Quat, Vec3};

/// A skin: joints and their inverse bind matrices.
#[derive(Clone, Debug, PartialEq)]
pub struct Skin {
    /// The name in the file, if any.
    pub name: Option<String>,
    /// Node indices of the joints; `JOINTS_0` values index this list.
    pub joints: Vec<usize>,
    /// One matrix per joint (identity when the file gives none).
    pub inverse_bind_matrices: Vec<Mat4>,
    /// The skeleton root node, if the file names one.
    pub skeleton: Option<usize>,
}

/// How values between keyframes are computed.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Interpolation {
    /// Linear (spherical linear for rotations).
    Linear,
    /// Hold the previous keyframe's value.
    Step,
    /// Cubic Hermite spline; each keyframe stores in-tangent, value, out-tangent.
    CubicSpline,
}

/// Which node property a channel animates.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum AnimatedProperty {
    /// Translation (3 components per value).
    Translation,
    /// Rotation quaternion `xyzw` (4 components per value).
    Rotation,
    /// Scale (3 components per value).
    Scale,
    /// Morph target weights (one component per target).
    MorphWeights,
}

/// Keyframes of one animated quantity.
#[derive(Clone, Debug, PartialEq)]
pub struct AnimationSampler {
    /// Interpolation mode.
    pub interpolation: Interpolation,
    /// Keyframe times in seconds, increasing.
    pub times: Vec<f32>,
    /// Output values, flattened: `times.len() × components` floats (three times that for
    /// cubic splines: in-tangent, value, out-tangent per keyframe). Normalised integer outputs
    /// are already converted to floats.
    pub values: Vec<f32>,
    /// Floats per value (3 for translation/scale, 4 for rotation, the target count for
    /// weights).
    pub components: usize,
}

/// Binds a sampler to a node property.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Channel {
    /// The animated node.
    pub node: usize,
    /// The animated property.
    pub property: AnimatedProperty,
    /// Index into [`Animation::samplers`].
    pub sampler: usize,
}

/// A named animation.
#[derive(Clone, Debug, PartialEq)]
pub struct Animation {
    /// The name in the file, if any.
    pub name: Option<String>,
    /// Its channels on nodes (`KHR_animation_pointer` channels on node properties included).
    pub channels: Vec<Channel>,
    /// Its `KHR_animation_pointer` channels on material, light and camera properties.
    pub pointers: Vec<PointerChannel>,
    /// Its samplers.
    pub samplers: Vec<AnimationSampler>,
}

/// A `KHR_animation_pointer` channel: a sampler driving a material, light or camera property.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PointerChannel {
    /// Index into [`Animation::samplers`].
    pub sampler: usize,
    /// What it drives.
    pub target: PointerTarget,
}

/// The property a [`PointerChannel`] drives (its JSON pointer, resolved).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PointerTarget {
    /// `/materials/N/…`.
    Material(usize, MaterialProperty),
    /// `/extensions/KHR_lights_punctual/lights/N/…`.
    Light(usize, LightProperty),
    /// `/cameras/N/…`.
    Camera(usize, CameraProperty),
}

impl PointerTarget {
    /// Floats per value.
    pub fn components(&self) -> usize {
        match self {
            Self::Material(_, MaterialProperty::BaseColorFactor) => 4,
            Self::Material(_, MaterialProperty::EmissiveFactor)
            | Self::Light(_, LightProperty::Color) => 3,
            _ => 1,
        }
    }
}

/// An animatable material property.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum MaterialProperty {
    /// `pbrMetallicRoughness/baseColorFactor`.
    BaseColorFactor,
    /// `pbrMetallicRoughness/metallicFactor`.
    MetallicFactor,
    /// `pbrMetallicRoughness/roughnessFactor`.
    RoughnessFactor,
    /// `emissiveFactor`.
    EmissiveFactor,
    /// `extensions/KHR_materials_emissive_strength/emissiveStrength`.
    EmissiveStrength,
    /// `alphaCutoff`.
    AlphaCutoff,
    /// `normalTexture/scale`.
    NormalScale,
    /// `occlusionTexture/strength`.
    OcclusionStrength,
    /// `extensions/KHR_materials_ior/ior`.
    Ior,
}

/// An animatable `KHR_lights_punctual` light property.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum LightProperty {
    /// `color`.
    Color,
    /// `intensity`.
    Intensity,
    /// `range`.
    Range,
    /// `spot/innerConeAngle`.
    InnerConeAngle,
    /// `spot/outerConeAngle`.
    OuterConeAngle,
}

/// An animatable camera property.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum CameraProperty {
    /// `perspective/yfov`.
    Yfov,
    /// `perspective/aspectRatio`.
    AspectRatio,
    /// `perspective/znear` or `orthographic/znear`.
    Znear,
    /// `perspective/zfar` or `orthographic/zfar`.
    Zfar,
    /// `orthographic/xmag`.
    Xmag,
    /// `orthographic/ymag`.
    Ymag,
}

impl Animation {
    /// Times that sample the whole animation for bounds: every key time, and `between`
    /// evenly spaced times inside each interval of every sampler (sorted, without repeats,
    /// at most 4096: spread evenly over the duration when there would be more).
    pub fn sample_times(&self, between: usize) -> Vec<f32> {
        let mut times: Vec<f32> = Vec::new();
        for s in &self.samplers {
            times.extend_from_slice(&s.times);
            for w in s.times.windows(2) {
                let step = (w[1] - w[0]) / (between + 1) as f32;
                times.extend((1..=between).map(|i| w[0] + step * i as f32));
            }
        }
        times.retain(|t| t.is_finite());
        times.sort_by(f32::total_cmp);
        times.dedup();
        const MOST: usize = 4096;
        if times.len() > MOST {
            let d = self.duration();
            times = (0..MOST)
                .map(|i| d * i as f32 / (MOST - 1) as f32)
                .collect();
        }
        if times.is_empty() {
            times.push(0.0);
        }
        times
    }

    /// Whether it drives material, light or camera properties (`KHR_animation_pointer`).
    pub fn drives_properties(&self) -> bool {
        !self.pointers.is_empty()
    }

    /// Whether a channel of this animation drives node `node`'s morph weights.
    pub fn morphs(&self, node: usize) -> bool {
        self.channels
            .iter()
            .any(|c| c.node == node && c.property == AnimatedProperty::MorphWeights)
    }

    /// The last keyframe time over all samplers (0 for an empty animation).
    pub fn duration(&self) -> f32 {
        self.samplers
            .iter()
            .filter_map(|s| s.times.last().copied())
            .fold(0.0, f32::max)
    }
}

/// A node's translation, rotation and scale: the local matrix `T · R · S` (scale first).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Trs {
    /// Translation.
    pub translation: Vec3,
    /// Rotation (unit quaternion, glam's `xyzw`).
    pub rotation: Quat,
    /// Scale.
    pub scale: Vec3,
}

impl Trs {
    /// No translation, rotation or scaling.
    pub const IDENTITY: Trs = Trs {
        translation: Vec3::ZERO,
        rotation: Quat::IDENTITY,
        scale: Vec3::ONE,
    };

    /// `T · R · S`.
    pub fn matrix(&self) -> Mat4 {
        Mat4::from_scale_rotation_translation(self.scale, self.rotation, self.translation)
    }
}
