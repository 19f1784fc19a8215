//! Benchmarks (not tests): per-pass GPU time from timestamp queries over many frames, the
//! CPU time to compile and record the graph, upload time, peak memory — and the same
//! geometry, camera and resolution drawn by a trivial pipeline (the floor), for ratios.

use crate::options::RenderOptions;
use crate::render_scene::RenderScene;
use crate::renderer::{add_colour, Renderer};
use crate::Result;
use ashlight_graph::passes::TonemapOutput;
use ashlight_graph::Graph;
use std::collections::BTreeMap;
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
    /// GPU time (timestamps).
    pub gpu_ms: Stats,
    /// CPU time recording it.
    pub cpu_record_ms: Stats,
}

/// What `ashlight bench` reports.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct BenchReport {
    /// Frames measured (after one warm-up frame).
    pub frames: u32,
    /// Output size.
    pub width: u32,
    /// Output size.
    pub height: u32,
    /// Draws per frame.
    pub draws: usize,
    /// Uploading the scene (geometry, textures), once.
    pub upload_ms: f64,
    /// Per pass of the full frame.
    pub passes: Vec<PassStats>,
    /// GPU time of the whole frame (sum of its passes).
    pub frame_gpu_ms: Stats,
    /// Wall time of a frame: record, submit, wait.
    pub frame_wall_ms: Stats,
    /// CPU time to build, compile and record the graph.
    pub compile_record_ms: Stats,
    /// The floor's GPU time per frame.
    pub floor_gpu_ms: Stats,
    /// The floor's wall time per frame.
    pub floor_wall_ms: Stats,
    /// Peak resident memory of the process so far, kilobytes (Linux `VmHWM`).
    pub peak_memory_kb: Option<u64>,
}

impl BenchReport {
    /// Frame GPU time over the floor's.
    pub fn gpu_ratio(&self) -> f64 {
        self.frame_gpu_ms.median / self.floor_gpu_ms.median.max(1e-9)
    }

    /// Frame wall time over the floor's.
    pub fn wall_ratio(&self) -> f64 {
        self.frame_wall_ms.median / self.floor_wall_ms.median.max(1e-9)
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

/// Renders `frames` frames of `scene` (after a warm-up), then as many of the floor.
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
    let mut per_pass: BTreeMap<usize, (String, Vec<f64>, Vec<f64>)> = BTreeMap::new();
    let (mut frame_gpu, mut frame_wall, mut compile) = (Vec::new(), Vec::new(), Vec::new());
    let (mut floor_gpu, mut floor_wall) = (Vec::new(), Vec::new());
    for floor in [false, true] {
        for i in 0..=frames {
            let wall = Instant::now();
            let slot = renderer.ring.slot();
            let cmd = renderer.ring.begin()?;
            let record = Instant::now();
            let mut graph = Graph::new();
            if floor {
                renderer
                    .lighting
                    .add_floor(&mut graph, &setup.prepared, &setup.scene)?;
            } else {
                // The image is kept (exported) as a render would read it back.
                let (_, ldr) = add_colour(
                    &renderer.lighting,
                    &mut graph,
                    &setup,
                    TonemapOutput::Unorm8,
                )?;
                graph.export(ldr, ashlight_device::Access::TransferRead);
            }
            let compiled = graph.compile()?;
            renderer.executor.execute(compiled, cmd, slot)?;
            let record_ms = record.elapsed().as_secs_f64() * 1e3;
            renderer.ring.end(&[], &[])?;
            renderer.ring.wait_all()?;
            let wall_ms = wall.elapsed().as_secs_f64() * 1e3;
            let timings = renderer.executor.timings(slot)?;
            let gpu: f64 = timings.iter().filter_map(|t| t.gpu_ns).sum::<f64>() * 1e-6;
            if i == 0 {
                continue; // warm-up: pipelines and pooled images are created here
            }
            if floor {
                floor_gpu.push(gpu);
                floor_wall.push(wall_ms);
            } else {
                frame_gpu.push(gpu);
                frame_wall.push(wall_ms);
                compile.push(record_ms);
                for (p, t) in timings.iter().enumerate() {
                    let e = per_pass
                        .entry(p)
                        .or_insert_with(|| (t.name.clone(), Vec::new(), Vec::new()));
                    e.1.push(t.gpu_ns.unwrap_or(f64::NAN) * 1e-6);
                    e.2.push(t.cpu_record_ns * 1e-6);
                }
            }
        }
    }
    Ok(BenchReport {
        frames,
        width: options.width,
        height: options.height,
        draws: setup.scene.draws.len(),
        upload_ms: setup.upload_ms,
        passes: per_pass
            .into_values()
            .map(|(name, gpu, cpu)| PassStats {
                name,
                gpu_ms: Stats::of(&gpu),
                cpu_record_ms: Stats::of(&cpu),
            })
            .collect(),
        frame_gpu_ms: Stats::of(&frame_gpu),
        frame_wall_ms: Stats::of(&frame_wall),
        compile_record_ms: Stats::of(&compile),
        floor_gpu_ms: Stats::of(&floor_gpu),
        floor_wall_ms: Stats::of(&floor_wall),
        peak_memory_kb: peak_memory_kb(),
    })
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
}
