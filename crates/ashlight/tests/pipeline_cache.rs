//! The pipeline cache file: a renderer loads its device's file before making pipelines and
//! saves the cache when dropped; a missing, damaged or foreign file is ignored and the
//! renderer works as without one (lavapipe, validation on).

use ashlight::{builtin, Readback, RenderOptions, Renderer};
use ashlight_device::pipeline_cache::HEADER_LEN;
use ashlight_device::{Context, ContextDesc};
use ashlight_passes::pipeline_cache::{encode, PipelineCacheStatus};
use ashlight_passes::textures::CacheDir;
use std::path::{Path, PathBuf};

fn context() -> Context {
    Context::new(ContextDesc::for_tests()).expect("a Vulkan device")
}

/// What one renderer saw: what loading found, the bytes its context's cache held when it
/// was dropped, and the validation messages counted.
struct Run {
    status: PipelineCacheStatus,
    cache_bytes: usize,
    messages: u32,
}

/// Renders the default scene at 32×32 with a renderer whose cache folder is `dir`.
fn render_with_cache(dir: &Path) -> Run {
    let ctx = context();
    let counters = ctx.validation();
    let mut renderer =
        Renderer::with_context_and_cache(ctx, &CacheDir::At(dir.to_owned())).unwrap();
    let status = renderer.pipeline_cache_status().clone();
    let options = RenderOptions {
        width: 32,
        height: 32,
        ..Default::default()
    };
    let scene = builtin::load(builtin::DEFAULT).unwrap();
    let out = renderer.render(&scene, &options, Readback::Ldr8).unwrap();
    assert!(out.ldr8.is_some());
    let cache_bytes = renderer.context().pipeline_cache_data().unwrap().len();
    drop(renderer);
    Run {
        status,
        cache_bytes,
        messages: counters.errors() + counters.warnings(),
    }
}

/// The one file a renderer on this device uses in `dir`.
fn cache_file(dir: &Path) -> PathBuf {
    let ctx = context();
    dir.join(format!("pipelines-{}.bin", ctx.pipeline_cache_id()))
}

#[test]
fn a_saved_cache_is_loaded_by_the_next_renderer() {
    let dir = tempfile::tempdir().unwrap();
    let first = render_with_cache(dir.path());
    assert_eq!(first.status, PipelineCacheStatus::Missing);
    assert_eq!(first.messages, 0);
    let file = cache_file(dir.path());
    println!("the driver kept {} bytes", first.cache_bytes);
    // Drivers that keep nothing but the header (lavapipe before Mesa 23.1) get no file.
    if first.cache_bytes > HEADER_LEN {
        assert!(file.exists(), "the cache was not saved");
        let second = render_with_cache(dir.path());
        assert!(
            matches!(second.status, PipelineCacheStatus::Loaded { .. }),
            "{:?}",
            second.status
        );
        assert_eq!(second.messages, 0);
    } else {
        assert!(!file.exists(), "a header alone was saved");
    }
}

#[test]
fn this_devices_own_data_loads() {
    let dir = tempfile::tempdir().unwrap();
    // What a context of this device holds before making anything: at least a header.
    let data = context().pipeline_cache_data().unwrap();
    assert!(data.len() >= HEADER_LEN);
    std::fs::write(cache_file(dir.path()), encode(&data)).unwrap();
    let run = render_with_cache(dir.path());
    assert_eq!(
        run.status,
        PipelineCacheStatus::Loaded { bytes: data.len() }
    );
    assert_eq!(run.messages, 0);
}

#[test]
fn damaged_and_foreign_files_are_ignored() {
    let dir = tempfile::tempdir().unwrap();
    let file = cache_file(dir.path());
    let own = context().pipeline_cache_data().unwrap();
    let mut foreign = own.clone();
    foreign[12] ^= 0xff; // another deviceID
    let mut flipped = encode(&own);
    flipped[25] ^= 1;
    let cases: [(&str, Vec<u8>); 4] = [
        ("empty", Vec::new()),
        ("damaged", flipped),
        (
            "not a cache file",
            b"ASHLENV\0 and then some more bytes than that".to_vec(),
        ),
        ("another device's", encode(&foreign)),
    ];
    for (name, bytes) in cases {
        std::fs::write(&file, &bytes).unwrap();
        let run = render_with_cache(dir.path());
        assert!(
            matches!(run.status, PipelineCacheStatus::Rejected(_)),
            "{name}: {:?}",
            run.status
        );
        assert_eq!(run.messages, 0, "{name}");
    }
}

#[test]
fn without_a_cache_folder_nothing_is_read_or_saved() {
    let ctx = context();
    let mut renderer = Renderer::with_context_and_cache(ctx, &CacheDir::Disabled).unwrap();
    assert_eq!(
        renderer.pipeline_cache_status(),
        &PipelineCacheStatus::Disabled
    );
    assert!(!renderer.save_pipeline_cache().unwrap());
}

/// Not a regular file where the cache file should be — a folder, a FIFO (opening it to read
/// would wait for a writer forever): ignored, not opened.
#[test]
fn a_folder_or_a_fifo_in_place_of_the_file_is_ignored() {
    for kind in ["folder", "fifo"] {
        let dir = tempfile::tempdir().unwrap();
        let file = cache_file(dir.path());
        if kind == "folder" {
            std::fs::create_dir(&file).unwrap();
        } else {
            let made = std::process::Command::new("mkfifo").arg(&file).status();
            assert!(made.is_ok_and(|s| s.success()), "mkfifo failed");
        }
        let run = render_with_cache(dir.path());
        assert!(
            matches!(run.status, PipelineCacheStatus::Rejected(_)),
            "{kind}: {:?}",
            run.status
        );
        assert_eq!(run.messages, 0, "{kind}");
    }
}
