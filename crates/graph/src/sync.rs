//! The per-resource synchronisation state the compiler walks through the pass order: what
//! was last written and where, who has read since, and which reads the last write is
//! already visible to. Barriers fall out of it; the access table itself lives in
//! `ashlight_device::Access`.

use ash::vk;
use ashlight_device::{Access, AccessInfo};

/// A barrier the graph will record, in terms of stages, accesses and layouts.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct BarrierSpec {
    /// Stages that must finish first.
    pub src_stages: vk::PipelineStageFlags2,
    /// Writes to make available.
    pub src_access: vk::AccessFlags2,
    /// Stages that wait.
    pub dst_stages: vk::PipelineStageFlags2,
    /// Accesses to make the memory visible to.
    pub dst_access: vk::AccessFlags2,
    /// Layout before (`UNDEFINED`: contents discarded).
    pub old_layout: vk::ImageLayout,
    /// Layout after.
    pub new_layout: vk::ImageLayout,
}

/// One resource's state between passes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) struct SyncState {
    pub layout: vk::ImageLayout,
    /// The last write (stages, access); a layout transition counts, with no access.
    pub write: Option<(vk::PipelineStageFlags2, vk::AccessFlags2)>,
    /// Stages that read since the last write.
    pub read_stages: vk::PipelineStageFlags2,
    /// Stages and accesses the last write has been made visible to.
    pub visible_stages: vk::PipelineStageFlags2,
    pub visible_access: vk::AccessFlags2,
}

impl SyncState {
    /// Nothing pending, contents undefined.
    pub fn fresh() -> Self {
        Self {
            layout: vk::ImageLayout::UNDEFINED,
            write: None,
            read_stages: vk::PipelineStageFlags2::NONE,
            visible_stages: vk::PipelineStageFlags2::NONE,
            visible_access: vk::AccessFlags2::NONE,
        }
    }

    /// The state after `access` (an import's `before`).
    pub fn after(access: Access) -> Self {
        let info = access.info();
        let mut s = Self::fresh();
        s.layout = info.layout;
        if access.is_write() {
            s.write = Some((info.stages, info.access));
        } else {
            s.read_stages = info.stages;
        }
        s
    }

    /// Stages of everything pending (the last write and the reads since).
    pub fn pending_stages(&self) -> vk::PipelineStageFlags2 {
        self.write.map_or(vk::PipelineStageFlags2::NONE, |w| w.0) | self.read_stages
    }

    /// Moves to `next` (all of one pass's accesses of this resource, `write` if any of
    /// them writes). With `discard`, the previous contents are not needed (old layout
    /// `UNDEFINED`). Returns the barrier needed first, if any.
    pub fn transition(
        &mut self,
        next: AccessInfo,
        write: bool,
        is_image: bool,
        discard: bool,
    ) -> Option<BarrierSpec> {
        let mut next = next;
        if !is_image {
            next.layout = vk::ImageLayout::UNDEFINED;
        }
        let old_layout = if discard {
            vk::ImageLayout::UNDEFINED
        } else {
            self.layout
        };
        let layout_change = is_image && old_layout != next.layout;
        if write || layout_change {
            let src_stages = self.pending_stages();
            let src_access = self.write.map_or(vk::AccessFlags2::NONE, |w| w.1);
            let needed = layout_change || src_stages != vk::PipelineStageFlags2::NONE;
            let barrier = needed.then_some(BarrierSpec {
                src_stages,
                src_access,
                dst_stages: next.stages,
                dst_access: next.access,
                old_layout: if is_image {
                    old_layout
                } else {
                    vk::ImageLayout::UNDEFINED
                },
                new_layout: if is_image {
                    next.layout
                } else {
                    vk::ImageLayout::UNDEFINED
                },
            });
            self.layout = next.layout;
            if write {
                *self = Self {
                    layout: next.layout,
                    write: Some((next.stages, next.access)),
                    ..Self::fresh()
                };
            } else {
                // A transition for a read: it acts as a write by the barrier, visible to
                // this read's stages.
                self.write = Some((next.stages, vk::AccessFlags2::NONE));
                self.read_stages = next.stages;
                self.visible_stages = next.stages;
                self.visible_access = next.access;
            }
            return barrier;
        }
        // A read in the same layout.
        let barrier = match self.write {
            Some((stages, access))
                if !(self.visible_stages.contains(next.stages)
                    && self.visible_access.contains(next.access)) =>
            {
                self.visible_stages |= next.stages;
                self.visible_access |= next.access;
                Some(BarrierSpec {
                    src_stages: stages,
                    src_access: access,
                    dst_stages: next.stages,
                    dst_access: next.access,
                    old_layout: self.layout,
                    new_layout: self.layout,
                })
            }
            _ => None,
        };
        self.read_stages |= next.stages;
        barrier
    }
}

/// The combined description of several accesses one pass makes of one resource.
pub(crate) fn combine(accesses: &[Access]) -> (AccessInfo, bool) {
    let mut info = AccessInfo {
        stages: vk::PipelineStageFlags2::NONE,
        access: vk::AccessFlags2::NONE,
        layout: vk::ImageLayout::UNDEFINED,
    };
    let mut write = false;
    for a in accesses {
        let i = a.info();
        info.stages |= i.stages;
        info.access |= i.access;
        info.layout = i.layout;
        write |= a.is_write();
    }
    (info, write)
}
