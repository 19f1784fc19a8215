//! Times importing FlightHelmet (JSON, 3 MB of buffers, 15 PNG textures decoded).
//!
//! `cargo bench -p ashlight-scene --bench import_flight_helmet`

use std::path::PathBuf;
use std::time::Instant;

use ashlight_scene::{LoadOptions, Scene};

fn main() {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../tests/assets/FlightHelmet/FlightHelmet.gltf");
    let runs = 5;
    let mut best = f64::INFINITY;
    let mut total = 0.0;
    for _ in 0..runs {
        let t = Instant::now();
        let scene = match Scene::load(&path, &LoadOptions::default()) {
            Ok(s) => s,
            Err(e) => {
                eprintln!("import failed: {e}");
                std::process::exit(1);
            }
        };
        let dt = t.elapsed().as_secs_f64();
        std::hint::black_box(&scene);
        best = best.min(dt);
        total += dt;
    }
    let serial = {
        let opts = LoadOptions {
            parallel_images: false,
            ..LoadOptions::default()
        };
        let t = Instant::now();
        let s = Scene::load(&path, &opts);
        std::hint::black_box(&s.is_ok());
        t.elapsed().as_secs_f64()
    };
    println!(
        "FlightHelmet import (with texture decoding): best {:.1} ms, mean {:.1} ms over {runs} runs; \
         serial image decoding {:.1} ms; {} threads",
        best * 1e3,
        total / runs as f64 * 1e3,
        serial * 1e3,
        rayon::current_num_threads()
    );
}
