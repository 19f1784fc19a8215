//! Reflection and error reporting, without a GPU.

use ashlight_shaders::{
    builtin, compile_wgsl, compiler, BindingKind, ScalarType, ShaderError, Stage,
};

#[test]
fn the_builtin_solid_shader_reflects_what_its_wgsl_declares() {
    let m = &builtin::SOLID;
    assert_eq!(m.name, "solid.wgsl");
    let names: Vec<&str> = m.entry_points.iter().map(|e| e.name.as_ref()).collect();
    assert_eq!(names, ["vs_main", "fs_linear", "fs_srgb"]);
    let vs = m.entry_point("vs_main").unwrap();
    assert_eq!(vs.stage, Stage::Vertex);
    // mat4x4<f32> + vec4<f32>.
    assert_eq!(vs.push_constant_size, 80);
    assert_eq!(vs.vertex_inputs.len(), 2);
    assert_eq!(
        (
            vs.vertex_inputs[0].location,
            vs.vertex_inputs[0].name.as_ref()
        ),
        (0, "position")
    );
    assert_eq!(
        (vs.vertex_inputs[0].scalar, vs.vertex_inputs[0].components),
        (ScalarType::Float, 3)
    );
    assert_eq!(
        (vs.vertex_inputs[1].location, vs.vertex_inputs[1].components),
        (1, 4)
    );
    let fs = m.entry_point("fs_srgb").unwrap();
    assert_eq!(fs.stage, Stage::Fragment);
    assert_eq!(fs.push_constant_size, 0);
    assert!(fs.bindings.is_empty());
    for ep in m.entry_points.iter() {
        assert_eq!(ep.spirv[0], 0x0723_0203, "{} is SPIR-V", ep.name);
    }
    assert!(builtin::ALL.iter().any(|m| m.name == "solid.wgsl"));
    assert!(builtin::library_source("color.wgsl")
        .unwrap()
        .contains("fn linear_to_srgb"));
}

const REFLECTED: &str = r#"
struct Globals { scale: vec4<f32> }
struct Push { offset: vec2<f32>, index: u32 }
@group(0) @binding(0) var<uniform> globals: Globals;
@group(0) @binding(1) var colour_texture: texture_2d<f32>;
@group(0) @binding(2) var colour_sampler: sampler;
@group(1) @binding(0) var<storage, read_write> results: array<vec4<f32>>;
@group(1) @binding(1) var shadow_map: texture_depth_2d;
@group(1) @binding(2) var shadow_sampler: sampler_comparison;
@group(2) @binding(0) var output: texture_storage_2d<rgba16float, write>;
@group(2) @binding(1) var<storage, read> unused_by_compute: array<u32>;
var<immediate> push: Push;

@compute @workgroup_size(8, 4, 1)
fn cs_main(@builtin(global_invocation_id) id: vec3<u32>) {
    let c = textureSampleLevel(colour_texture, colour_sampler, vec2<f32>(0.5), 0.0);
    let s = textureSampleCompareLevel(shadow_map, shadow_sampler, vec2<f32>(0.5), 0.5);
    results[id.x] = c * globals.scale * s + vec4<f32>(push.offset, 0.0, f32(push.index));
    textureStore(output, vec2<i32>(id.xy), c);
}

@vertex
fn vs_main(@location(3) uv: vec2<f32>, @location(0) id: u32) -> @builtin(position) vec4<f32> {
    return vec4<f32>(uv, f32(id + unused_by_compute[0]), 1.0) * globals.scale;
}
"#;

#[test]
fn runtime_reflection_lists_bindings_workgroup_size_push_constants_and_inputs() {
    let m = compile_wgsl(REFLECTED, "reflected.wgsl").unwrap();
    let cs = m.entry_point("cs_main").unwrap();
    assert_eq!(cs.stage, Stage::Compute);
    assert_eq!(cs.workgroup_size, [8, 4, 1]);
    assert_eq!(cs.push_constant_size, 16);
    let kinds: Vec<(u32, u32, BindingKind)> = cs
        .bindings
        .iter()
        .map(|b| (b.group, b.binding, b.kind))
        .collect();
    assert_eq!(
        kinds,
        [
            (0, 0, BindingKind::UniformBuffer),
            (
                0,
                1,
                BindingKind::SampledImage {
                    depth: false,
                    multisampled: false
                }
            ),
            (0, 2, BindingKind::Sampler { comparison: false }),
            (1, 0, BindingKind::StorageBuffer { read_only: false }),
            (
                1,
                1,
                BindingKind::SampledImage {
                    depth: true,
                    multisampled: false
                }
            ),
            (1, 2, BindingKind::Sampler { comparison: true }),
            (2, 0, BindingKind::StorageImage { read_only: false }),
        ]
    );
    let vs = m.entry_point("vs_main").unwrap();
    assert_eq!(vs.push_constant_size, 0);
    let inputs: Vec<(u32, ScalarType, u32)> = vs
        .vertex_inputs
        .iter()
        .map(|v| (v.location, v.scalar, v.components))
        .collect();
    assert_eq!(
        inputs,
        [(0, ScalarType::Uint, 1), (3, ScalarType::Float, 2)]
    );
    // Merged over entry points: the uniform is used by both stages.
    let merged = m.bindings();
    let globals = merged
        .iter()
        .find(|b| b.group == 0 && b.binding == 0)
        .unwrap();
    assert_eq!(globals.stages.as_ref(), [Stage::Compute, Stage::Vertex]);
    let storage = merged
        .iter()
        .find(|b| b.group == 2 && b.binding == 1)
        .unwrap();
    assert_eq!(storage.kind, BindingKind::StorageBuffer { read_only: true });
    assert_eq!(storage.stages.as_ref(), [Stage::Vertex]);
    assert_eq!(m.push_constant_size(), 16);
}

#[test]
fn a_parse_error_names_file_line_and_column() {
    let broken = "fn ok() -> f32 {\n    return 1.0;\n}\n\nfn broken() -> f32 {\n    let x = 1.0 +;\n    return x;\n}\n";
    let err = compile_wgsl(broken, "broken.wgsl").unwrap_err();
    assert!(matches!(err, ShaderError::Parse { .. }), "{err}");
    assert_eq!(err.line(), 6, "{err}");
    assert_eq!(err.file(), "broken.wgsl");
    assert!(err.to_string().starts_with("broken.wgsl:6:"), "{err}");
}

#[test]
fn a_validation_error_is_reported_with_its_line() {
    // Parses, but returns the wrong type: naga's validator rejects it.
    let invalid =
        "@compute @workgroup_size(1)\nfn main() {}\n\nfn f() -> u32 {\n    return 1.5;\n}\n";
    let err = compile_wgsl(invalid, "invalid.wgsl").unwrap_err();
    assert!(
        matches!(
            err,
            ShaderError::Parse { .. } | ShaderError::Validation { .. }
        ),
        "{err}"
    );
    assert_eq!(err.line(), 5, "{err}");
}

#[test]
fn errors_inside_included_files_map_back_to_those_files() {
    let resolver = |name: &str| match name {
        "shared.wgsl" => Some(
            "fn good() -> f32 { return 1.0; }\nfn bad() -> f32 { return good( ; }\n".to_owned(),
        ),
        "a.wgsl" => Some("#include \"b.wgsl\"\n".to_owned()),
        "b.wgsl" => Some("#include \"a.wgsl\"\n".to_owned()),
        _ => None,
    };
    let main = "// main\n#include \"shared.wgsl\"\n@compute @workgroup_size(1)\nfn main() {}\n";
    let err = compiler::compile("main.wgsl", main, &resolver).unwrap_err();
    assert_eq!((err.file(), err.line()), ("shared.wgsl", 2), "{err}");

    let missing =
        compiler::compile("main.wgsl", "\n#include \"nope.wgsl\"\n", &resolver).unwrap_err();
    assert!(
        matches!(missing, ShaderError::Include { line: 2, .. }),
        "{missing}"
    );
    let cycle = compiler::compile("main.wgsl", "#include \"a.wgsl\"\n", &resolver).unwrap_err();
    assert!(cycle.to_string().contains("cycle"), "{cycle}");
}

#[test]
fn includes_resolve_once_and_keep_line_numbers() {
    let resolver = |name: &str| (name == "lib.wgsl").then(|| "struct S { x: f32 }\n".to_owned());
    let src = "#include \"lib.wgsl\"\n#include \"lib.wgsl\"\nfn f(s: S) -> f32 { return s.x; }\n";
    let pre = compiler::preprocess("m.wgsl", src, &resolver).unwrap();
    assert_eq!(pre.source.matches("struct S").count(), 1);
    let line = pre
        .source
        .lines()
        .position(|l| l.starts_with("fn f"))
        .unwrap() as u32
        + 1;
    assert_eq!(pre.origin(line), ("m.wgsl".to_owned(), 3));
    // The built-in library is available to run-time shaders.
    let m = compile_wgsl(
        "#include \"color.wgsl\"\n@fragment fn fs() -> @location(0) vec4<f32> { return vec4<f32>(linear_to_srgb(vec3<f32>(0.5)), 1.0); }\n",
        "user.wgsl",
    )
    .unwrap();
    assert_eq!(m.entry_points.len(), 1);
}

#[test]
fn push_constants_over_128_bytes_are_rejected() {
    let big = "struct P { a: mat4x4<f32>, b: mat4x4<f32>, c: vec4<f32> }\nvar<immediate> p: P;\n@vertex fn vs() -> @builtin(position) vec4<f32> { return p.c; }\n";
    let err = compile_wgsl(big, "big.wgsl").unwrap_err();
    assert!(
        matches!(
            err,
            ShaderError::PushConstantsTooLarge {
                size: 144,
                limit: 128,
                ..
            }
        ),
        "{err}"
    );
}
