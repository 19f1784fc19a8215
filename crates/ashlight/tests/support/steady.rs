//! What the steady-state tests measure: a process's resident memory and a context's live
//! Vulkan objects before and after many frames (`steady_memory.rs`, `window.rs`).

use ashlight::device::{Context, LiveObjects};

/// Frames before the first measurement: pipelines, pooled images and caches are made here.
pub const WARM_UP: u64 = 50;
/// Frames between the two measurements.
pub const MEASURED: u64 = 500;
/// The most resident memory those frames may add.
pub const MAX_GROWTH_BYTES: u64 = 2 << 20;

/// The process's resident anonymous memory (Linux `RssAnon`): the heap and the driver's
/// allocations, without the pages of libraries read in late (LLVM, the validation layer).
pub fn resident_bytes() -> u64 {
    let status = std::fs::read_to_string("/proc/self/status").expect("/proc/self/status");
    let kb: u64 = status
        .lines()
        .find_map(|l| l.strip_prefix("RssAnon:"))
        .and_then(|v| v.split_whitespace().next())
        .and_then(|v| v.parse().ok())
        .expect("RssAnon in /proc/self/status");
    kb * 1024
}

/// What a process and a context hold at one moment, once the GPU has finished.
pub struct Held {
    objects: LiveObjects,
    resident: u64,
    at: std::time::Instant,
}

impl Held {
    /// Waits for `ctx`'s work, then measures.
    pub fn now(ctx: &Context) -> Self {
        ctx.wait_idle().expect("the GPU finishes");
        Self {
            objects: ctx.live_objects(),
            resident: resident_bytes(),
            at: std::time::Instant::now(),
        }
    }

    /// Fails if `later` (taken [`MEASURED`] frames after this) holds more Vulkan objects
    /// or device memory, or more than [`MAX_GROWTH_BYTES`] of resident memory.
    pub fn assert_no_growth_to(&self, later: &Held, what: &str) {
        eprintln!(
            "{what}: {MEASURED} frames in {:.1} s; resident {:.1} → {:.1} MiB; {}",
            (later.at - self.at).as_secs_f64(),
            self.resident as f64 / 1048576.0,
            later.resident as f64 / 1048576.0,
            later.objects
        );
        assert!(
            !later.objects.grew_since(&self.objects),
            "{what}: after {WARM_UP} frames the renderer held\n  {}\nand {MEASURED} frames \
             later\n  {}",
            self.objects,
            later.objects
        );
        let growth = later.resident.saturating_sub(self.resident);
        assert!(
            growth <= MAX_GROWTH_BYTES,
            "{what}: resident memory grew by {:.2} MiB over {MEASURED} frames ({:.1} KiB a \
             frame)",
            growth as f64 / 1048576.0,
            growth as f64 / 1024.0 / MEASURED as f64
        );
    }
}
