//! What compiling a [`crate::Graph`] produces (compile/ does it): the passes in order with
//! their barriers, the resources with lifetimes, usage flags and pool slots — all without a
//! GPU, so the result can be inspected and tested.

use crate::graph::{ExecuteFn, LoadOp, PassKind};
use crate::handle::ResourceId;
use crate::resource::{BufferInfo, ImageInfo, Origin};
use crate::sync::{BarrierSpec, SyncState};
use ash::vk;
use ashlight_device::Access;

/// A barrier of the plan.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct PlannedBarrier {
    /// The resource.
    pub resource: ResourceId,
    /// Its name.
    pub name: String,
    /// The barrier.
    pub spec: BarrierSpec,
    /// The resource's first use this frame in a pooled slot: the source scope is the slot's
    /// last use in the previous frame, filled in when the frame is recorded.
    pub from_previous_frame: bool,
}

impl std::fmt::Display for PlannedBarrier {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        fn flags<T: std::fmt::Debug + PartialEq + Default>(x: T) -> String {
            if x == T::default() {
                "NONE".into()
            } else {
                format!("{x:?}")
            }
        }
        let s = &self.spec;
        write!(
            f,
            "{}: {}/{} -> {}/{}",
            self.name,
            flags(s.src_stages),
            flags(s.src_access),
            flags(s.dst_stages),
            flags(s.dst_access)
        )?;
        if s.old_layout != s.new_layout || s.old_layout != vk::ImageLayout::UNDEFINED {
            write!(f, ", {:?} -> {:?}", s.old_layout, s.new_layout)?;
        }
        if self.from_previous_frame {
            write!(f, " (after previous frame)")?;
        }
        Ok(())
    }
}

/// A colour attachment as recorded.
#[derive(Clone, Debug, PartialEq)]
pub struct PlannedColor {
    /// The image.
    pub resource: ResourceId,
    /// Load op.
    pub load: LoadOp<[f32; 4]>,
    /// Whether the contents are stored (a later pass or the frame's outputs need them).
    pub store: bool,
}

/// A depth attachment as recorded.
#[derive(Clone, Debug, PartialEq)]
pub struct PlannedDepth {
    /// The image.
    pub resource: ResourceId,
    /// The array layer rendered into (`None`: the whole single-layer image).
    pub layer: Option<u32>,
    /// Load op.
    pub load: LoadOp<(f32, u32)>,
    /// Depth writes enabled (else read-only).
    pub write: bool,
    /// Whether the contents are stored.
    pub store: bool,
}

/// One pass of the plan, in execution order.
#[derive(Clone, Debug)]
pub struct PlannedPass {
    /// Its name.
    pub name: String,
    /// Graphics or compute.
    pub kind: PassKind,
    /// Its index in declaration order.
    pub declared: usize,
    /// The barriers recorded (in one `vkCmdPipelineBarrier2`) before it.
    pub barriers: Vec<PlannedBarrier>,
    /// Colour attachments.
    pub colors: Vec<PlannedColor>,
    /// Depth attachment.
    pub depth: Option<PlannedDepth>,
    /// The attachments' extent (graphics passes).
    pub extent: Option<vk::Extent2D>,
    /// Where rendering is confined within `extent` (`None`: all of it).
    pub render_area: Option<vk::Rect2D>,
    /// Resources it reads.
    pub reads: Vec<ResourceId>,
    /// Resources it writes.
    pub writes: Vec<ResourceId>,
}

/// What a pool slot holds: one physical image or buffer shared by transients with the same
/// description and disjoint lifetimes.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub enum SlotDesc {
    /// An image with derived usage.
    Image(ImageInfo, vk::ImageUsageFlags),
    /// A buffer with derived usage.
    Buffer(BufferInfo, vk::BufferUsageFlags),
}

impl SlotDesc {
    /// Whether a resource made for `self` can stand in for `other`: everything but the
    /// debug name is equal.
    pub fn compatible(&self, other: &SlotDesc) -> bool {
        match (self, other) {
            (SlotDesc::Image(a, ua), SlotDesc::Image(b, ub)) => {
                ua == ub
                    && ImageInfo {
                        name: String::new(),
                        ..a.clone()
                    } == ImageInfo {
                        name: String::new(),
                        ..b.clone()
                    }
            }
            (SlotDesc::Buffer(a, ua), SlotDesc::Buffer(b, ub)) => {
                ua == ub && a.size == b.size && a.location == b.location
            }
            _ => false,
        }
    }
}

/// A pool slot.
#[derive(Clone, Debug)]
pub struct Slot {
    /// What it holds.
    pub desc: SlotDesc,
    /// The transients assigned to it, in order of use.
    pub resources: Vec<ResourceId>,
}

/// One resource in the plan.
#[derive(Clone, Debug)]
pub struct PlannedResource {
    /// Name.
    pub name: String,
    /// First and last pass (positions in execution order) that use it.
    pub lifetime: Option<(usize, usize)>,
    /// Derived image usage (images).
    pub image_usage: vk::ImageUsageFlags,
    /// Derived buffer usage (buffers).
    pub buffer_usage: vk::BufferUsageFlags,
    /// The pool slot of a transient.
    pub slot: Option<usize>,
    /// Imported.
    pub imported: bool,
    /// Exported, and the access it is left in.
    pub export: Option<Access>,
    /// Its state at the end of the frame, for the pool.
    pub(crate) final_state: SyncState,
}

/// The compiled structure of a frame.
#[derive(Clone, Debug)]
pub struct Plan {
    /// Passes in execution order.
    pub passes: Vec<PlannedPass>,
    /// Names of culled passes.
    pub culled: Vec<String>,
    /// Every resource, by [`ResourceId`].
    pub resources: Vec<PlannedResource>,
    /// Pool slots for transients.
    pub slots: Vec<Slot>,
    /// Barriers after the last pass: imports and exports into their final access.
    pub epilogue: Vec<PlannedBarrier>,
}

impl Plan {
    /// The barriers before `pass`, one line each (for snapshots and debugging).
    pub fn barrier_lines(&self, pass: &str) -> Vec<String> {
        self.passes
            .iter()
            .find(|p| p.name == pass)
            .map(|p| p.barriers.iter().map(|b| b.to_string()).collect())
            .unwrap_or_default()
    }

    /// The pass names in execution order.
    pub fn order(&self) -> Vec<&str> {
        self.passes.iter().map(|p| p.name.as_str()).collect()
    }
}

/// A compiled graph: the plan plus the closures of the passes that survived culling.
pub struct CompiledGraph<'a> {
    pub(crate) graph: u32,
    pub(crate) plan: Plan,
    pub(crate) origins: Vec<Origin>,
    pub(crate) closures: Vec<Option<ExecuteFn<'a>>>,
}

impl CompiledGraph<'_> {
    /// The plan: order, barriers, lifetimes, slots.
    pub fn plan(&self) -> &Plan {
        &self.plan
    }
}
