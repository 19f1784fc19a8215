//! `Specializable`: pipeline constants give each pipeline its own SPIR-V, and bad constants
//! are typed errors.

use ashlight_shaders::{ShaderError, Specializable, Stage};

const SHADER: &str = r#"
override SCALE: f32 = 1.0;
override USE_RED: bool = false;

@fragment
fn fs_main() -> @location(0) vec4<f32> {
    if USE_RED {
        return vec4<f32>(SCALE, 0.0, 0.0, 1.0);
    }
    return vec4<f32>(0.0, SCALE, 0.0, 1.0);
}
"#;

fn module() -> Specializable {
    Specializable::new("test.wgsl", SHADER, &|_: &str| None).unwrap()
}

#[test]
fn lists_its_overrides() {
    let m = module();
    let mut names = m.overrides();
    names.sort();
    assert_eq!(names, ["SCALE", "USE_RED"]);
}

#[test]
fn different_constants_give_different_spirv() {
    let m = module();
    let defaults = m.spirv(Stage::Fragment, "fs_main", &[]).unwrap();
    let red = m
        .spirv(Stage::Fragment, "fs_main", &[("USE_RED", 1.0)])
        .unwrap();
    let scaled = m
        .spirv(Stage::Fragment, "fs_main", &[("SCALE", 0.5)])
        .unwrap();
    assert_eq!(defaults[0], 0x0723_0203, "SPIR-V magic number");
    assert_ne!(defaults, red);
    assert_ne!(defaults, scaled);
    // The defaults are what an explicit default gives.
    let explicit = m
        .spirv(
            Stage::Fragment,
            "fs_main",
            &[("SCALE", 1.0), ("USE_RED", 0.0)],
        )
        .unwrap();
    assert_eq!(defaults, explicit);
}

#[test]
fn an_unknown_constant_is_an_error_naming_it() {
    let e = module()
        .spirv(Stage::Fragment, "fs_main", &[("NO_SUCH", 1.0)])
        .unwrap_err();
    assert!(matches!(e, ShaderError::Override { .. }), "{e:?}");
    assert!(e.to_string().contains("NO_SUCH"), "{e}");
}

#[test]
fn a_value_the_type_cannot_hold_is_an_error() {
    let e = module()
        .spirv(Stage::Fragment, "fs_main", &[("SCALE", f64::NAN)])
        .unwrap_err();
    assert!(matches!(e, ShaderError::Override { .. }), "{e:?}");
}

#[test]
fn a_missing_entry_point_is_an_error() {
    let e = module().spirv(Stage::Vertex, "fs_main", &[]).unwrap_err();
    assert!(matches!(e, ShaderError::Spirv { .. }), "{e:?}");
}

#[test]
fn the_forward_shader_is_built_in_and_specializable() {
    let m = Specializable::builtin("forward.wgsl").unwrap();
    assert!(m.overrides().contains(&"LIGHTING_MODEL"));
    let spirv = m
        .spirv(
            Stage::Fragment,
            "fs_phong",
            &[("LIGHTING_MODEL", 2.0), ("LIGHT_COUNT", 2.0)],
        )
        .unwrap();
    assert!(spirv.len() > 100);
    assert!(matches!(
        Specializable::builtin("no-such.wgsl"),
        Err(ShaderError::Include { .. })
    ));
}
