//! glTF meshes → [`Mesh`]/[`Primitive`]: attributes, indices, validation, missing normals.

use glam::{Vec2, Vec3, Vec4};
use gltf::accessor::Dimensions;
use gltf::mesh::{Mode, Semantic};

use super::accessors::Reader;
use super::Ctx;
use crate::error::SceneError;
use crate::model::{Aabb, IndexType, Indices, Mesh, Primitive, Topology};
use crate::normals;

/// Converts every mesh of `doc`.
pub(crate) fn load_meshes(
    doc: &gltf::Document,
    reader: &Reader,
    ctx: &mut Ctx,
) -> Result<Vec<Mesh>, SceneError> {
    let mut out = Vec::new();
    for mesh in doc.meshes() {
        let mut primitives = Vec::new();
        for (pi, prim) in mesh.primitives().enumerate() {
            primitives.push(load_primitive(mesh.index(), pi, &prim, reader, ctx)?);
        }
        out.push(Mesh {
            name: mesh.name().map(str::to_owned),
            primitives,
        });
    }
    Ok(out)
}

fn vec2s(f: &[f32]) -> Vec<Vec2> {
    f.chunks_exact(2).map(Vec2::from_slice).collect()
}
fn vec3s(f: &[f32]) -> Vec<Vec3> {
    f.chunks_exact(3).map(Vec3::from_slice).collect()
}
fn vec4s(f: &[f32]) -> Vec<Vec4> {
    f.chunks_exact(4).map(Vec4::from_slice).collect()
}

fn topology(mode: Mode) -> Topology {
    match mode {
        Mode::Points => Topology::Points,
        Mode::Lines => Topology::Lines,
        Mode::LineLoop => Topology::LineLoop,
        Mode::LineStrip => Topology::LineStrip,
        Mode::Triangles => Topology::Triangles,
        Mode::TriangleStrip => Topology::TriangleStrip,
        Mode::TriangleFan => Topology::TriangleFan,
    }
}

#[expect(clippy::too_many_lines, reason = "to be split")]
fn load_primitive(
    mi: usize,
    pi: usize,
    prim: &gltf::Primitive,
    reader: &Reader,
    ctx: &mut Ctx,
) -> Result<Primitive, SceneError> {
    let file = ctx.file.clone();
    let Some(pos_acc) = prim.get(&Semantic::Positions) else {
        return Err(SceneError::Invalid {
            file,
            problems: vec![format!("meshes[{mi}].primitives[{pi}] has no POSITION")],
        });
    };
    let positions = vec3s(&reader.floats(&pos_acc, &[Dimensions::Vec3], "POSITION")?);
    if let Some(v) = positions.iter().position(|p| !p.is_finite()) {
        return Err(SceneError::NonFinitePosition {
            file,
            mesh: mi,
            primitive: pi,
            vertex: v,
        });
    }
    let n = positions.len();
    let mut out = Primitive {
        positions,
        topology: topology(prim.mode()),
        material: prim.material().index(),
        ..Primitive::default()
    };
    let check = |name: &str, len: usize| {
        if len == n {
            Ok(())
        } else {
            Err(SceneError::AttributeCountMismatch {
                file: file.clone(),
                mesh: mi,
                primitive: pi,
                attribute: name.to_owned(),
                expected: n,
                found: len,
            })
        }
    };
    let mut ignored = Vec::new();
    for (semantic, acc) in prim.attributes() {
        let name = semantic.to_string();
        match semantic {
            Semantic::Positions => {}
            Semantic::Normals => {
                out.normals = vec3s(&reader.floats(&acc, &[Dimensions::Vec3], "NORMAL")?);
                check(&name, out.normals.len())?;
            }
            Semantic::Tangents => {
                out.tangents = vec4s(&reader.floats(&acc, &[Dimensions::Vec4], "TANGENT")?);
                check(&name, out.tangents.len())?;
            }
            Semantic::TexCoords(set @ (0 | 1)) => {
                let uv = vec2s(&reader.floats(&acc, &[Dimensions::Vec2], &name)?);
                check(&name, uv.len())?;
                if set == 0 {
                    out.uv0 = uv;
                } else {
                    out.uv1 = uv;
                }
            }
            Semantic::Colors(0) => {
                let f = reader.floats(&acc, &[Dimensions::Vec3, Dimensions::Vec4], &name)?;
                out.colors = if acc.dimensions() == Dimensions::Vec3 {
                    vec3s(&f).into_iter().map(|c| c.extend(1.0)).collect()
                } else {
                    vec4s(&f)
                };
                check(&name, out.colors.len())?;
            }
            Semantic::Joints(0) => {
                let j = reader.uints(&acc, &[Dimensions::Vec4], &name)?;
                if let Some(bad) = j.iter().find(|&&v| v > u32::from(u16::MAX)) {
                    return Err(SceneError::BadAccessor {
                        file: file.clone(),
                        accessor: acc.index(),
                        reason: format!("joint index {bad} does not fit 16 bits"),
                    });
                }
                out.joints = j
                    .chunks_exact(4)
                    .map(|c| [c[0] as u16, c[1] as u16, c[2] as u16, c[3] as u16])
                    .collect();
                check(&name, out.joints.len())?;
            }
            Semantic::Weights(0) => {
                out.weights = vec4s(&reader.floats(&acc, &[Dimensions::Vec4], &name)?);
                check(&name, out.weights.len())?;
            }
            _ => ignored.push(name),
        }
    }
    if !ignored.is_empty() {
        ctx.warn(format!(
            "mesh {mi} primitive {pi}: attributes {} are not imported",
            ignored.join(", ")
        ));
    }
    if prim.morph_targets().len() > 0 {
        ctx.warn(format!(
            "mesh {mi} primitive {pi}: morph targets are not imported"
        ));
    }
    if let Some(acc) = prim.indices() {
        let source_type = match acc.data_type() {
            gltf::accessor::DataType::U8 => IndexType::U8,
            gltf::accessor::DataType::U16 => IndexType::U16,
            _ => IndexType::U32,
        };
        let values = reader.uints(&acc, &[Dimensions::Scalar], "indices")?;
        if let Some((position, &value)) = values.iter().enumerate().find(|(_, &v)| v as usize >= n)
        {
            return Err(SceneError::IndexOutOfRange {
                file,
                mesh: mi,
                primitive: pi,
                position,
                value,
                vertex_count: n,
            });
        }
        out.indices = Some(Indices {
            values,
            source_type,
        });
    }
    finish_normals(&mut out, ctx);
    out.bounds = Aabb::from_points(&out.positions);
    Ok(out)
}

/// Renormalises given normals or computes missing ones (flat or averaged per the options).
fn finish_normals(p: &mut Primitive, ctx: &Ctx) {
    if !p.normals.is_empty() {
        normals::renormalize(&mut p.normals);
    } else if p.topology.is_triangles() {
        if ctx.options.flat_normals {
            normals::compute_flat_normals(p);
        } else {
            normals::compute_smooth_normals(p, ctx.options.normal_weighting);
        }
    }
}
