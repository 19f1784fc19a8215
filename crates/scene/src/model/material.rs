//! Materials: the glTF metallic-roughness parameters plus the two lighting models of the
//! course (Phong and Cook-Torrance) derived from them.

use glam::{Mat3, Vec2, Vec3, Vec4};

/// How a material's alpha is interpreted (glTF `alphaMode`).
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub enum AlphaMode {
    /// Alpha is ignored.
    #[default]
    Opaque,
    /// Fragments with alpha below `cutoff` are discarded.
    Mask {
        /// The alpha cutoff (glTF default 0.5).
        cutoff: f32,
    },
    /// Alpha blending.
    Blend,
}

/// `KHR_texture_transform` on one texture reference: `uv' = T·R·S·uv`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TextureTransform {
    /// Translation.
    pub offset: Vec2,
    /// Rotation in radians (counter-clockwise in UV space).
    pub rotation: f32,
    /// Scale.
    pub scale: Vec2,
    /// A texture coordinate set that overrides the reference's `texCoord`.
    pub tex_coord: Option<u32>,
}

impl Default for TextureTransform {
    fn default() -> Self {
        TextureTransform {
            offset: Vec2::ZERO,
            rotation: 0.0,
            scale: Vec2::ONE,
            tex_coord: None,
        }
    }
}

impl TextureTransform {
    /// The 3×3 UV matrix `T·R·S` as the extension defines it.
    pub fn matrix(&self) -> Mat3 {
        let (s, c) = self.rotation.sin_cos();
        let t = Mat3::from_cols(
            Vec3::X,
            Vec3::Y,
            Vec3::new(self.offset.x, self.offset.y, 1.0),
        );
        let r = Mat3::from_cols(Vec3::new(c, -s, 0.0), Vec3::new(s, c, 0.0), Vec3::Z);
        let sc = Mat3::from_diagonal(Vec3::new(self.scale.x, self.scale.y, 1.0));
        t * r * sc
    }
}

/// A material's reference to a texture.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TextureRef {
    /// Index into [`Scene::textures`](crate::Scene::textures).
    pub texture: usize,
    /// Which texture coordinate set to sample with (0 or 1); already overridden by the
    /// transform's `texCoord` when present.
    pub tex_coord: u32,
    /// The `KHR_texture_transform` of this reference, if any.
    pub transform: Option<TextureTransform>,
}

/// Phong parameters (docs/equations.md §S3.8 names in brackets).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PhongParams {
    /// Ambient reflectivity `ρ_a` (linear RGB).
    pub ambient: Vec3,
    /// Diffuse reflectivity `ρ_d`.
    pub diffuse: Vec3,
    /// Specular reflectivity `ρ_s`.
    pub specular: Vec3,
    /// Emitted intensity `I_e`.
    pub emissive: Vec3,
    /// Specular exponent `f`.
    pub shininess: f32,
    /// Whether Schlick's Fresnel term is applied to `ρ_s` (`u_F` = 1 when on, 0 when off).
    pub schlick: bool,
}

impl Default for PhongParams {
    /// The defaults of docs/equations.md §S3.8 (with shininess 1 as scene files should set).
    fn default() -> Self {
        PhongParams {
            ambient: Vec3::splat(0.2),
            diffuse: Vec3::splat(0.8),
            specular: Vec3::ZERO,
            emissive: Vec3::ZERO,
            shininess: 1.0,
            schlick: false,
        }
    }
}

/// Which Fresnel formula Cook-Torrance uses.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum FresnelMode {
    /// The full Fresnel equation with the real index of refraction.
    #[default]
    Full,
    /// Schlick's approximation from `F0`.
    Schlick,
}

/// Cook-Torrance parameters (docs/equations.md §S4.6).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CookTorranceParams {
    /// Ambient reflectivity `ρ_a`.
    pub ambient: Vec3,
    /// Diffuse reflectivity `ρ_d`.
    pub diffuse: Vec3,
    /// Emitted intensity `I_e`.
    pub emissive: Vec3,
    /// Beckmann roughness `m` (≥ 1e-3).
    pub m: f32,
    /// Normal-incidence reflectance `F0` per channel, in `[0, 0.99999]`.
    pub f0: Vec3,
    /// Index of refraction `η` per channel, derived from `f0` by (IV.32) or given directly.
    pub ior: Vec3,
    /// The specular scale `s`.
    pub specular_scale: Vec3,
    /// Full Fresnel or Schlick.
    pub fresnel: FresnelMode,
}

impl Default for CookTorranceParams {
    /// The defaults of docs/equations.md §S4.6 (`m` 0.2, `η` 1.3).
    fn default() -> Self {
        let ior = Vec3::splat(1.3);
        CookTorranceParams {
            ambient: Vec3::splat(0.2),
            diffuse: Vec3::splat(0.8),
            emissive: Vec3::ZERO,
            m: 0.2,
            f0: f0_from_ior(ior),
            ior,
            specular_scale: Vec3::ONE,
            fresnel: FresnelMode::Full,
        }
    }
}

/// `F0 = ((η − 1)/(η + 1))²` per channel (docs/equations.md IV.32).
pub fn f0_from_ior(ior: Vec3) -> Vec3 {
    let r = (ior - Vec3::ONE) / (ior + Vec3::ONE);
    r * r
}

/// `η = (1 + √F0)/(1 − √F0)` per channel with `F0` clamped to `[0, 0.99999]` (IV.32).
pub fn ior_from_f0(f0: Vec3) -> Vec3 {
    let s = f0.clamp(Vec3::ZERO, Vec3::splat(0.99999)).powf(0.5);
    (Vec3::ONE + s) / (Vec3::ONE - s)
}

/// A material: the glTF metallic-roughness description and the derived Phong and
/// Cook-Torrance parameters (see the crate docs for the mapping and the `extras` override).
#[derive(Clone, Debug, PartialEq)]
pub struct Material {
    /// The name in the file, if any.
    pub name: Option<String>,
    /// Linear RGBA base colour factor.
    pub base_color_factor: Vec4,
    /// Base colour texture (sRGB).
    pub base_color_texture: Option<TextureRef>,
    /// Metalness factor in `[0, 1]`.
    pub metallic_factor: f32,
    /// Perceptual roughness factor in `[0, 1]`.
    pub roughness_factor: f32,
    /// Metallic (B) / roughness (G) texture (linear).
    pub metallic_roughness_texture: Option<TextureRef>,
    /// Tangent-space normal map (linear).
    pub normal_texture: Option<TextureRef>,
    /// The normal map's `scale`.
    pub normal_scale: f32,
    /// Ambient occlusion texture, red channel (linear).
    pub occlusion_texture: Option<TextureRef>,
    /// The occlusion `strength`.
    pub occlusion_strength: f32,
    /// Linear RGB emissive factor.
    pub emissive_factor: Vec3,
    /// `KHR_materials_emissive_strength` multiplier (1 when absent).
    pub emissive_strength: f32,
    /// Emissive texture (sRGB).
    pub emissive_texture: Option<TextureRef>,
    /// Alpha mode and cutoff.
    pub alpha_mode: AlphaMode,
    /// Whether back faces are lit and not culled.
    pub double_sided: bool,
    /// `KHR_materials_unlit`: shade with the base colour only.
    pub unlit: bool,
    /// `KHR_materials_ior`: the index of refraction of the dielectric part (1.5 when absent;
    /// 0 stands for infinity, as the extension says).
    pub ior: f32,
    /// Phong parameters.
    pub phong: PhongParams,
    /// Cook-Torrance parameters.
    pub cook_torrance: CookTorranceParams,
    /// The course's bump map (docs/textures.md §5): a height texture (red channel, linear) whose
    /// slopes perturb the normal by Blinn's formula (VI.5). Not a glTF field: set it in code
    /// or through `extras.ashlight`. A normal texture takes precedence.
    pub height_texture: Option<TextureRef>,
    /// Height (in scene units) of a texel value of 1 in [`Material::height_texture`].
    pub height_scale: f32,
    /// Mirror reflectivity of the environment map for Phong materials: `k_m · env(r)` is
    /// added, with `r` the view reflection direction (docs/textures.md §6).
    pub mirror: Vec3,
}

impl Default for Material {
    /// The glTF default material (white, metallic 1, roughness 1) with derived parameters.
    fn default() -> Self {
        let mut m = Material {
            name: None,
            base_color_factor: Vec4::ONE,
            base_color_texture: None,
            metallic_factor: 1.0,
            roughness_factor: 1.0,
            metallic_roughness_texture: None,
            normal_texture: None,
            normal_scale: 1.0,
            occlusion_texture: None,
            occlusion_strength: 1.0,
            emissive_factor: Vec3::ZERO,
            emissive_strength: 1.0,
            emissive_texture: None,
            alpha_mode: AlphaMode::Opaque,
            double_sided: false,
            unlit: false,
            ior: 1.5,
            phong: PhongParams::default(),
            cook_torrance: CookTorranceParams::default(),
            height_texture: None,
            height_scale: 0.0,
            mirror: Vec3::ZERO,
        };
        m.derive_lighting_params();
        m
    }
}

impl Material {
    /// The emitted radiance factor: `emissive_factor × emissive_strength`.
    pub fn emission(&self) -> Vec3 {
        self.emissive_factor * self.emissive_strength
    }

    /// The dielectric part's reflectance at normal incidence, `((ior − 1)/(ior + 1))²`:
    /// 0.04 for the default 1.5, 1 for `ior = 0` (infinity).
    pub fn dielectric_f0(&self) -> f32 {
        ((self.ior - 1.0) / (self.ior + 1.0)).powi(2)
    }

    /// Recomputes [`Material::phong`] and [`Material::cook_torrance`] from the glTF factors
    /// with the mapping documented at the crate root.
    pub fn derive_lighting_params(&mut self) {
        let base = self.base_color_factor.truncate();
        let metallic = self.metallic_factor.clamp(0.0, 1.0);
        let roughness = self.roughness_factor.clamp(0.0, 1.0);
        let alpha = roughness * roughness;
        let diffuse = base * (1.0 - metallic);
        let f0 = Vec3::splat(self.dielectric_f0()).lerp(base, metallic);
        let emissive = self.emission();
        self.phong = PhongParams {
            ambient: diffuse,
            diffuse,
            specular: f0,
            emissive,
            shininess: 2.0 / (alpha * alpha).max(1e-4) - 2.0,
            schlick: true,
        };
        let f0 = f0.clamp(Vec3::ZERO, Vec3::splat(0.99999));
        self.cook_torrance = CookTorranceParams {
            ambient: diffuse,
            diffuse,
            emissive,
            m: alpha.max(1e-3),
            f0,
            ior: ior_from_f0(f0),
            specular_scale: Vec3::ONE,
            fresnel: FresnelMode::Full,
        };
    }
}
