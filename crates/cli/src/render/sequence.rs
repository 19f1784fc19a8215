//! `ashlight render FILE --frames FIRST-LAST[:STEP]` and `--video FILE.mp4`: frames of one
//! glTF animation rendered in one process — one Vulkan device, one upload, the GPU re-posing
//! the skinned and morphed draws each frame (docs/animation.md) — each written as an image
//! named by an output template with `{frame}`, and/or piped as raw RGBA to the system's
//! `ffmpeg`. Images are encoded on a second thread while the next frame renders.

use super::{check_validation, context_desc, extension, options, RenderArgs, SequenceArgs};
use crate::failure::{self, Failure};
use crate::parse::FrameRange;
use ashlight::{AnimatedScene, Playback, Readback, RenderOutput, Renderer};
use ashlight_device::Context;
use std::io::{Read, Write};
use std::path::{Path, PathBuf};
use std::process::{Child, ChildStdin, Command, Stdio};
use std::sync::mpsc;

/// Runs `ashlight render` with `--frames` or `--video`.
pub(super) fn run(args: &RenderArgs, seq: &SequenceArgs, quiet: bool) -> Result<(), Failure> {
    let path = single_input(args)?;
    let loading = args.loading();
    let animated = AnimatedScene::load(&path, &loading.options)?;
    let playback = Playback {
        animation: args.animation.clone(),
        time: Some(0.0),
    };
    let Some(animation) = animated.animation(&playback)? else {
        return Err(usage(format!(
            "{}: --frames and --video need an animation, and the file has none",
            path.display()
        )));
    };
    let duration = animated.scene.animations[animation].duration();
    let range = seq.frames.unwrap_or(FrameRange {
        first: 0,
        last: (duration * seq.fps).floor() as u32,
        step: 1,
    });
    check_range(&range, seq, (&animated, animation))?;
    let template = image_template(args, seq)?;
    let readback = match (&template, args.png16) {
        (Some(t), _) if extension(Path::new(t)) == "exr" => Readback::Hdr,
        (_, true) => Readback::Ldr16,
        _ => Readback::Ldr8,
    };
    let mut renderer = Renderer::with_context(Context::new(context_desc(args))?)?;
    let first = animated.at(Some(animation), 0.0);
    let size = options(args, &first);
    let video = match &seq.video {
        Some(p) => Some(Video::start(p, (size.width, size.height), seq.fps)?),
        None => None,
    };
    let progress = (!quiet && std::io::IsTerminal::is_terminal(&std::io::stderr()))
        .then(|| indicatif::ProgressBar::new(range.frames().count() as u64));
    let (send, receive) = mpsc::sync_channel::<(u32, RenderOutput)>(2);
    let model = animated.name.clone();
    let exr_float = args.exr_float;
    let written = std::thread::scope(|scope| {
        let writer = scope
            .spawn(move || write_frames(&receive, (template.as_deref(), &model, exr_float), video));
        let rendered = render_frames(
            &mut renderer,
            (args, seq, readback),
            (&animated, animation, duration),
            &range,
            (&send, progress.as_ref()),
        );
        drop(send);
        let written = writer.join().unwrap_or_else(|_| {
            Err(Failure::new(
                failure::OTHER,
                "the image-writing thread panicked",
            ))
        });
        rendered.and(written)
    });
    if let Some(p) = progress {
        p.finish_and_clear();
    }
    written?;
    check_validation(&renderer)
}

/// Renders every frame of `range` and hands it to the writer; stops when the writer has.
fn render_frames(
    renderer: &mut Renderer,
    (args, seq, readback): (&RenderArgs, &SequenceArgs, Readback),
    (animated, animation, duration): (&AnimatedScene, usize, f32),
    range: &FrameRange,
    (send, progress): (
        &mpsc::SyncSender<(u32, RenderOutput)>,
        Option<&indicatif::ProgressBar>,
    ),
) -> Result<(), Failure> {
    for frame in range.frames() {
        let mut time = frame as f32 / seq.fps;
        if seq.looping && duration > 0.0 {
            time %= duration;
        }
        let scene = animated.at(Some(animation), time);
        let out = renderer.render(&scene, &options(args, &scene), readback)?;
        if send.send((frame, out)).is_err() {
            // The writer stopped on an error, which it reports.
            return Ok(());
        }
        if let Some(p) = progress {
            p.inc(1);
        }
    }
    Ok(())
}

/// The one glTF file `--frames` and `--video` render.
fn single_input(args: &RenderArgs) -> Result<PathBuf, Failure> {
    match (args.inputs.as_slice(), &args.builtin) {
        ([one], None) => Ok(one.clone()),
        _ => Err(usage(
            "--frames and --video render one glTF file (the built-ins have no animations)".into(),
        )),
    }
}

/// Fails unless every frame of `range` lies within the animation (or `--loop` wraps).
fn check_range(
    range: &FrameRange,
    args: &SequenceArgs,
    (animated, animation): (&AnimatedScene, usize),
) -> Result<(), Failure> {
    let anim = &animated.scene.animations[animation];
    let duration = anim.duration();
    let end = range.last as f32 / args.fps;
    // A frame within a thousandth of a frame of the end counts as on it.
    if args.looping || end <= duration + 1e-3 / args.fps {
        return Ok(());
    }
    let last = (duration * args.fps).floor() as u32;
    let name = anim.name.as_deref().unwrap_or("");
    Err(usage(format!(
        "frames {}-{} at {} fps run to {end:.3} s, past the end of animation {animation} {name:?} \
         ({duration:.3} s: frames 0-{last}); use --loop to wrap around",
        range.first, range.last, args.fps
    )))
}

/// The output template images are written by (`None`: only the video), checked to name
/// the frame and to be PNG or EXR.
fn image_template(args: &RenderArgs, seq: &SequenceArgs) -> Result<Option<String>, Failure> {
    let named = args.output.contains("{frame");
    if seq.video.is_some() && !named {
        return Ok(None);
    }
    if !named {
        return Err(usage(format!(
            "-o {:?} must name the frame, e.g. -o 'walk_{{frame:04}}.png'",
            args.output
        )));
    }
    let ext = extension(Path::new(&args.output));
    if ext != "png" && ext != "exr" {
        return Err(usage(format!(
            "-o {:?}: the output must end in .png or .exr",
            args.output
        )));
    }
    Ok(Some(args.output.clone()))
}

/// `template` with `{model}` and `{frame}` or `{frame:0N}` (zero-padded to N digits) filled in.
pub(super) fn frame_path(template: &str, model: &str, frame: u32) -> PathBuf {
    let mut out = template.replace("{model}", model);
    while let Some(start) = out.find("{frame") {
        let Some(len) = out[start..].find('}') else {
            break;
        };
        let spec = &out[start + "{frame".len()..start + len];
        // Ten digits hold every u32.
        let width = spec
            .strip_prefix(":0")
            .and_then(|w| w.parse::<usize>().ok())
            .unwrap_or(0)
            .min(10);
        out.replace_range(start..=start + len, &format!("{frame:0width$}"));
    }
    PathBuf::from(out)
}

/// Writes each frame received: an image when `template` names one, and to the video.
fn write_frames(
    frames: &mpsc::Receiver<(u32, RenderOutput)>,
    (template, model, exr_float): (Option<&str>, &str, bool),
    mut video: Option<Video>,
) -> Result<(), Failure> {
    for (frame, out) in frames {
        if let Some(t) = template {
            let path = frame_path(t, model, frame);
            if extension(&path) == "exr" {
                out.write_exr(&path, exr_float)?;
            } else {
                out.write_png(&path)?;
            }
        }
        if let Some(v) = &mut video {
            v.write(&out)?;
        }
    }
    match video {
        Some(v) => v.finish(),
        None => Ok(()),
    }
}

/// The system's `ffmpeg` encoding raw RGBA frames from its standard input into an MP4.
struct Video {
    child: Child,
    stdin: Option<ChildStdin>,
    /// Reads ffmpeg's messages as they come (a full pipe would stall it).
    errors: Option<std::thread::JoinHandle<String>>,
    path: PathBuf,
}

impl Video {
    /// Starts `ffmpeg` for frames of `size` at `fps` into `path`.
    fn start(path: &Path, (width, height): (u32, u32), fps: f32) -> Result<Self, Failure> {
        let mut child = Command::new("ffmpeg")
            .args(["-hide_banner", "-loglevel", "error", "-y", "-f", "rawvideo"])
            .args(["-pix_fmt", "rgba", "-s", &format!("{width}x{height}")])
            .args(["-r", &fps.to_string(), "-i", "-"])
            // H.264 in 4:2:0 needs even sizes.
            .args(["-vf", "pad=ceil(iw/2)*2:ceil(ih/2)*2", "-c:v", "libx264"])
            .args(["-pix_fmt", "yuv420p", "-movflags", "+faststart"])
            .arg(path)
            .stdin(Stdio::piped())
            .stdout(Stdio::null())
            .stderr(Stdio::piped())
            .spawn()
            .map_err(|e| {
                let why = if e.kind() == std::io::ErrorKind::NotFound {
                    "ffmpeg is not installed (Debian/Ubuntu: apt-get install ffmpeg)".to_owned()
                } else {
                    format!("ffmpeg could not start: {e}")
                };
                Failure::new(failure::OTHER, format!("--video {}: {why}", path.display()))
            })?;
        let stdin = child.stdin.take();
        let errors = child.stderr.take().map(|mut e| {
            std::thread::spawn(move || {
                let mut text = String::new();
                let _ = e.read_to_string(&mut text);
                text
            })
        });
        Ok(Self {
            child,
            stdin,
            errors,
            path: path.to_owned(),
        })
    }

    /// Sends one frame's 8-bit RGBA pixels.
    fn write(&mut self, out: &RenderOutput) -> Result<(), Failure> {
        let pixels: Vec<u8> = match (&out.ldr8, &out.ldr16) {
            (Some(p), _) => p.iter().flatten().copied().collect(),
            (None, Some(p)) => p.iter().flatten().map(|v| (v >> 8) as u8).collect(),
            (None, None) => Vec::new(),
        };
        let result = match self.stdin.as_mut() {
            Some(stdin) => stdin.write_all(&pixels),
            None => return Err(self.failed("its input is closed")),
        };
        // ffmpeg stopped reading: its own message says why.
        result.map_err(|_| match self.stop() {
            Ok(()) => self.failed("ffmpeg stopped reading its input"),
            Err(f) => f,
        })
    }

    /// Closes ffmpeg's input and waits for it; fails if it did.
    fn finish(mut self) -> Result<(), Failure> {
        self.stop()
    }

    /// Closes ffmpeg's input and waits for it; fails with its last message if it failed.
    fn stop(&mut self) -> Result<(), Failure> {
        drop(self.stdin.take());
        let status = self.child.wait().map_err(|e| self.failed(&e.to_string()))?;
        let errors = self
            .errors
            .take()
            .and_then(|t| t.join().ok())
            .unwrap_or_default();
        if status.success() {
            return Ok(());
        }
        let last = errors.lines().last().unwrap_or("no message").to_owned();
        Err(self.failed(&format!("ffmpeg exited with {status}: {last}")))
    }

    fn failed(&self, why: &str) -> Failure {
        Failure::new(
            failure::OTHER,
            format!("--video {}: {why}", self.path.display()),
        )
    }
}

fn usage(message: String) -> Failure {
    Failure::new(failure::USAGE, message)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn frame_templates_fill_in_the_frame_with_its_padding() {
        assert_eq!(
            frame_path("walk_{frame:04}.png", "fox", 7),
            PathBuf::from("walk_0007.png")
        );
        assert_eq!(
            frame_path("{model}-{frame}.exr", "fox", 12),
            PathBuf::from("fox-12.exr")
        );
        assert_eq!(
            frame_path("a{frame:02}b{frame}", "m", 3),
            PathBuf::from("a03b3")
        );
    }
}
