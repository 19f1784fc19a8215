//! The glTF conformance corpus (`crates/scene/tests/corpus/`, made by its `generate.py`)
//! through the `ashlight` command, as a user meets it: every `valid_*` file renders (exit 0,
//! no validation message), every other file is refused with exit 4 and one line that names
//! it — never a panic, a usage error or a lost device.

mod support;

use std::path::PathBuf;
use support::ashlight;

fn corpus() -> Vec<PathBuf> {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../scene/tests/corpus");
    let mut files: Vec<PathBuf> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "gltf" || e == "glb"))
        .collect();
    files.sort();
    files
}

#[test]
fn valid_files_render_and_invalid_ones_are_refused_in_one_line() {
    let out_dir = tempfile::tempdir().unwrap();
    let mut failures = Vec::new();
    let files = corpus();
    assert!(
        files.len() > 40,
        "the corpus is there: {} files",
        files.len()
    );
    for file in &files {
        let name = file.file_name().unwrap().to_string_lossy().into_owned();
        let out = ashlight()
            .arg("render")
            .arg(file)
            .args(["--size", "16x16", "-o"])
            .arg(out_dir.path().join("out.png"))
            .output()
            .unwrap();
        let stderr = String::from_utf8_lossy(&out.stderr);
        let errors: Vec<&str> = stderr.lines().filter(|l| !l.contains(" WARN ")).collect();
        let code = out.status.code();
        if name.starts_with("valid_") {
            if code != Some(0) || !errors.is_empty() {
                failures.push(format!("{name}: exit {code:?}, expected 0: {stderr}"));
            }
        } else if code != Some(4) || errors.len() != 1 || !errors[0].contains(&name) {
            failures.push(format!(
                "{name}: exit {code:?}, expected 4 and one line naming it: {stderr}"
            ));
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}
