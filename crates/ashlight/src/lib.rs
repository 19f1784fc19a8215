//! `ashlight`: the library facade.
//!
//! A [`Renderer`] turns a [`RenderScene`] — a glTF 2.0 file ([`load_scene`]) or one of the
//! course's [`builtin`] scenes — and [`RenderOptions`] into a [`RenderOutput`]: linear HDR
//! (for EXR), tone-mapped sRGB (for PNG), auxiliary outputs and timings.
//!
//! A host application with its own Vulkan device embeds it instead: see [`HostTarget`],
//! [`Renderer::from_external`], [`Renderer::record_into`] and [`Renderer::submit_into`].
//!
//! ```no_run
//! let mut renderer = ashlight::Renderer::new()?;
//! let scene = ashlight::builtin::load(ashlight::builtin::DEFAULT)?;
//! let out = renderer.render(&scene, &ashlight::RenderOptions::default(), ashlight::Readback::Ldr8)?;
//! out.write_png(std::path::Path::new("teapot.png"))?;
//! # Ok::<(), ashlight::Error>(())
//! ```
#![deny(missing_docs)]

mod animated;
pub mod bench;
pub mod builtin;
pub mod camera;
mod curve_scene;
mod error;
mod options;
mod output;
mod render_scene;
mod renderer;

pub use animated::{AnimatedScene, Playback};
pub use embed::{FrameToken, HostTarget};
pub use error::{Error, Result};
pub use options::{Aov, CameraOptions, RenderOptions, ShadowMode, UpAxis};
pub use output::{sibling, write_atomically, AovImage, Readback, RenderOutput, Timings};
pub use render_scene::{
    default_light_rig, Deforming, LookAt, Object, Preset, RenderScene, SceneAnimation, SceneCamera,
};
pub use renderer::embed;
pub use renderer::{camera_meta, effective_settings, Renderer};

pub use ashlight_device as device;
pub use ashlight_passes::textures::CacheDir;
pub use ashlight_passes::{
    Deformable, MsaaShading, ObjectPose, PhongMode, ShadingModel, Tonemap, Viewer,
};
pub use ashlight_scene as scene;

/// Loads a glTF 2.0 file (`.gltf` or `.glb`) as a [`RenderScene`], reading external files
/// only from the glTF file's own folder tree.
pub fn load_scene(path: &std::path::Path) -> Result<RenderScene> {
    load_scene_with(path, &ashlight_scene::LoadOptions::default())
}

/// [`load_scene`] with import options: which glTF scene, normals, limits, and the folder
/// tree external URIs may resolve inside (`LoadOptions::asset_root`). Skinned meshes are
/// drawn where their joints put them; no animation plays ([`load_scene_at`] plays one).
pub fn load_scene_with(
    path: &std::path::Path,
    options: &ashlight_scene::LoadOptions,
) -> Result<RenderScene> {
    load_scene_at(path, options, &Playback::default())
}

/// [`load_scene_with`] at a moment of one of the file's animations. A `.toml` file is a
/// curves-and-surfaces scene (docs/curves.md §6), which has no animations.
pub fn load_scene_at(
    path: &std::path::Path,
    options: &ashlight_scene::LoadOptions,
    playback: &Playback,
) -> Result<RenderScene> {
    let is_toml = path
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("toml"));
    if !is_toml {
        return AnimatedScene::load(path, options)?.posed(playback);
    }
    if let Some(asked) = &playback.animation {
        return Err(Error::UnknownAnimation {
            scene: path.display().to_string(),
            asked: asked.clone(),
            available: "none".into(),
        });
    }
    load_curves(path, false)
}

/// Loads a curves-and-surfaces scene file (`.toml`, docs/curves.md §6): its surfaces
/// tessellated, its curves as lines, and with `show_control_net` the control polygons and
/// points overlaid.
pub fn load_curves(path: &std::path::Path, show_control_net: bool) -> Result<RenderScene> {
    let name = path
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| "curves".into());
    let file = ashlight_scene::curves::CurveScene::load(path)?;
    Ok(curve_scene::from_curves(&file, &name, show_control_net))
}
