//! glTF 2.0 import (`.gltf` with external files or data URIs, and `.glb`).
//!
//! The pipeline: split the container ([`container`]) → parse the JSON → reject unsupported
//! required extensions ([`extensions`]) → validate with the `gltf` crate → resolve buffers
//! ([`buffers`]) and decode compressed views ([`meshopt`]) → decode images ([`images`]) →
//! materials ([`materials`]) → meshes ([`meshes`], reading through [`accessors`]) → nodes,
//! cameras, lights ([`nodes`]) → specular-glossiness textures converted ([`spec_gloss`]) →
//! skins and animations ([`animation`]) → tangents and bounds.

mod accessors;
mod animation;
mod buffers;
mod container;
pub mod extensions;
mod images;
mod materials;
mod meshes;
mod meshopt;
mod morph;
mod nodes;
mod pointer;
mod rigging;
mod spec_gloss;
mod uri;

use std::path::{Path, PathBuf};

use crate::error::SceneError;
use crate::model::{ColorSpace, Material, Sampler, Scene, Texture};
use crate::options::LoadOptions;
use crate::tangents;

/// State shared by the import steps.
pub(crate) struct Ctx {
    pub file: PathBuf,
    pub base_dir: Option<PathBuf>,
    pub options: LoadOptions,
    pub warnings: Vec<String>,
    /// The index of the material variant to draw (`LoadOptions::variant`), if any.
    pub variant: Option<u32>,
    /// Per glTF texture, the image it samples: `EXT_texture_webp`'s source where given,
    /// else `source`; `None` where neither names an image (an extension ashlight does not
    /// implement, such as `KHR_texture_basisu`, supplies it), so materials draw without it.
    pub texture_images: Vec<Option<usize>>,
    /// Materials whose specular-glossiness textures are converted once the images are
    /// decoded (spec_gloss.rs).
    pub spec_gloss_bakes: Vec<spec_gloss::PendingBake>,
    /// The `KHR_animation_pointer` channels taken out of the JSON (pointer.rs).
    pub pointer_channels: Vec<pointer::RawPointer>,
}

impl Ctx {
    /// The state of an import of `file` with `options`, nothing read yet.
    fn new(file: PathBuf, base_dir: Option<PathBuf>, options: LoadOptions) -> Self {
        Self {
            file,
            base_dir,
            options,
            warnings: Vec::new(),
            variant: None,
            texture_images: Vec::new(),
            spec_gloss_bakes: Vec::new(),
            pointer_channels: Vec::new(),
        }
    }

    /// Where this file's external URIs are looked up, and the tree they must stay inside.
    pub fn uri_base(&self) -> uri::UriBase<'_> {
        uri::UriBase {
            dir: self.base_dir.as_deref(),
            root: self.options.asset_root.as_deref(),
        }
    }

    /// Records a non-fatal problem.
    pub fn warn(&mut self, message: String) {
        self.warnings.push(message);
    }
}

/// Reads and imports a `.gltf` or `.glb` file.
pub(crate) fn load_path(path: &Path, options: &LoadOptions) -> Result<Scene, SceneError> {
    let bytes = std::fs::read(path).map_err(|source| SceneError::Io {
        file: path.into(),
        source,
    })?;
    let expect_glb = path
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("glb"));
    let base_dir = path.parent().map(Path::to_path_buf);
    import(&bytes, path.into(), base_dir, expect_glb, options)
}

/// Imports glTF from memory.
pub(crate) fn load_slice(
    bytes: &[u8],
    base_dir: Option<&Path>,
    options: &LoadOptions,
) -> Result<Scene, SceneError> {
    import(
        bytes,
        PathBuf::from("<memory>"),
        base_dir.map(Path::to_path_buf),
        false,
        options,
    )
}

fn import(
    bytes: &[u8],
    file: PathBuf,
    base_dir: Option<PathBuf>,
    expect_glb: bool,
    options: &LoadOptions,
) -> Result<Scene, SceneError> {
    let mut ctx = Ctx::new(file, base_dir, options.clone());
    let parts = container::split(bytes, &ctx.file, expect_glb)?;
    let (doc, extensions_required) = document(parts.json, &mut ctx)?;
    let variants: Vec<String> = doc
        .variants()
        .map(|v| v.map(|v| v.name().to_owned()).collect())
        .unwrap_or_default();
    ctx.variant = chosen_variant(&variants, &ctx)?;
    let extensions_used: Vec<String> = doc.extensions_used().map(str::to_owned).collect();
    extensions::warn_unsupported_used(&extensions_used, &mut ctx);

    let buffers = buffers::load_buffers(&doc, parts.bin, &ctx)?;
    let decoded = meshopt::decode_views(&doc, &buffers, &ctx)?;
    let reader = accessors::Reader {
        buffers: &buffers,
        decoded: &decoded,
        file: ctx.file.clone(),
        max_elements: ctx.options.max_accessor_elements,
    };
    let nodes = nodes::load_nodes(&doc, &mut ctx)?;
    let roots = nodes::scene_roots(&doc, &nodes, &ctx)?;
    let mut usage = vec![None; doc.textures().len()];
    let mut materials = materials::load_materials(&doc, &mut usage, &mut ctx)?;
    // The images decode on the other workers while this one reads the meshes (and makes
    // their tangents): both take milliseconds to tens of them.
    let image_ctx = Ctx::new(ctx.file.clone(), ctx.base_dir.clone(), ctx.options.clone());
    let load_images = || images::load_images(&doc, &buffers, &image_ctx);
    let load_meshes = |ctx: &mut Ctx| -> Result<_, SceneError> {
        let mut meshes = meshes::load_meshes(&doc, &reader, ctx)?;
        if ctx.options.generate_tangents {
            add_tangents(&mut meshes.0, &materials, ctx);
        }
        Ok(meshes)
    };
    let (images, meshes) = if ctx.options.parallel_images {
        rayon::join(load_images, || load_meshes(&mut ctx))
    } else {
        (load_images(), load_meshes(&mut ctx))
    };
    let (images, (mut meshes, node_meshes)) = (images?, meshes?);
    let mut nodes = nodes;
    for (node, mesh) in node_meshes {
        nodes[node].mesh = Some(mesh);
    }
    let mut textures: Vec<Texture> = doc
        .textures()
        .map(|t| {
            let color_space = usage[t.index()].unwrap_or(ColorSpace::Linear);
            let Some(image_index) = ctx.texture_images[t.index()] else {
                // No material samples it (materials.rs drops the references); a
                // placeholder keeps the texture indices.
                let name = t.name().unwrap_or("texture without a source");
                return Texture::from_rgba8(name, (1, 1), vec![255; 4], color_space);
            };
            Texture {
                name: t.name().map(str::to_owned),
                image_index,
                image: images[image_index].clone(),
                sampler: sampler(&t.sampler()),
                color_space,
            }
        })
        .collect();
    let bakes = std::mem::take(&mut ctx.spec_gloss_bakes);
    spec_gloss::bake(&bakes, &mut materials, &mut textures, &mut ctx.warnings);
    let (skins, animations) = rigging::load(&doc, &reader, &nodes, &mut meshes, &mut ctx)?;

    for w in &ctx.warnings {
        tracing::warn!(file = %ctx.file.display(), "{w}");
    }
    let mut scene = Scene {
        nodes,
        roots,
        meshes,
        materials,
        default_material: Material::default(),
        textures,
        cameras: nodes::load_cameras(&doc),
        lights: nodes::load_lights(&doc),
        skins,
        animations,
        bounds: Default::default(),
        variants,
        extensions_used,
        extensions_required,
        warnings: ctx.warnings,
    };
    scene.update_bounds();
    Ok(scene)
}

/// MikkTSpace tangents for primitives whose material has a normal map but that carry none.
fn add_tangents(meshes: &mut [crate::model::Mesh], materials: &[Material], ctx: &mut Ctx) {
    for (mi, mesh) in meshes.iter_mut().enumerate() {
        for (pi, prim) in mesh.primitives.iter_mut().enumerate() {
            let Some(normal_map) = prim
                .material
                .and_then(|m| materials.get(m))
                .and_then(|m| m.normal_texture)
            else {
                continue;
            };
            if !prim.tangents.is_empty() || !prim.topology.is_triangles() {
                continue;
            }
            if !tangents::generate_tangents(prim, normal_map.tex_coord) {
                ctx.warn(format!(
                    "mesh {mi} primitive {pi}: normal-mapped but tangents could not be generated \
                     (missing or non-finite TEXCOORD_{} or normals)",
                    normal_map.tex_coord
                ));
            }
        }
    }
}

fn sampler(s: &gltf::texture::Sampler) -> Sampler {
    use crate::model::{Filter, MipmapFilter, Wrap};
    use gltf::texture::{MagFilter, MinFilter, WrappingMode};
    let wrap = |w: WrappingMode| match w {
        WrappingMode::ClampToEdge => Wrap::ClampToEdge,
        WrappingMode::MirroredRepeat => Wrap::MirroredRepeat,
        WrappingMode::Repeat => Wrap::Repeat,
    };
    let (min_filter, mipmap_filter) = match s.min_filter() {
        None => (Filter::Linear, MipmapFilter::Linear),
        Some(MinFilter::Nearest) => (Filter::Nearest, MipmapFilter::None),
        Some(MinFilter::Linear) => (Filter::Linear, MipmapFilter::None),
        Some(MinFilter::NearestMipmapNearest) => (Filter::Nearest, MipmapFilter::Nearest),
        Some(MinFilter::LinearMipmapNearest) => (Filter::Linear, MipmapFilter::Nearest),
        Some(MinFilter::NearestMipmapLinear) => (Filter::Nearest, MipmapFilter::Linear),
        Some(MinFilter::LinearMipmapLinear) => (Filter::Linear, MipmapFilter::Linear),
    };
    Sampler {
        mag_filter: match s.mag_filter() {
            Some(MagFilter::Nearest) => Filter::Nearest,
            _ => Filter::Linear,
        },
        min_filter,
        mipmap_filter,
        wrap_s: wrap(s.wrap_s()),
        wrap_t: wrap(s.wrap_t()),
    }
}

/// Checks done before the `gltf` crate's validation, which indexes the accessor array with a
/// primitive's POSITION index unchecked.
fn precheck(root: &gltf::json::Root, ctx: &Ctx) -> Result<(), SceneError> {
    let mut problems = Vec::new();
    for (mi, mesh) in root.meshes.iter().enumerate() {
        for (pi, prim) in mesh.primitives.iter().enumerate() {
            for (semantic, index) in &prim.attributes {
                if index.value() >= root.accessors.len() {
                    let name = match semantic {
                        gltf::json::validation::Checked::Valid(s) => s.to_string(),
                        gltf::json::validation::Checked::Invalid => "?".into(),
                    };
                    problems.push(format!(
                        "meshes[{mi}].primitives[{pi}].attributes[\"{name}\"]: accessor {} out of bounds",
                        index.value()
                    ));
                }
            }
        }
    }
    problems.extend(image_problems(root));
    refuse_if_any(problems, ctx)
}

/// `Ok` without `problems`, else the file refused as invalid with all of them.
fn refuse_if_any(problems: Vec<String>, ctx: &Ctx) -> Result<(), SceneError> {
    if problems.is_empty() {
        Ok(())
    } else {
        Err(SceneError::Invalid {
            file: ctx.file.clone(),
            problems,
        })
    }
}

/// What the `gltf` crate would unwrap about images: each has a `uri` or a `bufferView`, and
/// one in a buffer view names its `mimeType` (both required by the specification).
fn image_problems(root: &gltf::json::Root) -> Vec<String> {
    let mut problems = Vec::new();
    for (i, image) in root.images.iter().enumerate() {
        match (&image.uri, &image.buffer_view) {
            (None, None) => problems.push(format!("images[{i}]: neither uri nor bufferView")),
            (_, Some(view)) if view.value() >= root.buffer_views.len() => problems.push(format!(
                "images[{i}].bufferView: buffer view {} out of bounds",
                view.value()
            )),
            (_, Some(_)) if image.mime_type.is_none() => problems.push(format!(
                "images[{i}]: stored in a bufferView without a mimeType"
            )),
            _ => {}
        }
    }
    problems
}

/// The glTF document of `json`, checked (required extensions, what the `gltf` crate would
/// unwrap, its validation as the specification allows), and its required extensions.
fn document(json: &[u8], ctx: &mut Ctx) -> Result<(gltf::Document, Vec<String>), SceneError> {
    let (mut root, pointers) = parse_root(json).map_err(|source| SceneError::Json {
        file: ctx.file.clone(),
        source,
    })?;
    ctx.pointer_channels = pointers;
    // ashlight decides which required extensions it supports (the `gltf` crate's own list
    // lacks KHR_mesh_quantization), so they are checked here and hidden from its validation.
    let extensions_required = std::mem::take(&mut root.extensions_required);
    extensions::check_required(&extensions_required, ctx)?;
    precheck(&root, ctx)?;
    validate(&root, ctx)?;
    ctx.texture_images = root
        .textures
        .iter()
        .map(|t| texture_image(t, root.images.len()))
        .collect();
    Ok((
        gltf::Document::from_json_without_validation(root),
        extensions_required,
    ))
}

/// The image texture `t` samples among `images` images: its `EXT_texture_webp` source
/// (preferred, as the Khronos Sample Viewer does) or its `source`, where in range.
fn texture_image(t: &gltf::json::Texture, images: usize) -> Option<usize> {
    let webp = t
        .extensions
        .as_ref()
        .and_then(|e| e.others.get("EXT_texture_webp"))
        .and_then(|w| w.get("source"))
        .and_then(serde_json::Value::as_u64)
        .and_then(|i| usize::try_from(i).ok());
    [webp, Some(t.source.value())]
        .into_iter()
        .flatten()
        .find(|&i| i < images)
}

/// The index among `variants` of the variant `LoadOptions::variant` names.
fn chosen_variant(variants: &[String], ctx: &Ctx) -> Result<Option<u32>, SceneError> {
    let Some(name) = &ctx.options.variant else {
        return Ok(None);
    };
    match variants.iter().position(|v| v == name) {
        Some(i) => Ok(Some(i as u32)),
        None => Err(SceneError::NoSuchVariant {
            file: ctx.file.clone(),
            variant: name.clone(),
            available: if variants.is_empty() {
                "none".into()
            } else {
                variants.join(", ")
            },
        }),
    }
}

/// The glTF JSON, and its `KHR_animation_pointer` channels (taken out: the `gltf` crate
/// refuses channels without a node). JSON does not tell integers from floats: a file may
/// write an index or a count as `1.0`, which the `gltf` crate's integer fields refuse; when
/// the fast parse fails, such numbers are made integers and the parse is tried again (a file
/// with no such number fails with the first error).
type ParsedRoot = (gltf::json::Root, Vec<pointer::RawPointer>);

fn parse_root(json: &[u8]) -> Result<ParsedRoot, gltf::json::Error> {
    let pointers_named = json.windows(21).any(|w| w == b"KHR_animation_pointer");
    let first = match gltf::json::Root::from_slice(json) {
        Ok(root) if !pointers_named => return Ok((root, Vec::new())),
        Ok(_) => None,
        Err(e) => Some(e),
    };
    let mut value = serde_json::from_slice::<serde_json::Value>(json)?;
    let pointers = pointer::take_pointer_channels(&mut value);
    let parsed = serde_json::from_value::<gltf::json::Root>(value.clone());
    match (parsed, first) {
        (Ok(root), _) => Ok((root, pointers)),
        (Err(e), first) => {
            if !integral_floats_to_integers(&mut value) {
                return Err(first.unwrap_or(e));
            }
            let root = serde_json::from_value(value).map_err(|e2| first.unwrap_or(e2))?;
            Ok((root, pointers))
        }
    }
}

/// Rewrites every float with an integral value (within ±2⁵³) as an integer; whether any was.
fn integral_floats_to_integers(value: &mut serde_json::Value) -> bool {
    use serde_json::Value;
    match value {
        Value::Number(n) if n.is_f64() => {
            let f = n.as_f64().unwrap_or(f64::NAN);
            if f.fract() == 0.0 && f.abs() <= 9_007_199_254_740_992.0 {
                *value = Value::from(f as i64);
                return true;
            }
            false
        }
        Value::Array(items) => items
            .iter_mut()
            .fold(false, |any, v| integral_floats_to_integers(v) | any),
        Value::Object(fields) => fields
            .values_mut()
            .fold(false, |any, v| integral_floats_to_integers(v) | any),
        _ => false,
    }
}

/// The `gltf` crate's validation, less what the glTF 2.0 specification allows and the
/// crate's validation refuses: an accessor without `bufferView` (zero-initialised,
/// typically with `sparse` on top) and a texture without `source` (an extension supplies
/// its image).
fn validate(root: &gltf::json::Root, ctx: &Ctx) -> Result<(), SceneError> {
    use gltf::json::validation::{Error, Validate};
    let mut problems = Vec::new();
    root.validate(root, gltf::json::Path::new, &mut |path, error| {
        let path = path().as_str().to_owned();
        let allowed = matches!(error, Error::Missing)
            && ((path.starts_with("accessors[") && path.ends_with("].bufferView"))
                || (path.starts_with("textures[") && path.ends_with("].source")));
        if !allowed {
            problems.push(format!("{path}: {error}"));
        }
    });
    refuse_if_any(problems, ctx)
}
