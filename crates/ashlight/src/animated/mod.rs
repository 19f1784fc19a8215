//! [`AnimatedScene`]: a glTF scene kept as imported so that it can be posed at any time of
//! any of its animations (docs/animation.md §6–§7) and turned into the [`RenderScene`] of
//! that moment. Skins deform their meshes even without an animation: a skinned mesh is drawn
//! where its joints put it. Skinned and morphed draws keep their rest vertices and carry the
//! moment's pose ([`crate::Deforming`]): the GPU moves their vertices, so the frames of one
//! animation share one upload.

mod plan;

use crate::render_scene::{Deforming, Placement};
use crate::{Error, RenderScene, Result};
use ashlight_passes::{Deformable, ObjectPose};
use ashlight_scene::animate::{apply_properties, joint_matrices, Animated};
use ashlight_scene::{LoadOptions, Scene};
use plan::DrawPlan;
use std::collections::HashMap;
use std::path::Path;
use std::sync::{Arc, Mutex, PoisonError};

/// Per animation (`None`: the rest pose), per draw, how it deforms.
type Plans = HashMap<Option<usize>, Arc<Vec<Option<DrawPlan>>>>;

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
    /// How each animation deforms the draws, worked out on first use.
    plans: Arc<Mutex<Plans>>,
}

impl AnimatedScene {
    /// Imports a glTF file.
    pub fn load(path: &Path, options: &LoadOptions) -> Result<Self> {
        let scene = Scene::load(path, options)?;
        let name = path
            .file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_else(|| "scene".into());
        Ok(Self::new(scene, name))
    }

    /// An imported `scene` named `name`.
    pub fn new(scene: Scene, name: String) -> Self {
        Self {
            scene,
            name,
            plans: Arc::default(),
        }
    }

    /// How `animation` deforms each draw (worked out once per animation).
    fn plan(&self, animation: Option<usize>) -> Arc<Vec<Option<DrawPlan>>> {
        let mut plans = self.plans.lock().unwrap_or_else(PoisonError::into_inner);
        plans
            .entry(animation)
            .or_insert_with(|| Arc::new(plan::plan(&self.scene, animation)))
            .clone()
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

    /// The scene to render at `time` seconds of `animation` (`None`: the rest pose): nodes
    /// where the animation puts them, deforming draws with their pose.
    pub fn at(&self, animation: Option<usize>, time: f32) -> RenderScene {
        if animation.is_none() && self.scene.skins.is_empty() {
            // The rest pose without skins is the scene as imported.
            return RenderScene::from_gltf(&self.scene, &self.name);
        }
        let pose = match animation {
            Some(a) => self.scene.pose(a, time),
            None => self.scene.rest_pose(),
        };
        let (mut materials, mut lights, mut cameras);
        let placement = if pose.properties.is_empty() {
            Placement {
                worlds: &pose.worlds,
                materials: &self.scene.materials,
                lights: &self.scene.lights,
                cameras: &self.scene.cameras,
            }
        } else {
            // KHR_animation_pointer: this moment's materials, lights and cameras.
            (materials, lights, cameras) = (
                self.scene.materials.clone(),
                self.scene.lights.clone(),
                self.scene.cameras.clone(),
            );
            let mut animated = Animated {
                materials: &mut materials,
                lights: &mut lights,
                cameras: &mut cameras,
            };
            apply_properties(&pose.properties, &mut animated);
            Placement {
                worlds: &pose.worlds,
                materials: &materials,
                lights: &lights,
                cameras: &cameras,
            }
        };
        let mut out = RenderScene::from_gltf_placed(&self.scene, &self.name, &placement);
        let plans = self.plan(animation);
        for ((object, draw), plan) in out
            .objects
            .iter_mut()
            .zip(self.scene.draws())
            .zip(plans.iter())
        {
            let Some(plan) = plan else {
                continue;
            };
            let mesh = &self.scene.meshes[draw.mesh];
            let weights = pose.morph_weights[draw.node]
                .as_deref()
                .unwrap_or(&mesh.morph_weights);
            if plan.cpu_morph {
                object.primitive = draw.primitive.morphed(weights);
            }
            if !plan.gpu_morph {
                // Its vertices are morphed already (at the weights the file or the CPU gave
                // them): the GPU must not morph them again from the base.
                object.primitive.morph = None;
            }
            if !plan.deforms() {
                continue;
            }
            let node = &self.scene.nodes[draw.node];
            let joints = node
                .skin
                .and_then(|s| self.scene.skins.get(s))
                .filter(|_| plan.joint_count > 0)
                .map_or_else(Vec::new, |s| {
                    joint_matrices(s, &pose.worlds, pose.worlds[draw.node])
                });
            // A flat rest pose says nothing of where a deformed surface lies.
            object.planar_receiver = None;
            object.deforming = Some(Deforming {
                deformable: Deformable {
                    joint_count: plan.joint_count,
                    extent: plan.extent,
                },
                pose: ObjectPose {
                    joints,
                    morph_weights: if plan.gpu_morph {
                        weights.to_vec()
                    } else {
                        Vec::new()
                    },
                },
            });
        }
        out
    }

    /// The scene at the start of `animation` (`None`: the rest pose), carrying the
    /// animation: a render with [`crate::RenderOptions::time`] draws it at that moment —
    /// what a host that renders frame after frame hands the renderer each frame.
    pub fn playing(self: &Arc<Self>, animation: Option<usize>) -> RenderScene {
        let mut scene = self.at(animation, 0.0);
        scene.animation = Some(crate::SceneAnimation {
            source: self.clone(),
            animation,
        });
        scene
    }

    /// The scene to render for `playback`.
    pub fn posed(&self, playback: &Playback) -> Result<RenderScene> {
        let animation = self.animation(playback)?;
        Ok(self.at(animation, playback.time.unwrap_or(0.0)))
    }
}
