//! glTF meshes → [`Mesh`]/[`Primitive`]: attributes, indices, validation, missing normals.

use std::path::PathBuf;

use glam::{Vec2, Vec3, Vec4};
use gltf::accessor::Dimensions;
use gltf::mesh::{Mode, Semantic};

use super::accessors::Reader;
use super::Ctx;
use crate::error::SceneError;
use crate::model::{Aabb, IndexType, Indices, Mesh, Primitive, Topology};
use crate::normals;

/// The file's meshes, then a copy per node that morphs its mesh with weights of its own,
/// and those nodes with their copy: `(node, mesh)`.
pub(crate) type LoadedMeshes = (Vec<Mesh>, Vec<(usize, usize)>);

/// Converts every mesh of `doc`, morph targets at their default weights, and a copy of a
/// mesh for each node with weights of its own.
pub(crate) fn load_meshes(
    doc: &gltf::Document,
    reader: &Reader,
    ctx: &mut Ctx,
) -> Result<LoadedMeshes, SceneError> {
    let mut out = Vec::new();
    for mesh in doc.meshes() {
        out.push(load_mesh(
            &mesh,
            &super::morph::default_weights(&mesh),
            reader,
            ctx,
        )?);
    }
    // Nodes that morph their mesh with weights of their own draw a copy of it.
    let mut node_meshes = Vec::new();
    for (node, mesh, weights) in super::morph::variants(doc) {
        if let Some(m) = doc.meshes().nth(mesh) {
            out.push(load_mesh(&m, &weights, reader, ctx)?);
            node_meshes.push((node, out.len() - 1));
        }
    }
    Ok((out, node_meshes))
}

/// Converts `mesh`, its morph targets at `weights`.
fn load_mesh(
    mesh: &gltf::Mesh,
    weights: &[f32],
    reader: &Reader,
    ctx: &mut Ctx,
) -> Result<Mesh, SceneError> {
    let mut primitives = Vec::new();
    for (pi, prim) in mesh.primitives().enumerate() {
        primitives.push(load_primitive(
            mesh.index(),
            pi,
            &prim,
            (reader, weights),
            ctx,
        )?);
    }
    let has_targets = primitives.iter().any(|p| p.morph.is_some());
    Ok(Mesh {
        name: mesh.name().map(str::to_owned),
        primitives,
        morph_weights: if has_targets {
            weights.to_vec()
        } else {
            Vec::new()
        },
    })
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

/// Which primitive is being loaded, for its errors.
struct Site {
    file: PathBuf,
    mesh: usize,
    primitive: usize,
}

impl Site {
    /// Checks that attribute `name` has `found` elements, as many as the `expected` positions.
    fn check_count(&self, name: &str, expected: usize, found: usize) -> Result<(), SceneError> {
        if found == expected {
            Ok(())
        } else {
            Err(SceneError::AttributeCountMismatch {
                file: self.file.clone(),
                mesh: self.mesh,
                primitive: self.primitive,
                attribute: name.to_owned(),
                expected,
                found,
            })
        }
    }
}

/// Converts primitive `pi` of mesh `mi`: attributes, morph targets at `weights`, indices,
/// normals and bounds.
fn load_primitive(
    mi: usize,
    pi: usize,
    prim: &gltf::Primitive,
    (reader, weights): (&Reader, &[f32]),
    ctx: &mut Ctx,
) -> Result<Primitive, SceneError> {
    let site = Site {
        file: ctx.file.clone(),
        mesh: mi,
        primitive: pi,
    };
    let positions = load_positions(&site, prim, reader)?;
    let mut out = Primitive {
        positions,
        topology: topology(prim.mode()),
        material: primitive_material(prim, ctx.variant),
        ..Primitive::default()
    };
    let ignored = load_attributes(&site, prim, reader, &mut out)?;
    warn_unimported(&site, &ignored, ctx);
    let targets = super::morph::read_targets(prim, reader, out.positions.len())?;
    super::morph::apply(&mut out, targets, weights);
    if let Some(acc) = prim.indices() {
        out.indices = Some(load_indices(&site, &acc, reader, out.positions.len())?);
    }
    let generated = out.normals.is_empty() && out.topology.is_triangles();
    finish_normals(&mut out, ctx);
    let (flat, weighting) = (ctx.options.flat_normals, ctx.options.normal_weighting);
    super::morph::set_normal_source(&mut out, generated, flat, weighting);
    out.bounds = Aabb::from_points(&out.positions);
    Ok(out)
}

/// The material `prim` is drawn with: the one its `KHR_materials_variants` mappings give
/// `variant`, else its own.
fn primitive_material(prim: &gltf::Primitive, variant: Option<u32>) -> Option<usize> {
    variant
        .and_then(|v| prim.mappings().find(|m| m.variants().contains(&v)))
        .map_or(prim.material().index(), |m| m.material().index())
}

/// Reads the primitive's (required) `POSITION`s and checks they are all finite.
fn load_positions(
    site: &Site,
    prim: &gltf::Primitive,
    reader: &Reader,
) -> Result<Vec<Vec3>, SceneError> {
    let (mi, pi) = (site.mesh, site.primitive);
    let Some(pos_acc) = prim.get(&Semantic::Positions) else {
        return Err(SceneError::Invalid {
            file: site.file.clone(),
            problems: vec![format!("meshes[{mi}].primitives[{pi}] has no POSITION")],
        });
    };
    let positions = vec3s(&reader.floats(&pos_acc, &[Dimensions::Vec3], "POSITION")?);
    if let Some(v) = positions.iter().position(|p| !p.is_finite()) {
        return Err(SceneError::NonFinitePosition {
            file: site.file.clone(),
            mesh: mi,
            primitive: pi,
            vertex: v,
        });
    }
    Ok(positions)
}

/// Reads every attribute but the positions into `out`; returns the names of those that are
/// not imported.
fn load_attributes(
    site: &Site,
    prim: &gltf::Primitive,
    reader: &Reader,
    out: &mut Primitive,
) -> Result<Vec<String>, SceneError> {
    let mut ignored = Vec::new();
    for (semantic, acc) in prim.attributes() {
        let name = semantic.to_string();
        if !load_attribute(site, semantic, &acc, &name, reader, out)? {
            ignored.push(name);
        }
    }
    Ok(ignored)
}

/// Reads one attribute into `out` and checks its count; `false` for one that is not imported.
fn load_attribute(
    site: &Site,
    semantic: Semantic,
    acc: &gltf::Accessor,
    name: &str,
    reader: &Reader,
    out: &mut Primitive,
) -> Result<bool, SceneError> {
    let len = match semantic {
        Semantic::Positions => return Ok(true),
        Semantic::Normals => {
            out.normals = vec3s(&reader.floats(acc, &[Dimensions::Vec3], "NORMAL")?);
            out.normals.len()
        }
        Semantic::Tangents => {
            out.tangents = vec4s(&reader.floats(acc, &[Dimensions::Vec4], "TANGENT")?);
            out.tangents.len()
        }
        Semantic::TexCoords(set @ (0 | 1)) => {
            let uv = vec2s(&reader.floats(acc, &[Dimensions::Vec2], name)?);
            site.check_count(name, out.positions.len(), uv.len())?;
            if set == 0 {
                out.uv0 = uv;
            } else {
                out.uv1 = uv;
            }
            return Ok(true);
        }
        Semantic::Colors(0) => {
            out.colors = read_colors(acc, name, reader)?;
            out.colors.len()
        }
        Semantic::Joints(0) => {
            out.joints = read_joints(site, acc, name, reader)?;
            out.joints.len()
        }
        Semantic::Weights(0) => {
            out.weights = vec4s(&reader.floats(acc, &[Dimensions::Vec4], name)?);
            out.weights.len()
        }
        Semantic::Joints(1) => {
            out.joints_1 = read_joints(site, acc, name, reader)?;
            out.joints_1.len()
        }
        Semantic::Weights(1) => {
            out.weights_1 = vec4s(&reader.floats(acc, &[Dimensions::Vec4], name)?);
            out.weights_1.len()
        }
        _ => return Ok(false),
    };
    site.check_count(name, out.positions.len(), len)?;
    Ok(true)
}

/// Reads `COLOR_0` (RGB or RGBA) as RGBA, opaque where no alpha is given.
fn read_colors(acc: &gltf::Accessor, name: &str, reader: &Reader) -> Result<Vec<Vec4>, SceneError> {
    let f = reader.floats(acc, &[Dimensions::Vec3, Dimensions::Vec4], name)?;
    Ok(if acc.dimensions() == Dimensions::Vec3 {
        vec3s(&f).into_iter().map(|c| c.extend(1.0)).collect()
    } else {
        vec4s(&f)
    })
}

/// Reads `JOINTS_0` or `JOINTS_1`, checking every joint index fits 16 bits.
fn read_joints(
    site: &Site,
    acc: &gltf::Accessor,
    name: &str,
    reader: &Reader,
) -> Result<Vec<[u16; 4]>, SceneError> {
    let j = reader.uints(acc, &[Dimensions::Vec4], name)?;
    if let Some(bad) = j.iter().find(|&&v| v > u32::from(u16::MAX)) {
        return Err(SceneError::BadAccessor {
            file: site.file.clone(),
            accessor: acc.index(),
            reason: format!("joint index {bad} does not fit 16 bits"),
        });
    }
    Ok(j.chunks_exact(4)
        .map(|c| [c[0] as u16, c[1] as u16, c[2] as u16, c[3] as u16])
        .collect())
}

/// Warns about the attributes (`ignored`) that are not imported.
fn warn_unimported(site: &Site, ignored: &[String], ctx: &mut Ctx) {
    let (mi, pi) = (site.mesh, site.primitive);
    if !ignored.is_empty() {
        ctx.warn(format!(
            "mesh {mi} primitive {pi}: attributes {} are not imported",
            ignored.join(", ")
        ));
    }
}

/// Reads the index accessor, checking every index against the `vertex_count`.
fn load_indices(
    site: &Site,
    acc: &gltf::Accessor,
    reader: &Reader,
    vertex_count: usize,
) -> Result<Indices, SceneError> {
    let source_type = match acc.data_type() {
        gltf::accessor::DataType::U8 => IndexType::U8,
        gltf::accessor::DataType::U16 => IndexType::U16,
        _ => IndexType::U32,
    };
    let values = reader.uints(acc, &[Dimensions::Scalar], "indices")?;
    if let Some((position, &value)) = values
        .iter()
        .enumerate()
        .find(|(_, &v)| v as usize >= vertex_count)
    {
        return Err(SceneError::IndexOutOfRange {
            file: site.file.clone(),
            mesh: site.mesh,
            primitive: site.primitive,
            position,
            value,
            vertex_count,
        });
    }
    Ok(Indices {
        values,
        source_type,
    })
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
