//! `ashlight render`: scenes to PNG or EXR.

mod batch;
mod sequence;

use crate::failure::{self, Failure};
use crate::parse;
use ashlight::scene::LoadOptions;
use ashlight::{
    builtin, Aov, CameraOptions, MsaaShading, PhongMode, Playback, RenderOptions, RenderScene,
    Renderer, ShadingModel, ShadowMode, Tonemap, UpAxis, Viewer,
};
use ashlight_device::{Context, ContextDesc, DeviceSelector};
use batch::Batch;
use clap::Args;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// Arguments of `ashlight render`.
#[derive(Args, Debug)]
#[command(after_help = "\
With no INPUT and no --builtin, renders the built-in default scene (teapot-gouraud-specular).
Scenes without lights get the default light rig: a white key light from the upper left front
(directional, 2.5, casts shadows) and a fill light from the right (0.6); scenes without a camera
are framed automatically (azimuth 30°, elevation 20°).
Output format by extension: .png (8-bit sRGB, straight alpha; --png16 for 16 bits), .exr
(scene-linear before tone mapping; half floats, --exr-float for 32-bit); -o - writes PNG to stdout.
-o accepts {model} (the input's name) and {index} (its position) for several inputs.")]
pub struct RenderArgs {
    /// glTF 2.0 files (.gltf, .glb).
    inputs: Vec<PathBuf>,
    /// Output file (.png or .exr), a template with {model}/{index}, or - for PNG on stdout.
    #[arg(short, long, default_value = "{model}.png")]
    output: String,
    /// Render a built-in scene (see --list-builtins).
    #[arg(long)]
    builtin: Option<String>,
    /// List the built-in scenes and exit.
    #[arg(long)]
    pub(crate) list_builtins: bool,
    /// Output size WIDTHxHEIGHT (default: the scene's preset, else 512x512).
    #[arg(long, value_parser = parse::size)]
    size: Option<(u32, u32)>,
    /// Multisample anti-aliasing: 1 or 4 samples.
    #[arg(long, default_value_t = 1)]
    msaa: u32,
    /// With --msaa 4: shade every sample in the forward pass, or once per pixel from a
    /// visibility buffer (deferred); auto picks deferred for heavily textured scenes
    #[arg(long, value_enum, default_value_t = MsaaShading::Auto)]
    msaa_shading: MsaaShading,
    /// Supersampling: render N× larger and average (the course's anti-aliasing).
    #[arg(long, default_value_t = 1)]
    ssaa: u32,
    /// Background colour R,G,B[,A], linear.
    #[arg(long, value_parser = parse::rgba)]
    background: Option<[f32; 4]>,
    /// Transparent background (alpha 0 where nothing is drawn).
    #[arg(long)]
    no_background: bool,
    /// Lighting model (default: the scene's; glTF files use the glTF BRDF).
    #[arg(long, value_enum)]
    shading: Option<ShadingModel>,
    /// Shading mode: flat, Gouraud or Phong shading.
    #[arg(long, value_enum)]
    phong_mode: Option<PhongMode>,
    /// Draw edges only.
    #[arg(long)]
    wireframe: bool,
    /// Where specular lighting puts the viewer: as the projection has it (at the eye under
    /// perspective, at infinity under --orthographic), or always local or at infinity (the
    /// course's local and non-local viewer).
    #[arg(long, value_enum)]
    viewer: Option<Viewer>,
    /// Shadow technique (default: the scene's; glTF files use shadow maps).
    #[arg(long, value_enum)]
    shadows: Option<ShadowMode>,
    /// Shadow-map size in texels.
    #[arg(long, default_value_t = 1024)]
    shadow_map_size: u32,
    /// Percentage-closer filtering radius in texels (1 → 3×3 taps).
    #[arg(long, default_value_t = 1)]
    pcf: u32,
    /// Use the scene's camera with this index.
    #[arg(long)]
    camera_index: Option<usize>,
    /// Camera position X,Y,Z.
    #[arg(long, value_parser = parse::vec3)]
    camera_position: Option<glam::Vec3>,
    /// Camera target X,Y,Z.
    #[arg(long, value_parser = parse::vec3)]
    camera_target: Option<glam::Vec3>,
    /// Up axis: +Y, -Z, ...
    #[arg(long, value_parser = |s: &str| UpAxis::parse(s).ok_or_else(|| format!("{s:?} is not an axis like +Y or -Z")))]
    up: Option<UpAxis>,
    /// Vertical field of view in degrees.
    #[arg(long)]
    fov: Option<f32>,
    /// Orthographic projection.
    #[arg(long)]
    orthographic: bool,
    /// Orbit: azimuth in degrees around the up axis.
    #[arg(long, allow_negative_numbers = true)]
    azimuth: Option<f32>,
    /// Orbit: elevation in degrees.
    #[arg(long, allow_negative_numbers = true)]
    elevation: Option<f32>,
    /// Multiply every light's intensity.
    #[arg(long, default_value_t = 1.0)]
    light_scale: f32,
    /// Global ambient R,G,B. glTF defines no ambient light: a glTF file with its own lights
    /// gets none unless this asks; one without lights gets the default rig's 0.03.
    #[arg(long, value_parser = parse::vec3)]
    ambient: Option<glam::Vec3>,
    /// Tone-map operator.
    #[arg(long, value_enum, default_value = "pbr-neutral")]
    tonemap: Tonemap,
    /// Exposure in EV (the image is scaled by 2^EV before tone mapping).
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
    exposure: f32,
    /// Equirectangular Radiance .hdr environment: image-based lighting, mirror reflections
    /// and the background (precomputed maps are cached, see ASHLIGHT_CACHE_DIR).
    #[arg(long)]
    hdri: Option<PathBuf>,
    /// Multiply the environment's radiance.
    #[arg(long, default_value_t = 1.0)]
    hdri_intensity: f32,
    /// The folder tree a glTF file's external buffers and images may come from (default:
    /// the file's own folder); URIs that resolve outside it are refused.
    #[arg(long, value_name = "DIR")]
    pub(crate) asset_root: Option<PathBuf>,
    /// Draw this material variant of a glTF file (KHR_materials_variants; `inspect` lists
    /// them).
    #[arg(long, value_name = "NAME")]
    variant: Option<String>,
    /// Play this animation of a glTF file, by name or index (`inspect` lists them; default
    /// with --time: the first).
    #[arg(long, value_name = "NAME|INDEX")]
    animation: Option<String>,
    /// Seconds into the animation (times outside its keys hold its first or last pose).
    #[arg(long, value_name = "SECONDS", value_parser = parse::finite_f32)]
    time: Option<f32>,
    /// With a curves-and-surfaces file (.toml): overlay the control polygons and points.
    #[arg(long)]
    show_control_net: bool,
    /// Auxiliary outputs, comma separated: EXR channels, or extra files beside a PNG.
    #[arg(long, value_enum, value_delimiter = ',')]
    aov: Vec<Aov>,
    /// Write a JSON file with device, options, timings and the camera.
    #[arg(long)]
    meta: Option<PathBuf>,
    /// Write the frame's render graph (passes, images, barriers) as a Graphviz DOT file.
    #[arg(long)]
    graph: Option<PathBuf>,
    /// 16-bit PNG.
    #[arg(long)]
    png16: bool,
    /// 32-bit float EXR channels.
    #[arg(long)]
    exr_float: bool,
    /// Vulkan device by name substring or index (default: ASHLIGHT_DEVICE, else the best).
    #[arg(long)]
    device: Option<String>,
    /// Enable the Khronos validation layer.
    #[arg(long)]
    validation: bool,
}

/// The arguments of `ashlight render` only (not of `bench`, which takes the others):
/// sequences of an animation's frames.
#[derive(Args, Debug)]
pub struct SequenceArgs {
    /// Render frames FIRST to LAST (every STEP-th) of the animation at --fps, in one process
    /// with one upload, into an output template with {frame} (-o 'walk_{frame:04}.png').
    #[arg(long, value_name = "FIRST-LAST[:STEP]", value_parser = parse::frames)]
    frames: Option<parse::FrameRange>,
    /// Frames per second of --frames and --video.
    #[arg(long, default_value_t = 30.0, value_parser = parse::positive_f32)]
    fps: f32,
    /// Loop the animation: times past its end wrap around to its start.
    #[arg(long = "loop")]
    looping: bool,
    /// Write the frames (default: the whole animation) as an H.264 MP4 video, encoded by the
    /// system's ffmpeg; PNGs are written too only when -o has {frame}.
    #[arg(long, value_name = "FILE.mp4")]
    video: Option<PathBuf>,
}

/// `ashlight render`: what to render and how, and sequences.
#[derive(Args, Debug)]
pub struct RenderCommand {
    /// What to render and how.
    #[command(flatten)]
    pub render: RenderArgs,
    /// Frame sequences and video.
    #[command(flatten)]
    pub sequence: SequenceArgs,
}

/// What to render: a file or a built-in.
enum Job {
    File(PathBuf),
    Builtin(String),
}

/// How to load a job's scene: the import options and the moment of which animation.
pub(crate) struct Loading {
    /// Import options.
    pub options: LoadOptions,
    /// The animation and time.
    pub playback: Playback,
    /// Overlay a curves file's control nets.
    pub show_control_net: bool,
}

impl Job {
    fn load(&self, loading: &Loading) -> Result<RenderScene, ashlight::Error> {
        match self {
            // load_scene_at reads curves files too; only the overlay needs asking for.
            Job::File(p) if loading.show_control_net && extension(p) == "toml" => {
                ashlight::load_curves(p, true)
            }
            Job::File(p) => ashlight::load_scene_at(p, &loading.options, &loading.playback),
            Job::Builtin(name) => match &loading.playback.animation {
                // The built-ins have no animations.
                Some(asked) => Err(ashlight::Error::UnknownAnimation {
                    scene: name.clone(),
                    asked: asked.clone(),
                    available: "none".into(),
                }),
                None => builtin::load(name),
            },
        }
    }

    /// [`Job::load`], logging how long it took.
    fn timed_load(&self, loading: &Loading) -> Result<RenderScene, ashlight::Error> {
        let start = Instant::now();
        let scene = self.load(loading)?;
        tracing::debug!("scene {} loaded in {:.1} ms", scene.name, ms_since(start));
        Ok(scene)
    }
}

pub(crate) fn options(args: &RenderArgs, scene: &RenderScene) -> RenderOptions {
    let (width, height) = args.size.or(scene.preset.size).unwrap_or((512, 512));
    let defaults = RenderOptions::default();
    RenderOptions {
        width,
        height,
        msaa: args.msaa,
        msaa_shading: args.msaa_shading,
        ssaa: args.ssaa,
        background: args.background.unwrap_or(defaults.background),
        transparent: args.no_background,
        shading: args.shading,
        phong_mode: args.phong_mode,
        wireframe: args.wireframe.then_some(true),
        viewer: args.viewer,
        shadows: args.shadows,
        shadow_map_size: args.shadow_map_size,
        pcf: args.pcf,
        camera: CameraOptions {
            index: args.camera_index,
            position: args.camera_position,
            target: args.camera_target,
            up: args.up,
            fov_deg: args.fov,
            orthographic: args.orthographic,
            azimuth_deg: args.azimuth,
            elevation_deg: args.elevation,
        },
        light_scale: args.light_scale,
        ambient: args.ambient,
        tonemap: args.tonemap,
        exposure: args.exposure,
        aovs: args.aov.clone(),
        hdri: args.hdri.clone(),
        hdri_intensity: args.hdri_intensity,
        time: None,
    }
}

/// Milliseconds since `start`.
fn ms_since(start: Instant) -> f64 {
    start.elapsed().as_secs_f64() * 1e3
}

fn output_path(template: &str, model: &str, n: usize) -> PathBuf {
    PathBuf::from(
        template
            .replace("{model}", model)
            .replace("{index}", &n.to_string())
            // `{n}` is the same placeholder (clap's help text cannot show it, so it is not
            // advertised there).
            .replace("{n}", &n.to_string()),
    )
}

/// Import options with external files confined to `asset_root` (default: each file's own
/// folder), drawing material `variant` (default: none).
pub(crate) fn load_options(asset_root: Option<&Path>, variant: Option<&str>) -> LoadOptions {
    LoadOptions {
        asset_root: asset_root.map(Path::to_path_buf),
        variant: variant.map(str::to_owned),
        ..Default::default()
    }
}

impl RenderArgs {
    /// The import options and the animation the arguments ask for.
    fn loading(&self) -> Loading {
        Loading {
            options: load_options(self.asset_root.as_deref(), self.variant.as_deref()),
            playback: Playback {
                animation: self.animation.clone(),
                time: self.time,
            },
            show_control_net: self.show_control_net,
        }
    }
}

fn extension(path: &Path) -> String {
    path.extension()
        .map(|e| e.to_string_lossy().to_ascii_lowercase())
        .unwrap_or_default()
}

/// The scene the arguments name (the first input, the built-in, or the default) and the
/// context they ask for.
pub(crate) fn first_scene(args: &RenderArgs) -> Result<(RenderScene, ContextDesc), Failure> {
    let job = match (args.inputs.first(), &args.builtin) {
        (Some(p), _) => Job::File(p.clone()),
        (None, Some(b)) => Job::Builtin(b.clone()),
        (None, None) => Job::Builtin(builtin::DEFAULT.into()),
    };
    let scene = job.load(&args.loading())?;
    Ok((scene, context_desc(args)))
}

/// Prints the built-in scenes (`--list-builtins`).
pub fn list_builtins() {
    for b in builtin::BUILTINS {
        let mark = if b.name == builtin::DEFAULT {
            " (default)"
        } else {
            ""
        };
        println!("{:<26} {}{mark}", b.name, b.description);
    }
}

/// Runs `ashlight render`.
pub fn run(command: &RenderCommand, quiet: bool) -> Result<(), Failure> {
    let started = Instant::now();
    let args = &command.render;
    if args.list_builtins {
        list_builtins();
        return Ok(());
    }
    let sequence = &command.sequence;
    if sequence.frames.is_some() || sequence.video.is_some() {
        return sequence::run(args, sequence, quiet);
    }
    let jobs = jobs_of(args);
    let to_stdout = args.output == "-";
    check_jobs(args, &jobs, to_stdout)?;
    let (mut renderer, first) = start_renderer(context_desc(args), (&jobs[0], &args.loading()))?;
    let mut first = Some(first);
    let batch = Batch {
        args,
        started,
        adapter: renderer.context().adapter().clone(),
        job_count: jobs.len(),
        to_stdout,
    };
    let progress =
        (jobs.len() > 1 && !quiet && std::io::IsTerminal::is_terminal(&std::io::stderr()))
            .then(|| indicatif::ProgressBar::new(jobs.len() as u64));
    for (n, job) in jobs.iter().enumerate() {
        let scene = match first.take() {
            Some(scene) => scene,
            None => job.timed_load(&args.loading())?,
        };
        let (path, render_ms) = batch.render_job(&mut renderer, job, n, &scene)?;
        if let Some(p) = &progress {
            p.inc(1);
        } else if !quiet && !to_stdout {
            tracing::info!("wrote {} in {render_ms:.0} ms", path.display());
        }
    }
    if let Some(p) = progress {
        p.finish_and_clear();
    }
    check_validation(&renderer)
}

/// The jobs the arguments name: the inputs, then the built-in; the default built-in when
/// there is neither.
fn jobs_of(args: &RenderArgs) -> Vec<Job> {
    let mut jobs: Vec<Job> = args.inputs.iter().cloned().map(Job::File).collect();
    if let Some(b) = &args.builtin {
        jobs.push(Job::Builtin(b.clone()));
    }
    if jobs.is_empty() {
        jobs.push(Job::Builtin(builtin::DEFAULT.into()));
    }
    jobs
}

/// Checks that several jobs have an output template and that every input file exists.
fn check_jobs(args: &RenderArgs, jobs: &[Job], to_stdout: bool) -> Result<(), Failure> {
    if jobs.len() > 1
        && (to_stdout
            || !(["{model}", "{index}", "{n}"]
                .iter()
                .any(|p| args.output.contains(p))))
    {
        return Err(Failure::new(
            failure::USAGE,
            "several inputs need an -o template with {model} or {index}",
        ));
    }
    for job in jobs {
        if let Job::File(p) = job {
            if !p.exists() {
                return Err(Failure::new(
                    failure::BAD_INPUT,
                    format!("{}: no such file", p.display()),
                ));
            }
        }
    }
    Ok(())
}

/// The context the arguments ask for (`--device`, `--validation`).
fn context_desc(args: &RenderArgs) -> ContextDesc {
    let mut desc = ContextDesc::default();
    if let Some(d) = &args.device {
        desc.device = DeviceSelector::parse(d);
    }
    if args.validation {
        desc.validation = true;
    }
    desc
}

/// Creates the Vulkan context and the renderer while `first` loads (as `loading` says) on
/// another thread; returns both.
fn start_renderer(
    desc: ContextDesc,
    (first, loading): (&Job, &Loading),
) -> Result<(Renderer, RenderScene), Failure> {
    // The first scene loads (its images decode on the other cores) while the Vulkan context
    // and the renderer are created: both take tens of milliseconds.
    let (renderer, first) = std::thread::scope(|scope| {
        let loader = scope.spawn(|| first.timed_load(loading));
        let ctx_start = Instant::now();
        let renderer = Context::new(desc).map_err(Failure::from).and_then(|ctx| {
            tracing::debug!("Vulkan context created in {:.1} ms", ms_since(ctx_start));
            Renderer::with_context(ctx).map_err(Failure::from)
        });
        let first = match loader.join() {
            Ok(loaded) => loaded.map_err(Failure::from),
            Err(_) => Err(Failure::new(
                failure::OTHER,
                "the scene-loading thread panicked",
            )),
        };
        (renderer, first)
    });
    Ok((renderer?, first?))
}

/// Fails if the Vulkan validation layer reported errors.
fn check_validation(renderer: &Renderer) -> Result<(), Failure> {
    let validation = renderer.context().validation();
    if validation.errors() > 0 {
        return Err(Failure::new(
            failure::OTHER,
            format!(
                "the Vulkan validation layer reported {} error(s)",
                validation.errors()
            ),
        ));
    }
    Ok(())
}
