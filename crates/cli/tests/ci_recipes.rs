//! The CI recipes in `examples/ci/` run here the way their CI would run them: the test lays
//! out a user's repository as the recipes expect (`ci/install-lavapipe.sh`,
//! `render-tests/` with its goldens), takes each recipe's shell steps from its YAML — the
//! GitHub Actions job's `run` steps, the GitLab job's `before_script` and `script` — and runs
//! them in order with the recipe's environment. `ashlight` is on PATH as a restored cache
//! puts it there, so the install step finds it; the lavapipe step installs nothing where the
//! packages are present (as after tools/setup.sh). Then it breaks a golden and checks that
//! the test step fails with exit 3 and still leaves the reports the recipe uploads.

mod support;

use std::path::{Path, PathBuf};
use std::process::Command;
use yaml_rust2::{Yaml, YamlLoader};

fn examples() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/ci")
}

fn copy_dir(from: &Path, to: &Path) {
    std::fs::create_dir_all(to).unwrap();
    for entry in std::fs::read_dir(from).unwrap() {
        let entry = entry.unwrap();
        let target = to.join(entry.file_name());
        if entry.file_type().unwrap().is_dir() {
            copy_dir(&entry.path(), &target);
        } else {
            std::fs::copy(entry.path(), target).unwrap();
        }
    }
}

/// A user's repository with the example suite and the install script where the recipes
/// look for them.
fn project() -> tempfile::TempDir {
    let dir = tempfile::tempdir().unwrap();
    copy_dir(
        &examples().join("render-tests"),
        &dir.path().join("render-tests"),
    );
    let _ = std::fs::remove_dir_all(dir.path().join("render-tests/render-test-output"));
    std::fs::create_dir_all(dir.path().join("ci")).unwrap();
    std::fs::copy(
        examples().join("install-lavapipe.sh"),
        dir.path().join("ci/install-lavapipe.sh"),
    )
    .unwrap();
    dir
}

fn recipe(name: &str) -> Yaml {
    let text = std::fs::read_to_string(examples().join(name)).unwrap();
    YamlLoader::load_from_str(&text)
        .unwrap_or_else(|e| panic!("{name}: {e}"))
        .remove(0)
}

/// A YAML mapping of names to strings as environment variables, `$CI_PROJECT_DIR` expanded
/// as GitLab does.
fn environment(map: &Yaml, project: &Path) -> Vec<(String, String)> {
    let map = map.as_hash().expect("an env/variables mapping");
    map.iter()
        .map(|(k, v)| {
            let value = v
                .as_str()
                .map(str::to_owned)
                .unwrap_or_else(|| panic!("{k:?}: environment values are strings in the recipes"));
            let value = value.replace("$CI_PROJECT_DIR", &project.display().to_string());
            (k.as_str().unwrap().to_owned(), value)
        })
        .collect()
}

/// Runs one shell step with bash in `project`; returns its exit code and output.
fn run_step(project: &Path, env: &[(String, String)], script: &str) -> (i32, String) {
    let bin = Path::new(env!("CARGO_BIN_EXE_ashlight")).parent().unwrap();
    let path = format!("{}:{}", bin.display(), std::env::var("PATH").unwrap());
    let out = Command::new("bash")
        .args(["-eo", "pipefail", "-c", script])
        .current_dir(project)
        .env_clear()
        .env("PATH", path)
        .env("HOME", project)
        .env("ASHLIGHT_VALIDATION", "1")
        .envs(env.iter().cloned())
        .output()
        .unwrap();
    let text = format!(
        "{}{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
    (out.status.code().unwrap_or(-1), text)
}

/// Runs `steps` in order as the CI would: stops at the first that fails and returns its exit
/// code (0 when all succeed) with the transcript.
fn run_steps(project: &Path, env: &[(String, String)], steps: &[String]) -> (i32, String) {
    let mut transcript = String::new();
    for step in steps {
        let (code, out) = run_step(project, env, step);
        transcript.push_str(&format!("$ {step}\n{out}"));
        if code != 0 {
            return (code, transcript);
        }
    }
    (0, transcript)
}

/// Checks the reports a recipe uploads.
fn assert_reports(project: &Path, failures: &str) {
    let junit = std::fs::read_to_string(project.join("render-tests.xml")).unwrap();
    assert!(junit.contains(r#"tests="2""#), "{junit}");
    assert!(
        junit.contains(&format!(r#"failures="{failures}""#)),
        "{junit}"
    );
    assert!(project.join("render-report/index.html").is_file());
}

/// Breaks the teapot's golden (the tori's image, the same size) so that the test step fails.
fn break_a_golden(project: &Path) {
    let goldens = project.join("render-tests/goldens");
    std::fs::copy(goldens.join("tori.png"), goldens.join("teapot.png")).unwrap();
}

fn exercise(project: &Path, env: &[(String, String)], steps: &[String]) {
    assert!(
        steps.iter().any(|s| s.contains("ashlight test")),
        "a recipe runs ashlight test: {steps:?}"
    );
    let (code, transcript) = run_steps(project, env, steps);
    assert_eq!(code, 0, "{transcript}");
    assert!(transcript.contains("2 passed, 0 failed"), "{transcript}");
    assert_reports(project, "0");

    break_a_golden(project);
    let (code, transcript) = run_steps(project, env, steps);
    assert_eq!(
        code, 3,
        "a failing render test fails the step: {transcript}"
    );
    assert_reports(project, "1");
    assert!(project
        .join("render-tests/render-test-output/teapot.flip.png")
        .is_file());
}

#[test]
fn the_github_actions_recipe_runs_its_steps_and_leaves_the_reports_it_uploads() {
    let doc = recipe("github-actions.yml");
    let job = &doc["jobs"]["render-tests"];
    let project = project();
    let env = environment(&job["env"], project.path());
    let steps: Vec<String> = job["steps"]
        .as_vec()
        .expect("steps")
        .iter()
        .filter_map(|s| s["run"].as_str().map(str::to_owned))
        .collect();
    assert_eq!(
        steps.len(),
        3,
        "install lavapipe, install ashlight, run: {steps:?}"
    );
    exercise(project.path(), &env, &steps);
    // What the upload and report steps read is what the run wrote.
    let uploads: Vec<&Yaml> = job["steps"]
        .as_vec()
        .unwrap()
        .iter()
        .filter(|s| {
            s["uses"]
                .as_str()
                .is_some_and(|u| u.starts_with("mikepenz/"))
        })
        .collect();
    let report = uploads[0]["with"]["report_paths"].as_str().unwrap();
    assert!(project.path().join(report).is_file());
}

#[test]
fn the_gitlab_recipe_runs_its_scripts_and_leaves_the_reports_it_keeps() {
    let doc = recipe("gitlab-ci.yml");
    let job = &doc["render-tests"];
    let project = project();
    let mut env = environment(&job["variables"], project.path());
    env.push((
        "CI_PROJECT_DIR".into(),
        project.path().display().to_string(),
    ));
    let lines = |key: &str| -> Vec<String> {
        job[key]
            .as_vec()
            .unwrap_or_else(|| panic!("{key}"))
            .iter()
            .map(|l| l.as_str().unwrap().to_owned())
            .collect()
    };
    // GitLab runs before_script and script in one shell: one step.
    let script = [lines("before_script"), lines("script")]
        .concat()
        .join("\n");
    exercise(project.path(), &env, &[script]);
    let junit = job["artifacts"]["reports"]["junit"].as_str().unwrap();
    assert!(project.path().join(junit).is_file());
}
