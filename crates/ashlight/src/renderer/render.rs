//! [`Renderer::render`]: a frame rendered into ashlight's own images and read back to memory.

use super::{add_colour, FrameSetup, Renderer};
use crate::camera::{self, ResolvedCamera};
use crate::options::{Aov, RenderOptions};
use crate::output::{AovImage, Readback, RenderOutput, Timings};
use crate::render_scene::RenderScene;
use crate::{Error, Result};
use ash::vk;
use ashlight_device::{Access, ReadbackImage};
use ashlight_graph::passes::TonemapOutput;
use ashlight_graph::Graph;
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

impl Renderer {
    /// Renders `scene` and reads back the images `readback` names.
    #[expect(clippy::too_many_lines, reason = "to be split")]
    pub fn render(
        &mut self,
        scene: &RenderScene,
        options: &RenderOptions,
        readback: Readback,
    ) -> Result<RenderOutput> {
        self.begin_frame()?;
        let setup = self.setup_frame(scene, options)?;
        let (w, h) = (options.width, options.height);
        let FrameSetup {
            ref camera,
            ref settings,
            ref lights,
            scene: ref gpu_scene,
            upload_ms,
            scene_reused,
            ..
        } = setup;
        let v = camera.viewport;
        // AOVs at the output size, never supersampled.
        let aov_frame = if options.aovs.is_empty() {
            None
        } else {
            self.lighting.prepare_aovs()?;
            let small = vk::Extent2D {
                width: w,
                height: h,
            };
            let mut f = self.lighting.prepare_frame(
                0,
                small,
                gpu_scene,
                &camera.camera,
                lights,
                settings,
            )?;
            if v.extent.width != w || v.extent.height != h {
                f.set_viewport(v);
            }
            Some(f)
        };

        let compile_start = Instant::now();
        let cmd = self.ring.begin()?;
        let mut graph = Graph::new();
        let sixteen_bit = readback == Readback::Ldr16;
        let output = if sixteen_bit {
            TonemapOutput::Float32
        } else {
            TonemapOutput::Unorm8
        };
        let (hdr, ldr) = add_colour(&self.lighting, &mut graph, &setup, output)?;
        let read_hdr = readback == Readback::Hdr;
        if read_hdr {
            graph.export(hdr, Access::TransferRead);
        }
        graph.export(ldr, Access::TransferRead);
        let aov_targets = if let Some(aov_frame) = &aov_frame {
            let t = self.lighting.add_aovs(&mut graph, aov_frame, gpu_scene)?;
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
        let wait_start = Instant::now();
        self.ring.end(&[], &[])?;
        self.ring.wait_all()?;
        self.lighting.frame_finished(setup.prepared.slot());

        let read = |h| -> Result<ReadbackImage> {
            let image = outputs
                .image(h)
                .ok_or_else(|| Error::InvalidOption("an output image was not exported".into()))?;
            Ok(self.ctx.read_image(&image, Access::TransferRead, 0, 0)?)
        };
        let hdr_image = read_hdr.then(|| read(hdr)).transpose()?;
        let ldr_image = read(ldr)?;
        let mut aovs = BTreeMap::new();
        if let Some(t) = aov_targets {
            for (aov, handle, channels) in [
                (Aov::Depth, t.depth, 1),
                (Aov::Normal, t.normal, 3),
                (Aov::Albedo, t.albedo, 3),
                (Aov::Instance, t.instance, 1),
            ] {
                if options.aovs.contains(&aov) {
                    aovs.insert(
                        aov.name(),
                        AovImage {
                            channels,
                            data: texels(&read(handle)?, channels),
                        },
                    );
                }
            }
        }
        let gpu_wait_ms = wait_start.elapsed().as_secs_f64() * 1e3;
        let passes = self
            .executor
            .timings(slot)?
            .into_iter()
            .map(|t| (t.name, t.gpu_ns.map(|n| n * 1e-6), t.cpu_record_ns * 1e-6))
            .collect();
        let (ldr8, ldr16) = if sixteen_bit {
            let texels = ldr_image.rgba_f32_texels();
            let quantized = texels
                .iter()
                .map(|c| c.map(|v| (v.clamp(0.0, 1.0) * 65535.0 + 0.5) as u16));
            (None, Some(quantized.collect()))
        } else {
            (Some(ldr_image.rgba8_texels()), None)
        };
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
                upload_ms,
                scene_reused,
                compile_ms,
                gpu_wait_ms,
            },
            frame_graph,
        })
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
