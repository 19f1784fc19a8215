//! glTF materials → [`Material`], texture colour spaces, and the `extras.ashlight` override.

use std::path::Path;

use glam::{Vec2, Vec3, Vec4};
use serde::Deserialize;

use super::Ctx;
use crate::error::SceneError;
use crate::model::{
    f0_from_ior, ior_from_f0, AlphaMode, ColorSpace, CookTorranceParams, FresnelMode, Material,
    PhongParams, TextureRef, TextureTransform,
};

/// Converts every material; records in `usage[texture]` the colour space each use implies.
pub(crate) fn load_materials(
    doc: &gltf::Document,
    usage: &mut [Option<ColorSpace>],
    ctx: &mut Ctx,
) -> Result<Vec<Material>, SceneError> {
    let mut out = Vec::new();
    for m in doc.materials() {
        let index = m.index().unwrap_or(out.len());
        out.push(convert(&m, index, usage, ctx)?);
    }
    Ok(out)
}

fn note_usage(
    usage: &mut [Option<ColorSpace>],
    r: &Option<TextureRef>,
    space: ColorSpace,
    ctx: &mut Ctx,
) {
    let Some(r) = r else { return };
    if let Some(slot) = usage.get_mut(r.texture) {
        match slot {
            None => *slot = Some(space),
            Some(s) if *s == space => {}
            Some(_) => {
                ctx.warn(format!(
                    "texture {} is used both as colour (sRGB) and as data (linear); treating it as sRGB",
                    r.texture
                ));
                *slot = Some(ColorSpace::Srgb);
            }
        }
    }
}

fn convert(
    m: &gltf::Material,
    index: usize,
    usage: &mut [Option<ColorSpace>],
    ctx: &mut Ctx,
) -> Result<Material, SceneError> {
    let pbr = m.pbr_metallic_roughness();
    let info_ref = |i: Option<gltf::texture::Info>, ctx: &mut Ctx| {
        i.and_then(|i| {
            let transform = i.texture_transform().map(|t| TextureTransform {
                offset: Vec2::from(t.offset()),
                rotation: t.rotation(),
                scale: Vec2::from(t.scale()),
                tex_coord: t.tex_coord(),
            });
            make_ref(i.texture().index(), i.tex_coord(), transform, index, ctx)
        })
    };
    let spec_gloss = m.pbr_specular_glossiness();
    let (base_color_texture, metallic_roughness_texture) = match &spec_gloss {
        // Converted to metallic-roughness (spec_gloss.rs): the diffuse texture stands for
        // the base colour's; with a specular-glossiness texture both are converted texel by
        // texel once the images are decoded.
        Some(sg) => {
            let diffuse = info_ref(sg.diffuse_texture(), ctx);
            if let Some(specular_glossiness) = info_ref(sg.specular_glossiness_texture(), ctx) {
                ctx.spec_gloss_bakes.push(super::spec_gloss::PendingBake {
                    material: index,
                    diffuse,
                    specular_glossiness,
                    diffuse_factor: Vec4::from(sg.diffuse_factor()),
                    specular_factor: Vec3::from(sg.specular_factor()),
                    glossiness_factor: sg.glossiness_factor(),
                    overridden: m.extras().is_some(),
                });
            }
            (diffuse, None)
        }
        None => (
            info_ref(pbr.base_color_texture(), ctx),
            info_ref(pbr.metallic_roughness_texture(), ctx),
        ),
    };
    let (base_color_factor, metallic_factor, roughness_factor) = match &spec_gloss {
        Some(sg) => super::spec_gloss::to_metallic_roughness(
            Vec4::from(sg.diffuse_factor()),
            Vec3::from(sg.specular_factor()),
            sg.glossiness_factor(),
        ),
        None => (
            Vec4::from(pbr.base_color_factor()),
            pbr.metallic_factor(),
            pbr.roughness_factor(),
        ),
    };
    let emissive_texture = info_ref(m.emissive_texture(), ctx);
    let normal = m.normal_texture();
    let normal_texture = normal.as_ref().and_then(|n| {
        let t = raw_transform(n.extension_value("KHR_texture_transform"));
        make_ref(n.texture().index(), n.tex_coord(), t, index, ctx)
    });
    let occlusion = m.occlusion_texture();
    let occlusion_texture = occlusion.as_ref().and_then(|o| {
        let t = raw_transform(o.extension_value("KHR_texture_transform"));
        make_ref(o.texture().index(), o.tex_coord(), t, index, ctx)
    });
    note_usage(usage, &base_color_texture, ColorSpace::Srgb, ctx);
    note_usage(usage, &emissive_texture, ColorSpace::Srgb, ctx);
    note_usage(usage, &metallic_roughness_texture, ColorSpace::Linear, ctx);
    note_usage(usage, &normal_texture, ColorSpace::Linear, ctx);
    note_usage(usage, &occlusion_texture, ColorSpace::Linear, ctx);

    let alpha_mode = match m.alpha_mode() {
        gltf::material::AlphaMode::Opaque => AlphaMode::Opaque,
        gltf::material::AlphaMode::Mask => AlphaMode::Mask {
            cutoff: m.alpha_cutoff().unwrap_or(0.5),
        },
        gltf::material::AlphaMode::Blend => AlphaMode::Blend,
    };
    let mut mat = Material {
        name: m.name().map(str::to_owned),
        base_color_factor,
        base_color_texture,
        metallic_factor,
        roughness_factor,
        metallic_roughness_texture,
        normal_texture,
        normal_scale: normal.as_ref().map_or(1.0, |n| n.scale()),
        occlusion_texture,
        occlusion_strength: occlusion.as_ref().map_or(1.0, |o| o.strength()),
        emissive_factor: Vec3::from(m.emissive_factor()),
        emissive_strength: m.emissive_strength().unwrap_or(1.0),
        emissive_texture,
        alpha_mode,
        double_sided: m.double_sided(),
        unlit: m.unlit(),
        ior: m
            .ior()
            .filter(|i| i.is_finite() && (*i == 0.0 || *i >= 1.0))
            .unwrap_or(1.5),
        ..Material::default()
    };
    mat.derive_lighting_params();
    if let Some(raw) = m.extras() {
        apply_override(&mut mat, raw.get(), index, ctx)?;
    }
    Ok(mat)
}

/// A material's reference to `texture`, or `None` (with a warning) when the texture has no
/// image ashlight can decode.
fn make_ref(
    texture: usize,
    tex_coord: u32,
    transform: Option<TextureTransform>,
    material: usize,
    ctx: &mut Ctx,
) -> Option<TextureRef> {
    if ctx.texture_images.get(texture).is_some_and(Option::is_none) {
        ctx.warn(format!(
            "material {material}: texture {texture} has no source ashlight can decode (an \
             extension supplies its image); drawn without it"
        ));
        return None;
    }
    let tex_coord = transform.and_then(|t| t.tex_coord).unwrap_or(tex_coord);
    if tex_coord > 1 {
        ctx.warn(format!(
            "material {material}: texture {texture} uses TEXCOORD_{tex_coord}; only sets 0 and 1 are imported"
        ));
    }
    Some(TextureRef {
        texture,
        tex_coord,
        transform,
    })
}

#[derive(Deserialize)]
#[serde(rename_all = "camelCase")]
struct RawTransform {
    offset: Option<[f32; 2]>,
    rotation: Option<f32>,
    scale: Option<[f32; 2]>,
    tex_coord: Option<u32>,
}

/// `KHR_texture_transform` from raw extension JSON (normal and occlusion references, which the
/// `gltf` crate does not type). Malformed objects are ignored.
fn raw_transform(v: Option<&serde_json::Value>) -> Option<TextureTransform> {
    let t: RawTransform = serde_json::from_value(v?.clone()).ok()?;
    Some(TextureTransform {
        offset: Vec2::from(t.offset.unwrap_or([0.0, 0.0])),
        rotation: t.rotation.unwrap_or(0.0),
        scale: Vec2::from(t.scale.unwrap_or([1.0, 1.0])),
        tex_coord: t.tex_coord,
    })
}

// ---- extras.ashlight override ------------------------------------------------------------

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct Override {
    phong: Option<PhongOverride>,
    cook_torrance: Option<CookTorranceOverride>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct PhongOverride {
    ambient: Option<[f32; 3]>,
    diffuse: Option<[f32; 3]>,
    specular: Option<[f32; 3]>,
    emissive: Option<[f32; 3]>,
    shininess: Option<f32>,
    schlick: Option<bool>,
}

#[derive(Deserialize)]
#[serde(untagged)]
enum Rgb {
    Scalar(f32),
    Triple([f32; 3]),
}

impl Rgb {
    fn vec(&self) -> Vec3 {
        match self {
            Rgb::Scalar(s) => Vec3::splat(*s),
            Rgb::Triple(t) => Vec3::from(*t),
        }
    }
}

#[derive(Deserialize)]
#[serde(rename_all = "lowercase")]
enum FresnelJson {
    Full,
    Schlick,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct CookTorranceOverride {
    ambient: Option<[f32; 3]>,
    diffuse: Option<[f32; 3]>,
    emissive: Option<[f32; 3]>,
    m: Option<f32>,
    ior: Option<Rgb>,
    f0: Option<Rgb>,
    specular_scale: Option<Rgb>,
    fresnel: Option<FresnelJson>,
}

/// Builds the errors of one material's override.
struct OverrideCheck<'a> {
    file: &'a Path,
    material: usize,
}

impl OverrideCheck<'_> {
    /// A [`SceneError::BadMaterialOverride`] saying `reason`.
    fn bad(&self, reason: String) -> SceneError {
        SceneError::BadMaterialOverride {
            file: self.file.to_owned(),
            material: self.material,
            reason,
        }
    }

    /// The colour `c`, if given, checked to be finite and non-negative.
    fn colour(&self, name: &str, c: Option<[f32; 3]>) -> Result<Option<Vec3>, SceneError> {
        match c {
            Some(c) if c.iter().all(|x| x.is_finite() && *x >= 0.0) => Ok(Some(Vec3::from(c))),
            Some(c) => Err(self.bad(format!("{name} {c:?} must be finite and non-negative"))),
            None => Ok(None),
        }
    }
}

/// Applies `extras.ashlight` (see the crate docs for the JSON form) to `mat`.
/// Other keys of `extras` are left alone.
pub(crate) fn apply_override(
    mat: &mut Material,
    extras_json: &str,
    material: usize,
    ctx: &Ctx,
) -> Result<(), SceneError> {
    let check = OverrideCheck {
        file: &ctx.file,
        material,
    };
    let Some(o) = parse_override(extras_json, &check)? else {
        return Ok(());
    };
    if let Some(p) = o.phong {
        apply_phong(&mut mat.phong, p, &check)?;
    }
    if let Some(c) = o.cook_torrance {
        apply_cook_torrance(&mut mat.cook_torrance, c, &check)?;
    }
    Ok(())
}

/// The `ashlight` key of the extras JSON object, parsed; `None` when the extras are not an
/// object or have no such key.
fn parse_override(
    extras_json: &str,
    check: &OverrideCheck,
) -> Result<Option<Override>, SceneError> {
    let Ok(serde_json::Value::Object(map)) = serde_json::from_str::<serde_json::Value>(extras_json)
    else {
        return Ok(None);
    };
    let Some(v) = map.get("ashlight") else {
        return Ok(None);
    };
    serde_json::from_value(v.clone())
        .map(Some)
        .map_err(|e| check.bad(e.to_string()))
}

/// Applies the `phong` part of an override, checking each value.
fn apply_phong(
    ph: &mut PhongParams,
    p: PhongOverride,
    check: &OverrideCheck,
) -> Result<(), SceneError> {
    if let Some(c) = check.colour("phong.ambient", p.ambient)? {
        ph.ambient = c;
    }
    if let Some(c) = check.colour("phong.diffuse", p.diffuse)? {
        ph.diffuse = c;
    }
    if let Some(c) = check.colour("phong.specular", p.specular)? {
        ph.specular = c;
    }
    if let Some(c) = check.colour("phong.emissive", p.emissive)? {
        ph.emissive = c;
    }
    if let Some(s) = p.shininess {
        if !(s.is_finite() && s >= 0.0) {
            return Err(check.bad(format!("phong.shininess {s} must be finite and >= 0")));
        }
        ph.shininess = s;
    }
    if let Some(s) = p.schlick {
        ph.schlick = s;
    }
    Ok(())
}

/// Applies the `cook_torrance` part of an override, checking each value.
fn apply_cook_torrance(
    ct: &mut CookTorranceParams,
    c: CookTorranceOverride,
    check: &OverrideCheck,
) -> Result<(), SceneError> {
    if let Some(v) = check.colour("cook_torrance.ambient", c.ambient)? {
        ct.ambient = v;
    }
    if let Some(v) = check.colour("cook_torrance.diffuse", c.diffuse)? {
        ct.diffuse = v;
    }
    if let Some(v) = check.colour("cook_torrance.emissive", c.emissive)? {
        ct.emissive = v;
    }
    if let Some(m) = c.m {
        if !(m.is_finite() && m >= 1e-3) {
            return Err(check.bad(format!("cook_torrance.m {m} must be >= 0.001")));
        }
        ct.m = m;
    }
    apply_ior_or_f0(ct, c.ior, c.f0, check)?;
    if let Some(s) = c.specular_scale {
        let s = s.vec();
        if !(s.is_finite() && s.min_element() >= 0.0) {
            return Err(check.bad(format!("cook_torrance.specular_scale {s} must be >= 0")));
        }
        ct.specular_scale = s;
    }
    if let Some(f) = c.fresnel {
        ct.fresnel = match f {
            FresnelJson::Full => FresnelMode::Full,
            FresnelJson::Schlick => FresnelMode::Schlick,
        };
    }
    Ok(())
}

/// Sets the Cook-Torrance index of refraction and `f0` from whichever of the two is given
/// (one at most), deriving the other.
fn apply_ior_or_f0(
    ct: &mut CookTorranceParams,
    ior: Option<Rgb>,
    f0: Option<Rgb>,
    check: &OverrideCheck,
) -> Result<(), SceneError> {
    match (ior, f0) {
        (Some(_), Some(_)) => {
            return Err(check.bad("give cook_torrance.ior or cook_torrance.f0, not both".into()))
        }
        (Some(ior), None) => {
            let ior = ior.vec();
            if !(ior.is_finite() && ior.min_element() > 0.0) {
                return Err(check.bad(format!("cook_torrance.ior {ior} must be > 0")));
            }
            ct.ior = ior;
            ct.f0 = f0_from_ior(ior);
        }
        (None, Some(f0)) => {
            let f0 = f0.vec();
            if !(f0.is_finite() && f0.min_element() >= 0.0 && f0.max_element() < 1.0) {
                return Err(check.bad(format!("cook_torrance.f0 {f0} must be in [0, 1)")));
            }
            let f0 = f0.min(Vec3::splat(0.99999));
            ct.f0 = f0;
            ct.ior = ior_from_f0(f0);
        }
        (None, None) => {}
    }
    Ok(())
}
