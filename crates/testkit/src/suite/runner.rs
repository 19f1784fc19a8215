//! [`Runner`]: renders a manifest's tests, compares each with its golden, blesses goldens,
//! writes the actual and FLIP images of failures, and counts validation errors per test.
//! With [`RunConfig::jobs`] above one, several renderers on the same device take tests from
//! one queue (see [`super::judge`] for what a test's image is judged by).

use super::config::RunConfig;
use super::driver::DriverRecord;
use super::image::Rgba8Image;
use super::judge::{judge, Judged};
use super::manifest::{Manifest, SceneSource, TestCase};
use super::report::{FailureKind, Outcome, Report, TestResult};
use super::SuiteError;
use ashlight::{RenderScene, Renderer};
use std::collections::{BTreeMap, HashMap};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::{mpsc, Arc, Mutex, OnceLock, PoisonError};
use std::time::Instant;

/// A scene loaded (once) or why it could not be.
type Loaded = Result<Arc<RenderScene>, Arc<ashlight::Error>>;

/// How many tests ahead of the renderers the loader thread loads scenes.
const LOAD_AHEAD: usize = 6;

fn load(source: &SceneSource) -> ashlight::Result<RenderScene> {
    match source {
        SceneSource::Builtin(name) => ashlight::builtin::load(name),
        SceneSource::File(path) => ashlight::load_scene(path),
        SceneSource::Posed { path, .. } => {
            ashlight::load_scene_at(path, &Default::default(), &source.playback())
        }
    }
}

/// Scenes loaded once per runner, shared by its renderers and the loader thread: whoever
/// asks first loads, anyone asking meanwhile waits for that load.
#[derive(Default)]
struct SceneCache(Mutex<HashMap<SceneSource, Arc<OnceLock<Loaded>>>>);

impl SceneCache {
    /// The scene of `source`, loaded on first use.
    fn get(&self, source: &SceneSource) -> Loaded {
        let cell = self
            .0
            .lock()
            .unwrap_or_else(PoisonError::into_inner)
            .entry(source.clone())
            .or_default()
            .clone();
        cell.get_or_init(|| load(source).map(Arc::new).map_err(Arc::new))
            .clone()
    }

    /// Loads the scenes of `tests` in order, staying at most [`LOAD_AHEAD`] tests ahead of
    /// `next` (the next test a renderer takes) so that a long suite does not hold every scene
    /// at once before it is needed.
    fn load_ahead(&self, tests: &[&TestCase], next: &AtomicUsize) {
        for (index, test) in tests.iter().enumerate() {
            loop {
                let taken = next.load(Ordering::Relaxed);
                if taken >= tests.len() {
                    return;
                }
                if index <= taken + LOAD_AHEAD {
                    break;
                }
                std::thread::sleep(std::time::Duration::from_millis(1));
            }
            let _ = self.get(&test.scene);
        }
    }
}

/// Runs suites; keeps its renderers and the scenes they have loaded.
pub struct Runner {
    /// The first renders every test of a one-job run; more are made on its context as
    /// [`RunConfig::jobs`] asks, and kept for the next run.
    renderers: Vec<Renderer>,
    scenes: SceneCache,
}

impl Runner {
    /// A runner on `renderer`.
    pub fn new(renderer: Renderer) -> Self {
        Self {
            renderers: vec![renderer],
            scenes: SceneCache::default(),
        }
    }

    /// The renderer (the first, when there are several).
    pub fn renderer(&self) -> &Renderer {
        &self.renderers[0]
    }

    /// The renderer, to render with directly (the first, when there are several).
    pub fn renderer_mut(&mut self) -> &mut Renderer {
        &mut self.renderers[0]
    }

    /// The device and driver this runner renders with.
    pub fn driver(&self) -> DriverRecord {
        DriverRecord::of(self.renderer().context().adapter())
    }

    /// A copy of a test's scene, to change before [`Runner::render`].
    pub fn scene(&mut self, test: &TestCase) -> ashlight::Result<RenderScene> {
        match self.scenes.get(&test.scene) {
            Ok(scene) => Ok(scene.as_ref().clone()),
            // Loading again gives the error to return (the cache shares its copy).
            Err(_) => load(&test.scene),
        }
    }

    /// Renders `scene` with `test`'s options; returns the image and its PNG encoding.
    pub fn render(
        &mut self,
        test: &TestCase,
        scene: &RenderScene,
    ) -> ashlight::Result<(Rgba8Image, Vec<u8>)> {
        render(&mut self.renderers[0], test, scene)
    }

    /// Makes sure there are `jobs` renderers. The extra ones share the first one's device,
    /// queue and pipelines (`Renderer::sharing_pipelines`: each is compiled once for all).
    fn add_renderers(&mut self, jobs: usize) -> Result<(), SuiteError> {
        while self.renderers.len() < jobs {
            let renderer = self.renderer().sharing_pipelines()?;
            self.renderers.push(renderer);
        }
        Ok(())
    }

    /// The warning for goldens made on another driver (or without a record); none when
    /// blessing.
    fn driver_warning(
        &self,
        manifest: &Manifest,
        recorded: Option<&DriverRecord>,
        bless: bool,
    ) -> Option<String> {
        let driver = self.driver();
        match recorded {
            _ if bless => None,
            None => Some(format!(
                "{} has no driver record; this run uses {driver}",
                manifest.goldens_dir.display()
            )),
            Some(r) if *r != driver => Some(format!(
                "the goldens were rendered on {r}; this run uses {driver} — differences may come from the driver"
            )),
            _ => None,
        }
    }

    /// Runs the selected tests of `manifest`, calling `each` with every result in manifest
    /// order as soon as it and those before it are done.
    pub fn run_with(
        &mut self,
        manifest: &Manifest,
        config: &RunConfig,
        each: impl FnMut(&TestResult),
    ) -> Result<Report, SuiteError> {
        let start = Instant::now();
        let driver = self.driver();
        let recorded = DriverRecord::read(&manifest.goldens_dir)?;
        let tests: Vec<&TestCase> = manifest
            .selected(config.filter.as_deref(), config.exact)
            .collect();
        let jobs = config.jobs.clamp(1, tests.len().max(1));
        self.add_renderers(jobs)?;
        let results = self.run_tests(&tests, manifest, config, jobs, each)?;
        if config.bless && !results.is_empty() && recorded.as_ref() != Some(&driver) {
            driver.write(&manifest.goldens_dir)?;
        }
        let validation = self.renderer().context().validation();
        Ok(Report {
            manifest: manifest.path.clone(),
            driver: driver.to_string(),
            driver_warning: self.driver_warning(manifest, recorded.as_ref(), config.bless),
            results,
            validation_errors: validation.errors(),
            validation_messages: validation.messages(),
            elapsed: start.elapsed(),
            jobs,
        })
    }

    /// Runs `tests` on the first `jobs` renderers, one thread each, handing `each` the
    /// results in order. The first error that stops a test stops the run.
    fn run_tests(
        &mut self,
        tests: &[&TestCase],
        manifest: &Manifest,
        config: &RunConfig,
        jobs: usize,
        mut each: impl FnMut(&TestResult),
    ) -> Result<Vec<TestResult>, SuiteError> {
        let next = AtomicUsize::new(0);
        let scenes = &self.scenes;
        let (sender, receiver) = mpsc::channel();
        std::thread::scope(|scope| {
            scope.spawn(|| scenes.load_ahead(tests, &next));
            // However this closure ends — done, an error, a panic in `each` (printing to a
            // closed pipe) — the loader and the renderers stop taking tests, so that the
            // scope's threads end and the error or panic comes out instead of a hang.
            let _stop = StopTaking {
                next: &next,
                end: tests.len(),
            };
            for renderer in self.renderers.iter_mut().take(jobs) {
                let (sender, next) = (sender.clone(), &next);
                scope.spawn(move || loop {
                    let index = next.fetch_add(1, Ordering::Relaxed);
                    let Some(test) = tests.get(index) else { break };
                    let result = run_test(renderer, scenes, manifest, test, config);
                    let stop = result.is_err();
                    if sender.send((index, result)).is_err() || stop {
                        break;
                    }
                });
            }
            drop(sender);
            let mut done = BTreeMap::new();
            let mut results = Vec::with_capacity(tests.len());
            for (index, result) in receiver {
                match result {
                    Ok(result) => done.insert(index, result),
                    Err(e) => return Err(e),
                };
                while let Some(result) = done.remove(&results.len()) {
                    each(&result);
                    results.push(result);
                }
            }
            Ok(results)
        })
    }

    /// Runs the selected tests of `manifest`.
    pub fn run(&mut self, manifest: &Manifest, config: &RunConfig) -> Result<Report, SuiteError> {
        self.run_with(manifest, config, |_| {})
    }
}

/// On drop, moves the next test to take past the end: no thread starts another test.
struct StopTaking<'a> {
    next: &'a AtomicUsize,
    end: usize,
}

impl Drop for StopTaking<'_> {
    fn drop(&mut self) {
        self.next.fetch_max(self.end, Ordering::Relaxed);
    }
}

/// Renders `scene` with `test`'s options on `renderer`.
fn render(
    renderer: &mut Renderer,
    test: &TestCase,
    scene: &RenderScene,
) -> ashlight::Result<(Rgba8Image, Vec<u8>)> {
    let out = renderer.render(scene, &test.options, ashlight::Readback::Ldr8)?;
    Ok((Rgba8Image::from_output(&out), out.encode_png()?))
}

/// Renders and judges one test; a render or validation error fails the test. (With several
/// jobs, a validation error is counted against the test that was rendering when it came,
/// which may be a neighbour's.)
fn run_test(
    renderer: &mut Renderer,
    scenes: &SceneCache,
    manifest: &Manifest,
    test: &TestCase,
    config: &RunConfig,
) -> Result<TestResult, SuiteError> {
    let validation = renderer.context().validation();
    let errors_before = validation.errors();
    let start = Instant::now();
    let rendered = match scenes.get(&test.scene) {
        Ok(scene) => render(renderer, test, &scene).map_err(|e| e.to_string()),
        Err(e) => Err(e.to_string()),
    };
    let render_ms = start.elapsed().as_secs_f64() * 1e3;
    let new_errors = validation.errors() - errors_before;
    let failed = |kind, reason| Judged {
        outcome: Outcome::Failed {
            kind,
            reason,
            comparison: None,
        },
        actual: None,
        difference: None,
    };
    let judge_start = Instant::now();
    let judged = match rendered {
        Err(e) => failed(FailureKind::RenderError, format!("render failed: {e}")),
        Ok(_) if new_errors > 0 => failed(
            FailureKind::ValidationError,
            format!("{new_errors} Vulkan validation error(s)"),
        ),
        Ok((image, png)) => judge(manifest, test, &image, &png, config)?,
    };
    Ok(TestResult {
        name: test.name.clone(),
        outcome: judged.outcome,
        scene: test.scene.to_string(),
        golden: manifest.golden_path(test),
        actual: judged.actual,
        difference: judged.difference,
        thresholds: test.thresholds,
        render_ms,
        judge_ms: judge_start.elapsed().as_secs_f64() * 1e3,
    })
}
