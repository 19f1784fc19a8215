//! What the steady-state tests measure: a process's resident memory and a context's live
//! Vulkan objects before and after many frames (`steady_memory.rs`, `window.rs`).

use ashlight::device::{Context, LiveObjects};

/// Frames before the first measurement: pipelines, pooled images and caches are made here.
pub const WARM_UP: u64 = 50;
/// Frames between the two measurements.
pub const MEASURED: u64 = 500;
/// The most resident memory those frames may add.
pub const MAX_GROWTH_BYTES: u64 = 2 << 20;
/// Frames at each end of the measured ones whose lowest resident memory is compared:
/// a frame's transients (pooled images, the driver's bins) come and go with what it draws,
/// several MiB on lavapipe, where device memory is the process's; what a leak adds stays.
pub const WINDOW: u64 = 25;

/// Runs `frame` for the warm-up and the measured frames; fails if the measured frames left
/// `ctx` more Vulkan objects or device memory, or the process more resident
/// memory, than [`Held::assert_no_growth_to`] allows.
///
/// Resident memory is the lowest over [`WINDOW`] frames at each end. On lavapipe device
/// memory is the process's own, and which pages of the allocator's blocks a frame's
/// transients touch wanders with placement: the low-water mark can sit on one of two levels
/// some MiB apart for hundreds of frames. So when the measured frames end above the limit,
/// [`MEASURED`] more frames decide: memory that grows with every frame grows again, a level
/// reached once does not.
pub fn assert_steady(what: &str, ctx: &Context, mut frame: impl FnMut(u64)) {
    for i in 0..WARM_UP {
        frame(i);
    }
    let mut start = Held::now(ctx);
    for i in WARM_UP..WARM_UP + WINDOW {
        frame(i);
        start.sample();
    }
    let mut run = |from: u64| {
        for i in from + WINDOW..from + MEASURED - WINDOW {
            frame(i);
        }
        let mut lowest = u64::MAX;
        for i in from + MEASURED - WINDOW..from + MEASURED {
            frame(i);
            lowest = lowest.min(resident_bytes());
        }
        let mut end = Held::now(ctx);
        end.lower_to(lowest);
        end
    };
    let end = run(WARM_UP);
    if start.grew_too_much_to(&end) {
        start.assert_objects_held(&end, what);
        let again = run(WARM_UP + MEASURED);
        end.assert_no_growth_to(&again, &format!("{what}, {MEASURED} frames more"));
    } else {
        start.assert_no_growth_to(&end, what);
    }
}

/// The process's resident anonymous memory (Linux `RssAnon`): the heap and the driver's
/// allocations, without the pages of libraries read in late (LLVM, the validation layer) —
/// after handing the allocator's free memory back to the system, so that memory freed and
/// kept for reuse does not count.
pub fn resident_bytes() -> u64 {
    #[cfg(all(target_os = "linux", target_env = "gnu"))]
    // SAFETY: malloc_trim only releases free memory of glibc's allocator.
    unsafe {
        libc::malloc_trim(0);
    }
    let status = std::fs::read_to_string("/proc/self/status").expect("/proc/self/status");
    let kb: u64 = status
        .lines()
        .find_map(|l| l.strip_prefix("RssAnon:"))
        .and_then(|v| v.split_whitespace().next())
        .and_then(|v| v.parse().ok())
        .expect("RssAnon in /proc/self/status");
    kb * 1024
}

/// What a process and a context hold: the context's live objects at one moment, once the
/// GPU has finished, and the lowest resident memory seen over a window of frames.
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

    /// Takes the process's resident memory into the window (call after each of its frames).
    pub fn sample(&mut self) {
        self.lower_to(resident_bytes());
    }

    /// Takes a resident figure of the window measured elsewhere into it.
    pub fn lower_to(&mut self, resident: u64) {
        self.resident = self.resident.min(resident);
    }

    /// Whether `later`'s resident memory is more than [`MAX_GROWTH_BYTES`] above this one's.
    pub fn grew_too_much_to(&self, later: &Held) -> bool {
        later.resident.saturating_sub(self.resident) > MAX_GROWTH_BYTES
    }

    /// Fails if `later` holds more Vulkan objects or device memory than this.
    pub fn assert_objects_held(&self, later: &Held, what: &str) {
        assert!(
            !later.objects.grew_since(&self.objects),
            "{what}: after {WARM_UP} frames the renderer held\n  {}\nand {MEASURED} frames \
             later\n  {}",
            self.objects,
            later.objects
        );
    }

    /// Fails if `later` (taken [`MEASURED`] frames after this) holds more Vulkan objects
    /// or device memory, or its window's lowest resident memory is more than
    /// [`MAX_GROWTH_BYTES`] above this one's.
    pub fn assert_no_growth_to(&self, later: &Held, what: &str) {
        eprintln!(
            "{what}: {MEASURED} frames in {:.1} s; resident {:.1} → {:.1} MiB; {}",
            (later.at - self.at).as_secs_f64(),
            self.resident as f64 / 1048576.0,
            later.resident as f64 / 1048576.0,
            later.objects
        );
        self.assert_objects_held(later, what);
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
