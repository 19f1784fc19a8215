//! The node hierarchy (with cycle detection), world transforms, cameras and lights.

use glam::{Mat4, Quat, Vec3};

use super::Ctx;
use crate::error::SceneError;
use crate::model::{Camera, Light, LightKind, Node, Projection, Trs};

/// Builds every node with its parent link and world transform; fails on cycles and on nodes
/// with two parents.
pub(crate) fn load_nodes(doc: &gltf::Document, ctx: &mut Ctx) -> Result<Vec<Node>, SceneError> {
    let mut nodes: Vec<Node> = Vec::new();
    for n in doc.nodes() {
        let m = Mat4::from_cols_array_2d(&n.transform().matrix());
        let local = if m.is_finite() {
            m
        } else {
            ctx.warn(format!(
                "node {}: non-finite transform replaced by identity",
                n.index()
            ));
            Mat4::IDENTITY
        };
        let trs = match n.transform() {
            gltf::scene::Transform::Decomposed {
                translation,
                rotation,
                scale,
            } if local == m => Some(Trs {
                translation: Vec3::from(translation),
                rotation: Quat::from_array(rotation),
                scale: Vec3::from(scale),
            }),
            _ => None,
        };
        nodes.push(Node {
            name: n.name().map(str::to_owned),
            parent: None,
            children: n.children().map(|c| c.index()).collect(),
            local,
            trs,
            world: local,
            mesh: n.mesh().map(|m| m.index()),
            camera: n.camera().map(|c| c.index()),
            light: n.light().map(|l| l.index()),
            skin: n.skin().map(|s| s.index()),
        });
    }
    let hierarchy_error = |node: usize, reason: &str| SceneError::BadHierarchy {
        file: ctx.file.clone(),
        node,
        reason: reason.to_owned(),
    };
    for p in 0..nodes.len() {
        for c in nodes[p].children.clone() {
            if c == p {
                return Err(hierarchy_error(c, "is part of a cycle (its own child)"));
            }
            match nodes.get_mut(c) {
                Some(child) if child.parent.is_none() => child.parent = Some(p),
                Some(_) => return Err(hierarchy_error(c, "has more than one parent")),
                None => return Err(hierarchy_error(p, "has a child index out of range")),
            }
        }
    }
    // With unique parents, every node not reachable from a parentless node is on a cycle.
    let mut visited = vec![false; nodes.len()];
    let mut stack: Vec<usize> = (0..nodes.len())
        .filter(|&i| nodes[i].parent.is_none())
        .collect();
    while let Some(i) = stack.pop() {
        visited[i] = true;
        let world = nodes[i].world;
        for c in nodes[i].children.clone() {
            nodes[c].world = world * nodes[c].local;
            stack.push(c);
        }
    }
    if let Some(i) = visited.iter().position(|v| !v) {
        return Err(hierarchy_error(i, "is part of a cycle"));
    }
    Ok(nodes)
}

/// The root nodes of the chosen scene.
pub(crate) fn scene_roots(
    doc: &gltf::Document,
    nodes: &[Node],
    ctx: &Ctx,
) -> Result<Vec<usize>, SceneError> {
    let count = doc.scenes().len();
    let scene = match ctx.options.scene {
        Some(i) => Some(doc.scenes().nth(i).ok_or_else(|| SceneError::NoSuchScene {
            file: ctx.file.clone(),
            scene: i,
            count,
        })?),
        None => doc.default_scene().or_else(|| doc.scenes().next()),
    };
    Ok(match scene {
        Some(s) => s.nodes().map(|n| n.index()).collect(),
        None => (0..nodes.len())
            .filter(|&i| nodes[i].parent.is_none())
            .collect(),
    })
}

/// Converts the cameras.
pub(crate) fn load_cameras(doc: &gltf::Document) -> Vec<Camera> {
    doc.cameras()
        .map(|c| Camera {
            name: c.name().map(str::to_owned),
            projection: match c.projection() {
                gltf::camera::Projection::Perspective(p) => Projection::Perspective {
                    yfov: p.yfov(),
                    znear: p.znear(),
                    zfar: p.zfar(),
                    aspect_ratio: p.aspect_ratio(),
                },
                gltf::camera::Projection::Orthographic(o) => Projection::Orthographic {
                    xmag: o.xmag(),
                    ymag: o.ymag(),
                    znear: o.znear(),
                    zfar: o.zfar(),
                },
            },
        })
        .collect()
}

/// Converts the `KHR_lights_punctual` lights.
pub(crate) fn load_lights(doc: &gltf::Document) -> Vec<Light> {
    let Some(lights) = doc.lights() else {
        return Vec::new();
    };
    lights
        .map(|l| Light {
            name: l.name().map(str::to_owned),
            kind: match l.kind() {
                gltf::khr_lights_punctual::Kind::Directional => LightKind::Directional,
                gltf::khr_lights_punctual::Kind::Point => LightKind::Point,
                gltf::khr_lights_punctual::Kind::Spot {
                    inner_cone_angle,
                    outer_cone_angle,
                } => LightKind::Spot {
                    inner_cone_angle,
                    outer_cone_angle,
                },
            },
            color: Vec3::from(l.color()),
            intensity: l.intensity(),
            range: l.range(),
        })
        .collect()
}
