//! [`Manifest`]: a suite's TOML file — `goldens` (the folder of golden PNGs, default
//! `goldens`), `[presets.NAME]` tables of shared settings and `[[test]]` tables — parsed,
//! merged and checked into [`TestCase`]s, with `file:line` in every error.

use super::compare::Thresholds;
use super::settings::Settings;
use super::SuiteError;
use ashlight::{builtin, RenderOptions};
use serde::Deserialize;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use toml::Spanned;

/// `scene` posed as `settings`' `animation` and `time` say (unchanged when they say nothing).
fn posed(scene: SceneSource, settings: &Settings) -> Result<SceneSource, String> {
    if settings.animation.is_none() && settings.time.is_none() {
        return Ok(scene);
    }
    let SceneSource::File(path) = scene else {
        return Err("`animation` and `time` need a glTF scene (the built-ins have none)".into());
    };
    let time = settings.time.unwrap_or(0.0);
    if !time.is_finite() {
        return Err(format!("time = {time} is not a finite number of seconds"));
    }
    Ok(SceneSource::Posed {
        path,
        animation: settings.animation.clone(),
        time_bits: time.to_bits(),
    })
}

/// The largest width and height a test may render at.
pub const MAX_SIZE: u32 = 256;

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawManifest {
    goldens: Option<String>,
    #[serde(default)]
    presets: BTreeMap<String, Spanned<Settings>>,
    #[serde(default)]
    test: Vec<Spanned<Settings>>,
}

/// Where a test's scene comes from.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub enum SceneSource {
    /// A built-in scene (`builtin:NAME`).
    Builtin(String),
    /// A glTF file (resolved against the manifest's folder).
    File(PathBuf),
    /// A glTF file posed at a moment of one of its animations.
    Posed {
        /// The file (resolved against the manifest's folder).
        path: PathBuf,
        /// The animation by name or index (`None`: the first).
        animation: Option<String>,
        /// The time in seconds, as `f32::to_bits` (so that sources compare and hash).
        time_bits: u32,
    },
}

impl SceneSource {
    /// What [`SceneSource::Posed`] plays (the default for the others).
    pub fn playback(&self) -> ashlight::Playback {
        match self {
            SceneSource::Posed {
                animation,
                time_bits,
                ..
            } => ashlight::Playback {
                animation: animation.clone(),
                time: Some(f32::from_bits(*time_bits)),
            },
            _ => ashlight::Playback::default(),
        }
    }
}

impl std::fmt::Display for SceneSource {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            SceneSource::Builtin(name) => write!(f, "builtin:{name}"),
            SceneSource::File(path) => write!(f, "{}", path.display()),
            SceneSource::Posed {
                path,
                animation,
                time_bits,
            } => {
                let which = animation.as_deref().unwrap_or("0");
                let time = f32::from_bits(*time_bits);
                write!(f, "{} (animation {which} at {time} s)", path.display())
            }
        }
    }
}

/// One test, its preset merged in and checked.
#[derive(Clone, Debug, PartialEq)]
pub struct TestCase {
    /// Its name.
    pub name: String,
    /// Its scene.
    pub scene: SceneSource,
    /// Its settings (the preset's merged in).
    pub settings: Settings,
    /// What to render.
    pub options: RenderOptions,
    /// What to accept.
    pub thresholds: Thresholds,
    /// The manifest line its table starts on.
    pub line: usize,
}

/// A parsed suite.
#[derive(Clone, Debug, PartialEq)]
pub struct Manifest {
    /// The manifest file.
    pub path: PathBuf,
    /// The folder scene paths are relative to.
    pub dir: PathBuf,
    /// The folder of golden PNGs (`NAME.png`) and `DRIVER.txt`.
    pub goldens_dir: PathBuf,
    /// The tests, in file order.
    pub tests: Vec<TestCase>,
}

fn line_of(text: &str, offset: usize) -> usize {
    text[..offset.min(text.len())].matches('\n').count() + 1
}

fn valid_name(name: &str) -> bool {
    !name.is_empty()
        && name
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || matches!(c, '-' | '_' | '.'))
        && !name.starts_with('.')
}

/// A [`SuiteError::Manifest`] at `line` of the manifest `path`.
fn manifest_error(path: &Path, line: usize, message: String) -> SuiteError {
    SuiteError::Manifest {
        path: path.to_owned(),
        line,
        message,
    }
}

/// What checking the tables of a parsed manifest needs: its text (for line numbers), its
/// path and folder, and its presets.
struct Parser<'a> {
    text: &'a str,
    path: &'a Path,
    dir: &'a Path,
    presets: &'a BTreeMap<String, Spanned<Settings>>,
}

impl Parser<'_> {
    /// A [`SuiteError::Manifest`] at `line` of this manifest.
    fn error(&self, line: usize, message: String) -> SuiteError {
        manifest_error(self.path, line, message)
    }

    /// Checks that no preset holds a test's own keys (`name`, `scene`, `preset`).
    fn check_presets(&self) -> Result<(), SuiteError> {
        for (name, preset) in self.presets {
            let line = line_of(self.text, preset.span().start);
            let p = preset.get_ref();
            if p.name.is_some() || p.scene.is_some() || p.preset.is_some() {
                return Err(self.error(
                    line,
                    format!(
                        "preset {name:?}: `name`, `scene` and `preset` belong in [[test]] tables"
                    ),
                ));
            }
        }
        Ok(())
    }

    /// Checks one `[[test]]` table (its name against the `earlier` tests) and merges its
    /// preset in.
    fn test_case(
        &self,
        entry: &Spanned<Settings>,
        earlier: &[TestCase],
    ) -> Result<TestCase, SuiteError> {
        let line = line_of(self.text, entry.span().start);
        let own = entry.get_ref();
        let name = own
            .name
            .clone()
            .ok_or_else(|| self.error(line, "a [[test]] needs a `name`".into()))?;
        let at = |m: String| self.error(line, format!("test {name:?}: {m}"));
        if !valid_name(&name) {
            return Err(at(
                "names may hold only letters, digits, '-', '_' and '.'".into()
            ));
        }
        if earlier.iter().any(|t| t.name == name) {
            return Err(at("a test of this name comes earlier".into()));
        }
        let settings = self.merged_settings(own).map_err(&at)?;
        let scene = settings
            .scene
            .as_deref()
            .ok_or_else(|| at("needs a `scene` (\"builtin:NAME\" or a glTF path)".into()))?;
        let scene = self.scene_source(scene).map_err(&at)?;
        let scene = posed(scene, &settings).map_err(&at)?;
        check_size(&settings).map_err(&at)?;
        let options = settings.render_options().map_err(&at)?;
        let thresholds = settings.thresholds().map_err(&at)?;
        Ok(TestCase {
            name,
            scene,
            settings,
            options,
            thresholds,
            line,
        })
    }

    /// A test's settings with those of its preset (if it names one) merged in.
    fn merged_settings(&self, own: &Settings) -> Result<Settings, String> {
        match &own.preset {
            None => Ok(own.clone()),
            Some(p) => {
                let preset = self
                    .presets
                    .get(p)
                    .ok_or_else(|| format!("no [presets.{p}] table"))?;
                Ok(own.over(preset.get_ref()))
            }
        }
    }

    /// Resolves a test's `scene`: a known built-in, or an existing file relative to the
    /// manifest's folder.
    fn scene_source(&self, scene: &str) -> Result<SceneSource, String> {
        match scene.strip_prefix("builtin:") {
            Some(b) => {
                if !builtin::BUILTINS.iter().any(|i| i.name == b) {
                    let names: Vec<&str> = builtin::BUILTINS.iter().map(|i| i.name).collect();
                    return Err(format!(
                        "no built-in scene {b:?}; available: {}",
                        names.join(", ")
                    ));
                }
                Ok(SceneSource::Builtin(b.to_owned()))
            }
            // A file that is missing or broken fails its test when it is loaded; the rest
            // of the suite still runs.
            None => Ok(SceneSource::File(self.dir.join(scene))),
        }
    }
}

/// Checks a test's `size` against [`MAX_SIZE`].
fn check_size(settings: &Settings) -> Result<(), String> {
    if let Some([w, h]) = settings.size {
        if w > MAX_SIZE || h > MAX_SIZE {
            return Err(format!(
                "size {w}x{h} exceeds the suite's limit of {MAX_SIZE}x{MAX_SIZE}"
            ));
        }
    }
    Ok(())
}

impl Manifest {
    /// Reads and parses a manifest file.
    pub fn load(path: &Path) -> Result<Self, SuiteError> {
        let text = std::fs::read_to_string(path).map_err(SuiteError::io(path))?;
        Self::parse(&text, path)
    }

    /// Parses manifest `text` as if read from `path` (paths resolve against its folder).
    pub fn parse(text: &str, path: &Path) -> Result<Self, SuiteError> {
        let raw: RawManifest = toml::from_str(text).map_err(|e| {
            let line = e.span().map_or(0, |s| line_of(text, s.start));
            manifest_error(path, line, e.message().trim().to_owned())
        })?;
        let dir = path
            .parent()
            .filter(|p| !p.as_os_str().is_empty())
            .unwrap_or(Path::new("."))
            .to_owned();
        let parser = Parser {
            text,
            path,
            dir: &dir,
            presets: &raw.presets,
        };
        parser.check_presets()?;
        let mut tests: Vec<TestCase> = Vec::new();
        for entry in &raw.test {
            let test = parser.test_case(entry, &tests)?;
            tests.push(test);
        }
        let goldens_dir = dir.join(raw.goldens.as_deref().unwrap_or("goldens"));
        Ok(Self {
            path: path.to_owned(),
            dir,
            goldens_dir,
            tests,
        })
    }

    /// The tests whose names contain `filter` — or equal it, when `exact` — (all of them
    /// for `None`).
    pub fn selected<'a>(
        &'a self,
        filter: Option<&'a str>,
        exact: bool,
    ) -> impl Iterator<Item = &'a TestCase> {
        self.tests.iter().filter(move |t| {
            filter.is_none_or(|f| {
                if exact {
                    t.name == f
                } else {
                    t.name.contains(f)
                }
            })
        })
    }

    /// The golden image of `test`.
    pub fn golden_path(&self, test: &TestCase) -> PathBuf {
        self.goldens_dir.join(format!("{}.png", test.name))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse(text: &str) -> Result<Manifest, SuiteError> {
        Manifest::parse(text, Path::new("suite/manifest.toml"))
    }

    fn message(e: SuiteError) -> (usize, String) {
        match e {
            SuiteError::Manifest { line, message, .. } => (line, message),
            other => panic!("not a manifest error: {other}"),
        }
    }

    const GOOD: &str = r#"
[presets.small]
size = [64, 48]
shading = "phong"
flip_mean = 0.002

[[test]]
name = "teapot"
scene = "builtin:teapot-flat"
preset = "small"
phong_mode = "gouraud"

[[test]]
name = "tori-big"
scene = "builtin:tori"
size = [256, 256]
max_abs_diff = 4
"#;

    #[test]
    fn presets_merge_into_tests_and_paths_resolve_against_the_manifest() {
        let m = parse(GOOD).unwrap();
        assert_eq!(m.goldens_dir, Path::new("suite/goldens"));
        assert_eq!(m.tests.len(), 2);
        let t = &m.tests[0];
        assert_eq!(t.scene, SceneSource::Builtin("teapot-flat".into()));
        assert_eq!((t.options.width, t.options.height), (64, 48));
        assert_eq!(t.options.shading, Some(ashlight::ShadingModel::Phong));
        assert_eq!(t.options.phong_mode, Some(ashlight::PhongMode::Gouraud));
        assert_eq!(t.thresholds.flip_mean, 0.002);
        assert_eq!(t.line, 7, "the line of its [[test]] header");
        assert_eq!(m.tests[1].thresholds.max_abs_diff, Some(4));
        assert_eq!(m.golden_path(t), Path::new("suite/goldens/teapot.png"));
        assert_eq!(m.selected(Some("tori"), false).count(), 1);
        assert_eq!(m.selected(Some("tor"), true).count(), 0);
        assert_eq!(m.selected(None, false).count(), 2);
    }

    #[test]
    fn an_animation_and_time_pose_a_gltf_scene_and_are_refused_for_built_ins() {
        let m = parse(
            "[[test]]\nname = \"a\"\nscene = \"fox.glb\"\nanimation = \"Walk\"\ntime = 0.25\n",
        )
        .unwrap();
        let t = &m.tests[0];
        assert_eq!(
            t.scene.playback(),
            ashlight::Playback {
                animation: Some("Walk".into()),
                time: Some(0.25)
            }
        );
        assert_eq!(
            t.scene.to_string(),
            "suite/fox.glb (animation Walk at 0.25 s)"
        );
        let (_, msg) = message(
            parse("[[test]]\nname = \"a\"\nscene = \"builtin:tori\"\ntime = 1.0\n").unwrap_err(),
        );
        assert!(msg.contains("need a glTF scene"), "{msg}");
    }

    #[test]
    fn unknown_keys_and_bad_values_are_errors_with_their_line() {
        let (line, msg) = message(
            parse("[[test]]\nname = \"a\"\nscene = \"builtin:tori\"\nshinyness = 3\n").unwrap_err(),
        );
        assert_eq!(line, 4);
        assert!(msg.contains("unknown field `shinyness`"), "{msg}");

        let (line, msg) = message(
            parse("[[test]]\nname = \"a\"\nscene = \"builtin:tori\"\nsize = [512, 512]\n")
                .unwrap_err(),
        );
        assert_eq!(line, 1);
        assert!(msg.contains("exceeds") && msg.contains("256"), "{msg}");

        let (_, msg) =
            message(parse("[[test]]\nname = \"a\"\nscene = \"builtin:nope\"\n").unwrap_err());
        assert!(msg.contains("nope"), "{msg}");
        let missing = parse("[[test]]\nname = \"a\"\nscene = \"missing.glb\"\n").unwrap();
        assert_eq!(
            missing.tests[0].scene,
            SceneSource::File("suite/missing.glb".into()),
            "a missing file fails its test when run, not the manifest"
        );
        let (_, msg) = message(
            parse("[[test]]\nname = \"a\"\nscene = \"builtin:tori\"\npreset = \"p\"\n")
                .unwrap_err(),
        );
        assert!(msg.contains("presets.p"), "{msg}");
        let (_, msg) =
            message(parse("[[test]]\nname = \"a/b\"\nscene = \"builtin:tori\"\n").unwrap_err());
        assert!(msg.contains("names may hold"), "{msg}");
        let (_, msg) = message(
            parse("[[test]]\nname = \"a\"\nscene = \"builtin:tori\"\nshading = \"toon\"\n")
                .unwrap_err(),
        );
        assert!(msg.contains("toon"), "{msg}");
        let dup = "[[test]]\nname = \"a\"\nscene = \"builtin:tori\"\n[[test]]\nname = \"a\"\nscene = \"builtin:tori\"\n";
        let (line, msg) = message(parse(dup).unwrap_err());
        assert!(line == 4 && msg.contains("earlier"), "{line} {msg}");
        let (line, _) = message(parse("[presets.p]\nscene = \"builtin:tori\"\n").unwrap_err());
        assert_eq!(line, 1);
        let (line, _) = message(parse("goldens = 3\n").unwrap_err());
        assert_eq!(line, 1);
    }
}
