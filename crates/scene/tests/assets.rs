//! Real models from `tests/assets/` load with the right counts (numbers read from the files
//! with python3's json module).

use std::path::PathBuf;

use ashlight_scene::*;

fn asset(rel: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../tests/assets")
        .join(rel)
}

fn load(rel: &str) -> Scene {
    Scene::load(asset(rel), &LoadOptions::default()).unwrap_or_else(|e| panic!("{e}"))
}

#[derive(Debug, PartialEq)]
struct Counts {
    meshes: usize,
    primitives: usize,
    vertices: usize,
    materials: usize,
    textures: usize,
    skins: usize,
    animations: usize,
}

fn counts(s: &Scene) -> Counts {
    Counts {
        meshes: s.meshes.len(),
        primitives: s.primitive_count(),
        vertices: s.vertex_count(),
        materials: s.materials.len(),
        textures: s.textures.len(),
        skins: s.skins.len(),
        animations: s.animations.len(),
    }
}

fn assert_sane(s: &Scene) {
    for d in s.draws() {
        let p = d.primitive;
        assert_eq!(p.normals.len(), p.vertex_count());
        assert!(p.normals.iter().all(|n| (n.length() - 1.0).abs() < 1e-3));
        assert!(!d.world_bounds.is_empty());
    }
    assert!(!s.bounds.is_empty());
}

#[test]
fn flight_helmet() {
    let s = load("FlightHelmet/FlightHelmet.gltf");
    assert_eq!(
        counts(&s),
        Counts {
            meshes: 6,
            primitives: 6,
            vertices: 55392,
            materials: 6,
            textures: 15,
            skins: 0,
            animations: 0
        }
    );
    let idx: usize = s.draws().map(|d| d.primitive.element_count()).sum();
    assert_eq!(idx, 284166);
    assert_sane(&s);
    for m in &s.materials {
        let base = &s.textures[m.base_color_texture.unwrap().texture];
        let normal = &s.textures[m.normal_texture.unwrap().texture];
        let orm = &s.textures[m.occlusion_texture.unwrap().texture];
        assert_eq!(base.color_space, ColorSpace::Srgb, "{:?}", base.name);
        assert_eq!(normal.color_space, ColorSpace::Linear, "{:?}", normal.name);
        assert_eq!(orm.color_space, ColorSpace::Linear, "{:?}", orm.name);
        assert_eq!(
            m.metallic_roughness_texture.unwrap().texture,
            m.occlusion_texture.unwrap().texture
        );
    }
    for t in &s.textures {
        assert!(t.image.width > 0 && t.image.height > 0);
        assert_eq!(
            t.image.pixels.len(),
            (t.image.width * t.image.height * 4) as usize
        );
        assert_eq!(t.sampler.mipmap_filter, MipmapFilter::Linear);
    }
    assert_eq!(s.materials[5].alpha_mode, AlphaMode::Blend);
    // The file carries tangents.
    assert!(s
        .meshes
        .iter()
        .all(|m| m.primitives[0].tangents.len() == m.primitives[0].vertex_count()));
}

#[test]
fn box_gltf_and_glb_agree() {
    let a = load("Box/Box.gltf");
    let b = load("Box/Box.glb");
    let expected = Counts {
        meshes: 1,
        primitives: 1,
        vertices: 24,
        materials: 1,
        textures: 0,
        skins: 0,
        animations: 0,
    };
    assert_eq!(counts(&a), expected);
    assert_eq!(counts(&b), expected);
    assert_eq!(a.meshes, b.meshes);
    assert_eq!(a.meshes[0].primitives[0].element_count(), 36);
    assert_eq!(
        a.meshes[0].primitives[0]
            .indices
            .as_ref()
            .unwrap()
            .source_type,
        IndexType::U16
    );
    assert_eq!(a.nodes.len(), 2);
    assert_sane(&a);
    // The Box is a unit cube rotated by its root node's matrix.
    let size = a.bounds.size();
    assert!(
        (size - glam::Vec3::ONE).abs().max_element() < 1e-5,
        "{size}"
    );
}

#[test]
fn cornell_box() {
    let s = load("CornellBox/CornellBox.glb");
    assert_eq!(
        counts(&s),
        Counts {
            meshes: 4,
            primitives: 6,
            vertices: 74,
            materials: 5,
            textures: 0,
            skins: 0,
            animations: 0
        }
    );
    assert_sane(&s);
    let light = s
        .materials
        .iter()
        .find(|m| m.name.as_deref() == Some("Emitter_Light_temp"))
        .unwrap();
    assert_eq!(light.emissive_strength, 100.0);
    assert_eq!(light.emission(), glam::Vec3::splat(100.0));
    assert_eq!(light.phong.emissive, glam::Vec3::splat(100.0));
    let red = s
        .materials
        .iter()
        .find(|m| m.name.as_deref() == Some("cbox.red.002"))
        .unwrap();
    assert_eq!(red.phong.diffuse, glam::Vec3::new(0.5, 0.0, 0.0));
    assert!(s.warnings.is_empty(), "{:?}", s.warnings);
    assert!(s
        .draws()
        .any(|d| !d.primitive.colors.is_empty() && !d.primitive.uv1.is_empty()));
}

#[test]
fn fox_skin_and_animations() {
    let s = load("Fox/Fox.glb");
    assert_eq!(
        counts(&s),
        Counts {
            meshes: 1,
            primitives: 1,
            vertices: 1728,
            materials: 1,
            textures: 1,
            skins: 1,
            animations: 3
        }
    );
    assert_sane(&s);
    let p = &s.meshes[0].primitives[0];
    assert!(p.indices.is_none());
    assert_eq!(p.joints.len(), 1728);
    assert_eq!(p.weights.len(), 1728);
    assert_eq!(s.skins[0].joints.len(), 24);
    assert_eq!(s.skins[0].inverse_bind_matrices.len(), 24);
    let names: Vec<_> = s
        .animations
        .iter()
        .map(|a| a.name.as_deref().unwrap())
        .collect();
    assert_eq!(names, ["Survey", "Walk", "Run"]);
    for a in &s.animations {
        assert_eq!(a.channels.len(), 21);
        assert!(a.duration() > 0.0);
        for smp in &a.samplers {
            assert_eq!(smp.values.len(), smp.times.len() * smp.components);
        }
    }
    assert_eq!(s.textures[0].color_space, ColorSpace::Srgb);
    // No NORMAL in the file: flat normals (glTF rule), one per face.
    for t in p
        .positions
        .chunks_exact(3)
        .zip(p.normals.chunks_exact(3))
        .take(50)
    {
        assert_eq!(t.1[0], t.1[1]);
    }
}

#[test]
fn simple_skin_flat_and_smooth() {
    let s = load("SimpleSkin/SimpleSkin.gltf");
    assert_eq!(
        counts(&s),
        Counts {
            meshes: 1,
            primitives: 1,
            vertices: 24, // 8 triangles un-indexed for flat normals
            materials: 0,
            textures: 0,
            skins: 1,
            animations: 1
        }
    );
    assert_eq!(s.skins[0].joints, vec![1, 2]);
    assert_eq!(
        s.animations[0].channels[0].property,
        AnimatedProperty::Rotation
    );
    assert_eq!(s.animations[0].samplers[0].components, 4);
    let smooth = Scene::load(
        asset("SimpleSkin/SimpleSkin.gltf"),
        &LoadOptions {
            flat_normals: false,
            ..LoadOptions::default()
        },
    )
    .unwrap();
    assert_eq!(smooth.vertex_count(), 10);
    let p = &smooth.meshes[0].primitives[0];
    assert_eq!(p.element_count(), 24);
    assert!(p.normals.iter().all(|n| (n.length() - 1.0).abs() < 1e-5));
    assert_eq!(smooth.material(p.material), &Material::default());
}

#[test]
fn sphere_torus_cube_and_tonemapping() {
    let s = load("sphere/sphere.gltf");
    assert_eq!(
        (s.meshes.len(), s.primitive_count(), s.vertex_count()),
        (1, 1, 2143)
    );
    assert_eq!(s.meshes[0].primitives[0].element_count(), 11904);
    assert_sane(&s);
    let t = load("torus/torus.gltf");
    assert_eq!(
        (t.meshes.len(), t.primitive_count(), t.vertex_count()),
        (1, 1, 1666)
    );
    assert_eq!(t.meshes[0].primitives[0].element_count(), 9216);
    assert_sane(&t);
    let c = load("cube/cube.gltf");
    assert_eq!((c.vertex_count(), c.materials.len()), (24, 1));
    let tm = load("TonemappingTest/TonemappingTest.gltf");
    assert_eq!(
        (
            tm.meshes.len(),
            tm.primitive_count(),
            tm.vertex_count(),
            tm.materials.len(),
            tm.textures.len()
        ),
        (3, 8, 3874, 8, 1)
    );
    assert_sane(&tm);
}

#[test]
fn from_slice_with_base_dir_matches_load() {
    let bytes = std::fs::read(asset("Box/Box.gltf")).unwrap();
    let a = Scene::from_slice(&bytes, Some(&asset("Box")), &LoadOptions::default()).unwrap();
    assert_eq!(a.meshes, load("Box/Box.gltf").meshes);
}
