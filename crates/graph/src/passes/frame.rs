//! One lit frame as explicit graph passes: shadow maps (2D layers for directional and spot
//! lights, cube faces for point lights), forward lighting with planar projected shadows and
//! optional MSAA resolve, and the tone-map compute pass.

use super::gpu_types::{GpuFrame, GpuLight, MAX_LIGHTS};
use super::lights::{
    directional_shadow, planar_shadow_allowed, planar_shadow_matrix, point_shadow, spot_shadow,
    LightDesc, LightKind,
};
use super::pipelines::{
    LightingPipelines, PipelineKind, DEPTH_FORMAT, HDR_FORMAT, LDR_FORMAT, SHADOW_FORMAT,
};
use super::scene::GpuScene;
use super::settings::LightingSettings;
use crate::error::GraphError;
use crate::executor::PassContext;
use crate::graph::{Graph, LoadOp, PassKind};
use crate::handle::{Handle, Image};
use crate::resource::ImageInfo;
use ash::vk;
use ashlight_device::{
    Buffer, BufferDesc, Context, ImageKind, MemoryLocation, Sampler, SamplerDesc, ShaderStages,
};
use glam::{Mat4, Vec3, Vec4};

/// The camera of a frame, in ashlight's Vulkan convention.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Camera {
    /// World → view (LookAt).
    pub view_from_world: Mat4,
    /// View → clip (`P_vk`).
    pub clip_from_view: Mat4,
}

impl Camera {
    /// A perspective camera at `eye` looking at `target`.
    pub fn perspective(
        eye: Vec3,
        target: Vec3,
        up: Vec3,
        fov_y: f32,
        aspect: f32,
        near: f32,
        far: f32,
    ) -> Self {
        Self {
            view_from_world: ashlight_shaders::convention::look_at(eye, target, up),
            clip_from_view: ashlight_shaders::convention::perspective(fov_y, aspect, near, far),
        }
    }

    /// An orthographic camera at `eye` looking at `target`, seeing `[l, r] × [b, t]`.
    #[allow(clippy::too_many_arguments)]
    pub fn orthographic(
        eye: Vec3,
        target: Vec3,
        up: Vec3,
        l: f32,
        r: f32,
        b: f32,
        t: f32,
        near: f32,
        far: f32,
    ) -> Self {
        Self {
            view_from_world: ashlight_shaders::convention::look_at(eye, target, up),
            clip_from_view: ashlight_shaders::convention::orthographic(l, r, b, t, near, far),
        }
    }
}

/// What a frame's passes produce.
#[derive(Clone, Copy, Debug)]
pub struct FrameTargets {
    /// Linear HDR radiance (resolved when multisampled): what EXR output reads.
    pub hdr: Handle<Image>,
    /// Tone-mapped, sRGB-encoded 8-bit colour.
    pub ldr: Handle<Image>,
}

/// A shadow map a light renders, prepared on the CPU.
#[derive(Clone, Debug)]
struct ShadowJob {
    name: String,
    /// Layers of the 2D array, or cube faces (layer = 6·cube + face).
    layers: Vec<(u32, Mat4)>,
    cube: bool,
}

/// Everything `prepare_frame` worked out for `add_passes`.
pub struct PreparedFrame {
    slot: usize,
    extent: vk::Extent2D,
    settings: LightingSettings,
    shadow_jobs: Vec<ShadowJob>,
    layers_2d: u32,
    cubes: u32,
    /// (light homogeneous vector, light index) of planar-shadow lights.
    planar_lights: Vec<Vec4>,
}

/// The lighting renderer: pipelines, the shadow sampler, and one frame-uniform buffer per
/// frame in flight.
pub struct LightingRenderer {
    ctx: Context,
    pipelines: LightingPipelines,
    shadow_sampler: Sampler,
    uniforms: Vec<Buffer>,
}

fn sample_count(settings: &LightingSettings) -> u32 {
    if settings.msaa >= 4 {
        4
    } else {
        1
    }
}

impl LightingRenderer {
    /// A renderer for a ring of `frames_in_flight` frames.
    pub fn new(ctx: &Context, frames_in_flight: usize) -> Result<Self, GraphError> {
        let pipelines = LightingPipelines::new(ctx)?;
        let shadow_sampler = Sampler::new(
            ctx,
            &SamplerDesc {
                mag_filter: vk::Filter::NEAREST,
                min_filter: vk::Filter::NEAREST,
                mipmap_mode: vk::SamplerMipmapMode::NEAREST,
                address_mode: [vk::SamplerAddressMode::CLAMP_TO_BORDER; 3],
                max_anisotropy: None,
                compare: Some(vk::CompareOp::LESS_OR_EQUAL),
                border_color: vk::BorderColor::FLOAT_OPAQUE_WHITE,
            },
        )?;
        let uniforms = (0..frames_in_flight.max(1))
            .map(|i| {
                Buffer::new(
                    ctx,
                    &BufferDesc {
                        name: &format!("frame uniforms {i}"),
                        size: std::mem::size_of::<GpuFrame>() as u64,
                        usage: vk::BufferUsageFlags::UNIFORM_BUFFER,
                        location: MemoryLocation::CpuToGpu,
                    },
                )
            })
            .collect::<Result<_, _>>()?;
        Ok(Self {
            ctx: ctx.clone(),
            pipelines,
            shadow_sampler,
            uniforms,
        })
    }

    /// Works out the frame on the CPU (lights in view space, shadow cameras), writes frame
    /// slot `slot`'s uniforms (its previous frame must have finished) and creates the
    /// pipelines the settings need.
    pub fn prepare_frame(
        &mut self,
        slot: usize,
        extent: vk::Extent2D,
        scene: &GpuScene,
        camera: &Camera,
        lights: &[LightDesc],
        settings: &LightingSettings,
    ) -> Result<PreparedFrame, GraphError> {
        if lights.len() > MAX_LIGHTS {
            return Err(GraphError::InvalidResource {
                resource: "lights".into(),
                detail: format!(
                    "{} lights; at most {MAX_LIGHTS} are supported",
                    lights.len()
                ),
            });
        }
        let samples = sample_count(settings);
        self.pipelines.prepare(
            PipelineKind::Forward {
                mode: settings.mode,
                wireframe: settings.wireframe,
            },
            samples,
        )?;
        let view = camera.view_from_world;
        let world_from_view = view.inverse();
        let shadows = &settings.shadows;
        let mut gpu_lights = [GpuLight::zeroed_light(); MAX_LIGHTS];
        let mut jobs = Vec::new();
        let (mut layers_2d, mut cubes) = (0u32, 0u32);
        let mut planar_lights = Vec::new();
        for (i, light) in lights.iter().enumerate() {
            let mut g = light.to_gpu(&view);
            if light.casts_shadows && shadows.techniques.maps {
                let size = shadows.map_size;
                let (camera, layers, cube) = match light.kind {
                    LightKind::Directional { direction } => {
                        let c = directional_shadow(direction, &scene.bounds, size);
                        (c, vec![(layers_2d, c.clip_from_world)], false)
                    }
                    LightKind::Spot {
                        position,
                        axis,
                        cutoff,
                        ..
                    } => {
                        let c = spot_shadow(position, axis, cutoff, &scene.bounds, size);
                        (c, vec![(layers_2d, c.clip_from_world)], false)
                    }
                    LightKind::Point { position } => {
                        let (faces, c) = point_shadow(position, &scene.bounds, size);
                        let layers = faces
                            .iter()
                            .enumerate()
                            .map(|(f, m)| (6 * cubes + f as u32, *m))
                            .collect();
                        (c, layers, true)
                    }
                };
                let index = if cube { cubes } else { layers_2d };
                g.attenuation[3] = if cube { 2.0 } else { 1.0 };
                g.shadow = [index as f32, camera.near, camera.far, camera.texel];
                g.shadow_from_view = (camera.clip_from_world * world_from_view).to_cols_array_2d();
                if cube {
                    cubes += 1;
                } else {
                    layers_2d += 1;
                }
                jobs.push(ShadowJob {
                    name: format!("shadow map {i}"),
                    layers,
                    cube,
                });
            }
            if light.casts_shadows && shadows.techniques.planar && planar_lights.len() < 7 {
                planar_lights.push(light.homogeneous());
            }
            gpu_lights[i] = g;
        }
        if !jobs.is_empty() {
            self.pipelines.prepare(PipelineKind::ShadowDepth, 1)?;
        }
        if !planar_lights.is_empty() {
            self.pipelines.prepare(PipelineKind::Planar, samples)?;
        }
        let frame = GpuFrame {
            view_from_world: view.to_cols_array_2d(),
            clip_from_view: camera.clip_from_view.to_cols_array_2d(),
            world_from_view: world_from_view.to_cols_array_2d(),
            global_ambient: settings.global_ambient.extend(0.0).to_array(),
            settings: [
                settings.model_id(),
                settings.flags(),
                lights.len() as u32,
                shadows.pcf_radius,
            ],
            shadow_params: [
                shadows.map_size as f32,
                shadows.map_size as f32,
                shadows.receiver_bias,
                shadows.normal_offset,
            ],
            lights: gpu_lights,
        };
        let slot = slot % self.uniforms.len();
        self.uniforms[slot].write(0, bytemuck::bytes_of(&frame))?;
        Ok(PreparedFrame {
            slot,
            extent,
            settings: *settings,
            shadow_jobs: jobs,
            layers_2d,
            cubes,
            planar_lights,
        })
    }

    /// Adds the frame's passes to `graph`; returns the HDR and tone-mapped images.
    pub fn add_passes<'a>(
        &'a self,
        graph: &mut Graph<'a>,
        frame: &PreparedFrame,
        scene: &'a GpuScene,
    ) -> Result<FrameTargets, GraphError> {
        let settings = frame.settings;
        let samples = sample_count(&settings);
        let size = settings.shadows.map_size;
        let map_size = |used: u32| if used > 0 { size } else { 1 };
        let mut maps = graph.create_image(ImageInfo {
            array_layers: frame.layers_2d.max(1),
            kind: ImageKind::D2Array,
            ..ImageInfo::d2(
                "shadow maps",
                SHADOW_FORMAT,
                map_size(frame.layers_2d),
                map_size(frame.layers_2d),
            )
        });
        let mut cubes = graph.create_image(ImageInfo {
            array_layers: 6 * frame.cubes.max(1),
            kind: ImageKind::CubeArray,
            ..ImageInfo::d2(
                "shadow cubes",
                SHADOW_FORMAT,
                map_size(frame.cubes),
                map_size(frame.cubes),
            )
        });
        let bias = (settings.shadows.bias_constant, settings.shadows.bias_slope);
        for job in &frame.shadow_jobs {
            for (layer, clip_from_world) in &job.layers {
                let target = if job.cube { &mut cubes } else { &mut maps };
                let mut pass =
                    graph.add_pass(&format!("{} layer {layer}", job.name), PassKind::Graphics);
                *target = pass.depth_attachment_layer(*target, *layer, LoadOp::Clear((1.0, 0)));
                let clip_from_world = *clip_from_world;
                pass.execute(move |pc| self.record_shadow(pc, scene, clip_from_world, bias));
            }
        }
        // Images no light rendered into still get defined contents (depth 1: lit).
        for (used, target, name) in [
            (frame.layers_2d, &mut maps, "clear shadow maps"),
            (frame.cubes, &mut cubes, "clear shadow cubes"),
        ] {
            if used == 0 {
                let mut pass = graph.add_pass(name, PassKind::Compute);
                let h = pass.transfer_dst(*target);
                pass.execute(move |pc| {
                    let image = pc.image(h)?;
                    let range = vk::ImageSubresourceRange {
                        aspect_mask: vk::ImageAspectFlags::DEPTH,
                        base_mip_level: 0,
                        level_count: 1,
                        base_array_layer: 0,
                        layer_count: vk::REMAINING_ARRAY_LAYERS,
                    };
                    // SAFETY: the image is in TRANSFER_DST_OPTIMAL (the pass declared it).
                    unsafe {
                        pc.device().cmd_clear_depth_stencil_image(
                            pc.cmd,
                            image.image,
                            vk::ImageLayout::TRANSFER_DST_OPTIMAL,
                            &vk::ClearDepthStencilValue {
                                depth: 1.0,
                                stencil: 0,
                            },
                            &[range],
                        )
                    };
                    Ok(())
                });
                *target = h;
            }
        }

        let (w, h) = (frame.extent.width, frame.extent.height);
        let colour =
            graph.create_image(ImageInfo::d2("hdr", HDR_FORMAT, w, h).with_samples(samples));
        let depth =
            graph.create_image(ImageInfo::d2("depth", DEPTH_FORMAT, w, h).with_samples(samples));
        let resolved = (samples > 1)
            .then(|| graph.create_image(ImageInfo::d2("hdr resolved", HDR_FORMAT, w, h)));
        let mut pass = graph.add_pass("lighting", PassKind::Graphics);
        pass.depth_sampled(maps, ShaderStages::GRAPHICS);
        pass.depth_sampled(cubes, ShaderStages::GRAPHICS);
        let mut hdr = pass.color_attachment(colour, LoadOp::Clear(settings.background));
        pass.depth_attachment(depth, LoadOp::Clear((1.0, 0)));
        if let Some(r) = resolved {
            hdr = pass.resolve_attachment(colour, r);
        }
        let prepared = frame.slot;
        let planar = frame.planar_lights.clone();
        pass.execute(move |pc| {
            self.record_lighting(pc, scene, prepared, maps, cubes, &settings, &planar)
        });

        let ldr = self.add_tonemap(graph, hdr, w, h, settings.tonemap, settings.exposure_ev);
        Ok(FrameTargets { hdr, ldr })
    }

    /// Adds the tone-map compute pass: `hdr` (`w`×`h`, linear) scaled by 2^`exposure_ev`,
    /// mapped by `operator`, sRGB-encoded into a new 8-bit image.
    pub fn add_tonemap<'a>(
        &'a self,
        graph: &mut Graph<'a>,
        hdr: Handle<Image>,
        w: u32,
        h: u32,
        operator: super::settings::Tonemap,
        exposure_ev: f32,
    ) -> Handle<Image> {
        let ldr = graph.create_image(ImageInfo::d2("ldr", LDR_FORMAT, w, h));
        let mut pass = graph.add_pass("tonemap", PassKind::Compute);
        pass.sampled(hdr, ShaderStages::COMPUTE);
        let ldr = pass.storage_write(ldr, ShaderStages::COMPUTE);
        let push = [operator.id(), exposure_ev.exp2().to_bits()];
        pass.execute(move |pc| self.record_tonemap(pc, hdr, ldr, push));
        ldr
    }

    fn bind_scene(
        &self,
        pc: &PassContext<'_>,
        scene: &GpuScene,
        bind_point: vk::PipelineBindPoint,
        slot: usize,
        shadow_views: Option<(vk::ImageView, vk::ImageView)>,
    ) -> Result<(), GraphError> {
        let push = self
            .ctx
            .push_descriptor()
            .ok_or_else(|| GraphError::InvalidResource {
                resource: "device".into(),
                detail: "VK_KHR_push_descriptor is required by the lighting passes".into(),
            })?;
        let frame = [vk::DescriptorBufferInfo {
            buffer: self.uniforms[slot].raw(),
            offset: 0,
            range: vk::WHOLE_SIZE,
        }];
        let materials = [vk::DescriptorBufferInfo {
            buffer: scene.material_buffer.raw(),
            offset: 0,
            range: vk::WHOLE_SIZE,
        }];
        let draws = [vk::DescriptorBufferInfo {
            buffer: scene.draw_buffer.raw(),
            offset: 0,
            range: vk::WHOLE_SIZE,
        }];
        let mut writes = vec![
            vk::WriteDescriptorSet::default()
                .dst_binding(0)
                .descriptor_type(vk::DescriptorType::UNIFORM_BUFFER)
                .buffer_info(&frame),
            vk::WriteDescriptorSet::default()
                .dst_binding(1)
                .descriptor_type(vk::DescriptorType::STORAGE_BUFFER)
                .buffer_info(&materials),
            vk::WriteDescriptorSet::default()
                .dst_binding(2)
                .descriptor_type(vk::DescriptorType::STORAGE_BUFFER)
                .buffer_info(&draws),
        ];
        let layout = vk::ImageLayout::DEPTH_STENCIL_READ_ONLY_OPTIMAL;
        let (maps, cubes, sampler);
        if let Some((m, c)) = shadow_views {
            maps = [vk::DescriptorImageInfo {
                sampler: vk::Sampler::null(),
                image_view: m,
                image_layout: layout,
            }];
            cubes = [vk::DescriptorImageInfo {
                sampler: vk::Sampler::null(),
                image_view: c,
                image_layout: layout,
            }];
            sampler = [vk::DescriptorImageInfo {
                sampler: self.shadow_sampler.raw(),
                image_view: vk::ImageView::null(),
                image_layout: vk::ImageLayout::UNDEFINED,
            }];
            writes.push(
                vk::WriteDescriptorSet::default()
                    .dst_binding(3)
                    .descriptor_type(vk::DescriptorType::SAMPLED_IMAGE)
                    .image_info(&maps),
            );
            writes.push(
                vk::WriteDescriptorSet::default()
                    .dst_binding(4)
                    .descriptor_type(vk::DescriptorType::SAMPLED_IMAGE)
                    .image_info(&cubes),
            );
            writes.push(
                vk::WriteDescriptorSet::default()
                    .dst_binding(5)
                    .descriptor_type(vk::DescriptorType::SAMPLER)
                    .image_info(&sampler),
            );
        }
        let d = pc.device();
        // SAFETY: recording inside the pass; every buffer and view is alive until the frame
        // finishes (scene and renderer outlive the graph, transients the frame).
        unsafe {
            push.cmd_push_descriptor_set(
                pc.cmd,
                bind_point,
                self.pipelines.scene_layout.raw(),
                0,
                &writes,
            );
            d.cmd_bind_vertex_buffers(pc.cmd, 0, &[scene.vertices.raw()], &[0]);
            d.cmd_bind_index_buffer(pc.cmd, scene.indices.raw(), 0, vk::IndexType::UINT32);
        }
        Ok(())
    }

    fn push_constants(&self, pc: &PassContext<'_>, bytes: &[u8]) {
        // SAFETY: the range lies within the layout's push-constant range (checked by the
        // validation layer in tests).
        unsafe {
            pc.device().cmd_push_constants(
                pc.cmd,
                self.pipelines.scene_layout.raw(),
                vk::ShaderStageFlags::VERTEX | vk::ShaderStageFlags::FRAGMENT,
                0,
                bytes,
            )
        };
    }

    fn record_shadow(
        &self,
        pc: &mut PassContext<'_>,
        scene: &GpuScene,
        clip_from_world: Mat4,
        bias: (f32, f32),
    ) -> Result<(), GraphError> {
        let pipeline = self.pipelines.get(PipelineKind::ShadowDepth, 1)?;
        let d = pc.device();
        unsafe {
            d.cmd_bind_pipeline(pc.cmd, vk::PipelineBindPoint::GRAPHICS, pipeline.raw());
            d.cmd_set_depth_bias(pc.cmd, bias.0, 0.0, bias.1);
        }
        self.bind_scene(pc, scene, vk::PipelineBindPoint::GRAPHICS, 0, None)?;
        let mut push = [0u8; 80];
        push[..64].copy_from_slice(bytemuck::cast_slice(&clip_from_world.to_cols_array()));
        for (i, draw) in scene
            .draws
            .iter()
            .enumerate()
            .filter(|(_, d)| d.casts_shadows)
        {
            push[64..68].copy_from_slice(&(i as u32).to_le_bytes());
            self.push_constants(pc, &push);
            unsafe {
                pc.device().cmd_draw_indexed(
                    pc.cmd,
                    draw.index_count,
                    1,
                    draw.first_index,
                    draw.vertex_offset,
                    0,
                )
            };
        }
        Ok(())
    }

    #[allow(clippy::too_many_arguments)]
    fn record_lighting(
        &self,
        pc: &mut PassContext<'_>,
        scene: &GpuScene,
        slot: usize,
        maps: Handle<Image>,
        cubes: Handle<Image>,
        settings: &LightingSettings,
        planar: &[Vec4],
    ) -> Result<(), GraphError> {
        let samples = sample_count(settings);
        let pipeline = self.pipelines.get(
            PipelineKind::Forward {
                mode: settings.mode,
                wireframe: settings.wireframe,
            },
            samples,
        )?;
        let views = (pc.image(maps)?.view, pc.image(cubes)?.view);
        let d = pc.device();
        unsafe { d.cmd_bind_pipeline(pc.cmd, vk::PipelineBindPoint::GRAPHICS, pipeline.raw()) };
        self.bind_scene(
            pc,
            scene,
            vk::PipelineBindPoint::GRAPHICS,
            slot,
            Some(views),
        )?;
        let faces = vk::StencilFaceFlags::FRONT_AND_BACK;
        for (i, draw) in scene.draws.iter().enumerate() {
            let receiver = !planar.is_empty() && draw.planar_receiver.is_some();
            // SAFETY: recording inside the lighting pass with its pipeline bound; all of these
            // states are declared dynamic in it.
            unsafe {
                d.cmd_set_cull_mode(
                    pc.cmd,
                    if draw.double_sided {
                        vk::CullModeFlags::NONE
                    } else {
                        vk::CullModeFlags::BACK
                    },
                );
                d.cmd_set_front_face(
                    pc.cmd,
                    if draw.mirrored {
                        vk::FrontFace::CLOCKWISE
                    } else {
                        vk::FrontFace::COUNTER_CLOCKWISE
                    },
                );
                // Receivers of planar shadows: pushed back (S2.1 step 1) and marked with
                // stencil bit 0x80.
                d.cmd_set_depth_bias_enable(pc.cmd, receiver);
                d.cmd_set_depth_bias(pc.cmd, 1.0, 0.0, 1.0);
                d.cmd_set_stencil_test_enable(pc.cmd, receiver);
                d.cmd_set_stencil_op(
                    pc.cmd,
                    faces,
                    vk::StencilOp::KEEP,
                    vk::StencilOp::REPLACE,
                    vk::StencilOp::KEEP,
                    vk::CompareOp::ALWAYS,
                );
                d.cmd_set_stencil_compare_mask(pc.cmd, faces, 0xff);
                d.cmd_set_stencil_write_mask(pc.cmd, faces, 0xff);
                d.cmd_set_stencil_reference(pc.cmd, faces, 0x80);
            }
            self.push_constants(pc, &(i as u32).to_le_bytes());
            unsafe {
                d.cmd_draw_indexed(
                    pc.cmd,
                    draw.index_count,
                    1,
                    draw.first_index,
                    draw.vertex_offset,
                    0,
                )
            };
        }
        if !planar.is_empty() {
            self.record_planar(pc, scene, settings, planar)?;
        }
        Ok(())
    }

    /// Planar projected shadows (S2.1 step 2): each light's casters drawn through S onto
    /// each receiver plane. Light k owns stencil bit 1<<k: a pixel is darkened at most once
    /// per light, and only on receiver pixels (bit 0x80).
    fn record_planar(
        &self,
        pc: &mut PassContext<'_>,
        scene: &GpuScene,
        settings: &LightingSettings,
        planar: &[Vec4],
    ) -> Result<(), GraphError> {
        let pipeline = self
            .pipelines
            .get(PipelineKind::Planar, sample_count(settings))?;
        let d = pc.device();
        let faces = vk::StencilFaceFlags::FRONT_AND_BACK;
        unsafe {
            d.cmd_bind_pipeline(pc.cmd, vk::PipelineBindPoint::GRAPHICS, pipeline.raw());
            d.cmd_set_cull_mode(pc.cmd, vk::CullModeFlags::NONE);
            d.cmd_set_front_face(pc.cmd, vk::FrontFace::COUNTER_CLOCKWISE);
            d.cmd_set_depth_bias_enable(pc.cmd, false);
            d.cmd_set_stencil_test_enable(pc.cmd, true);
            d.cmd_set_stencil_op(
                pc.cmd,
                faces,
                vk::StencilOp::KEEP,
                vk::StencilOp::INVERT,
                vk::StencilOp::KEEP,
                vk::CompareOp::EQUAL,
            );
            d.cmd_set_stencil_reference(pc.cmd, faces, 0x80);
        }
        let opacity = settings.shadows.planar_opacity.clamp(0.0, 1.0);
        let mut planes: Vec<Vec4> = scene
            .draws
            .iter()
            .filter_map(|d| d.planar_receiver)
            .collect();
        planes.dedup();
        for (k, light) in planar.iter().enumerate() {
            let bit = 1u32 << k;
            unsafe {
                d.cmd_set_stencil_compare_mask(pc.cmd, faces, 0x80 | bit);
                d.cmd_set_stencil_write_mask(pc.cmd, faces, bit);
            }
            for plane in &planes {
                let Some(s) = planar_shadow_matrix(*plane, *light) else {
                    continue;
                };
                let mut push = [0u8; 84];
                push[..64].copy_from_slice(bytemuck::cast_slice(&s.to_cols_array()));
                push[64..80].copy_from_slice(bytemuck::cast_slice(&[0.0f32, 0.0, 0.0, opacity]));
                for (i, draw) in scene.draws.iter().enumerate() {
                    if !draw.casts_shadows
                        || draw.planar_receiver == Some(*plane)
                        || !planar_shadow_allowed(*plane, *light, &draw.bounds)
                    {
                        continue;
                    }
                    push[80..84].copy_from_slice(&(i as u32).to_le_bytes());
                    self.push_constants(pc, &push);
                    unsafe {
                        d.cmd_draw_indexed(
                            pc.cmd,
                            draw.index_count,
                            1,
                            draw.first_index,
                            draw.vertex_offset,
                            0,
                        )
                    };
                }
            }
        }
        Ok(())
    }

    fn record_tonemap(
        &self,
        pc: &mut PassContext<'_>,
        hdr: Handle<Image>,
        ldr: Handle<Image>,
        push: [u32; 2],
    ) -> Result<(), GraphError> {
        let source = pc.image(hdr)?;
        let target = pc.image(ldr)?;
        let push_fns = self
            .ctx
            .push_descriptor()
            .ok_or_else(|| GraphError::InvalidResource {
                resource: "device".into(),
                detail: "VK_KHR_push_descriptor is required by the tone-map pass".into(),
            })?;
        let src = [vk::DescriptorImageInfo {
            sampler: vk::Sampler::null(),
            image_view: source.view,
            image_layout: vk::ImageLayout::SHADER_READ_ONLY_OPTIMAL,
        }];
        let dst = [vk::DescriptorImageInfo {
            sampler: vk::Sampler::null(),
            image_view: target.view,
            image_layout: vk::ImageLayout::GENERAL,
        }];
        let writes = [
            vk::WriteDescriptorSet::default()
                .dst_binding(0)
                .descriptor_type(vk::DescriptorType::SAMPLED_IMAGE)
                .image_info(&src),
            vk::WriteDescriptorSet::default()
                .dst_binding(1)
                .descriptor_type(vk::DescriptorType::STORAGE_IMAGE)
                .image_info(&dst),
        ];
        let d = pc.device();
        // SAFETY: recording inside the tone-map pass; the images are in the layouts the
        // pass declared.
        unsafe {
            d.cmd_bind_pipeline(
                pc.cmd,
                vk::PipelineBindPoint::COMPUTE,
                self.pipelines.tonemap.raw(),
            );
            push_fns.cmd_push_descriptor_set(
                pc.cmd,
                vk::PipelineBindPoint::COMPUTE,
                self.pipelines.tonemap_layout.raw(),
                0,
                &writes,
            );
            d.cmd_push_constants(
                pc.cmd,
                self.pipelines.tonemap_layout.raw(),
                vk::ShaderStageFlags::COMPUTE,
                0,
                bytemuck::cast_slice(&push),
            );
            d.cmd_dispatch(
                pc.cmd,
                target.extent.width.div_ceil(8),
                target.extent.height.div_ceil(8),
                1,
            );
        }
        Ok(())
    }
}

impl GpuLight {
    fn zeroed_light() -> Self {
        bytemuck::Zeroable::zeroed()
    }
}
