//! `ashlight view SCENE` (feature `window`): the scene in a window, re-rendered every frame
//! into the swapchain image through the embedding API (`Renderer::record_into`).
//!
//! Mouse: left drag orbits, right or middle drag pans, the wheel zooms. Keys: `L` switches
//! Phong / Cook-Torrance, `M` cycles the Phong shading mode (flat, Gouraud, Phong), `S`
//! cycles shadows (off, maps, planar, both), `W` toggles wireframe, `R` resets the camera,
//! `Esc`/`Q` quits. A glTF file with animations plays its first (view_player.rs): space
//! pauses, `[`/`]` switch animation, the arrow keys scrub. The title shows the settings, the
//! animation and the frame time.

use crate::failure::{Failure, OTHER};
use crate::view_player::Player;
use ashlight::{
    builtin, effective_settings, AnimatedScene, CameraOptions, FrameToken, HostTarget, PhongMode,
    RenderOptions, RenderScene, Renderer, ShadingModel, ShadowMode,
};
use ashlight_device::{
    vk, Access, Context, ContextDesc, Surface, Swapchain, SwapchainDesc, ValidationCounters,
};
use glam::Vec3;
use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::time::{Duration, Instant};
use winit::application::ApplicationHandler;
use winit::dpi::{PhysicalPosition, PhysicalSize};
use winit::event::{ElementState, MouseButton, MouseScrollDelta, WindowEvent};
use winit::event_loop::{ActiveEventLoop, EventLoop};
use winit::keyboard::{Key, NamedKey};
use winit::raw_window_handle::{HasDisplayHandle, HasWindowHandle};
use winit::window::{Window, WindowId};

/// `ashlight view` arguments.
#[derive(clap::Args, Debug)]
pub struct ViewArgs {
    /// A glTF file (.gltf/.glb) or a built-in scene name.
    #[arg(default_value = builtin::DEFAULT)]
    scene: String,
    /// The folder tree a glTF file's external buffers and images may come from (default:
    /// the file's own folder).
    #[arg(long, value_name = "DIR")]
    asset_root: Option<PathBuf>,
    /// Initial window size WIDTHxHEIGHT.
    #[arg(long, value_parser = crate::parse::size, default_value = "640x480")]
    size: (u32, u32),
    /// Exit after this many frames (for automated runs: then any validation message is a
    /// failure).
    #[arg(long)]
    frames: Option<u64>,
    /// Every 5 frames, press the next of the keys L, M, S, W, R, ] (for automated runs that
    /// exercise every setting).
    #[arg(long)]
    cycle_keys: bool,
    /// The present mode; FIFO (vsync) when the surface does not offer the one asked for.
    #[arg(long, value_enum, default_value_t = PresentMode::Fifo)]
    present_mode: PresentMode,
}

/// `--present-mode` values.
#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
enum PresentMode {
    /// Wait for vertical blank (always available).
    Fifo,
    /// Replace the queued image; no tearing.
    Mailbox,
    /// Present at once; may tear.
    Immediate,
}

impl PresentMode {
    fn vk(self) -> vk::PresentModeKHR {
        match self {
            Self::Fifo => vk::PresentModeKHR::FIFO,
            Self::Mailbox => vk::PresentModeKHR::MAILBOX,
            Self::Immediate => vk::PresentModeKHR::IMMEDIATE,
        }
    }
}

/// The keys `--cycle-keys` presses in turn.
const CYCLED_KEYS: [&str; 6] = ["l", "m", "s", "w", "r", "]"];

/// The orbit camera the mouse drives.
#[derive(Clone, Copy, Debug)]
struct Orbit {
    azimuth: f32,
    elevation: f32,
    distance: f32,
    target: Vec3,
}

impl Orbit {
    /// Looks at the scene's preset target (or the centre of its bounds) from the preset's
    /// distance (or one that frames the bounds).
    fn home(scene: &RenderScene) -> Self {
        let bounds = scene.bounds();
        let (centre, radius) = if bounds.is_empty() {
            (Vec3::ZERO, 1.0)
        } else {
            (bounds.center(), (bounds.size().length() * 0.5).max(1e-3))
        };
        let (target, distance) = match scene.preset.camera {
            Some(p) => (p.target, (p.eye - p.target).length().max(1e-3)),
            None => (centre, radius / (20f32.to_radians()).sin() * 1.05),
        };
        Self {
            azimuth: 30.0,
            elevation: 20.0,
            distance,
            target,
        }
    }

    fn camera(&self) -> CameraOptions {
        CameraOptions {
            target: Some(self.target),
            // With an orbit angle given, only the eye's distance to the target is used.
            position: Some(self.target + Vec3::Z * self.distance),
            azimuth_deg: Some(self.azimuth),
            elevation_deg: Some(self.elevation),
            ..CameraOptions::default()
        }
    }

    fn rotate(&mut self, dx: f32, dy: f32) {
        self.azimuth = (self.azimuth - dx * 0.4).rem_euclid(360.0);
        self.elevation = (self.elevation + dy * 0.4).clamp(-89.0, 89.0);
    }

    fn pan(&mut self, dx: f32, dy: f32) {
        let (az, el) = (self.azimuth.to_radians(), self.elevation.to_radians());
        let right = Vec3::new(az.cos(), 0.0, -az.sin());
        let back = Vec3::new(az.sin() * el.cos(), el.sin(), az.cos() * el.cos());
        let up = back.cross(right).normalize_or_zero();
        let k = self.distance * 0.0015;
        self.target += (-right * dx + up * dy) * k;
    }

    fn zoom(&mut self, steps: f32) {
        self.distance = (self.distance * 0.9f32.powf(steps)).max(1e-3);
    }
}

fn next_model(m: ShadingModel) -> ShadingModel {
    match m {
        ShadingModel::Phong => ShadingModel::CookTorrance,
        _ => ShadingModel::Phong,
    }
}

fn next_mode(m: PhongMode) -> PhongMode {
    match m {
        PhongMode::Flat => PhongMode::Gouraud,
        PhongMode::Gouraud => PhongMode::Phong,
        PhongMode::Phong => PhongMode::Flat,
    }
}

fn next_shadows(maps: bool, planar: bool) -> ShadowMode {
    match (maps, planar) {
        (false, false) => ShadowMode::Map,
        (true, false) => ShadowMode::Planar,
        (false, true) => ShadowMode::Both,
        (true, true) => ShadowMode::Off,
    }
}

/// The open window and everything drawing into it. Field order is drop order: the renderer
/// and the swapchain (with its surface) go before the context and the window.
struct Viewer {
    renderer: Renderer,
    swapchain: Swapchain,
    ctx: Context,
    window: Window,
    scene: RenderScene,
    options: RenderOptions,
    orbit: Orbit,
    cursor: Option<PhysicalPosition<f64>>,
    rotating: bool,
    panning: bool,
    frames: u64,
    frame_time: Duration,
    /// The animation playing, for a glTF file that has some.
    player: Option<Player>,
}

impl Viewer {
    fn new(event_loop: &ActiveEventLoop, args: &ViewArgs) -> Result<Self, Failure> {
        let (scene, player) = load(&args.scene, args.asset_root.as_deref())?;
        let window = event_loop
            .create_window(
                Window::default_attributes()
                    .with_title("ashlight view")
                    .with_inner_size(PhysicalSize::new(args.size.0, args.size.1)),
            )
            .map_err(|e| Failure::new(OTHER, format!("creating the window failed: {e}")))?;
        let no_handle = |e| Failure::new(OTHER, format!("the window has no handle: {e}"));
        let display = window.display_handle().map_err(no_handle)?.as_raw();
        let handle = window.window_handle().map_err(no_handle)?.as_raw();
        let ctx = Context::new(ContextDesc::for_window(display)?)?;
        // SAFETY: the window outlives the surface: the swapchain that owns it is dropped
        // first (field order of `Viewer`).
        let surface = unsafe { Surface::new(&ctx, display, handle) }?;
        let size = window.inner_size();
        let desc = SwapchainDesc {
            present_mode: args.present_mode.vk(),
            ..SwapchainDesc::new(size.width, size.height)
        };
        let swapchain = Swapchain::new(&ctx, surface, desc)?;
        tracing::info!(present_mode = ?swapchain.present_mode(), format = ?swapchain.format(), "swapchain");
        let renderer = Renderer::with_context(ctx.clone())?;
        Ok(Self {
            renderer,
            swapchain,
            ctx,
            window,
            orbit: Orbit::home(&scene),
            scene,
            options: RenderOptions::default(),
            cursor: None,
            rotating: false,
            panning: false,
            frames: 0,
            frame_time: Duration::ZERO,
            player,
        })
    }

    /// Renders and presents one frame; waits for it, so the next one sees fresh input.
    fn draw(&mut self) -> Result<(), Failure> {
        let started = Instant::now();
        let Some(frame) = self.swapchain.acquire()? else {
            return Ok(()); // minimised
        };
        // The acquired image's transition, chained to the acquire wait (ALL_COMMANDS).
        let to_transfer = vk::ImageMemoryBarrier2::default()
            .src_stage_mask(vk::PipelineStageFlags2::ALL_COMMANDS)
            .dst_stage_mask(vk::PipelineStageFlags2::ALL_TRANSFER)
            .dst_access_mask(vk::AccessFlags2::TRANSFER_WRITE)
            .old_layout(vk::ImageLayout::UNDEFINED)
            .new_layout(vk::ImageLayout::TRANSFER_DST_OPTIMAL)
            .src_queue_family_index(vk::QUEUE_FAMILY_IGNORED)
            .dst_queue_family_index(vk::QUEUE_FAMILY_IGNORED)
            .image(frame.image)
            .subresource_range(vk::ImageSubresourceRange {
                aspect_mask: vk::ImageAspectFlags::COLOR,
                base_mip_level: 0,
                level_count: 1,
                base_array_layer: 0,
                layer_count: 1,
            });
        self.ctx.cmd_barriers(frame.cmd, &[to_transfer], &[]);
        let target = HostTarget {
            image: frame.image,
            view: frame.view,
            format: frame.format,
            extent: frame.extent,
            before: Access::TransferWrite,
            after: Access::Present,
            queue_family: self.ctx.graphics_queue().family,
        };
        self.options.camera = self.orbit.camera();
        if let Some(player) = &mut self.player {
            player.advance(self.frame_time);
            self.options.time = Some(player.time);
        }
        // SAFETY: the frame's command buffer is recording, outside any rendering; the image
        // is the acquired one, in TRANSFER_DST_OPTIMAL; `present` submits it once to the
        // context's queue under its lock, and the token is given back after its fence.
        let token: FrameToken = unsafe {
            self.renderer
                .record_into(frame.cmd, &self.scene, &self.options, &target)
        }?;
        let fence = frame.fence;
        self.swapchain.present(frame)?;
        self.swapchain.wait_for(fence)?;
        self.renderer.frame_finished(token)?;
        self.frames += 1;
        self.frame_time = started.elapsed();
        self.update_title();
        Ok(())
    }

    fn update_title(&self) {
        let s = effective_settings(&self.scene, &self.options);
        let model = match s.model {
            ShadingModel::Phong => format!("Phong ({:?})", s.mode),
            m => format!("{m:?}"),
        };
        let shadows = match (s.shadows.techniques.maps, s.shadows.techniques.planar) {
            (false, false) => "off",
            (true, false) => "maps",
            (false, true) => "planar",
            (true, true) => "maps+planar",
        };
        let playing = self
            .player
            .as_ref()
            .map_or(String::new(), |p| format!(" — {}", p.describe()));
        self.window.set_title(&format!(
            "ashlight view — {}{playing} — {model}, shadows {shadows}{} — {:.1} ms",
            self.scene.name,
            if s.wireframe { ", wireframe" } else { "" },
            self.frame_time.as_secs_f64() * 1e3
        ));
    }

    /// Handles a key; false to quit.
    fn key(&mut self, key: &Key) -> bool {
        let s = effective_settings(&self.scene, &self.options);
        let playback = match key {
            Key::Named(NamedKey::Space) => Some(" "),
            Key::Named(NamedKey::ArrowLeft) => Some("left"),
            Key::Named(NamedKey::ArrowRight) => Some("right"),
            Key::Character(c) if c.as_str() == "[" || c.as_str() == "]" => Some(c.as_str()),
            _ => None,
        };
        if let (Some(k), Some(player)) = (playback, &mut self.player) {
            if player.key(k) {
                self.scene = player.scene();
            }
            return true;
        }
        match key {
            Key::Named(NamedKey::Escape) => return false,
            Key::Character(c) => match c.to_lowercase().as_str() {
                "q" => return false,
                "l" => self.options.shading = Some(next_model(s.model)),
                "m" => {
                    self.options.shading = Some(ShadingModel::Phong);
                    self.options.phong_mode = Some(next_mode(s.mode));
                }
                "s" => {
                    let t = s.shadows.techniques;
                    self.options.shadows = Some(next_shadows(t.maps, t.planar));
                }
                "w" => self.options.wireframe = Some(!s.wireframe),
                "r" => self.orbit = Orbit::home(&self.scene),
                _ => {}
            },
            _ => {}
        }
        true
    }

    fn cursor_moved(&mut self, to: PhysicalPosition<f64>) {
        if let Some(from) = self.cursor {
            let (dx, dy) = ((to.x - from.x) as f32, (to.y - from.y) as f32);
            if self.rotating {
                self.orbit.rotate(dx, dy);
            } else if self.panning {
                self.orbit.pan(dx, dy);
            }
        }
        self.cursor = Some(to);
    }
}

/// The scene to view — a glTF file (playing its first animation, if it has one) or a
/// built-in — and its player.
fn load(scene: &str, asset_root: Option<&Path>) -> Result<(RenderScene, Option<Player>), Failure> {
    let path = Path::new(scene);
    let is_file = path.exists()
        || matches!(
            path.extension().and_then(|e| e.to_str()),
            Some("gltf" | "glb")
        );
    if !is_file {
        return Ok((builtin::load(scene)?, None));
    }
    let options = crate::render::load_options(asset_root, None);
    let animated = Arc::new(AnimatedScene::load(path, &options)?);
    Ok(match Player::new(animated.clone()) {
        Some(player) => (player.scene(), Some(player)),
        None => (animated.at(None, 0.0), None),
    })
}

/// The winit application: the viewer once resumed, and the first failure.
struct App<'a> {
    args: &'a ViewArgs,
    viewer: Option<Viewer>,
    failure: Option<Failure>,
    /// The context's validation counters (they outlive it).
    validation: Option<Arc<ValidationCounters>>,
    frames: u64,
}

impl App<'_> {
    fn fail(&mut self, event_loop: &ActiveEventLoop, failure: Failure) {
        self.failure.get_or_insert(failure);
        event_loop.exit();
    }
}

impl ApplicationHandler for App<'_> {
    fn resumed(&mut self, event_loop: &ActiveEventLoop) {
        if self.viewer.is_none() {
            match Viewer::new(event_loop, self.args) {
                Ok(v) => {
                    self.validation = Some(v.ctx.validation());
                    self.viewer = Some(v);
                }
                Err(f) => self.fail(event_loop, f),
            }
        }
    }

    fn window_event(&mut self, event_loop: &ActiveEventLoop, _: WindowId, event: WindowEvent) {
        let Some(viewer) = self.viewer.as_mut() else {
            return;
        };
        match event {
            WindowEvent::CloseRequested => event_loop.exit(),
            WindowEvent::Resized(size) => viewer.swapchain.resize(size.width, size.height),
            WindowEvent::KeyboardInput { event, .. }
                if event.state == ElementState::Pressed && !viewer.key(&event.logical_key) =>
            {
                event_loop.exit();
            }
            WindowEvent::MouseInput { state, button, .. } => {
                let pressed = state == ElementState::Pressed;
                match button {
                    MouseButton::Left => viewer.rotating = pressed,
                    MouseButton::Right | MouseButton::Middle => viewer.panning = pressed,
                    _ => {}
                }
            }
            WindowEvent::CursorMoved { position, .. } => viewer.cursor_moved(position),
            WindowEvent::CursorLeft { .. } => viewer.cursor = None,
            WindowEvent::MouseWheel { delta, .. } => viewer.orbit.zoom(match delta {
                MouseScrollDelta::LineDelta(_, y) => y,
                MouseScrollDelta::PixelDelta(p) => p.y as f32 / 40.0,
            }),
            WindowEvent::RedrawRequested => {
                if let Err(f) = viewer.draw() {
                    return self.fail(event_loop, f);
                }
                self.frames = viewer.frames;
                if self.args.cycle_keys && viewer.frames % 5 == 0 {
                    let key = CYCLED_KEYS[(viewer.frames / 5) as usize % CYCLED_KEYS.len()];
                    viewer.key(&Key::Character(key.into()));
                }
                if self.args.frames.is_some_and(|n| viewer.frames >= n) {
                    event_loop.exit();
                }
            }
            _ => {}
        }
    }

    fn exiting(&mut self, _: &ActiveEventLoop) {
        // Vulkan objects go while the window system connection is certainly alive.
        self.viewer = None;
    }

    fn about_to_wait(&mut self, _: &ActiveEventLoop) {
        if let Some(viewer) = &self.viewer {
            viewer.window.request_redraw();
        }
    }
}

/// Opens the window and runs until it is closed (or `--frames` frames were shown).
pub fn run(args: &ViewArgs) -> Result<(), Failure> {
    let event_loop = EventLoop::new().map_err(|e| {
        Failure::new(
            OTHER,
            format!("no window system (is DISPLAY or WAYLAND_DISPLAY set?): {e}"),
        )
    })?;
    let mut app = App {
        args,
        viewer: None,
        failure: None,
        validation: None,
        frames: 0,
    };
    if let Err(e) = event_loop.run_app(&mut app) {
        app.failure
            .get_or_insert(Failure::new(OTHER, format!("event loop: {e}")));
    }
    app.viewer = None;
    if let Some(failure) = app.failure {
        return Err(failure);
    }
    let (errors, warnings) = app
        .validation
        .as_ref()
        .map_or((0, 0), |v| (v.errors(), v.warnings()));
    tracing::info!(frames = app.frames, errors, warnings, "view closed");
    if args.frames.is_some() {
        println!(
            "ashlight view: {} frames; validation: {errors} errors, {warnings} warnings",
            app.frames
        );
        if errors + warnings > 0 {
            return Err(Failure::new(
                OTHER,
                format!(
                    "the validation layer reported {errors} error(s) and {warnings} warning(s)"
                ),
            ));
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn keys_cycle_the_settings() {
        assert_eq!(next_model(ShadingModel::Phong), ShadingModel::CookTorrance);
        assert_eq!(next_model(ShadingModel::Gltf), ShadingModel::Phong);
        assert_eq!(next_mode(PhongMode::Phong), PhongMode::Flat);
        assert_eq!(next_shadows(true, true), ShadowMode::Off);
        assert_eq!(next_shadows(false, false), ShadowMode::Map);
    }

    #[test]
    fn the_orbit_keeps_its_elevation_in_range_and_zooms_in() {
        let mut o = Orbit {
            azimuth: 0.0,
            elevation: 0.0,
            distance: 10.0,
            target: Vec3::ZERO,
        };
        o.rotate(0.0, 1000.0);
        assert_eq!(o.elevation, 89.0);
        o.zoom(1.0);
        assert!(o.distance < 10.0);
        o.pan(10.0, 0.0);
        assert!(o.target.length() > 0.0);
    }
}
