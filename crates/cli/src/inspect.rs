//! `ashlight inspect`: what a glTF file holds, without rendering it.

use crate::failure::Failure;
use ashlight_scene::curves::CurveScene;
use ashlight_scene::{is_extension_supported, Projection, Scene};
use serde_json::{json, Value};
use std::path::PathBuf;

/// Arguments of `ashlight inspect`.
#[derive(clap::Args, Debug)]
pub struct InspectArgs {
    /// A glTF 2.0 file (.gltf or .glb).
    input: PathBuf,
    /// Print JSON instead of text.
    #[arg(long)]
    json: bool,
    /// The folder tree the file's external buffers and images may come from (default: the
    /// file's own folder).
    #[arg(long, value_name = "DIR")]
    asset_root: Option<PathBuf>,
}

/// The summary as JSON (also what the text form prints).
pub fn summary(scene: &Scene) -> Value {
    let meshes: Vec<Value> = scene
        .meshes
        .iter()
        .map(|m| {
            json!({
                "name": m.name,
                "primitives": m.primitives.iter().map(|p| json!({
                    "vertices": p.vertex_count(),
                    "triangles": if p.topology.is_triangles() { p.triangles().len() } else { 0 },
                    "topology": format!("{:?}", p.topology),
                    "material": p.material,
                })).collect::<Vec<_>>(),
            })
        })
        .collect();
    let unsupported: Vec<&String> = scene
        .extensions_used
        .iter()
        .filter(|e| !is_extension_supported(e))
        .collect();
    json!({
        "meshes": meshes,
        "mesh_count": scene.meshes.len(),
        "primitive_count": scene.primitive_count(),
        "vertex_count": scene.vertex_count(),
        "triangle_count": scene.meshes.iter().flat_map(|m| &m.primitives).filter(|p| p.topology.is_triangles()).map(|p| p.triangles().len()).sum::<usize>(),
        "materials": scene.materials.iter().map(|m| json!({
            "name": m.name,
            "base_color": m.base_color_factor.to_array(),
            "metallic": m.metallic_factor,
            "roughness": m.roughness_factor,
            "alpha_mode": format!("{:?}", m.alpha_mode),
            "double_sided": m.double_sided,
            "unlit": m.unlit,
        })).collect::<Vec<_>>(),
        "textures": scene.textures.iter().map(|t| json!({
            "name": t.name,
            "width": t.image.width,
            "height": t.image.height,
            "color_space": format!("{:?}", t.color_space),
        })).collect::<Vec<_>>(),
        "cameras": scene.cameras.iter().map(|c| match &c.projection {
            Projection::Perspective { yfov, znear, zfar, aspect_ratio } => json!({ "name": c.name, "type": "perspective", "yfov_degrees": yfov.to_degrees(), "znear": znear, "zfar": zfar, "aspect_ratio": aspect_ratio }),
            Projection::Orthographic { xmag, ymag, znear, zfar } => json!({ "name": c.name, "type": "orthographic", "xmag": xmag, "ymag": ymag, "znear": znear, "zfar": zfar }),
        }).collect::<Vec<_>>(),
        "lights": scene.lights.iter().map(|l| json!({
            "name": l.name,
            "kind": format!("{:?}", l.kind),
            "color": l.color.to_array(),
            "intensity": l.intensity,
            "range": l.range,
        })).collect::<Vec<_>>(),
        "skins": scene.skins.len(),
        "animations": scene.animations.iter().enumerate().map(|(i, a)| json!({ "index": i, "name": a.name, "channels": a.channels.len(), "duration_seconds": a.duration() })).collect::<Vec<_>>(),
        "extensions_used": scene.extensions_used,
        "extensions_required": scene.extensions_required,
        "extensions_unsupported": unsupported,
        "extensions": extension_report(scene),
        "variants": scene.variants,
        "bounds": if scene.bounds.is_empty() { Value::Null } else { json!({ "min": scene.bounds.min.to_array(), "max": scene.bounds.max.to_array() }) },
        "warnings": scene.warnings,
    })
}

/// Every extension the file names, used and/or required, and whether ashlight implements it.
fn extension_report(scene: &Scene) -> Vec<Value> {
    let mut names: Vec<&String> = scene
        .extensions_used
        .iter()
        .chain(&scene.extensions_required)
        .collect();
    names.sort();
    names.dedup();
    names
        .into_iter()
        .map(|name| {
            json!({
                "name": name,
                "used": scene.extensions_used.contains(name),
                "required": scene.extensions_required.contains(name),
                "implemented": is_extension_supported(name),
            })
        })
        .collect()
}

/// What `inspect` says of a curves-and-surfaces file: its surfaces (degrees, nets, the
/// triangles their tessellation makes) and curves.
fn curves_summary(file: &CurveScene) -> Value {
    json!({
        "materials": file.materials.iter().map(|m| m.name.clone()).collect::<Vec<_>>(),
        "surfaces": file.surfaces.iter().map(|s| {
            let (rows, columns, _) = s.surface.control_net();
            let (cu, cv) = s.cells;
            json!({ "control_points": [rows, columns], "cells": [cu, cv], "triangles_at_most": 2 * cu * cv })
        }).collect::<Vec<_>>(),
        "curves": file.curves.iter().map(|c| json!({
            "degree": c.curve.degree(),
            "control_points": c.curve.points().len(),
            "knots": c.curve.knots().len(),
            "segments": c.segments,
        })).collect::<Vec<_>>(),
    })
}

/// `inspect` of a curves-and-surfaces file (`.toml`).
fn inspect_curves(args: &InspectArgs) -> Result<(), Failure> {
    let file = CurveScene::load(&args.input).map_err(ashlight::Error::from)?;
    let s = curves_summary(&file);
    if args.json {
        println!("{}", serde_json::to_string_pretty(&s).unwrap_or_default());
        return Ok(());
    }
    println!("{}", args.input.display());
    let triangles: u64 = s["surfaces"]
        .as_array()
        .into_iter()
        .flatten()
        .filter_map(|x| x["triangles_at_most"].as_u64())
        .sum();
    println!(
        "  {} surfaces (at most {triangles} triangles), {} curves, {} materials",
        file.surfaces.len(),
        file.curves.len(),
        file.materials.len()
    );
    for (i, c) in s["curves"].as_array().into_iter().flatten().enumerate() {
        println!(
            "    curve {i}: degree {}, {} control points, {} knots",
            c["degree"], c["control_points"], c["knots"]
        );
    }
    Ok(())
}

/// Runs `ashlight inspect`.
pub fn run(args: &InspectArgs) -> Result<(), Failure> {
    if args
        .input
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("toml"))
    {
        return inspect_curves(args);
    }
    let options = crate::render::load_options(args.asset_root.as_deref(), None);
    let scene = Scene::load(&args.input, &options).map_err(ashlight::Error::from)?;
    let s = summary(&scene);
    if args.json {
        println!("{}", serde_json::to_string_pretty(&s).unwrap_or_default());
        return Ok(());
    }
    println!("{}", args.input.display());
    println!(
        "  {} meshes, {} primitives, {} vertices, {} triangles",
        s["mesh_count"], s["primitive_count"], s["vertex_count"], s["triangle_count"]
    );
    let list = |key: &str| s[key].as_array().map_or(0, |a| a.len());
    println!(
        "  {} materials, {} textures, {} cameras, {} lights, {} skins, {} animations",
        list("materials"),
        list("textures"),
        list("cameras"),
        list("lights"),
        s["skins"],
        list("animations")
    );
    for t in s["textures"].as_array().into_iter().flatten() {
        println!(
            "    texture {}: {}x{} {}",
            t["name"],
            t["width"],
            t["height"],
            t["color_space"].as_str().unwrap_or("")
        );
    }
    if let Some(b) = s["bounds"].as_object() {
        println!("  bounds {} .. {}", b["min"], b["max"]);
    }
    println!(
        "  extensions used: {}; required: {}; unsupported: {}",
        s["extensions_used"], s["extensions_required"], s["extensions_unsupported"]
    );
    if !scene.variants.is_empty() {
        println!("  material variants: {}", scene.variants.join(", "));
    }
    for a in s["animations"].as_array().into_iter().flatten() {
        println!(
            "    animation {} {}: {:.3} s, {} channels",
            a["index"],
            a["name"],
            a["duration_seconds"].as_f64().unwrap_or(0.0),
            a["channels"]
        );
    }
    for w in s["warnings"].as_array().into_iter().flatten() {
        println!("  warning: {}", w.as_str().unwrap_or(""));
    }
    Ok(())
}
