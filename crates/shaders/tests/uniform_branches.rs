//! No built-in shader has a branch decided by uniform data alone: Debian 12's lavapipe
//! would recompile such a shader, and leak the copy, every time a frame binds its uniforms
//! (`ashlight_shaders::uniform_branches`, docs/lavapipe.md).

use ashlight_shaders::builtin;
use ashlight_shaders::compiler::{parse_and_validate, preprocess};
use ashlight_shaders::uniform_branches::uniform_branches;

#[test]
fn no_built_in_shader_branches_on_uniform_data_alone() {
    let resolver = |n: &str| builtin::library_source(n).map(str::to_owned);
    let mut found = Vec::new();
    for (name, source) in builtin::SOURCES {
        let (module, info) = parse_and_validate(name, source, &resolver).expect("built-in WGSL");
        let combined = preprocess(name, source, &resolver).expect("built-in includes");
        for branch in uniform_branches(&module, &info) {
            let line = branch.span.location(&combined.source).line_number;
            let (file, line) = combined.origin(line);
            found.push(format!(
                "{file}:{line} (in {}, via {name})",
                branch.function
            ));
        }
    }
    found.sort();
    found.dedup();
    assert!(
        found.is_empty(),
        "branches decided by uniform-buffer or push-constant values alone (make them \
         pipeline constants, read them from a storage buffer, or use select()):\n{}",
        found.join("\n")
    );
}
