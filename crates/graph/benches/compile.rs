//! Benchmark (not a test): graph compile time for chains of 10, 100 and 1000 passes.
//! Target: at most 20 µs per pass. Run with `cargo bench -p ashlight-graph --bench compile`.

use ash::vk;
use ashlight_device::{MemoryLocation, ShaderStages};
use ashlight_graph::{BufferInfo, Graph, ImageInfo, LoadOp, PassKind};
use std::time::{Duration, Instant};

/// A frame-like graph: each pass samples the previous pass's image and renders the next,
/// every fourth pass also runs a compute step over a shared buffer, and every eighth image
/// is exported (so pool slots, culling and barriers all get work).
fn build(passes: usize) -> Graph<'static> {
    let mut g = Graph::new();
    let mut image = g.create_image(ImageInfo::d2(
        "image 0",
        vk::Format::R16G16B16A16_SFLOAT,
        256,
        256,
    ));
    image = g
        .add_pass("first", PassKind::Graphics)
        .color_attachment(image, LoadOp::Clear([0.0; 4]));
    let mut buffer = g.create_buffer(BufferInfo {
        name: "buffer".into(),
        size: 4096,
        location: MemoryLocation::GpuOnly,
    });
    buffer = g
        .add_pass("init buffer", PassKind::Compute)
        .storage_write(buffer, ShaderStages::COMPUTE);
    for i in 1..passes {
        let next = g.create_image(ImageInfo::d2(
            &format!("image {i}"),
            vk::Format::R16G16B16A16_SFLOAT,
            256,
            256,
        ));
        let mut p = g.add_pass(&format!("pass {i}"), PassKind::Graphics);
        p.sampled(image, ShaderStages::FRAGMENT);
        p.storage_read(buffer, ShaderStages::FRAGMENT);
        image = p.color_attachment(next, LoadOp::DontCare);
        p.execute(|_| Ok(()));
        if i % 4 == 0 {
            buffer = g
                .add_pass(&format!("compute {i}"), PassKind::Compute)
                .storage_read_write(buffer, ShaderStages::COMPUTE);
        }
        if i % 8 == 0 {
            g.export(image, ashlight_device::Access::TransferRead);
        }
    }
    g.export(image, ashlight_device::Access::TransferRead);
    g
}

fn main() {
    for passes in [10, 100, 1000] {
        let iterations = (20_000 / passes).max(20);
        let mut times: Vec<Duration> = (0..iterations)
            .map(|_| {
                let g = build(passes);
                let start = Instant::now();
                let compiled = g.compile().expect("valid graph");
                let t = start.elapsed();
                std::hint::black_box(compiled);
                t
            })
            .collect();
        times.sort();
        let median = times[times.len() / 2];
        let per_pass = median.as_secs_f64() * 1e6 / passes as f64;
        println!(
            "compile {passes:>5} passes: median {:>9.1} µs, {per_pass:.2} µs/pass (target ≤ 20)",
            median.as_secs_f64() * 1e6
        );
    }
}
