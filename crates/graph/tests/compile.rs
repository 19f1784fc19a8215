//! The graph compiler without a GPU: culling, ordering, lifetimes, pool reuse, barrier
//! derivation for the common hazards, a snapshot of a realistic frame, and typed errors.

use ash::vk;
use ashlight_device::{Access, MemoryLocation, ShaderStages};
use ashlight_graph::{
    BufferInfo, Graph, GraphError, Handle, Image, ImageInfo, ImportedImage, LoadOp, PassKind, Plan,
    PlannedBarrier,
};

const FS: ShaderStages = ShaderStages::FRAGMENT;
const CS: ShaderStages = ShaderStages::COMPUTE;
const CLEAR: LoadOp<[f32; 4]> = LoadOp::Clear([0.0; 4]);

fn hdr(name: &str) -> ImageInfo {
    ImageInfo::d2(name, vk::Format::R16G16B16A16_SFLOAT, 64, 64)
}

fn target(g: &mut Graph<'_>) -> Handle<Image> {
    g.import_image(ImportedImage {
        name: "target".into(),
        image: vk::Image::null(),
        view: vk::ImageView::null(),
        format: vk::Format::R8G8B8A8_UNORM,
        extent: vk::Extent2D {
            width: 64,
            height: 64,
        },
        mip_levels: 1,
        array_layers: 1,
        samples: 1,
        before: Access::Nothing,
        after: Access::TransferRead,
    })
}

fn barrier<'p>(plan: &'p Plan, pass: &str, resource: &str) -> Option<&'p PlannedBarrier> {
    plan.passes
        .iter()
        .find(|p| p.name == pass)
        .expect("pass exists")
        .barriers
        .iter()
        .find(|b| b.name == resource)
}

#[test]
fn passes_that_contribute_nothing_are_culled_and_side_effects_stay() {
    let mut g = Graph::new();
    let out = target(&mut g);
    let a = g.create_image(hdr("a"));
    let unused = g.create_image(hdr("unused"));
    let a = g
        .add_pass("draw a", PassKind::Graphics)
        .color_attachment(a, CLEAR);
    g.add_pass("draw unused", PassKind::Graphics)
        .color_attachment(unused, CLEAR);
    g.add_pass("readback marker", PassKind::Compute)
        .side_effect();
    let mut p = g.add_pass("compose", PassKind::Graphics);
    p.sampled(a, FS);
    p.color_attachment(out, CLEAR);
    let compiled = g.compile().unwrap();
    let plan = compiled.plan();
    assert_eq!(plan.order(), ["draw a", "readback marker", "compose"]);
    assert_eq!(plan.culled, ["draw unused"]);
    assert!(plan.resources[unused.id().0 as usize].lifetime.is_none());
}

#[test]
fn order_follows_the_data_not_the_declaration_order() {
    let mut g = Graph::new();
    let out = target(&mut g);
    let x = g.create_buffer(BufferInfo {
        name: "x".into(),
        size: 256,
        location: MemoryLocation::GpuOnly,
    });
    let x1 = g
        .add_pass("write x v1", PassKind::Compute)
        .storage_write(x, CS);
    // Declared second, but it overwrites x: it must wait for every reader of v1.
    let x2 = g
        .add_pass("write x v2", PassKind::Compute)
        .storage_read_write(x1, CS);
    let mut reader = g.add_pass("read x v1", PassKind::Graphics);
    reader.storage_read(x1, FS);
    let out = reader.color_attachment(out, CLEAR);
    let mut last = g.add_pass("read x v2", PassKind::Graphics);
    last.storage_read(x2, FS);
    last.color_attachment(out, LoadOp::Load);
    let compiled = g.compile().unwrap();
    assert_eq!(
        compiled.plan().order(),
        ["write x v1", "read x v1", "write x v2", "read x v2"]
    );
    // Write-after-read: an execution dependency from the fragment read, no access flags.
    let b = barrier(compiled.plan(), "write x v2", "x").unwrap();
    assert_eq!(
        b.spec.src_stages,
        vk::PipelineStageFlags2::FRAGMENT_SHADER | vk::PipelineStageFlags2::COMPUTE_SHADER
    );
    assert_eq!(
        b.spec.dst_access,
        vk::AccessFlags2::SHADER_STORAGE_READ | vk::AccessFlags2::SHADER_STORAGE_WRITE
    );
}

#[test]
fn lifetimes_and_pool_reuse_of_identical_transients() {
    let mut g = Graph::new();
    let out = target(&mut g);
    let a = g.create_image(hdr("a"));
    let b = g.create_image(hdr("b"));
    let c = g.create_image(hdr("c"));
    let small = g.create_image(ImageInfo::d2(
        "small",
        vk::Format::R16G16B16A16_SFLOAT,
        32,
        32,
    ));
    let a = g
        .add_pass("1 draw a", PassKind::Graphics)
        .color_attachment(a, CLEAR);
    let mut p = g.add_pass("2 a->b", PassKind::Graphics);
    p.sampled(a, FS);
    let b = p.color_attachment(b, CLEAR);
    let mut p = g.add_pass("3 b->c", PassKind::Graphics);
    p.sampled(b, FS);
    let c = p.color_attachment(c, CLEAR);
    let mut p = g.add_pass("4 c->small", PassKind::Graphics);
    p.sampled(c, FS);
    let small = p.color_attachment(small, CLEAR);
    let mut p = g.add_pass("5 small->out", PassKind::Graphics);
    p.sampled(small, FS);
    p.color_attachment(out, CLEAR);
    let plan = g.compile().unwrap().plan().clone();
    let r = |h: Handle<Image>| &plan.resources[h.id().0 as usize];
    assert_eq!(r(a).lifetime, Some((0, 1)));
    assert_eq!(r(b).lifetime, Some((1, 2)));
    assert_eq!(r(c).lifetime, Some((2, 3)));
    // a and c share a slot (same description, disjoint lifetimes); b overlaps both.
    assert_eq!(r(a).slot, r(c).slot);
    assert_ne!(r(a).slot, r(b).slot);
    assert_ne!(r(small).slot, r(a).slot);
    assert_eq!(plan.slots.len(), 3);
    // Usage derived from every access.
    assert_eq!(
        r(a).image_usage,
        vk::ImageUsageFlags::COLOR_ATTACHMENT | vk::ImageUsageFlags::SAMPLED
    );
    // c's first use waits for a's last use in the same slot and discards its contents.
    let first_c = barrier(&plan, "3 b->c", "c").unwrap();
    assert_eq!(first_c.spec.old_layout, vk::ImageLayout::UNDEFINED);
    assert_eq!(
        first_c.spec.src_stages,
        vk::PipelineStageFlags2::FRAGMENT_SHADER
    );
    assert!(!first_c.from_previous_frame);
    // a's first use waits for the slot's use in the previous frame.
    assert!(barrier(&plan, "1 draw a", "a").unwrap().from_previous_frame);
}

#[test]
fn colour_write_then_fragment_sample_changes_layout() {
    let mut g = Graph::new();
    let out = target(&mut g);
    let a = g.create_image(hdr("a"));
    let a = g
        .add_pass("draw", PassKind::Graphics)
        .color_attachment(a, CLEAR);
    let mut p = g.add_pass("sample", PassKind::Graphics);
    p.sampled(a, FS);
    p.color_attachment(out, CLEAR);
    let plan = g.compile().unwrap().plan().clone();
    let b = barrier(&plan, "sample", "a").unwrap().spec;
    assert_eq!(
        (b.src_stages, b.src_access),
        (
            vk::PipelineStageFlags2::COLOR_ATTACHMENT_OUTPUT,
            vk::AccessFlags2::COLOR_ATTACHMENT_WRITE
        )
    );
    assert_eq!(
        (b.dst_stages, b.dst_access),
        (
            vk::PipelineStageFlags2::FRAGMENT_SHADER,
            vk::AccessFlags2::SHADER_SAMPLED_READ
        )
    );
    assert_eq!(
        (b.old_layout, b.new_layout),
        (
            vk::ImageLayout::COLOR_ATTACHMENT_OPTIMAL,
            vk::ImageLayout::SHADER_READ_ONLY_OPTIMAL
        )
    );
}

#[test]
fn compute_write_then_compute_read_and_then_vertex_and_index_reads() {
    let mut g = Graph::new();
    let out = target(&mut g);
    let info = |n: &str| BufferInfo {
        name: n.into(),
        size: 1024,
        location: MemoryLocation::GpuOnly,
    };
    let verts = g.create_buffer(info("vertices"));
    let verts = g
        .add_pass("generate", PassKind::Compute)
        .storage_write(verts, CS);
    let mut p = g.add_pass("inspect", PassKind::Compute);
    p.storage_read(verts, CS);
    p.side_effect();
    let mut draw = g.add_pass("draw", PassKind::Graphics);
    draw.vertex_buffer(verts).index_buffer(verts);
    draw.color_attachment(out, CLEAR);
    let plan = g.compile().unwrap().plan().clone();
    let b = barrier(&plan, "inspect", "vertices").unwrap().spec;
    assert_eq!(
        (b.src_stages, b.src_access),
        (
            vk::PipelineStageFlags2::COMPUTE_SHADER,
            vk::AccessFlags2::SHADER_STORAGE_WRITE
        )
    );
    assert_eq!(
        (b.dst_stages, b.dst_access),
        (
            vk::PipelineStageFlags2::COMPUTE_SHADER,
            vk::AccessFlags2::SHADER_STORAGE_READ
        )
    );
    assert_eq!(
        b.old_layout,
        vk::ImageLayout::UNDEFINED,
        "buffers have no layout"
    );
    // The vertex/index read is a new stage: the write must be made visible to it too.
    let b = barrier(&plan, "draw", "vertices").unwrap().spec;
    assert_eq!(b.src_stages, vk::PipelineStageFlags2::COMPUTE_SHADER);
    assert_eq!(
        b.dst_stages,
        vk::PipelineStageFlags2::VERTEX_INPUT | vk::PipelineStageFlags2::INDEX_INPUT
    );
    assert_eq!(
        b.dst_access,
        vk::AccessFlags2::VERTEX_ATTRIBUTE_READ | vk::AccessFlags2::INDEX_READ
    );
}

#[test]
fn transfer_write_then_sampled_read_and_read_after_read_needs_nothing() {
    let mut g = Graph::new();
    let out = target(&mut g);
    let tex = g.create_image(ImageInfo::d2("texture", vk::Format::R8G8B8A8_SRGB, 16, 16));
    let tex = g.add_pass("upload", PassKind::Compute).transfer_dst(tex);
    let mut p = g.add_pass("sample 1", PassKind::Graphics);
    p.sampled(tex, FS);
    let out = p.color_attachment(out, CLEAR);
    let mut p = g.add_pass("sample 2", PassKind::Graphics);
    p.sampled(tex, FS);
    p.color_attachment(out, LoadOp::Load);
    let plan = g.compile().unwrap().plan().clone();
    let b = barrier(&plan, "sample 1", "texture").unwrap().spec;
    assert_eq!(
        (b.src_stages, b.src_access),
        (
            vk::PipelineStageFlags2::ALL_TRANSFER,
            vk::AccessFlags2::TRANSFER_WRITE
        )
    );
    assert_eq!(
        (b.old_layout, b.new_layout),
        (
            vk::ImageLayout::TRANSFER_DST_OPTIMAL,
            vk::ImageLayout::SHADER_READ_ONLY_OPTIMAL
        )
    );
    assert!(
        barrier(&plan, "sample 2", "texture").is_none(),
        "read after read in one layout"
    );
}

#[test]
fn depth_write_then_depth_read_as_a_texture() {
    let mut g = Graph::new();
    let out = target(&mut g);
    let shadow = g.create_image(ImageInfo::d2("shadow map", vk::Format::D32_SFLOAT, 64, 64));
    let shadow = g
        .add_pass("shadow", PassKind::Graphics)
        .depth_attachment(shadow, LoadOp::Clear((1.0, 0)));
    let mut p = g.add_pass("light", PassKind::Graphics);
    p.depth_sampled(shadow, FS);
    p.color_attachment(out, CLEAR);
    let plan = g.compile().unwrap().plan().clone();
    let b = barrier(&plan, "light", "shadow map").unwrap().spec;
    assert_eq!(
        b.src_stages,
        vk::PipelineStageFlags2::EARLY_FRAGMENT_TESTS
            | vk::PipelineStageFlags2::LATE_FRAGMENT_TESTS
    );
    assert_eq!(
        b.src_access,
        vk::AccessFlags2::DEPTH_STENCIL_ATTACHMENT_READ
            | vk::AccessFlags2::DEPTH_STENCIL_ATTACHMENT_WRITE
    );
    assert_eq!(
        (b.old_layout, b.new_layout),
        (
            vk::ImageLayout::DEPTH_STENCIL_ATTACHMENT_OPTIMAL,
            vk::ImageLayout::DEPTH_STENCIL_READ_ONLY_OPTIMAL
        )
    );
    assert!(
        plan.passes[0].depth.as_ref().unwrap().store,
        "a later pass reads the shadow map"
    );
}

/// Shadow → lighting → tone map, the frame the lighting issue builds.
fn realistic_frame(g: &mut Graph<'_>) {
    let out = target(g);
    let shadow = g.create_image(ImageInfo::d2("shadow map", vk::Format::D32_SFLOAT, 64, 64));
    let hdr_image = g.create_image(hdr("hdr"));
    let depth = g.create_image(ImageInfo::d2("depth", vk::Format::D32_SFLOAT, 64, 64));
    let ldr = g.create_image(ImageInfo::d2("ldr", vk::Format::R8G8B8A8_UNORM, 64, 64));
    let shadow = g
        .add_pass("shadow", PassKind::Graphics)
        .depth_attachment(shadow, LoadOp::Clear((1.0, 0)));
    let mut p = g.add_pass("lighting", PassKind::Graphics);
    p.depth_sampled(shadow, FS);
    let hdr_image = p.color_attachment(hdr_image, LoadOp::Clear([0.0, 0.0, 0.0, 1.0]));
    p.depth_attachment(depth, LoadOp::Clear((1.0, 0)));
    let mut p = g.add_pass("tonemap", PassKind::Compute);
    p.sampled(hdr_image, CS);
    let ldr = p.storage_write(ldr, CS);
    g.add_pass("copy out", PassKind::Compute)
        .transfer_src(ldr)
        .transfer_dst(out);
}

#[test]
fn snapshot_of_a_shadow_lighting_tonemap_frame() {
    let mut g = Graph::new();
    realistic_frame(&mut g);
    let compiled = g.compile().unwrap();
    let plan = compiled.plan();
    let mut lines = Vec::new();
    for p in &plan.passes {
        lines.push(format!("[{}]", p.name));
        lines.extend(p.barriers.iter().map(|b| format!("  {b}")));
    }
    lines.push("[epilogue]".into());
    lines.extend(plan.epilogue.iter().map(|b| format!("  {b}")));
    let expected = "\
[shadow]
  shadow map: NONE/NONE -> EARLY_FRAGMENT_TESTS | LATE_FRAGMENT_TESTS/DEPTH_STENCIL_ATTACHMENT_READ | DEPTH_STENCIL_ATTACHMENT_WRITE, UNDEFINED -> DEPTH_STENCIL_ATTACHMENT_OPTIMAL (after previous frame)
[lighting]
  shadow map: EARLY_FRAGMENT_TESTS | LATE_FRAGMENT_TESTS/DEPTH_STENCIL_ATTACHMENT_READ | DEPTH_STENCIL_ATTACHMENT_WRITE -> FRAGMENT_SHADER/SHADER_SAMPLED_READ, DEPTH_STENCIL_ATTACHMENT_OPTIMAL -> DEPTH_STENCIL_READ_ONLY_OPTIMAL
  hdr: NONE/NONE -> COLOR_ATTACHMENT_OUTPUT/COLOR_ATTACHMENT_WRITE, UNDEFINED -> COLOR_ATTACHMENT_OPTIMAL (after previous frame)
  depth: NONE/NONE -> EARLY_FRAGMENT_TESTS | LATE_FRAGMENT_TESTS/DEPTH_STENCIL_ATTACHMENT_READ | DEPTH_STENCIL_ATTACHMENT_WRITE, UNDEFINED -> DEPTH_STENCIL_ATTACHMENT_OPTIMAL (after previous frame)
[tonemap]
  hdr: COLOR_ATTACHMENT_OUTPUT/COLOR_ATTACHMENT_WRITE -> COMPUTE_SHADER/SHADER_SAMPLED_READ, COLOR_ATTACHMENT_OPTIMAL -> SHADER_READ_ONLY_OPTIMAL
  ldr: NONE/NONE -> COMPUTE_SHADER/SHADER_STORAGE_WRITE, UNDEFINED -> GENERAL (after previous frame)
[copy out]
  ldr: COMPUTE_SHADER/SHADER_STORAGE_WRITE -> ALL_TRANSFER/TRANSFER_READ, GENERAL -> TRANSFER_SRC_OPTIMAL
  target: NONE/NONE -> ALL_TRANSFER/TRANSFER_WRITE, UNDEFINED -> TRANSFER_DST_OPTIMAL
[epilogue]
  target: ALL_TRANSFER/TRANSFER_WRITE -> ALL_TRANSFER/TRANSFER_READ, TRANSFER_DST_OPTIMAL -> TRANSFER_SRC_OPTIMAL";
    assert_eq!(lines.join("\n"), expected);
    // The lighting pass's depth buffer is read by nobody later: not stored.
    let lighting = &plan.passes[1];
    assert!(!lighting.depth.as_ref().unwrap().store);
    assert!(!lighting.colors.is_empty() && lighting.colors[0].store);
    let dot = compiled.to_dot();
    assert!(dot.starts_with("digraph frame {"));
    for name in ["shadow", "lighting", "tonemap", "copy out", "hdr", "target"] {
        assert!(dot.contains(name), "{name} in {dot}");
    }
}

#[test]
fn typed_errors_for_every_misuse() {
    // Reading what nothing wrote.
    let mut g = Graph::new();
    let a = g.create_image(hdr("a"));
    g.add_pass("p", PassKind::Compute).sampled(a, CS);
    assert!(matches!(
        g.compile(),
        Err(GraphError::ReadBeforeWrite { .. })
    ));

    // Writing a stale version.
    let mut g = Graph::new();
    let a = g.create_image(hdr("a"));
    g.add_pass("first", PassKind::Compute).storage_write(a, CS);
    g.add_pass("second", PassKind::Compute).storage_write(a, CS);
    assert!(matches!(
        g.compile(),
        Err(GraphError::StaleVersion {
            version: 0,
            latest: 1,
            ..
        })
    ));

    // A handle from another graph.
    let mut other = Graph::new();
    let foreign = other.create_image(hdr("foreign"));
    let mut g = Graph::new();
    g.add_pass("p", PassKind::Compute)
        .storage_write(foreign, CS);
    assert!(matches!(g.compile(), Err(GraphError::ForeignHandle { .. })));

    // Attachments of different extents.
    let mut g = Graph::new();
    let a = g.create_image(hdr("a"));
    let d = g.create_image(ImageInfo::d2("d", vk::Format::D32_SFLOAT, 32, 32));
    let mut p = g.add_pass("p", PassKind::Graphics);
    p.color_attachment(a, CLEAR);
    p.depth_attachment(d, LoadOp::Clear((1.0, 0)));
    p.side_effect();
    assert!(matches!(
        g.compile(),
        Err(GraphError::AttachmentConflict { .. })
    ));

    // Attachment and sampled in one pass.
    let mut g = Graph::new();
    let a = g.create_image(hdr("a"));
    let a = g
        .add_pass("w", PassKind::Graphics)
        .color_attachment(a, CLEAR);
    let mut p = g.add_pass("p", PassKind::Graphics);
    p.sampled(a, FS);
    p.color_attachment(a, LoadOp::Load);
    p.side_effect();
    assert!(matches!(
        g.compile(),
        Err(GraphError::AttachmentAndSampled { .. })
    ));

    // A compute pass with attachments.
    let mut g = Graph::new();
    let a = g.create_image(hdr("a"));
    g.add_pass("c", PassKind::Compute)
        .color_attachment(a, CLEAR);
    g.add_pass("s", PassKind::Compute).side_effect();
    let err = g.compile().err().expect("error");
    assert!(matches!(err, GraphError::ComputeAttachment { .. }), "{err}");

    // A cycle through write-after-read edges.
    let mut g = Graph::new();
    let x = g.create_image(hdr("x"));
    let y = g.create_image(hdr("y"));
    let x1 = g.add_pass("init x", PassKind::Compute).storage_write(x, CS);
    let y1 = g.add_pass("init y", PassKind::Compute).storage_write(y, CS);
    let mut a = g.add_pass("a", PassKind::Compute);
    a.storage_read(x1, CS);
    a.storage_read_write(y1, CS);
    a.side_effect();
    let mut b = g.add_pass("b", PassKind::Compute);
    b.storage_read(y1, CS);
    b.storage_read_write(x1, CS);
    b.side_effect();
    assert!(matches!(g.compile(), Err(GraphError::Cycle { .. })));
}
