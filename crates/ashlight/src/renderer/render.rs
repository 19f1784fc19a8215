//! [`Renderer::render`]: a frame rendered into ashlight's own images and read back to memory.

use super::{add_colour, FrameSetup, Renderer};
use crate::camera::{self, ResolvedCamera};
use crate::options::{Aov, RenderOptions};
use crate::output::{AovImage, Readback, RenderOutput, Timings};
use crate::render_scene::RenderScene;
use crate::{Error, Result};
use ash::vk;
use ashlight_device::{Access, ReadbackImage};
use ashlight_graph::{FrameOutputs, Graph, Handle, Image as GraphImage};
use ashlight_passes::{AovTargets, PreparedFrame, TonemapOutput};
use std::collections::BTreeMap;
use std::time::Instant;

fn texels(image: &ReadbackImage, channels: usize) -> Vec<f32> {
    let bytes = image.tight();
    match image.format {
        vk::Format::R32_UINT => bytes
            .chunks_exact(4)
            .map(|c| u32::from_le_bytes([c[0], c[1], c[2], c[3]]) as f32)
            .collect(),
        vk::Format::R32_SFLOAT => bytes
            .chunks_exact(4)
            .map(|c| f32::from_le_bytes([c[0], c[1], c[2], c[3]]))
            .collect(),
        _ => (0..image.height)
            .flat_map(|y| (0..image.width).map(move |x| (x, y)))
            .flat_map(|(x, y)| image.rgba_f32(x, y).into_iter().take(channels))
            .collect(),
    }
}

/// The render's graph, executed and waited for: what [`Renderer::render`] reads back.
struct ExecutedFrame {
    outputs: FrameOutputs,
    /// The HDR image was read back too ([`Readback::Hdr`]), into `Renderer::readbacks`.
    read_hdr: bool,
    aov_targets: Option<AovTargets>,
    /// The compiled graph in Graphviz form.
    frame_graph: String,
    /// CPU time to build and compile the graph.
    compile_ms: f64,
    /// The ring slot the frame was recorded in (its timings are read from there).
    slot: usize,
    /// When waiting for the GPU began (reading the images back counts as waiting).
    wait_start: Instant,
}

impl Renderer {
    /// Renders `scene` and reads back the images `readback` names.
    pub fn render(
        &mut self,
        scene: &RenderScene,
        options: &RenderOptions,
        readback: Readback,
    ) -> Result<RenderOutput> {
        self.begin_frame()?;
        let setup = self.setup_frame(scene, options)?;
        let (w, h) = (options.width, options.height);
        let aov_frame = self.prepare_aov_frame(&setup, options)?;
        let frame = self.execute_render_graph(&setup, aov_frame.as_ref(), readback)?;
        let outputs = &frame.outputs;
        let hdr_image = frame
            .read_hdr
            .then(|| self.readbacks.hdr.read())
            .transpose()?;
        let ldr_image = self.readbacks.ldr.read()?;
        let aovs = match &frame.aov_targets {
            Some(t) => self.read_aovs(outputs, t, options)?,
            None => BTreeMap::new(),
        };
        let gpu_wait_ms = frame.wait_start.elapsed().as_secs_f64() * 1e3;
        let passes = self
            .executor
            .timings(frame.slot)?
            .into_iter()
            .map(|t| (t.name, t.gpu_ns.map(|n| n * 1e-6), t.cpu_record_ns * 1e-6))
            .collect();
        let (ldr8, ldr16) = ldr_texels(&ldr_image, readback == Readback::Ldr16);
        Ok(RenderOutput {
            width: w,
            height: h,
            hdr: hdr_image.map(|image| image.rgba_f32_texels()),
            ldr8,
            ldr16,
            aovs,
            camera: setup.camera,
            timings: Timings {
                passes,
                upload_ms: setup.upload_ms,
                scene_reused: setup.scene_reused,
                compile_ms: frame.compile_ms,
                gpu_wait_ms,
            },
            frame_graph: frame.frame_graph,
        })
    }

    /// The frame of the AOV pass when `options` asks for AOVs: at the output size, never
    /// supersampled, letterboxed like the camera.
    fn prepare_aov_frame(
        &mut self,
        setup: &FrameSetup,
        options: &RenderOptions,
    ) -> Result<Option<PreparedFrame>> {
        // AOVs at the output size, never supersampled.
        if options.aovs.is_empty() {
            return Ok(None);
        }
        let (w, h) = (options.width, options.height);
        let FrameSetup {
            ref camera,
            ref settings,
            ref lights,
            scene: ref gpu_scene,
            ..
        } = *setup;
        let v = camera.viewport;
        self.lighting.prepare_aovs()?;
        let small = vk::Extent2D {
            width: w,
            height: h,
        };
        let mut f =
            self.lighting
                .prepare_frame(0, small, gpu_scene, &camera.camera, lights, settings)?;
        if v.extent.width != w || v.extent.height != h {
            f.set_viewport(v);
        }
        Ok(Some(f))
    }

    /// Builds the frame's graph (colour, and the AOVs of `aov_frame`), with the images
    /// `readback` needs exported, compiles and executes it, submits and waits.
    fn execute_render_graph(
        &mut self,
        setup: &FrameSetup,
        aov_frame: Option<&PreparedFrame>,
        readback: Readback,
    ) -> Result<ExecutedFrame> {
        let compile_start = Instant::now();
        let cmd = self.ring.begin()?;
        let mut graph = Graph::new();
        let output = if readback == Readback::Ldr16 {
            TonemapOutput::Float32
        } else {
            TonemapOutput::Unorm8
        };
        let input = self
            .lighting
            .add_deformation(&mut graph, &setup.prepared, &setup.scene);
        let (hdr, ldr) = add_colour(&self.lighting, &mut graph, (setup, input), output)?;
        let read_hdr = readback == Readback::Hdr;
        if read_hdr {
            graph.export(hdr, Access::TransferRead);
        }
        graph.export(ldr, Access::TransferRead);
        let aov_targets = if let Some(aov_frame) = aov_frame {
            let t = self.lighting.add_aovs(&mut graph, aov_frame, input)?;
            for h in [t.depth, t.normal, t.albedo, t.instance] {
                graph.export(h, Access::TransferRead);
            }
            Some(t)
        } else {
            None
        };
        let compiled = graph.compile()?;
        let frame_graph = compiled.to_dot();
        let compile_ms = compile_start.elapsed().as_secs_f64() * 1e3;
        let slot = self.ring.slot();
        let outputs = self.executor.execute(compiled, cmd, slot)?;
        // The images to read back are copied to the host in the frame's own commands.
        let exported = |h| {
            outputs
                .image(h)
                .ok_or_else(|| Error::InvalidOption("an output image was not exported".into()))
        };
        let read = (Access::TransferRead, &self.ctx);
        if read_hdr {
            self.readbacks
                .hdr
                .record(read.1, cmd, (&*exported(hdr)?, read.0))?;
        }
        self.readbacks
            .ldr
            .record(read.1, cmd, (&*exported(ldr)?, read.0))?;
        let wait_start = Instant::now();
        self.ring.end(&[], &[])?;
        self.ring.wait_all()?;
        self.lighting.frame_finished(setup.prepared.slot());
        Ok(ExecutedFrame {
            outputs,
            read_hdr,
            aov_targets,
            frame_graph,
            compile_ms,
            slot,
            wait_start,
        })
    }

    /// Reads back the exported image `h` of `outputs`.
    fn read_output(&self, outputs: &FrameOutputs, h: Handle<GraphImage>) -> Result<ReadbackImage> {
        let image = outputs
            .image(h)
            .ok_or_else(|| Error::InvalidOption("an output image was not exported".into()))?;
        Ok(self.ctx.read_image(&image, Access::TransferRead, 0, 0)?)
    }

    /// Reads back the AOVs of `targets` that `options` asks for, by name.
    fn read_aovs(
        &self,
        outputs: &FrameOutputs,
        targets: &AovTargets,
        options: &RenderOptions,
    ) -> Result<BTreeMap<&'static str, AovImage>> {
        let mut aovs = BTreeMap::new();
        for (aov, handle, channels) in [
            (Aov::Depth, targets.depth, 1),
            (Aov::Normal, targets.normal, 3),
            (Aov::Albedo, targets.albedo, 3),
            (Aov::Instance, targets.instance, 1),
        ] {
            if options.aovs.contains(&aov) {
                aovs.insert(
                    aov.name(),
                    AovImage {
                        channels,
                        data: texels(&self.read_output(outputs, handle)?, channels),
                    },
                );
            }
        }
        Ok(aovs)
    }
}

/// [`RenderOutput::ldr8`] and [`RenderOutput::ldr16`]: one of them is set.
type LdrTexels = (Option<Vec<[u8; 4]>>, Option<Vec<[u16; 4]>>);

/// The tone-mapped image's texels: 8-bit, or with `sixteen_bit` quantized to 16 bits (the
/// other of the pair is `None`).
fn ldr_texels(ldr_image: &ReadbackImage, sixteen_bit: bool) -> LdrTexels {
    if sixteen_bit {
        let texels = ldr_image.rgba_f32_texels();
        let quantized = texels
            .iter()
            .map(|c| c.map(|v| (v.clamp(0.0, 1.0) * 65535.0 + 0.5) as u16));
        (None, Some(quantized.collect()))
    } else {
        (Some(ldr_image.rgba8_texels()), None)
    }
}

/// What `--meta` writes about a camera: intrinsics and extrinsics with the convention stated.
pub fn camera_meta(c: &ResolvedCamera) -> serde_json::Value {
    let world_from_camera = camera::world_from_camera(c);
    serde_json::json!({
        "convention": "right-handed world; the camera looks down its local -Z with +Y up; image row 0 is the top; matrices are column-major arrays of 16",
        "projection": if c.fov_y.is_some() { "perspective" } else { "orthographic" },
        "position": c.eye.to_array(),
        "fov_y_degrees": c.fov_y.map(|f| f.to_degrees()),
        "ortho_half_height": c.half_height,
        "near": c.near,
        "far": c.far,
        "intrinsics": c.intrinsics().map(|[fx, fy, cx, cy]| serde_json::json!({ "fx": fx, "fy": fy, "cx": cx, "cy": cy })),
        "viewport": [c.viewport.offset.x, c.viewport.offset.y, c.viewport.extent.width, c.viewport.extent.height],
        "world_from_camera": world_from_camera.to_cols_array(),
        "camera_from_world": c.camera.view_from_world.to_cols_array(),
        "clip_from_camera": c.camera.clip_from_view.to_cols_array(),
    })
}
