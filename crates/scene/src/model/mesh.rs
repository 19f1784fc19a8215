//! Meshes, primitives and bounding boxes.

use glam::{Mat4, Vec2, Vec3, Vec4};

use super::morph::MorphTargets;

/// How a primitive's vertices (or indices) form geometry (glTF `mode`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Topology {
    /// Each vertex is a point.
    Points,
    /// Each pair of vertices is a line segment.
    Lines,
    /// A closed polyline.
    LineLoop,
    /// An open polyline.
    LineStrip,
    /// Each three vertices form a triangle (counter-clockwise front faces).
    #[default]
    Triangles,
    /// A triangle strip.
    TriangleStrip,
    /// A triangle fan.
    TriangleFan,
}

impl Topology {
    /// Whether this topology draws filled triangles.
    pub fn is_triangles(self) -> bool {
        matches!(
            self,
            Topology::Triangles | Topology::TriangleStrip | Topology::TriangleFan
        )
    }
}

/// The integer width a primitive's indices had in the source file.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum IndexType {
    /// 8-bit indices (glTF `UNSIGNED_BYTE`).
    U8,
    /// 16-bit indices (`UNSIGNED_SHORT`).
    U16,
    /// 32-bit indices (`UNSIGNED_INT`).
    U32,
}

/// A primitive's index buffer: always widened to `u32`, remembering the source width so a
/// renderer can upload 16-bit indices where they fit.
#[derive(Clone, Debug, PartialEq)]
pub struct Indices {
    /// The indices, each smaller than the primitive's vertex count.
    pub values: Vec<u32>,
    /// The width in the source (procedural meshes say [`IndexType::U32`]).
    pub source_type: IndexType,
}

/// An axis-aligned bounding box. An empty box has `min > max` (see [`Aabb::EMPTY`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Aabb {
    /// The smallest corner.
    pub min: Vec3,
    /// The largest corner.
    pub max: Vec3,
}

impl Default for Aabb {
    fn default() -> Self {
        Aabb::EMPTY
    }
}

impl Aabb {
    /// The box containing nothing; [`Aabb::include`] of any point makes it non-empty.
    pub const EMPTY: Aabb = Aabb {
        min: Vec3::splat(f32::INFINITY),
        max: Vec3::splat(f32::NEG_INFINITY),
    };

    /// The smallest box containing all `points` ([`Aabb::EMPTY`] for none).
    pub fn from_points<'a>(points: impl IntoIterator<Item = &'a Vec3>) -> Aabb {
        points.into_iter().fold(Aabb::EMPTY, |b, p| b.include(*p))
    }

    /// Whether the box contains no point.
    pub fn is_empty(&self) -> bool {
        self.min.x > self.max.x || self.min.y > self.max.y || self.min.z > self.max.z
    }

    /// This box grown to contain `p`.
    pub fn include(self, p: Vec3) -> Aabb {
        Aabb {
            min: self.min.min(p),
            max: self.max.max(p),
        }
    }

    /// The smallest box containing both boxes.
    pub fn union(self, other: Aabb) -> Aabb {
        if other.is_empty() {
            return self;
        }
        Aabb {
            min: self.min.min(other.min),
            max: self.max.max(other.max),
        }
    }

    /// The centre point (meaningless for an empty box).
    pub fn center(&self) -> Vec3 {
        (self.min + self.max) * 0.5
    }

    /// The edge lengths (meaningless for an empty box).
    pub fn size(&self) -> Vec3 {
        self.max - self.min
    }

    /// The box containing this box's eight corners transformed by `m` (an empty box stays empty).
    pub fn transformed(&self, m: &Mat4) -> Aabb {
        if self.is_empty() {
            return *self;
        }
        let mut out = Aabb::EMPTY;
        for i in 0..8 {
            let c = Vec3::new(
                if i & 1 == 0 { self.min.x } else { self.max.x },
                if i & 2 == 0 { self.min.y } else { self.max.y },
                if i & 4 == 0 { self.min.z } else { self.max.z },
            );
            out = out.include(m.transform_point3(c));
        }
        out
    }
}

/// One draw's worth of geometry with one material: the type both glTF import and the
/// procedural generators produce.
///
/// All per-vertex arrays are either empty (attribute absent) or exactly
/// [`Primitive::vertex_count`] long.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Primitive {
    /// Vertex positions (object space; always finite).
    pub positions: Vec<Vec3>,
    /// Unit vertex normals; computed on import when the file has none (triangle topologies).
    pub normals: Vec<Vec3>,
    /// Tangents `xyz` with the bitangent sign in `w` (glTF convention); generated with
    /// MikkTSpace for normal-mapped primitives that lack them.
    pub tangents: Vec<Vec4>,
    /// Texture coordinate set 0 (`TEXCOORD_0`).
    pub uv0: Vec<Vec2>,
    /// Texture coordinate set 1 (`TEXCOORD_1`).
    pub uv1: Vec<Vec2>,
    /// Linear RGBA vertex colours (`COLOR_0`; RGB sources get alpha 1).
    pub colors: Vec<Vec4>,
    /// Skinning joint indices (`JOINTS_0`), indices into the skin's joint list.
    pub joints: Vec<[u16; 4]>,
    /// Skinning weights (`WEIGHTS_0`), normalised on import to sum to 1 with
    /// [`Primitive::weights_1`].
    pub weights: Vec<Vec4>,
    /// A second set of four joints (`JOINTS_1`), empty when the file has none.
    pub joints_1: Vec<[u16; 4]>,
    /// Their weights (`WEIGHTS_1`), empty when the file has none.
    pub weights_1: Vec<Vec4>,
    /// The morph targets and the unmorphed attributes they displace, `None` without targets
    /// (shared between copies: a posed scene morphs from them, [`Primitive::morphed`]).
    pub morph: Option<std::sync::Arc<MorphTargets>>,
    /// The index buffer, or `None` for non-indexed geometry (draw vertices in order).
    pub indices: Option<Indices>,
    /// How the vertices form geometry.
    pub topology: Topology,
    /// Index into [`Scene::materials`](crate::Scene::materials), or `None` for the default
    /// material.
    pub material: Option<usize>,
    /// Object-space bounds of `positions`.
    pub bounds: Aabb,
}

impl Primitive {
    /// The number of vertices.
    pub fn vertex_count(&self) -> usize {
        self.positions.len()
    }

    /// The number of indices a draw consumes (the vertex count when not indexed).
    pub fn element_count(&self) -> usize {
        match &self.indices {
            Some(i) => i.values.len(),
            None => self.positions.len(),
        }
    }

    /// The vertex index of each element in draw order.
    pub fn element_indices(&self) -> Box<dyn Iterator<Item = u32> + '_> {
        match &self.indices {
            Some(i) => Box::new(i.values.iter().copied()),
            None => Box::new(0..self.positions.len() as u32),
        }
    }

    /// The triangles this primitive draws as vertex-index triples, counter-clockwise, with
    /// strips and fans expanded (empty for point and line topologies).
    pub fn triangles(&self) -> Vec<[u32; 3]> {
        let e: Vec<u32> = self.element_indices().collect();
        match self.topology {
            Topology::Triangles => e.chunks_exact(3).map(|c| [c[0], c[1], c[2]]).collect(),
            // glTF: triangle k is (k, k+1+k%2, k+2−k%2).
            Topology::TriangleStrip => (0..e.len().saturating_sub(2))
                .map(|k| {
                    if k % 2 == 0 {
                        [e[k], e[k + 1], e[k + 2]]
                    } else {
                        [e[k], e[k + 2], e[k + 1]]
                    }
                })
                .collect(),
            Topology::TriangleFan => (2..e.len()).map(|i| [e[0], e[i - 1], e[i]]).collect(),
            _ => Vec::new(),
        }
    }

    /// The line segments this primitive draws as vertex-index pairs, with strips and loops
    /// expanded (glTF: a loop also joins its last vertex to its first; empty for point and
    /// triangle topologies).
    pub fn line_segments(&self) -> Vec<[u32; 2]> {
        let e: Vec<u32> = self.element_indices().collect();
        match self.topology {
            Topology::Lines => e.chunks_exact(2).map(|c| [c[0], c[1]]).collect(),
            Topology::LineStrip => e.windows(2).map(|w| [w[0], w[1]]).collect(),
            Topology::LineLoop if e.len() >= 2 => e
                .windows(2)
                .map(|w| [w[0], w[1]])
                .chain(std::iter::once([e[e.len() - 1], e[0]]))
                .collect(),
            _ => Vec::new(),
        }
    }

    /// The vertices this primitive draws as points (empty for line and triangle topologies).
    pub fn points(&self) -> Vec<u32> {
        match self.topology {
            Topology::Points => self.element_indices().collect(),
            _ => Vec::new(),
        }
    }

    /// Recomputes [`Primitive::bounds`] from the positions.
    pub fn update_bounds(&mut self) {
        self.bounds = Aabb::from_points(&self.positions);
    }

    /// Replaces the geometry by a non-indexed triangle list: every triangle gets its own three
    /// vertices (all attributes copied). Used for flat shading.
    pub fn unindex_triangles(&mut self) {
        let tris = self.triangles();
        let order: Vec<usize> = tris.iter().flatten().map(|&i| i as usize).collect();
        fn pick<T: Copy + Default>(v: &[T], order: &[usize]) -> Vec<T> {
            if v.is_empty() {
                Vec::new()
            } else {
                order
                    .iter()
                    .map(|&i| v.get(i).copied().unwrap_or_default())
                    .collect()
            }
        }
        self.positions = pick(&self.positions, &order);
        self.normals = pick(&self.normals, &order);
        self.tangents = pick(&self.tangents, &order);
        self.uv0 = pick(&self.uv0, &order);
        self.uv1 = pick(&self.uv1, &order);
        self.colors = pick(&self.colors, &order);
        self.joints = pick(&self.joints, &order);
        self.weights = pick(&self.weights, &order);
        self.joints_1 = pick(&self.joints_1, &order);
        self.weights_1 = pick(&self.weights_1, &order);
        if let Some(morph) = &self.morph {
            self.morph = Some(std::sync::Arc::new(morph.reordered(&order)));
        }
        self.indices = None;
        self.topology = Topology::Triangles;
    }
}

/// A glTF mesh: a list of primitives drawn together.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Mesh {
    /// The mesh's name in the file, if any.
    pub name: Option<String>,
    /// Its primitives.
    pub primitives: Vec<Primitive>,
    /// The morph weights its primitives' vertices are displaced by (empty: none, or no
    /// targets).
    pub morph_weights: Vec<f32>,
}
