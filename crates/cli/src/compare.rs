//! `ashlight compare`: the FLIP difference of two images, its mean and a percentile, and a
//! heat-map of it.

use crate::failure::{self, Failure};
use ashlight_testkit::suite::FlipResult;
use std::path::{Path, PathBuf};

/// Arguments of `ashlight compare`.
#[derive(clap::Args, Debug)]
pub struct CompareArgs {
    /// The reference image (PNG).
    reference: PathBuf,
    /// The test image (PNG).
    test: PathBuf,
    /// Fail (exit 3) when the mean FLIP error exceeds this.
    #[arg(long, default_value_t = 0.05)]
    threshold: f32,
    /// The percentile to report, 0–100.
    #[arg(long, default_value_t = 99.0)]
    percentile: f32,
    /// Write the FLIP error map (magma colours) to this PNG.
    #[arg(long)]
    diff: Option<PathBuf>,
}

fn load_rgb8(path: &Path) -> Result<image::RgbImage, Failure> {
    image::open(path)
        .map(|i| i.into_rgb8())
        .map_err(|e| Failure::new(failure::BAD_INPUT, format!("{}: {e}", path.display())))
}

/// Compares two RGB8 images of the same size (the suite's FLIP implementation).
pub fn flip(reference: &image::RgbImage, test: &image::RgbImage, percentile: f32) -> FlipResult {
    let (w, h) = reference.dimensions();
    ashlight_testkit::suite::flip(w, h, reference.as_raw(), test.as_raw(), percentile)
}

/// Runs `ashlight compare`.
pub fn run(args: &CompareArgs) -> Result<(), Failure> {
    let reference = load_rgb8(&args.reference)?;
    let test = load_rgb8(&args.test)?;
    if reference.dimensions() != test.dimensions() {
        return Err(Failure::new(
            failure::BAD_INPUT,
            format!(
                "the images differ in size: {:?} vs {:?}",
                reference.dimensions(),
                test.dimensions()
            ),
        ));
    }
    let result = flip(&reference, &test, args.percentile);
    if let Some(diff) = &args.diff {
        let image = image::RgbImage::from_raw(result.width, result.height, result.heat.clone())
            .ok_or_else(|| Failure::new(failure::OTHER, "FLIP returned a malformed error map"))?;
        let mut bytes = std::io::Cursor::new(Vec::new());
        image
            .write_to(&mut bytes, image::ImageFormat::Png)
            .map_err(|e| Failure::new(failure::OTHER, format!("{}: {e}", diff.display())))?;
        ashlight::write_atomically(diff, |f| std::io::Write::write_all(f, bytes.get_ref()))?;
    }
    println!(
        "FLIP mean {:.6}, p{} {:.6} (threshold {})",
        result.mean, args.percentile, result.percentile, args.threshold
    );
    if result.mean > args.threshold {
        return Err(Failure::new(
            failure::OVER_THRESHOLD,
            format!(
                "FLIP mean {:.6} exceeds the threshold {}",
                result.mean, args.threshold
            ),
        ));
    }
    Ok(())
}
