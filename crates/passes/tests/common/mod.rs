//! Shared harness of the lighting tests: render a scene through the lighting passes on
//! lavapipe (validation on) and read back the linear HDR image and the 8-bit output.

#![allow(dead_code)]

use ash::vk;
use ashlight_device::{Access, Context, FrameRing};
use ashlight_graph::{Executor, Graph};
use ashlight_passes::{
    Camera, GpuScene, LightDesc, LightingRenderer, LightingSettings, SceneObject,
};

/// A rendered frame.
pub struct Rendered {
    pub width: u32,
    pub height: u32,
    /// Linear HDR RGBA, row-major, top row first.
    pub hdr: Vec<[f32; 4]>,
    /// Tone-mapped sRGB RGBA8.
    pub ldr: Vec<[u8; 4]>,
    /// The frame took the deferred (visibility-buffer) path.
    pub deferred: bool,
}

impl Rendered {
    pub fn hdr_at(&self, x: u32, y: u32) -> [f32; 4] {
        self.hdr[(y * self.width + x) as usize]
    }

    pub fn ldr_at(&self, x: u32, y: u32) -> [u8; 4] {
        self.ldr[(y * self.width + x) as usize]
    }

    /// Writes the 8-bit image under target/test-output/NAME.png for people to look at.
    pub fn save(&self, name: &str) {
        let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../target/test-output");
        let _ = std::fs::create_dir_all(&dir);
        let Ok(file) = std::fs::File::create(dir.join(format!("{name}.png"))) else {
            return;
        };
        let mut encoder = png::Encoder::new(std::io::BufWriter::new(file), self.width, self.height);
        encoder.set_color(png::ColorType::Rgba);
        encoder.set_depth(png::BitDepth::Eight);
        if let Ok(mut writer) = encoder.write_header() {
            let bytes: Vec<u8> = self.ldr.iter().flatten().copied().collect();
            let _ = writer.write_image_data(&bytes);
        }
    }
}

/// Renders `objects` lit by `lights` from `camera` at `width`×`height`.
pub fn render(
    ctx: &Context,
    objects: &[SceneObject<'_>],
    camera: &Camera,
    lights: &[LightDesc],
    settings: &LightingSettings,
    width: u32,
    height: u32,
) -> Rendered {
    let frame = Frame {
        camera,
        lights,
        settings,
        width,
        height,
    };
    render_textured(ctx, objects, &[], frame)
}

/// What a test frame is: seen from `camera`, lit by `lights` with `settings`, at
/// `width`×`height`.
#[derive(Clone, Copy)]
pub struct Frame<'a> {
    pub camera: &'a Camera,
    pub lights: &'a [LightDesc],
    pub settings: &'a LightingSettings,
    pub width: u32,
    pub height: u32,
}

/// [`render`] with textures the materials refer to.
pub fn render_textured(
    ctx: &Context,
    objects: &[SceneObject<'_>],
    textures: &[ashlight_scene::Texture],
    frame: Frame<'_>,
) -> Rendered {
    render_with(ctx, objects, textures, frame, |_| {})
}

/// [`render_textured`] with a chance to configure the renderer first (an environment).
pub fn render_with(
    ctx: &Context,
    objects: &[SceneObject<'_>],
    textures: &[ashlight_scene::Texture],
    frame: Frame<'_>,
    configure: impl FnOnce(&mut LightingRenderer),
) -> Rendered {
    render_in_viewport(ctx, objects, textures, frame, configure, None)
}

/// [`render_with`] into `viewport` only (letterboxing) when given.
pub fn render_in_viewport(
    ctx: &Context,
    objects: &[SceneObject<'_>],
    textures: &[ashlight_scene::Texture],
    frame: Frame<'_>,
    configure: impl FnOnce(&mut LightingRenderer),
    viewport: Option<vk::Rect2D>,
) -> Rendered {
    let Frame {
        camera,
        lights,
        settings,
        width,
        height,
    } = frame;
    let scene = GpuScene::upload(ctx, objects, textures).expect("upload");
    let mut renderer = LightingRenderer::new(ctx, 1).expect("renderer");
    configure(&mut renderer);
    let extent = vk::Extent2D { width, height };
    let mut prepared = renderer
        .prepare_frame(0, extent, &scene, camera, lights, settings)
        .expect("prepare");
    if let Some(rect) = viewport {
        prepared.set_viewport(rect);
    }
    let deferred = prepared.deferred();
    let mut ring = FrameRing::new(ctx, 1).expect("ring");
    let mut executor = Executor::new(ctx, 1);
    let cmd = ring.begin().expect("begin");
    let mut graph = Graph::new();
    let targets = renderer
        .add_passes(&mut graph, &prepared, &scene)
        .expect("passes");
    graph.export(targets.hdr, Access::TransferRead);
    graph.export(targets.ldr, Access::TransferRead);
    let outputs = executor
        .execute(graph.compile().expect("compile"), cmd, 0)
        .expect("execute");
    ring.end(&[], &[]).expect("submit");
    ring.wait_all().expect("wait");
    let hdr_image = outputs.image(targets.hdr).expect("hdr exported");
    let ldr_image = outputs.image(targets.ldr).expect("ldr exported");
    let hdr = ctx
        .read_image(&hdr_image, Access::TransferRead, 0, 0)
        .expect("read hdr");
    let ldr = ctx
        .read_image(&ldr_image, Access::TransferRead, 0, 0)
        .expect("read ldr");
    let mut out = Rendered {
        width,
        height,
        hdr: Vec::with_capacity((width * height) as usize),
        ldr: Vec::with_capacity((width * height) as usize),
        deferred,
    };
    for y in 0..height {
        for x in 0..width {
            out.hdr.push(hdr.rgba_f32(x, y));
            out.ldr.push(ldr.rgba8(x, y));
        }
    }
    out
}
