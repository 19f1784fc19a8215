//! WGSL pipelines on the GPU (lavapipe), validation on, zero validation messages.

use ashlight_device::testing::with_clean_context;
use ashlight_device::{
    vk, Access, Blend, Buffer, BufferDesc, Context, GraphicsPipelineDesc, Image, ImageDesc,
    MemoryLocation, Pipeline, ReadbackImage,
};
use ashlight_shaders::{builtin, compile_wgsl, convention};
use glam::{Mat4, Vec3};

#[repr(C)]
#[derive(Clone, Copy, bytemuck::Pod, bytemuck::Zeroable)]
struct Vertex {
    position: [f32; 3],
    color: [f32; 4],
}

#[repr(C)]
#[derive(Clone, Copy, bytemuck::Pod, bytemuck::Zeroable)]
struct SolidConstants {
    clip_from_world: [[f32; 4]; 4],
    tint: [f32; 4],
}

const SIZE: u32 = 64;
const CLEAR: [f32; 4] = [0.0, 0.0, 0.0, 1.0];

/// Draws `vertices` with the built-in solid shader into an RGBA8 target through dynamic
/// rendering, and reads the target back.
fn draw(ctx: &Context, vertices: &[Vertex], clip_from_world: Mat4) -> ReadbackImage {
    let module = &builtin::SOLID;
    let vs = module.entry_point("vs_main").unwrap();
    let fs = module.entry_point("fs_linear").unwrap();
    let layout = module.pipeline_layout(ctx, false).unwrap();
    let (attributes, stride) = vs.interleaved_vertex_layout();
    assert_eq!(stride as usize, std::mem::size_of::<Vertex>());
    let bindings = [vk::VertexInputBindingDescription {
        binding: 0,
        stride,
        input_rate: vk::VertexInputRate::VERTEX,
    }];
    let format = vk::Format::R8G8B8A8_UNORM;
    let pipeline = Pipeline::graphics(
        ctx,
        &layout,
        &GraphicsPipelineDesc {
            name: "solid",
            vertex: vs.stage(),
            fragment: Some(fs.stage()),
            vertex_bindings: &bindings,
            vertex_attributes: &attributes,
            cull_mode: vk::CullModeFlags::BACK,
            color_attachments: &[(format, Blend::Replace)],
            ..Default::default()
        },
    )
    .unwrap();
    let vertex_buffer = ctx
        .create_buffer_with_data(
            "triangle vertices",
            bytemuck::cast_slice(vertices),
            vk::BufferUsageFlags::VERTEX_BUFFER,
        )
        .unwrap();
    let target = Image::new(
        ctx,
        &ImageDesc::d2(
            "target",
            format,
            SIZE,
            SIZE,
            vk::ImageUsageFlags::COLOR_ATTACHMENT | vk::ImageUsageFlags::TRANSFER_SRC,
        ),
    )
    .unwrap();
    let constants = SolidConstants {
        clip_from_world: clip_from_world.to_cols_array_2d(),
        tint: [1.0; 4],
    };
    ctx.submit_and_wait(|cmd| {
        ctx.cmd_image_transition(cmd, &target, Access::Nothing, Access::ColorAttachmentWrite);
        let attachment = [vk::RenderingAttachmentInfo::default()
            .image_view(target.view())
            .image_layout(vk::ImageLayout::COLOR_ATTACHMENT_OPTIMAL)
            .load_op(vk::AttachmentLoadOp::CLEAR)
            .store_op(vk::AttachmentStoreOp::STORE)
            .clear_value(vk::ClearValue {
                color: vk::ClearColorValue { float32: CLEAR },
            })];
        let area = vk::Rect2D {
            offset: vk::Offset2D::default(),
            extent: target.extent(),
        };
        let rendering = vk::RenderingInfo::default()
            .render_area(area)
            .layer_count(1)
            .color_attachments(&attachment);
        let d = ctx.device();
        // SAFETY: recording into `cmd`; every handle is live until the submission finishes.
        unsafe {
            d.cmd_begin_rendering(cmd, &rendering);
            d.cmd_set_viewport(
                cmd,
                0,
                &[vk::Viewport {
                    x: 0.0,
                    y: 0.0,
                    width: SIZE as f32,
                    height: SIZE as f32,
                    min_depth: 0.0,
                    max_depth: 1.0,
                }],
            );
            d.cmd_set_scissor(cmd, 0, &[area]);
            d.cmd_bind_pipeline(cmd, vk::PipelineBindPoint::GRAPHICS, pipeline.raw());
            d.cmd_push_constants(
                cmd,
                layout.raw(),
                vk::ShaderStageFlags::VERTEX,
                0,
                bytemuck::bytes_of(&constants),
            );
            d.cmd_bind_vertex_buffers(cmd, 0, &[vertex_buffer.raw()], &[0]);
            d.cmd_draw(cmd, vertices.len() as u32, 1, 0, 0);
            d.cmd_end_rendering(cmd);
        }
        Ok(())
    })
    .unwrap();
    ctx.read_image(&target, Access::ColorAttachmentWrite, 0, 0)
        .unwrap()
}

fn vertex(x: f32, y: f32, color: [f32; 4]) -> Vertex {
    Vertex {
        position: [x, y, 0.0],
        color,
    }
}

#[test]
fn a_wgsl_pipeline_draws_a_triangle_through_dynamic_rendering() {
    with_clean_context(|ctx| {
        let orange = [1.0, 0.5, 0.0, 1.0];
        // Counter-clockwise as seen by the viewer (front-facing; back faces are culled).
        let triangle = [
            vertex(-0.5, -0.5, orange),
            vertex(0.5, -0.5, orange),
            vertex(0.0, 0.5, orange),
        ];
        let image = draw(
            ctx,
            &triangle,
            convention::orthographic(-1.0, 1.0, -1.0, 1.0, -1.0, 1.0),
        );
        // Inside: the centroid and points near each corner.
        for (x, y) in [(32, 37), (20, 44), (44, 44), (32, 20)] {
            assert_eq!(
                image.rgba8(x, y),
                [255, 128, 0, 255],
                "inside at ({x}, {y})"
            );
        }
        // Outside: corners of the image and just beside the edges.
        for (x, y) in [
            (0, 0),
            (63, 63),
            (0, 63),
            (63, 0),
            (10, 20),
            (54, 20),
            (32, 52),
        ] {
            assert_eq!(image.rgba8(x, y), [0, 0, 0, 255], "outside at ({x}, {y})");
        }
        let covered = (0..SIZE)
            .flat_map(|y| (0..SIZE).map(move |x| (x, y)))
            .filter(|&(x, y)| image.rgba8(x, y)[0] == 255)
            .count();
        // Half of a 32×32 box: 512 pixels, give or take the edge pixels.
        assert!((480..=544).contains(&covered), "covered {covered}");

        // The same triangle wound clockwise is a back face: culled, nothing drawn.
        let clockwise = [triangle[0], triangle[2], triangle[1]];
        let image = draw(
            ctx,
            &clockwise,
            convention::orthographic(-1.0, 1.0, -1.0, 1.0, -1.0, 1.0),
        );
        assert!(image.tight().chunks(4).all(|p| p == [0, 0, 0, 255]));
    });
}

#[test]
fn world_plus_y_appears_in_the_top_rows_and_plus_x_on_the_right() {
    with_clean_context(|ctx| {
        let red = [1.0, 0.0, 0.0, 1.0];
        let blue = [0.0, 0.0, 1.0, 1.0];
        let green = [0.0, 1.0, 0.0, 1.0];
        // A camera at +z looking at the origin with +y up, like any upright scene camera.
        let view = convention::look_at(Vec3::new(0.0, 0.0, 5.0), Vec3::ZERO, Vec3::Y);
        let projection = convention::perspective(60f32.to_radians(), 1.0, 0.1, 100.0);
        let scene = [
            // Red, high up (+y).
            vertex(-0.5, 1.0, red),
            vertex(0.5, 1.0, red),
            vertex(0.0, 2.0, red),
            // Blue, low down (−y).
            vertex(-0.5, -2.0, blue),
            vertex(0.5, -2.0, blue),
            vertex(0.0, -1.0, blue),
            // Green, to the right (+x).
            vertex(1.0, -0.25, green),
            vertex(2.0, 0.0, green),
            vertex(1.0, 0.25, green),
        ];
        let image = draw(ctx, &scene, projection * view);
        let rows_with = |channel: usize| -> Vec<u32> {
            (0..SIZE)
                .filter(|&y| (0..SIZE).any(|x| image.rgba8(x, y)[channel] == 255))
                .collect()
        };
        let columns_with_green: Vec<u32> = (0..SIZE)
            .filter(|&x| (0..SIZE).any(|y| image.rgba8(x, y)[1] == 255))
            .collect();
        let red_rows = rows_with(0);
        let blue_rows = rows_with(2);
        assert!(!red_rows.is_empty() && !blue_rows.is_empty() && !columns_with_green.is_empty());
        assert!(
            red_rows.iter().all(|&y| y < SIZE / 2),
            "red (+y) rows {red_rows:?}"
        );
        assert!(
            blue_rows.iter().all(|&y| y >= SIZE / 2),
            "blue (−y) rows {blue_rows:?}"
        );
        assert!(
            columns_with_green.iter().all(|&x| x >= SIZE / 2),
            "green (+x) columns {columns_with_green:?}"
        );
    });
}

#[test]
fn a_wgsl_compute_shader_fills_a_storage_buffer_with_squares() {
    const SQUARES: &str = r#"
struct Params { count: u32 }
@group(0) @binding(0) var<storage, read_write> values: array<u32>;
var<immediate> params: Params;

@compute @workgroup_size(64)
fn fill(@builtin(global_invocation_id) id: vec3<u32>) {
    if id.x < params.count {
        values[id.x] = id.x * id.x;
    }
}
"#;
    with_clean_context(|ctx| {
        let module = compile_wgsl(SQUARES, "squares.wgsl").unwrap();
        let entry = module.entry_point("fill").unwrap();
        assert_eq!(entry.workgroup_size, [64, 1, 1]);
        let layout = module.pipeline_layout(ctx, true).unwrap();
        let pipeline = Pipeline::compute(ctx, &layout, "squares", entry.stage()).unwrap();
        let count = 1000u32;
        let buffer = Buffer::new(
            ctx,
            &BufferDesc {
                name: "squares",
                size: count as u64 * 4,
                usage: vk::BufferUsageFlags::STORAGE_BUFFER | vk::BufferUsageFlags::TRANSFER_SRC,
                location: MemoryLocation::GpuOnly,
            },
        )
        .unwrap();
        let push = ctx
            .push_descriptor()
            .expect("lavapipe offers VK_KHR_push_descriptor");
        ctx.submit_and_wait(|cmd| {
            let info = [vk::DescriptorBufferInfo {
                buffer: buffer.raw(),
                offset: 0,
                range: vk::WHOLE_SIZE,
            }];
            let write = vk::WriteDescriptorSet::default()
                .dst_binding(0)
                .descriptor_type(vk::DescriptorType::STORAGE_BUFFER)
                .buffer_info(&info);
            // SAFETY: recording into `cmd`; the buffer and pipeline outlive the submission.
            unsafe {
                ctx.device()
                    .cmd_bind_pipeline(cmd, vk::PipelineBindPoint::COMPUTE, pipeline.raw());
                push.cmd_push_descriptor_set(
                    cmd,
                    vk::PipelineBindPoint::COMPUTE,
                    layout.raw(),
                    0,
                    &[write],
                );
                ctx.device().cmd_push_constants(
                    cmd,
                    layout.raw(),
                    vk::ShaderStageFlags::COMPUTE,
                    0,
                    &count.to_le_bytes(),
                );
                ctx.device().cmd_dispatch(cmd, count.div_ceil(64), 1, 1);
            }
            Ok(())
        })
        .unwrap();
        let bytes = ctx
            .read_buffer(
                &buffer,
                Access::StorageWrite(ashlight_device::ShaderStages::COMPUTE),
            )
            .unwrap();
        let values: &[u32] = bytemuck::cast_slice(&bytes);
        for (i, v) in values.iter().enumerate() {
            assert_eq!(*v, (i * i) as u32, "element {i}");
        }
    });
}
