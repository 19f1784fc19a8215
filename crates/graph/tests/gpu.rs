//! A three-pass graph on lavapipe with validation and synchronization validation on:
//! raster into an HDR transient → compute reads it and writes a storage image → raster
//! samples that into an imported target. Several frames in flight prove that pooled
//! transients and barriers across frames are right.

use ash::vk;
use ashlight_device::testing::with_clean_context;
use ashlight_device::{
    Access, Blend, Context, FrameRing, GraphicsPipelineDesc, Image, ImageDesc, Pipeline,
    PipelineLayout, ShaderStages,
};
use ashlight_graph::{
    Executor, Graph, Handle, Image as ImageResource, ImageInfo, ImportedImage, LoadOp, PassKind,
};
use ashlight_shaders::{builtin, compile_wgsl, convention, ShaderModule};

const SIZE: u32 = 32;

const INVERT: &str = r#"
@group(0) @binding(0) var hdr: texture_2d<f32>;
@group(0) @binding(1) var processed: texture_storage_2d<rgba16float, write>;

@compute @workgroup_size(8, 8)
fn main(@builtin(global_invocation_id) id: vec3<u32>) {
    let size = textureDimensions(hdr);
    if id.x >= size.x || id.y >= size.y {
        return;
    }
    let c = textureLoad(hdr, vec2<i32>(id.xy), 0);
    textureStore(processed, vec2<i32>(id.xy), vec4<f32>(vec3<f32>(1.0) - c.rgb, 1.0));
}
"#;

const BLIT: &str = r#"
@group(0) @binding(0) var source: texture_2d<f32>;

@vertex
fn vs(@builtin(vertex_index) i: u32) -> @builtin(position) vec4<f32> {
    let uv = vec2<f32>(f32((i << 1u) & 2u), f32(i & 2u));
    return vec4<f32>(uv * 2.0 - 1.0, 0.0, 1.0);
}

@fragment
fn fs(@builtin(position) p: vec4<f32>) -> @location(0) vec4<f32> {
    return textureLoad(source, vec2<i32>(p.xy), 0);
}
"#;

#[repr(C)]
#[derive(Clone, Copy, bytemuck::Pod, bytemuck::Zeroable)]
struct Vertex {
    position: [f32; 3],
    color: [f32; 4],
}

struct Pipelines {
    solid_layout: PipelineLayout,
    solid: Pipeline,
    invert_layout: PipelineLayout,
    invert: Pipeline,
    blit_layout: PipelineLayout,
    blit: Pipeline,
}

fn pipelines(ctx: &Context) -> Pipelines {
    let solid_module = &builtin::SOLID;
    let vs = solid_module.entry_point("vs_main").unwrap();
    let (attributes, stride) = vs.interleaved_vertex_layout();
    let bindings = [vk::VertexInputBindingDescription {
        binding: 0,
        stride,
        input_rate: vk::VertexInputRate::VERTEX,
    }];
    let solid_layout = solid_module.pipeline_layout(ctx, false).unwrap();
    let solid = Pipeline::graphics(
        ctx,
        &solid_layout,
        &GraphicsPipelineDesc {
            vertex: vs.stage(),
            fragment: Some(solid_module.entry_point("fs_linear").unwrap().stage()),
            vertex_bindings: &bindings,
            vertex_attributes: &attributes,
            color_attachments: &[(vk::Format::R16G16B16A16_SFLOAT, Blend::Replace)],
            ..Default::default()
        },
    )
    .unwrap();
    let invert_module: ShaderModule = compile_wgsl(INVERT, "invert.wgsl").unwrap();
    let invert_layout = invert_module.pipeline_layout(ctx, true).unwrap();
    let invert = Pipeline::compute(
        ctx,
        &invert_layout,
        "invert",
        invert_module.entry_point("main").unwrap().stage(),
    )
    .unwrap();
    let blit_module = compile_wgsl(BLIT, "blit.wgsl").unwrap();
    let blit_layout = blit_module.pipeline_layout(ctx, true).unwrap();
    let blit = Pipeline::graphics(
        ctx,
        &blit_layout,
        &GraphicsPipelineDesc {
            vertex: blit_module.entry_point("vs").unwrap().stage(),
            fragment: Some(blit_module.entry_point("fs").unwrap().stage()),
            color_attachments: &[(vk::Format::R8G8B8A8_UNORM, Blend::Replace)],
            ..Default::default()
        },
    )
    .unwrap();
    Pipelines {
        solid_layout,
        solid,
        invert_layout,
        invert,
        blit_layout,
        blit,
    }
}

fn image_write(
    binding: u32,
    kind: vk::DescriptorType,
    info: &[vk::DescriptorImageInfo],
) -> vk::WriteDescriptorSet<'_> {
    vk::WriteDescriptorSet::default()
        .dst_binding(binding)
        .descriptor_type(kind)
        .image_info(info)
}

/// What the three-pass test draws with: its pipelines, a triangle and the target image.
struct TriangleScene<'c> {
    ctx: &'c Context,
    pipelines: Pipelines,
    vertex_buffer: ashlight_device::Buffer,
    /// The solid pipeline's push constants: clip-from-world and a colour scale.
    constants: Vec<u8>,
    target: Image,
    push: &'c ash::khr::push_descriptor::Device,
}

impl<'c> TriangleScene<'c> {
    fn new(ctx: &'c Context, colour: [f32; 4]) -> Self {
        let vertices: Vec<Vertex> = [[-0.5, -0.5], [0.5, -0.5], [0.0, 0.5]]
            .iter()
            .map(|[x, y]| Vertex {
                position: [*x, *y, 0.0],
                color: colour,
            })
            .collect();
        let vertex_buffer = ctx
            .create_buffer_with_data(
                "vertices",
                bytemuck::cast_slice(&vertices),
                vk::BufferUsageFlags::VERTEX_BUFFER,
            )
            .unwrap();
        let target = Image::new(
            ctx,
            &ImageDesc::d2(
                "target",
                vk::Format::R8G8B8A8_UNORM,
                SIZE,
                SIZE,
                vk::ImageUsageFlags::COLOR_ATTACHMENT | vk::ImageUsageFlags::TRANSFER_SRC,
            ),
        )
        .unwrap();
        let clip_from_world = convention::orthographic(-1.0, 1.0, -1.0, 1.0, -1.0, 1.0);
        let mut constants = Vec::with_capacity(80);
        constants.extend_from_slice(bytemuck::cast_slice(&clip_from_world.to_cols_array()));
        constants.extend_from_slice(bytemuck::cast_slice(&[1.0f32; 4]));
        Self {
            ctx,
            pipelines: pipelines(ctx),
            vertex_buffer,
            constants,
            target,
            push: ctx.push_descriptor().expect("push descriptors"),
        }
    }

    /// One frame's graph: two culled passes, then raster → invert → blit into the target.
    fn frame_graph(&self, first_frame: bool) -> Graph<'_> {
        let mut g = Graph::new();
        let out = g.import_image(ImportedImage::from_image(
            &self.target,
            if first_frame {
                Access::Nothing
            } else {
                Access::TransferRead
            },
            Access::TransferRead,
        ));
        let transient = |g: &mut Graph<'_>, name, format| {
            g.create_image(ImageInfo::d2(name, format, SIZE, SIZE))
        };
        let hdr = transient(&mut g, "hdr", vk::Format::R16G16B16A16_SFLOAT);
        let processed = transient(&mut g, "processed", vk::Format::R16G16B16A16_SFLOAT);
        // A pass nobody needs: culled, never recorded.
        let unused = transient(&mut g, "unused", vk::Format::R8G8B8A8_UNORM);
        g.add_pass("unused", PassKind::Graphics)
            .color_attachment(unused, LoadOp::Clear([1.0; 4]));
        g.add_pass("unused", PassKind::Graphics)
            .execute(|_| panic!("culled passes never run"));
        let hdr = self.add_raster(&mut g, hdr);
        let processed = self.add_invert(&mut g, hdr, processed);
        self.add_blit(&mut g, processed, out);
        g
    }

    /// Draws the triangle into `hdr`.
    fn add_raster<'s>(
        &'s self,
        g: &mut Graph<'s>,
        hdr: Handle<ImageResource>,
    ) -> Handle<ImageResource> {
        let p = &self.pipelines;
        let mut raster = g.add_pass("raster", PassKind::Graphics);
        let hdr = raster.color_attachment(hdr, LoadOp::Clear([0.0, 0.0, 0.0, 1.0]));
        raster.execute(move |pc| {
            let d = pc.device();
            unsafe {
                d.cmd_bind_pipeline(pc.cmd, vk::PipelineBindPoint::GRAPHICS, p.solid.raw());
                d.cmd_push_constants(
                    pc.cmd,
                    p.solid_layout.raw(),
                    vk::ShaderStageFlags::VERTEX,
                    0,
                    &self.constants,
                );
                d.cmd_bind_vertex_buffers(pc.cmd, 0, &[self.vertex_buffer.raw()], &[0]);
                d.cmd_draw(pc.cmd, 3, 1, 0, 0);
            }
            Ok(())
        });
        hdr
    }

    /// A compute pass writing `1 − hdr` into `processed`.
    fn add_invert<'s>(
        &'s self,
        g: &mut Graph<'s>,
        hdr: Handle<ImageResource>,
        processed: Handle<ImageResource>,
    ) -> Handle<ImageResource> {
        let p = &self.pipelines;
        let mut compute = g.add_pass("invert", PassKind::Compute);
        compute.sampled(hdr, ShaderStages::COMPUTE);
        let processed = compute.storage_write(processed, ShaderStages::COMPUTE);
        compute.execute(move |pc| {
            let src = [image_info(
                pc.image(hdr)?.view,
                vk::ImageLayout::SHADER_READ_ONLY_OPTIMAL,
            )];
            let dst = [image_info(
                pc.image(processed)?.view,
                vk::ImageLayout::GENERAL,
            )];
            let writes = [
                image_write(0, vk::DescriptorType::SAMPLED_IMAGE, &src),
                image_write(1, vk::DescriptorType::STORAGE_IMAGE, &dst),
            ];
            unsafe {
                pc.device().cmd_bind_pipeline(
                    pc.cmd,
                    vk::PipelineBindPoint::COMPUTE,
                    p.invert.raw(),
                );
                self.push.cmd_push_descriptor_set(
                    pc.cmd,
                    vk::PipelineBindPoint::COMPUTE,
                    p.invert_layout.raw(),
                    0,
                    &writes,
                );
                pc.device().cmd_dispatch(pc.cmd, SIZE / 8, SIZE / 8, 1);
            }
            Ok(())
        });
        processed
    }

    /// A full-screen pass copying `processed` into the imported target `out`.
    fn add_blit<'s>(
        &'s self,
        g: &mut Graph<'s>,
        processed: Handle<ImageResource>,
        out: Handle<ImageResource>,
    ) {
        let p = &self.pipelines;
        let mut present = g.add_pass("blit", PassKind::Graphics);
        present.sampled(processed, ShaderStages::FRAGMENT);
        present.color_attachment(out, LoadOp::DontCare);
        present.execute(move |pc| {
            let src = [image_info(
                pc.image(processed)?.view,
                vk::ImageLayout::SHADER_READ_ONLY_OPTIMAL,
            )];
            let writes = [image_write(0, vk::DescriptorType::SAMPLED_IMAGE, &src)];
            unsafe {
                pc.device().cmd_bind_pipeline(
                    pc.cmd,
                    vk::PipelineBindPoint::GRAPHICS,
                    p.blit.raw(),
                );
                self.push.cmd_push_descriptor_set(
                    pc.cmd,
                    vk::PipelineBindPoint::GRAPHICS,
                    p.blit_layout.raw(),
                    0,
                    &writes,
                );
                pc.device().cmd_draw(pc.cmd, 3, 1, 0, 0);
            }
            Ok(())
        });
    }

    /// The target holds `1 − colour` inside the triangle and white outside.
    fn check_pixels(&self) {
        let image = self
            .ctx
            .read_image(&self.target, Access::TransferRead, 0, 0)
            .unwrap();
        // Inside the triangle: 1 − (0.25, 0.5, 0.75).
        for (x, y) in [(16, 17), (12, 21), (20, 21), (16, 10)] {
            assert_eq!(
                image.rgba8(x, y),
                [191, 128, 64, 255],
                "inside at ({x}, {y})"
            );
        }
        // Outside: 1 − black.
        for (x, y) in [(0, 0), (31, 31), (0, 31), (31, 0)] {
            assert_eq!(
                image.rgba8(x, y),
                [255, 255, 255, 255],
                "outside at ({x}, {y})"
            );
        }
    }
}

fn image_info(view: vk::ImageView, layout: vk::ImageLayout) -> vk::DescriptorImageInfo {
    vk::DescriptorImageInfo {
        sampler: vk::Sampler::null(),
        image_view: view,
        image_layout: layout,
    }
}

#[test]
fn three_passes_over_several_frames_in_flight_give_the_expected_pixels() {
    with_clean_context(|ctx| {
        let scene = TriangleScene::new(ctx, [0.25, 0.5, 0.75, 1.0]);
        let mut ring = FrameRing::new(ctx, 2).unwrap();
        let mut executor = Executor::new(ctx, 2);
        let mut allocations_after_first = 0;
        const FRAMES: usize = 5;
        for frame in 0..FRAMES {
            let slot = ring.slot();
            let cmd = ring.begin().unwrap();
            let compiled = scene.frame_graph(frame == 0).compile().unwrap();
            assert_eq!(compiled.plan().order(), ["raster", "invert", "blit"]);
            assert_eq!(compiled.plan().culled, ["unused", "unused"]);
            executor.execute(compiled, cmd, slot).unwrap();
            ring.end(&[], &[]).unwrap();
            if frame == 0 {
                allocations_after_first = executor.pool_stats().allocations;
                assert_eq!(allocations_after_first, 2, "hdr and processed");
            }
            if frame >= 2 {
                // The frame two back used this ring slot; it is done now that begin() waited.
                let timings = executor.timings((slot + 1) % 2).unwrap();
                assert_eq!(timings.len(), 3);
            }
        }
        ring.wait_all().unwrap();
        // Frames reuse pooled transients: no allocation after the first frame's (two frames
        // in flight may need a second set).
        assert!(executor.pool_stats().allocations <= 2 * allocations_after_first);
        let timings = executor.timings((FRAMES - 1) % 2).unwrap();
        let names: Vec<&str> = timings.iter().map(|t| t.name.as_str()).collect();
        assert_eq!(names, ["raster", "invert", "blit"]);
        for t in &timings {
            assert!(t.gpu_ns.is_some_and(|ns| ns >= 0.0), "{t:?}");
            assert!(t.cpu_record_ns > 0.0);
        }
        scene.check_pixels();
    });
}

#[test]
fn identical_transients_alive_at_once_get_distinct_images_every_frame() {
    with_clean_context(|ctx| {
        let mut ring = FrameRing::new(ctx, 1).unwrap();
        let mut executor = Executor::new(ctx, 1);
        for frame in 0..3 {
            let cmd = ring.begin().unwrap();
            let mut g = Graph::new();
            let info = |n: &str| ImageInfo::d2(n, vk::Format::R8G8B8A8_UNORM, 8, 8);
            let a = g.create_image(info("a"));
            let b = g.create_image(info("b"));
            let mut p = g.add_pass("clear both", PassKind::Graphics);
            let a = p.color_attachment(a, LoadOp::Clear([1.0, 0.0, 0.0, 1.0]));
            let b = p.color_attachment(b, LoadOp::Clear([0.0, 0.0, 1.0, 1.0]));
            g.export(a, Access::TransferRead);
            g.export(b, Access::TransferRead);
            let out = executor.execute(g.compile().unwrap(), cmd, 0).unwrap();
            ring.end(&[], &[]).unwrap();
            ring.wait_all().unwrap();
            let (ia, ib) = (out.image(a).unwrap(), out.image(b).unwrap());
            assert_ne!(
                ia.raw(),
                ib.raw(),
                "frame {frame}: two live transients share an image"
            );
            assert_eq!(
                ctx.read_image(&ia, Access::TransferRead, 0, 0)
                    .unwrap()
                    .rgba8(3, 3),
                [255, 0, 0, 255]
            );
            assert_eq!(
                ctx.read_image(&ib, Access::TransferRead, 0, 0)
                    .unwrap()
                    .rgba8(3, 3),
                [0, 0, 255, 255]
            );
        }
        assert_eq!(executor.pool_stats().allocations, 2);
    });
}

#[test]
fn a_pass_confined_to_a_render_area_clears_only_there() {
    with_clean_context(|ctx| {
        let mut ring = FrameRing::new(ctx, 1).unwrap();
        let mut executor = Executor::new(ctx, 1);
        let cmd = ring.begin().unwrap();
        let mut g = Graph::new();
        let image = g.create_image(ImageInfo::d2("target", vk::Format::R8G8B8A8_UNORM, 8, 8));
        let mut p = g.add_pass("blue in the area", PassKind::Graphics);
        let image = p.color_attachment(image, LoadOp::Clear([0.0, 0.0, 1.0, 1.0]));
        p.render_area(vk::Rect2D {
            offset: vk::Offset2D { x: 2, y: 3 },
            extent: vk::Extent2D {
                width: 4,
                height: 2,
            },
        });
        g.export(image, Access::TransferRead);
        let out = executor.execute(g.compile().unwrap(), cmd, 0).unwrap();
        ring.end(&[], &[]).unwrap();
        ring.wait_all().unwrap();
        let texels = ctx
            .read_image(&out.image(image).unwrap(), Access::TransferRead, 0, 0)
            .unwrap();
        let blue = [0, 0, 255, 255];
        for y in 0..8 {
            for x in 0..8 {
                // Outside the area the (fresh) image's contents are undefined: whatever they
                // are, the clear's colour there would mean the area was ignored.
                let inside = (2..6).contains(&x) && (3..5).contains(&y);
                assert_eq!(texels.rgba8(x, y) == blue, inside, "texel ({x}, {y})");
            }
        }
    });
}
