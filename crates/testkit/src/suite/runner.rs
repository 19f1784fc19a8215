//! [`Runner`]: renders a manifest's tests with one [`Renderer`], compares each with its
//! golden, blesses goldens, writes the actual and FLIP images of failures, and counts
//! validation errors per test.

use super::compare::compare;
use super::driver::DriverRecord;
use super::image::{encode_rgb_png, Rgba8Image};
use super::manifest::{Manifest, SceneSource, TestCase};
use super::report::{Outcome, Report, TestResult};
use super::SuiteError;
use ashlight::{RenderScene, Renderer};
use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// How to run a suite.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct RunConfig {
    /// Where failing tests' actual and difference images go.
    pub out_dir: PathBuf,
    /// Only tests whose names contain this.
    pub filter: Option<String>,
    /// Rewrite goldens (and `DRIVER.txt`) instead of comparing.
    pub bless: bool,
    /// Running in CI: a missing golden is a failure.
    pub ci: bool,
}

impl RunConfig {
    /// Compare (no bless, no filter), writing failures under `out_dir`; in CI when the
    /// environment has `CI=true` (or `CI=1`).
    pub fn new(out_dir: impl Into<PathBuf>) -> Self {
        Self {
            out_dir: out_dir.into(),
            filter: None,
            bless: false,
            ci: ci_from_env(),
        }
    }
}

/// Whether `CI` says this is a CI run (`true`/`1`, any case).
pub fn ci_from_env() -> bool {
    std::env::var("CI").is_ok_and(|v| v.eq_ignore_ascii_case("true") || v == "1")
}

/// Runs suites; keeps one renderer and the scenes it has loaded.
pub struct Runner {
    renderer: Renderer,
    scenes: HashMap<SceneSource, RenderScene>,
}

fn write_file(path: &Path, bytes: &[u8]) -> Result<(), SuiteError> {
    if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir).map_err(SuiteError::io(dir))?;
    }
    ashlight::write_atomically(path, |f| std::io::Write::write_all(f, bytes))?;
    Ok(())
}

impl Runner {
    /// A runner on `renderer`.
    pub fn new(renderer: Renderer) -> Self {
        Self {
            renderer,
            scenes: HashMap::new(),
        }
    }

    /// The renderer.
    pub fn renderer(&self) -> &Renderer {
        &self.renderer
    }

    /// The device and driver this runner renders with.
    pub fn driver(&self) -> DriverRecord {
        DriverRecord::of(self.renderer.context().adapter())
    }

    fn cached_scene(&mut self, source: &SceneSource) -> ashlight::Result<&RenderScene> {
        if !self.scenes.contains_key(source) {
            let scene = match source {
                SceneSource::Builtin(name) => ashlight::builtin::load(name)?,
                SceneSource::File(path) => ashlight::load_scene(path)?,
            };
            self.scenes.insert(source.clone(), scene);
        }
        Ok(&self.scenes[source])
    }

    /// A copy of a test's scene, to change before [`Runner::render`].
    pub fn scene(&mut self, test: &TestCase) -> ashlight::Result<RenderScene> {
        self.cached_scene(&test.scene).cloned()
    }

    /// Renders `scene` with `test`'s options; returns the image and its PNG encoding.
    pub fn render(
        &mut self,
        test: &TestCase,
        scene: &RenderScene,
    ) -> ashlight::Result<(Rgba8Image, Vec<u8>)> {
        let out = self
            .renderer
            .render(scene, &test.options, ashlight::Readback::Ldr8)?;
        Ok((Rgba8Image::from_output(&out), out.encode_png()?))
    }

    fn render_cached(&mut self, test: &TestCase) -> ashlight::Result<(Rgba8Image, Vec<u8>)> {
        self.cached_scene(&test.scene)?;
        let scene = &self.scenes[&test.scene];
        let out = self
            .renderer
            .render(scene, &test.options, ashlight::Readback::Ldr8)?;
        Ok((Rgba8Image::from_output(&out), out.encode_png()?))
    }

    /// Judges a rendered image of `test` against its golden (or blesses it), writing the
    /// actual and FLIP images of a failure under `config.out_dir`.
    pub fn judge(
        &self,
        manifest: &Manifest,
        test: &TestCase,
        actual: &Rgba8Image,
        png: &[u8],
        config: &RunConfig,
    ) -> Result<(Outcome, Vec<PathBuf>), SuiteError> {
        let golden_path = manifest.golden_path(test);
        if config.bless {
            let changed = std::fs::read(&golden_path).map_or(true, |old| old != png);
            if changed {
                write_file(&golden_path, png)?;
            }
            return Ok((Outcome::Blessed { changed }, vec![]));
        }
        let actual_path = config.out_dir.join(format!("{}.actual.png", test.name));
        if !golden_path.exists() {
            write_file(&actual_path, png)?;
            let outcome = if config.ci {
                Outcome::Failed {
                    reason: format!(
                        "no golden {} (CI=true: goldens are never created in CI)",
                        golden_path.display()
                    ),
                    comparison: None,
                }
            } else {
                Outcome::Missing
            };
            return Ok((outcome, vec![actual_path]));
        }
        let golden = Rgba8Image::read_png(&golden_path)?;
        let Some(comparison) = compare(&golden, actual, test.thresholds) else {
            write_file(&actual_path, png)?;
            let reason = format!(
                "the golden is {}x{}, the render {}x{}",
                golden.width, golden.height, actual.width, actual.height
            );
            return Ok((
                Outcome::Failed {
                    reason,
                    comparison: None,
                },
                vec![actual_path],
            ));
        };
        if comparison.passed() {
            return Ok((Outcome::Passed(comparison), vec![]));
        }
        let flip_path = config.out_dir.join(format!("{}.flip.png", test.name));
        write_file(&actual_path, png)?;
        let heat = encode_rgb_png(
            comparison.flip.width,
            comparison.flip.height,
            &comparison.flip.heat,
        )?;
        write_file(&flip_path, &heat)?;
        Ok((
            Outcome::Failed {
                reason: format!("over {}", comparison.violations().join(", ")),
                comparison: Some(comparison),
            },
            vec![actual_path, flip_path],
        ))
    }

    /// Renders and judges one test; a render or validation error fails the test.
    pub fn run_test(
        &mut self,
        manifest: &Manifest,
        test: &TestCase,
        config: &RunConfig,
    ) -> Result<TestResult, SuiteError> {
        let validation = self.renderer.context().validation();
        let errors_before = validation.errors();
        let start = Instant::now();
        let rendered = self.render_cached(test);
        let render_ms = start.elapsed().as_secs_f64() * 1e3;
        let new_errors = validation.errors() - errors_before;
        let (outcome, artifacts) = match rendered {
            Err(e) => (
                Outcome::Failed {
                    reason: format!("render failed: {e}"),
                    comparison: None,
                },
                vec![],
            ),
            Ok(_) if new_errors > 0 => (
                Outcome::Failed {
                    reason: format!("{new_errors} Vulkan validation error(s)"),
                    comparison: None,
                },
                vec![],
            ),
            Ok((image, png)) => self.judge(manifest, test, &image, &png, config)?,
        };
        Ok(TestResult {
            name: test.name.clone(),
            outcome,
            artifacts,
            render_ms,
        })
    }

    /// Runs the selected tests of `manifest`, calling `each` with every result as it comes.
    pub fn run_with(
        &mut self,
        manifest: &Manifest,
        config: &RunConfig,
        mut each: impl FnMut(&TestResult),
    ) -> Result<Report, SuiteError> {
        let start = Instant::now();
        let driver = self.driver();
        let recorded = DriverRecord::read(&manifest.goldens_dir)?;
        let driver_warning = match (&recorded, config.bless) {
            (_, true) => None,
            (None, false) => Some(format!(
                "{} has no driver record; this run uses {driver}",
                manifest.goldens_dir.display()
            )),
            (Some(r), false) if *r != driver => Some(format!(
                "the goldens were rendered on {r}; this run uses {driver} — differences may come from the driver"
            )),
            _ => None,
        };
        let mut report = Report {
            driver_warning,
            ..Report::default()
        };
        for test in manifest.selected(config.filter.as_deref()) {
            let result = self.run_test(manifest, test, config)?;
            each(&result);
            report.results.push(result);
        }
        if config.bless && !report.results.is_empty() && recorded.as_ref() != Some(&driver) {
            driver.write(&manifest.goldens_dir)?;
        }
        let validation = self.renderer.context().validation();
        report.validation_errors = validation.errors();
        report.validation_messages = validation.messages();
        report.elapsed = start.elapsed();
        Ok(report)
    }

    /// Runs the selected tests of `manifest`.
    pub fn run(&mut self, manifest: &Manifest, config: &RunConfig) -> Result<Report, SuiteError> {
        self.run_with(manifest, config, |_| {})
    }
}
