//! `ashlight bench`: per-pass GPU time, CPU compile-and-record time, upload time,
//! end-to-end time and peak memory, with the trivial-pipeline floor and the ratios to it.

use crate::failure::Failure;
use crate::render::{first_scene, options, RenderArgs};
use ashlight::{bench, Renderer};
use ashlight_device::Context;
use std::time::Instant;

/// Arguments of `ashlight bench` (every `render` option applies).
#[derive(clap::Args, Debug)]
pub struct BenchArgs {
    /// Frames to measure of each kind — frames that draw their shadow maps, steady-state
    /// frames, floor frames — interleaved, after one warm-up frame of each.
    #[arg(long, default_value_t = 20)]
    frames: u32,
    /// Print JSON instead of a table.
    #[arg(long)]
    json: bool,
    #[command(flatten)]
    render: RenderArgs,
}

/// Runs `ashlight bench`; `started` is when the process started.
pub fn run(args: &BenchArgs, started: Instant) -> Result<(), Failure> {
    if args.render.list_builtins {
        crate::render::list_builtins();
        return Ok(());
    }
    let (scene, desc) = first_scene(&args.render)?;
    let options = options(&args.render, &scene);
    let ctx = Context::new(desc)?;
    let adapter = ctx.adapter().clone();
    let mut renderer = Renderer::with_context(ctx)?;
    // End to end: process start to a written image (PNG encoded in memory).
    let out = renderer.render(&scene, &options, ashlight::Readback::Ldr8)?;
    let _png = out.encode_png()?;
    let end_to_end_ms = started.elapsed().as_secs_f64() * 1e3;
    // The benchmark's frames upload the scene again (the report's upload, in a warm process).
    renderer.release_scene();
    let report = bench::run(&mut renderer, &scene, &options, args.frames)?;
    if args.json {
        let json = serde_json::json!({
            "scene": scene.name,
            "device": adapter.name,
            "driver_info": adapter.driver_info,
            "end_to_end_ms": end_to_end_ms,
            "report": report,
            "end_to_end_upload_ms": out.timings.upload_ms,
            "ratio_gpu_to_floor": report.gpu_ratio(),
            "ratio_redrawn_gpu_to_floor": report.redrawn_gpu_ratio(),
            "ratio_wall_to_floor": report.wall_ratio(),
            "ratio_cpu_to_floor": report.cpu_ratio(),
        });
        println!(
            "{}",
            serde_json::to_string_pretty(&json).unwrap_or_default()
        );
        return Ok(());
    }
    let floor = report.floor_gpu_ms.median.max(1e-9);
    println!(
        "{} at {}x{}, {} draws, {} frames on {} ({})",
        scene.name,
        report.width,
        report.height,
        report.draws,
        report.frames,
        adapter.name,
        adapter.driver_info
    );
    println!(
        "{:<28} {:>10} {:>10} {:>10} {:>10} {:>7}",
        "pass", "gpu ms", "min", "max", "cpu ms", "frames"
    );
    for p in &report.passes {
        println!(
            "{:<28} {:>10.3} {:>10.3} {:>10.3} {:>10.3} {:>7}",
            p.name, p.gpu_ms.median, p.gpu_ms.min, p.gpu_ms.max, p.cpu_record_ms.median, p.frames
        );
    }
    for (name, stats) in [
        ("frame, shadows drawn (GPU)", &report.frame_redrawn_gpu_ms),
        ("frame, steady (GPU)", &report.frame_gpu_ms),
    ] {
        println!(
            "{:<28} {:>10.3} {:>10.3} {:>10.3}   ({:.2}x the floor)",
            name,
            stats.median,
            stats.min,
            stats.max,
            stats.median / floor
        );
    }
    println!(
        "{:<28} {:>10.3} {:>10.3} {:>10.3}",
        "floor (GPU)", report.floor_gpu_ms.median, report.floor_gpu_ms.min, report.floor_gpu_ms.max
    );
    println!(
        "{:<28} {:>10.3}   floor {:.3} ({:.2}x)",
        "steady frame wall (record+submit+wait)",
        report.frame_wall_ms.median,
        report.floor_wall_ms.median,
        report.wall_ratio()
    );
    println!(
        "{:<28} {:>10.3}   floor {:.3} ({:.2}x)",
        "steady frame CPU (all threads)",
        report.frame_cpu_ms.median,
        report.floor_cpu_ms.median,
        report.cpu_ratio()
    );
    println!(
        "{:<28} {:>10.3}",
        "graph compile + record (CPU)", report.compile_record_ms.median
    );
    println!("{:<28} {:>10.3}", "upload", out.timings.upload_ms);
    println!("{:<28} {:>10.3}", "end to end", end_to_end_ms);
    if let Some(kb) = report.peak_memory_kb {
        println!("{:<28} {:>10.1} MiB", "peak memory", kb as f64 / 1024.0);
    }
    Ok(())
}
