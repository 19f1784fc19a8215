//! Benchmarks (not tests): per-pass GPU time from timestamp queries over many frames, the
//! CPU time to compile and record the graph, upload time, peak memory — and the same
//! geometry, camera and resolution drawn by a trivial pipeline (the floor), for ratios.

use crate::options::RenderOptions;
use crate::render_scene::RenderScene;
use crate::renderer::{add_colour, FrameSetup, Renderer};
use crate::Result;
use ashlight_graph::{Graph, PassTiming};
use ashlight_passes::TonemapOutput;
use std::time::Instant;

/// Median, minimum and maximum of a series, in milliseconds.
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize)]
pub struct Stats {
    /// The median.
    pub median: f64,
    /// The smallest value.
    pub min: f64,
    /// The largest value.
    pub max: f64,
}

impl Stats {
    /// The statistics of `values` (zeros when empty).
    pub fn of(values: &[f64]) -> Self {
        let mut v: Vec<f64> = values.iter().copied().filter(|x| x.is_finite()).collect();
        if v.is_empty() {
            return Self::default();
        }
        v.sort_by(f64::total_cmp);
        Self {
            median: v[v.len() / 2],
            min: v[0],
            max: v[v.len() - 1],
        }
    }
}

/// One pass over the frames.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct PassStats {
    /// The pass.
    pub name: String,
    /// In how many of the measured frames it ran (shadow passes run only in the frames that
    /// draw their shadow maps).
    pub frames: usize,
    /// GPU time (timestamps).
    pub gpu_ms: Stats,
    /// CPU time recording it.
    pub cpu_record_ms: Stats,
}

/// What `ashlight bench` reports.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct BenchReport {
    /// Frames measured of each kind (after one warm-up frame): frames that draw their
    /// shadow maps, steady-state frames, floor frames.
    pub frames: u32,
    /// Output size.
    pub width: u32,
    /// Output size.
    pub height: u32,
    /// Draws per frame.
    pub draws: usize,
    /// Uploading the scene (geometry, textures) for these frames, once (0 when the renderer
    /// still held the scene's upload from an earlier render: `ashlight bench` releases it
    /// first).
    pub upload_ms: f64,
    /// Per pass of the full frames, both kinds.
    pub passes: Vec<PassStats>,
    /// GPU time of the steady-state frame (sum of its passes): the scene and its lights are
    /// static, so the frame samples the shadow maps an earlier frame drew.
    pub frame_gpu_ms: Stats,
    /// GPU time of a frame that draws its shadow maps (as every frame does while the
    /// lights or the scene move).
    pub frame_redrawn_gpu_ms: Stats,
    /// Wall time of a frame: record, submit, wait.
    pub frame_wall_ms: Stats,
    /// CPU time to build, compile and record the graph (of the frames that draw their shadow
    /// maps: every pass).
    pub compile_record_ms: Stats,
    /// The floor's GPU time per frame.
    pub floor_gpu_ms: Stats,
    /// The floor's wall time per frame.
    pub floor_wall_ms: Stats,
    /// CPU time of the steady-state frame: what every thread of the process used (on a CPU
    /// implementation such as lavapipe, its rasterizer threads' work included; zeros where
    /// the OS has no process CPU clock). Against the GPU time it shows how much of the
    /// frame the CPUs sat idle waiting on each other.
    pub frame_cpu_ms: Stats,
    /// The floor's CPU time per frame.
    pub floor_cpu_ms: Stats,
    /// Peak resident memory of the process so far, kilobytes (Linux `VmHWM`).
    pub peak_memory_kb: Option<u64>,
}

impl BenchReport {
    /// Steady-state frame GPU time over the floor's.
    pub fn gpu_ratio(&self) -> f64 {
        self.frame_gpu_ms.median / self.floor_gpu_ms.median.max(1e-9)
    }

    /// GPU time of a frame that draws its shadow maps over the floor's.
    pub fn redrawn_gpu_ratio(&self) -> f64 {
        self.frame_redrawn_gpu_ms.median / self.floor_gpu_ms.median.max(1e-9)
    }

    /// Frame wall time over the floor's.
    pub fn wall_ratio(&self) -> f64 {
        self.frame_wall_ms.median / self.floor_wall_ms.median.max(1e-9)
    }

    /// Steady-state frame CPU time over the floor's (0 where CPU time is not measured).
    pub fn cpu_ratio(&self) -> f64 {
        self.frame_cpu_ms.median / self.floor_cpu_ms.median.max(1e-9)
    }
}

/// The CPU time all threads of this process have used so far (those that ended included),
/// in milliseconds: the POSIX process CPU clock. `None` where there is none.
pub fn process_cpu_ms() -> Option<f64> {
    #[cfg(unix)]
    {
        let mut t = libc::timespec {
            tv_sec: 0,
            tv_nsec: 0,
        };
        // SAFETY: `t` is a valid, writable timespec for the duration of the call, and
        // CLOCK_PROCESS_CPUTIME_ID is a clock every POSIX system defines.
        let status = unsafe { libc::clock_gettime(libc::CLOCK_PROCESS_CPUTIME_ID, &mut t) };
        (status == 0).then_some(t.tv_sec as f64 * 1e3 + t.tv_nsec as f64 * 1e-6)
    }
    #[cfg(not(unix))]
    {
        None
    }
}

/// Peak resident set size of this process in kilobytes, where the OS reports it.
pub fn peak_memory_kb() -> Option<u64> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    status
        .lines()
        .find(|l| l.starts_with("VmHWM:"))?
        .split_whitespace()
        .nth(1)?
        .parse()
        .ok()
}

/// Which frames a run of [`run`] measures.
#[derive(Clone, Copy, PartialEq)]
enum FrameKind {
    /// Full frames that draw their shadow maps.
    Redrawn,
    /// Full frames that keep the shadow maps of the frame before.
    Steady,
    /// The trivial pipeline.
    Floor,
}

/// Renders `frames` frames of `scene` that draw their shadow maps, `frames` steady-state
/// frames and as many of the floor, after one warm-up frame of each: interleaved (one of each
/// kind per round), so that a shared machine's drift in speed touches every kind alike and
/// the ratios to the floor hold even where the absolute times wander.
pub fn run(
    renderer: &mut Renderer,
    scene: &RenderScene,
    options: &RenderOptions,
    frames: u32,
) -> Result<BenchReport> {
    let frames = frames.max(1);
    renderer.begin_frame()?;
    let setup = renderer.setup_frame(scene, options)?;
    renderer.lighting.prepare_floor(
        crate::renderer::effective_settings(scene, options)
            .msaa
            .clamp(1, 4),
    )?;
    let mut series = Series::default();
    // Round 0 is the warm-up: pipelines and pooled images are created there. A steady frame
    // follows a frame that drew the shadow maps it keeps.
    for round in 0..=frames {
        for kind in [FrameKind::Redrawn, FrameKind::Steady, FrameKind::Floor] {
            let sample = run_frame(renderer, &setup, kind)?;
            if round == 0 {
                continue;
            }
            series.add(kind, sample);
        }
    }
    Ok(series.report(frames, options, &setup))
}

/// What one frame of [`run`] took.
struct FrameSample {
    /// CPU time to build, compile and record the graph, milliseconds.
    record_ms: f64,
    /// Wall time of the frame (record, submit, wait), milliseconds.
    wall_ms: f64,
    /// CPU time of every thread of the process over the frame, where measured.
    cpu_ms: Option<f64>,
    /// GPU time of the frame (sum of its passes), milliseconds.
    gpu_ms: f64,
    /// Its passes' timings.
    timings: Vec<PassTiming>,
}

/// Builds, records and submits one frame of `kind` for `setup`, waits for it and measures
/// it. A redrawn frame first asks for the shadow maps to be drawn again.
fn run_frame(renderer: &mut Renderer, setup: &FrameSetup, kind: FrameKind) -> Result<FrameSample> {
    if kind == FrameKind::Redrawn {
        renderer.lighting.redraw_shadow_maps();
    }
    let wall = Instant::now();
    let cpu = process_cpu_ms();
    let slot = renderer.ring.slot();
    let cmd = renderer.ring.begin()?;
    let record = Instant::now();
    let mut graph = Graph::new();
    let lighting = &renderer.lighting;
    let input = lighting.add_deformation(&mut graph, &setup.prepared, &setup.scene);
    if kind == FrameKind::Floor {
        lighting.add_floor(&mut graph, &setup.prepared, input)?;
    } else {
        // The image is kept (exported) as a render would read it back.
        let (_, ldr) = add_colour(lighting, &mut graph, (setup, input), TonemapOutput::Unorm8)?;
        graph.export(ldr, ashlight_device::Access::TransferRead);
    }
    let compiled = graph.compile()?;
    renderer.executor.execute(compiled, cmd, slot)?;
    let record_ms = record.elapsed().as_secs_f64() * 1e3;
    renderer.ring.end(&[], &[])?;
    renderer.ring.wait_all()?;
    renderer.lighting.frame_finished(setup.prepared.slot());
    let wall_ms = wall.elapsed().as_secs_f64() * 1e3;
    let cpu_ms = cpu.zip(process_cpu_ms()).map(|(start, end)| end - start);
    let timings = renderer.executor.timings(slot)?;
    let gpu_ms: f64 = timings.iter().filter_map(|t| t.gpu_ns).sum::<f64>() * 1e-6;
    Ok(FrameSample {
        record_ms,
        wall_ms,
        cpu_ms,
        gpu_ms,
        timings,
    })
}

/// The series [`run`] collects over the measured frames, in milliseconds.
#[derive(Default)]
struct Series {
    /// Per pass name, in order of first appearance: GPU and CPU milliseconds.
    per_pass: Vec<(String, Vec<f64>, Vec<f64>)>,
    frame_gpu: Vec<f64>,
    frame_wall: Vec<f64>,
    compile: Vec<f64>,
    redrawn_gpu: Vec<f64>,
    floor_gpu: Vec<f64>,
    floor_wall: Vec<f64>,
    frame_cpu: Vec<f64>,
    floor_cpu: Vec<f64>,
}

impl Series {
    /// Adds a measured frame of `kind`; the passes of full frames (not the floor's) also
    /// join the per-pass series.
    fn add(&mut self, kind: FrameKind, sample: FrameSample) {
        match kind {
            FrameKind::Floor => {
                self.floor_gpu.push(sample.gpu_ms);
                self.floor_wall.push(sample.wall_ms);
                self.floor_cpu.extend(sample.cpu_ms);
                return;
            }
            FrameKind::Redrawn => {
                self.redrawn_gpu.push(sample.gpu_ms);
                // The frame with every pass: what compiling and recording costs.
                self.compile.push(sample.record_ms);
            }
            FrameKind::Steady => {
                self.frame_gpu.push(sample.gpu_ms);
                self.frame_wall.push(sample.wall_ms);
                self.frame_cpu.extend(sample.cpu_ms);
            }
        }
        self.add_passes(sample.timings);
    }

    /// Adds each pass's GPU and CPU recording time to its series (a new one for a pass not
    /// seen before).
    fn add_passes(&mut self, timings: Vec<PassTiming>) {
        for t in timings {
            let at = match self.per_pass.iter().position(|(name, ..)| *name == t.name) {
                Some(at) => at,
                None => {
                    self.per_pass.push((t.name.clone(), Vec::new(), Vec::new()));
                    self.per_pass.len() - 1
                }
            };
            self.per_pass[at]
                .1
                .push(t.gpu_ns.unwrap_or(f64::NAN) * 1e-6);
            self.per_pass[at].2.push(t.cpu_record_ns * 1e-6);
        }
    }

    /// The report of these series, for `frames` frames of each kind of `setup` at the size
    /// of `options`.
    fn report(self, frames: u32, options: &RenderOptions, setup: &FrameSetup) -> BenchReport {
        BenchReport {
            frames,
            width: options.width,
            height: options.height,
            draws: setup.scene.draws.len(),
            upload_ms: setup.upload_ms,
            passes: self
                .per_pass
                .into_iter()
                .map(|(name, gpu, cpu)| PassStats {
                    name,
                    frames: gpu.len(),
                    gpu_ms: Stats::of(&gpu),
                    cpu_record_ms: Stats::of(&cpu),
                })
                .collect(),
            frame_gpu_ms: Stats::of(&self.frame_gpu),
            frame_redrawn_gpu_ms: Stats::of(&self.redrawn_gpu),
            frame_wall_ms: Stats::of(&self.frame_wall),
            compile_record_ms: Stats::of(&self.compile),
            floor_gpu_ms: Stats::of(&self.floor_gpu),
            floor_wall_ms: Stats::of(&self.floor_wall),
            frame_cpu_ms: Stats::of(&self.frame_cpu),
            floor_cpu_ms: Stats::of(&self.floor_cpu),
            peak_memory_kb: peak_memory_kb(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn stats_are_median_min_max() {
        let s = Stats::of(&[3.0, 1.0, 2.0, f64::NAN, 10.0]);
        assert_eq!((s.median, s.min, s.max), (3.0, 1.0, 10.0));
        assert_eq!(Stats::of(&[]), Stats::default());
    }

    #[cfg(unix)]
    #[test]
    fn process_cpu_time_grows_with_work() {
        let before = process_cpu_ms().expect("POSIX systems have a process CPU clock");
        let start = Instant::now();
        let mut x = 0u64;
        while start.elapsed().as_millis() < 30 {
            x = std::hint::black_box(x.wrapping_mul(6364136223846793005).wrapping_add(1));
        }
        let spent = process_cpu_ms().unwrap() - before;
        // At least most of the 30 ms spun (a busy machine may deschedule the thread).
        assert!(spent > 10.0, "{spent} ms");
    }
}
