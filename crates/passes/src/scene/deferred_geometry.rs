//! The scene's geometry as textures for the deferred shading passes, which fetch a pixel's
//! triangle and vertices by index (docs/deferred-msaa.md).

use super::{DrawItem, MeshVertex};
use crate::gpu_types::GpuDraw;
use ash::vk;
use ashlight_device::Context;
use ashlight_graph::GraphError;
use glam::{Mat4, Vec3, Vec4};

/// The scene's geometry as textures for deferred shading (deferred.wgsl, bindings 27–28):
/// texel fetches are what lavapipe reads fastest from a fragment shader.
pub(crate) struct DeferredGeometry {
    /// Per vertex, in world space, `VERTEX_TEXELS` RGBA32F texels: position and uv0,
    /// normal, tangent, then uv1 and colour — what every material reads first, so that a
    /// material without a second UV set or vertex colours loads three texels, not five
    /// (deferred.wgsl `load_vertex`).
    pub(crate) vertices: ashlight_device::Image,
    /// Per triangle of the scene, one RGBA32UI texel: its corners' vertex indices (offset
    /// included), and its shading group (low 16 bits) with its world-space face normal
    /// (`octahedral_normal`, high 16 bits).
    pub(crate) triangles: ashlight_device::Image,
}

/// A unit vector in 16 bits: its octahedral projection, 8 bits a coordinate (x low, y high;
/// to within about a degree; deferred.wgsl `one_surface` compares two of them). A zero
/// vector encodes as +z.
pub(crate) fn octahedral_normal(n: Vec3) -> u32 {
    let l1 = n.x.abs() + n.y.abs() + n.z.abs();
    if !l1.is_finite() || l1 <= 0.0 {
        return octahedral_normal(Vec3::Z);
    }
    let p = glam::Vec2::new(n.x, n.y) / l1;
    let p = if n.z < 0.0 {
        (glam::Vec2::ONE - glam::Vec2::new(p.y.abs(), p.x.abs())) * p.signum()
    } else {
        p
    };
    let byte = |v: f32| ((v.clamp(-1.0, 1.0) * 0.5 + 0.5) * 255.0).round() as u32;
    byte(p.x) | byte(p.y) << 8
}

/// Texels per row of the geometry textures (`GEOMETRY_ROW` in deferred.wgsl).
const GEOMETRY_ROW: usize = 4096;
/// Texels per vertex (`VERTEX_TEXELS`).
const VERTEX_TEXELS: usize = 5;

/// Rows of the geometry textures holding `texels` texels.
fn geometry_rows(texels: usize) -> usize {
    texels.div_ceil(GEOMETRY_ROW).max(1)
}

impl DeferredGeometry {
    /// Whether the geometry textures of `vertices` vertices and `triangles` triangles fit:
    /// within the device's image size, and below 2^31 triangles (the visibility buffer keeps
    /// bit 31 for the facing).
    pub(super) fn fits(ctx: &Context, vertices: usize, triangles: usize) -> bool {
        let max_rows = ctx.capabilities().max_image_dimension_2d as usize;
        triangles < (1 << 31) - 1
            && [vertices * VERTEX_TEXELS, triangles]
                .iter()
                .all(|&t| geometry_rows(t) <= max_rows)
    }

    /// Uploads the geometry textures (which [`DeferredGeometry::fits`] allows). Vertices are
    /// stored in world space, as each draw's matrices place them: the shading then needs no
    /// per-pixel matrices (every draw's vertices are its own).
    pub(super) fn upload(
        ctx: &Context,
        vertices: &[MeshVertex],
        indices: &[u32],
        draws: &[DrawItem],
        gpu_draws: &[GpuDraw],
    ) -> Result<Self, GraphError> {
        let triangles = indices.len() / 3;
        // Which draw's matrices place each vertex: draws own consecutive vertex ranges.
        let mut draw_of_vertex = vec![0usize; vertices.len()];
        for (i, d) in draws.iter().enumerate() {
            let end = draws
                .get(i + 1)
                .map_or(vertices.len(), |next| next.vertex_offset as usize);
            for slot in &mut draw_of_vertex[d.vertex_offset as usize..end] {
                *slot = i;
            }
        }
        let placements: Vec<(Mat4, Mat4)> = gpu_draws
            .iter()
            .map(|g| {
                (
                    Mat4::from_cols_array_2d(&g.world_from_local),
                    Mat4::from_cols_array_2d(&g.normal_from_local),
                )
            })
            .collect();
        let mut vertex_texels: Vec<[f32; 4]> = Vec::with_capacity(vertices.len() * VERTEX_TEXELS);
        for (v, &d) in vertices.iter().zip(&draw_of_vertex) {
            let (world, normal) = placements[d];
            let p = world * Vec4::new(v.position[0], v.position[1], v.position[2], 1.0);
            let n = normal * Vec4::new(v.normal[0], v.normal[1], v.normal[2], 0.0);
            let t = world * Vec4::new(v.tangent[0], v.tangent[1], v.tangent[2], 0.0);
            let c = v.color;
            vertex_texels.extend([
                [p.x, p.y, p.z, v.uv0[0]],
                [v.uv0[1], n.x, n.y, n.z],
                [t.x, t.y, t.z, v.tangent[3]],
                [v.uv1[0], v.uv1[1], c[0], c[1]],
                [c[2], c[3], 0.0, 0.0],
            ]);
        }
        let mut triangle_texels: Vec<[u32; 4]> = Vec::with_capacity(triangles);
        for draw in draws {
            let first = draw.first_index as usize;
            let corners = &indices[first..first + draw.index_count as usize];
            for t in corners.chunks_exact(3) {
                let at = |k: usize| (t[k] as i64 + draw.vertex_offset as i64) as u32;
                let world = |k: usize| {
                    let p = vertex_texels
                        .get(at(k) as usize * VERTEX_TEXELS)
                        .copied()
                        .unwrap_or_default();
                    Vec3::new(p[0], p[1], p[2])
                };
                let (p0, p1, p2) = (world(0), world(1), world(2));
                let normal = octahedral_normal((p1 - p0).cross(p2 - p0));
                debug_assert!(draw.group < 1 << 16, "deferred_possible allows 2^16 groups");
                triangle_texels.push([at(0), at(1), at(2), draw.group | normal << 16]);
            }
        }
        // Images of whole rows, the last one padded (the texel vectors with it).
        let image = |name: &str, format: vk::Format, count: &mut usize| {
            let height = geometry_rows(*count) as u32;
            let width = if height == 1 {
                (*count).max(1)
            } else {
                GEOMETRY_ROW
            } as u32;
            *count = width as usize * height as usize;
            ashlight_device::Image::new(
                ctx,
                &ashlight_device::ImageDesc::d2(
                    name,
                    format,
                    width,
                    height,
                    vk::ImageUsageFlags::SAMPLED | vk::ImageUsageFlags::TRANSFER_DST,
                ),
            )
        };
        let (mut vertex_count, mut triangle_count) = (vertex_texels.len(), triangle_texels.len());
        let geometry = Self {
            vertices: image(
                "deferred vertices",
                vk::Format::R32G32B32A32_SFLOAT,
                &mut vertex_count,
            )?,
            triangles: image(
                "deferred triangles",
                vk::Format::R32G32B32A32_UINT,
                &mut triangle_count,
            )?,
        };
        vertex_texels.resize(vertex_count, [0.0; 4]);
        triangle_texels.resize(triangle_count, [0; 4]);
        // Not waited for: the frame's submission comes after it on the queue.
        ctx.upload_images_submitted(
            &[
                (&geometry.vertices, bytemuck::cast_slice(&vertex_texels)),
                (&geometry.triangles, bytemuck::cast_slice(&triangle_texels)),
            ],
            crate::textures::TEXTURE_ACCESS,
        )?;
        Ok(geometry)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The octahedral projection's inverse.
    fn decode_octahedral(bits: u32) -> Vec3 {
        let e = |b: u32| (b & 0xff) as f32 * (2.0 / 255.0) - 1.0;
        let (x, y) = (e(bits), e(bits >> 8));
        let mut n = Vec3::new(x, y, 1.0 - x.abs() - y.abs());
        let fold = (-n.z).max(0.0);
        n.x += if n.x >= 0.0 { -fold } else { fold };
        n.y += if n.y >= 0.0 { -fold } else { fold };
        n.normalize()
    }

    #[test]
    fn face_normals_survive_sixteen_bits_to_within_a_degree() {
        let mut directions = vec![Vec3::X, -Vec3::X, Vec3::Y, -Vec3::Y, Vec3::Z, -Vec3::Z];
        // A spiral over the sphere, both hemispheres, and the octahedron's folds.
        for i in 0..2000 {
            let z = 1.0 - (i as f32 + 0.5) / 1000.0;
            let phi = i as f32 * 2.399_963;
            let r = (1.0 - z * z).max(0.0).sqrt();
            directions.push(Vec3::new(r * phi.cos(), r * phi.sin(), z));
        }
        directions.extend([Vec3::new(1.0, 1.0, 0.0), Vec3::new(-1.0, 1.0, -1e-3)]);
        for n in directions {
            let n = n.normalize();
            // Scaled as a cross product is: the length does not matter.
            let back = decode_octahedral(octahedral_normal(n * 0.03));
            let degrees = n.dot(back).clamp(-1.0, 1.0).acos().to_degrees();
            assert!(degrees < 1.0, "{n} came back as {back} ({degrees}°)");
            assert_eq!(octahedral_normal(n) >> 16, 0, "16 bits");
        }
        // A degenerate triangle's zero normal, or a non-finite one, is +z.
        for n in [Vec3::ZERO, Vec3::NAN, Vec3::INFINITY] {
            assert_eq!(octahedral_normal(n), octahedral_normal(Vec3::Z));
        }
    }
}
