//! The access table, entry by entry, and the barriers it derives.

use super::*;
use vk::AccessFlags2 as A;
use vk::ImageLayout as L;
use vk::PipelineStageFlags2 as S;

fn check(access: Access, stages: S, flags: A, layout: L) {
    assert_eq!(
        access.info(),
        AccessInfo {
            stages,
            access: flags,
            layout
        },
        "{access:?}"
    );
}

/// Checks every `(access, stages, access flags, layout)` row of `rows` with [`check`].
fn check_rows(rows: &[(Access, S, A, L)]) {
    for &(access, stages, flags, layout) in rows {
        check(access, stages, flags, layout);
    }
}

#[test]
fn every_fixed_function_input_entry_of_the_table() {
    check_rows(&[
        (Access::Nothing, S::NONE, A::NONE, L::UNDEFINED),
        (
            Access::IndirectRead,
            S::DRAW_INDIRECT,
            A::INDIRECT_COMMAND_READ,
            L::UNDEFINED,
        ),
        (
            Access::VertexBufferRead,
            S::VERTEX_INPUT,
            A::VERTEX_ATTRIBUTE_READ,
            L::UNDEFINED,
        ),
        (
            Access::IndexBufferRead,
            S::INDEX_INPUT,
            A::INDEX_READ,
            L::UNDEFINED,
        ),
    ]);
}

#[test]
fn every_shader_entry_of_the_table() {
    let fs = ShaderStages::FRAGMENT;
    let cs = ShaderStages::COMPUTE;
    let vs = ShaderStages::VERTEX;
    check_rows(&[
        (
            Access::UniformRead(ShaderStages::GRAPHICS),
            S::VERTEX_SHADER | S::FRAGMENT_SHADER,
            A::UNIFORM_READ,
            L::UNDEFINED,
        ),
        (
            Access::SampledRead(fs),
            S::FRAGMENT_SHADER,
            A::SHADER_SAMPLED_READ,
            L::SHADER_READ_ONLY_OPTIMAL,
        ),
        (
            Access::SampledRead(cs),
            S::COMPUTE_SHADER,
            A::SHADER_SAMPLED_READ,
            L::SHADER_READ_ONLY_OPTIMAL,
        ),
        (
            Access::StorageRead(vs),
            S::VERTEX_SHADER,
            A::SHADER_STORAGE_READ,
            L::GENERAL,
        ),
        (
            Access::StorageWrite(cs),
            S::COMPUTE_SHADER,
            A::SHADER_STORAGE_WRITE,
            L::GENERAL,
        ),
        (
            Access::StorageReadWrite(cs),
            S::COMPUTE_SHADER,
            A::SHADER_STORAGE_READ | A::SHADER_STORAGE_WRITE,
            L::GENERAL,
        ),
    ]);
}

#[test]
fn every_attachment_entry_of_the_table() {
    let fs = ShaderStages::FRAGMENT;
    check_rows(&[
        (
            Access::ColorAttachmentWrite,
            S::COLOR_ATTACHMENT_OUTPUT,
            A::COLOR_ATTACHMENT_WRITE,
            L::COLOR_ATTACHMENT_OPTIMAL,
        ),
        (
            Access::ColorAttachmentReadWrite,
            S::COLOR_ATTACHMENT_OUTPUT,
            A::COLOR_ATTACHMENT_READ | A::COLOR_ATTACHMENT_WRITE,
            L::COLOR_ATTACHMENT_OPTIMAL,
        ),
        (
            Access::DepthStencilAttachmentWrite,
            S::EARLY_FRAGMENT_TESTS | S::LATE_FRAGMENT_TESTS,
            A::DEPTH_STENCIL_ATTACHMENT_READ | A::DEPTH_STENCIL_ATTACHMENT_WRITE,
            L::DEPTH_STENCIL_ATTACHMENT_OPTIMAL,
        ),
        (
            Access::DepthStencilAttachmentRead,
            S::EARLY_FRAGMENT_TESTS | S::LATE_FRAGMENT_TESTS,
            A::DEPTH_STENCIL_ATTACHMENT_READ,
            L::DEPTH_STENCIL_READ_ONLY_OPTIMAL,
        ),
        (
            Access::DepthSampledRead(fs),
            S::FRAGMENT_SHADER,
            A::SHADER_SAMPLED_READ,
            L::DEPTH_STENCIL_READ_ONLY_OPTIMAL,
        ),
    ]);
}

#[test]
fn every_transfer_host_and_other_entry_of_the_table() {
    check_rows(&[
        (
            Access::TransferRead,
            S::ALL_TRANSFER,
            A::TRANSFER_READ,
            L::TRANSFER_SRC_OPTIMAL,
        ),
        (
            Access::TransferWrite,
            S::ALL_TRANSFER,
            A::TRANSFER_WRITE,
            L::TRANSFER_DST_OPTIMAL,
        ),
        (Access::HostRead, S::HOST, A::HOST_READ, L::GENERAL),
        (Access::HostWrite, S::HOST, A::HOST_WRITE, L::GENERAL),
        (Access::Present, S::NONE, A::NONE, L::PRESENT_SRC_KHR),
        (
            Access::General,
            S::ALL_COMMANDS,
            A::MEMORY_READ | A::MEMORY_WRITE,
            L::GENERAL,
        ),
    ]);
}

#[test]
fn writes_are_recognised() {
    let cs = ShaderStages::COMPUTE;
    for w in [
        Access::StorageWrite(cs),
        Access::StorageReadWrite(cs),
        Access::ColorAttachmentWrite,
        Access::ColorAttachmentReadWrite,
        Access::DepthStencilAttachmentWrite,
        Access::TransferWrite,
        Access::HostWrite,
        Access::General,
    ] {
        assert!(w.is_write(), "{w:?}");
    }
    for r in [
        Access::Nothing,
        Access::IndirectRead,
        Access::VertexBufferRead,
        Access::IndexBufferRead,
        Access::UniformRead(cs),
        Access::SampledRead(cs),
        Access::StorageRead(cs),
        Access::DepthStencilAttachmentRead,
        Access::DepthSampledRead(cs),
        Access::TransferRead,
        Access::HostRead,
        Access::Present,
    ] {
        assert!(!r.is_write(), "{r:?}");
    }
}

#[test]
fn usage_flags() {
    let fs = ShaderStages::FRAGMENT;
    assert_eq!(
        Access::SampledRead(fs).image_usage(),
        vk::ImageUsageFlags::SAMPLED
    );
    assert_eq!(
        Access::DepthStencilAttachmentWrite.image_usage(),
        vk::ImageUsageFlags::DEPTH_STENCIL_ATTACHMENT
    );
    assert_eq!(
        Access::StorageWrite(fs).buffer_usage(),
        vk::BufferUsageFlags::STORAGE_BUFFER
    );
    assert_eq!(
        Access::IndexBufferRead.buffer_usage(),
        vk::BufferUsageFlags::INDEX_BUFFER
    );
    assert_eq!(
        Access::TransferWrite.image_usage(),
        vk::ImageUsageFlags::TRANSFER_DST
    );
}

fn whole() -> vk::ImageSubresourceRange {
    vk::ImageSubresourceRange::default()
        .aspect_mask(vk::ImageAspectFlags::COLOR)
        .level_count(1)
        .layer_count(1)
}

#[test]
fn read_after_read_in_one_layout_needs_no_barrier() {
    let fs = ShaderStages::FRAGMENT;
    let cs = ShaderStages::COMPUTE;
    assert!(image_barrier(
        Access::SampledRead(fs),
        Access::SampledRead(cs),
        vk::Image::null(),
        whole()
    )
    .is_none());
    assert!(buffer_barrier(
        Access::VertexBufferRead,
        Access::StorageRead(cs),
        vk::Buffer::null()
    )
    .is_none());
}

#[test]
fn read_after_read_with_a_layout_change_needs_a_transition() {
    let b = image_barrier(
        Access::TransferRead,
        Access::SampledRead(ShaderStages::FRAGMENT),
        vk::Image::null(),
        whole(),
    )
    .expect("layout change");
    assert_eq!(b.old_layout, L::TRANSFER_SRC_OPTIMAL);
    assert_eq!(b.new_layout, L::SHADER_READ_ONLY_OPTIMAL);
    assert_eq!(b.src_access_mask, A::NONE);
}

#[test]
fn colour_write_then_fragment_sample() {
    let b = image_barrier(
        Access::ColorAttachmentWrite,
        Access::SampledRead(ShaderStages::FRAGMENT),
        vk::Image::null(),
        whole(),
    )
    .expect("barrier");
    assert_eq!(b.src_stage_mask, S::COLOR_ATTACHMENT_OUTPUT);
    assert_eq!(b.src_access_mask, A::COLOR_ATTACHMENT_WRITE);
    assert_eq!(b.dst_stage_mask, S::FRAGMENT_SHADER);
    assert_eq!(b.dst_access_mask, A::SHADER_SAMPLED_READ);
    assert_eq!(b.old_layout, L::COLOR_ATTACHMENT_OPTIMAL);
    assert_eq!(b.new_layout, L::SHADER_READ_ONLY_OPTIMAL);
}

#[test]
fn write_after_read_is_an_execution_dependency() {
    let cs = ShaderStages::COMPUTE;
    let b = buffer_barrier(
        Access::StorageRead(cs),
        Access::StorageWrite(cs),
        vk::Buffer::null(),
    )
    .expect("WAR");
    assert_eq!(b.src_access_mask, A::NONE);
    assert_eq!(b.src_stage_mask, S::COMPUTE_SHADER);
    assert_eq!(b.dst_access_mask, A::SHADER_STORAGE_WRITE);
}

#[test]
fn first_use_discards_contents() {
    let b = image_barrier(
        Access::Nothing,
        Access::ColorAttachmentWrite,
        vk::Image::null(),
        whole(),
    )
    .expect("transition");
    assert_eq!(b.old_layout, L::UNDEFINED);
    assert_eq!(b.src_stage_mask, S::NONE);
}
