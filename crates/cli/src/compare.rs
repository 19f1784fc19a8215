//! `ashlight compare`: the FLIP difference of two images, its mean and a percentile, and a
//! heat-map of it.

use crate::failure::{self, Failure};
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

/// FLIP statistics of a comparison.
#[derive(Debug, Clone, PartialEq)]
pub struct FlipResult {
    /// Mean error.
    pub mean: f32,
    /// The requested percentile.
    pub percentile: f32,
    /// The error map as RGB8 magma colours.
    pub heat: Vec<u8>,
    /// Width.
    pub width: u32,
    /// Height.
    pub height: u32,
}

fn load_rgb8(path: &Path) -> Result<image::RgbImage, Failure> {
    image::open(path)
        .map(|i| i.into_rgb8())
        .map_err(|e| Failure::new(failure::BAD_INPUT, format!("{}: {e}", path.display())))
}

/// Compares two RGB8 images of the same size.
pub fn flip(reference: &image::RgbImage, test: &image::RgbImage, percentile: f32) -> FlipResult {
    let (w, h) = reference.dimensions();
    let r = nv_flip::FlipImageRgb8::with_data(w, h, reference.as_raw());
    let t = nv_flip::FlipImageRgb8::with_data(w, h, test.as_raw());
    let error = nv_flip::flip(r, t, nv_flip::DEFAULT_PIXELS_PER_DEGREE);
    let mut pool = nv_flip::FlipPool::from_image(&error);
    let heat = error.apply_color_lut(&nv_flip::magma_lut()).to_vec();
    FlipResult {
        mean: pool.mean(),
        percentile: pool.get_percentile(percentile.clamp(0.0, 100.0) / 100.0, false),
        heat,
        width: w,
        height: h,
    }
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
