//! Tangent generation with MikkTSpace (the `mikktspace` crate).

use glam::{Vec2, Vec3, Vec4};

use crate::model::Primitive;

struct Geometry<'a> {
    positions: &'a [Vec3],
    normals: &'a [Vec3],
    uvs: &'a [Vec2],
    triangles: &'a [[u32; 3]],
    tangents: &'a mut [Vec4],
}

impl Geometry<'_> {
    fn vertex(&self, face: usize, vert: usize) -> usize {
        self.triangles
            .get(face)
            .and_then(|t| t.get(vert))
            .map_or(0, |&i| i as usize)
    }
}

impl mikktspace::Geometry for Geometry<'_> {
    fn num_faces(&self) -> usize {
        self.triangles.len()
    }
    fn num_vertices_of_face(&self, _face: usize) -> usize {
        3
    }
    fn position(&self, face: usize, vert: usize) -> [f32; 3] {
        let v = self.vertex(face, vert);
        self.positions.get(v).copied().unwrap_or_default().into()
    }
    fn normal(&self, face: usize, vert: usize) -> [f32; 3] {
        let v = self.vertex(face, vert);
        self.normals.get(v).copied().unwrap_or(Vec3::Z).into()
    }
    fn tex_coord(&self, face: usize, vert: usize) -> [f32; 2] {
        let v = self.vertex(face, vert);
        self.uvs.get(v).copied().unwrap_or_default().into()
    }
    fn set_tangent_encoded(&mut self, tangent: [f32; 4], face: usize, vert: usize) {
        let v = self.vertex(face, vert);
        if let Some(t) = self.tangents.get_mut(v) {
            *t = Vec4::from(tangent);
        }
    }
}

/// Generates MikkTSpace tangents for a triangle primitive from its normals and the given
/// texture coordinate set (0 or 1). Returns `false` (leaving `tangents` empty) when the
/// primitive has no triangles, normals or those texture coordinates, holds non-finite
/// normals or texture coordinates, or the algorithm fails.
///
/// Vertices shared by several faces keep one tangent (the last face's), as usual for indexed
/// meshes.
pub fn generate_tangents(prim: &mut Primitive, uv_set: u32) -> bool {
    let uvs = if uv_set == 1 { &prim.uv1 } else { &prim.uv0 };
    let n = prim.vertex_count();
    if n == 0 || prim.normals.len() != n || uvs.len() != n {
        return false;
    }
    if !prim.normals.iter().all(|v| v.is_finite()) || !uvs.iter().all(|v| v.is_finite()) {
        return false;
    }
    let triangles = prim.triangles();
    if triangles.is_empty() {
        return false;
    }
    let mut tangents = vec![Vec4::new(1.0, 0.0, 0.0, 1.0); n];
    let ok = mikktspace::generate_tangents(&mut Geometry {
        positions: &prim.positions,
        normals: &prim.normals,
        uvs,
        triangles: &triangles,
        tangents: &mut tangents,
    });
    if ok {
        prim.tangents = tangents;
    }
    ok
}
