//! [`AnimatedScene`]: a glTF scene kept as imported so that it can be posed at any time of
//! any of its animations (docs/animation.md §6–§7) and turned into the [`RenderScene`] of
//! that moment. Skins deform their meshes even without an animation: a skinned mesh is drawn
//! where its joints put it.

use crate::{Error, RenderScene, Result};
use ashlight_scene::{LoadOptions, Scene};
use std::path::Path;

/// Which animation plays, and at what time.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Playback {
    /// The animation by name or index (`None`: none plays, unless `time` is set, when the
    /// first does).
    pub animation: Option<String>,
    /// Seconds into the animation (`None`: the rest pose, or 0 when an animation is named).
    /// Times outside its keys hold its first or last pose.
    pub time: Option<f32>,
}

/// A glTF scene with its animations.
#[derive(Clone, Debug)]
pub struct AnimatedScene {
    /// The imported scene (in its rest pose).
    pub scene: Scene,
    /// A name for messages and `{model}` templates.
    pub name: String,
}

impl AnimatedScene {
    /// Imports a glTF file.
    pub fn load(path: &Path, options: &LoadOptions) -> Result<Self> {
        let scene = Scene::load(path, options)?;
        let name = path
            .file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_else(|| "scene".into());
        Ok(Self { scene, name })
    }

    /// The animation `playback` names (`None` when none plays); an unknown name or index
    /// is [`Error::UnknownAnimation`], listing the ones there are.
    pub fn animation(&self, playback: &Playback) -> Result<Option<usize>> {
        match (&playback.animation, playback.time) {
            (Some(which), _) => {
                self.scene
                    .find_animation(which)
                    .map(Some)
                    .ok_or_else(|| Error::UnknownAnimation {
                        scene: self.name.clone(),
                        asked: which.clone(),
                        available: self.animation_list(),
                    })
            }
            (None, Some(_)) if !self.scene.animations.is_empty() => Ok(Some(0)),
            (None, _) => Ok(None),
        }
    }

    /// `0 "Survey" (3.38 s), 1 "Walk" …`, or `none`.
    pub fn animation_list(&self) -> String {
        if self.scene.animations.is_empty() {
            return "none".into();
        }
        self.scene
            .animations
            .iter()
            .enumerate()
            .map(|(i, a)| {
                let name = a.name.as_deref().unwrap_or("");
                format!("{i} {name:?} ({:.2} s)", a.duration())
            })
            .collect::<Vec<_>>()
            .join(", ")
    }

    /// The scene to render at `time` seconds of `animation` (`None`: the rest pose).
    pub fn at(&self, animation: Option<usize>, time: f32) -> RenderScene {
        if animation.is_none() && self.scene.skins.is_empty() {
            // The rest pose without skins is the scene as imported.
            return RenderScene::from_gltf(&self.scene, &self.name);
        }
        let posed = self.scene.posed(animation, time);
        RenderScene::from_gltf(&posed, &self.name)
    }

    /// The scene to render for `playback`.
    pub fn posed(&self, playback: &Playback) -> Result<RenderScene> {
        let animation = self.animation(playback)?;
        Ok(self.at(animation, playback.time.unwrap_or(0.0)))
    }
}
