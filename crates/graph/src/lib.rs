//! `ashlight-graph`: the render graph.
//!
//! A frame is a [`Graph`] of virtual resources (transient images and buffers, and imports
//! owned elsewhere) and passes that declare every read and write through a
//! [`PassBuilder`]. Handles are typed and versioned: each write returns the next version,
//! so the pass order follows from the data. [`Graph::compile`] culls passes that contribute
//! to nothing, orders the rest, derives lifetimes, usage flags and pool slots, and one
//! synchronization2 barrier batch per pass from `ashlight_device::Access` — all without a
//! GPU ([`Plan`], [`CompiledGraph::to_dot`]). An [`Executor`] records compiled graphs frame
//! after frame, reusing pooled transients, with per-pass GPU timestamps and CPU record times.
#![deny(missing_docs)]

mod compile;
mod dot;
mod error;
mod executor;
mod graph;
mod handle;
mod pass_context;
mod persistent;
mod plan;
mod rendering;
mod resource;
mod sync;

pub use error::GraphError;
pub use executor::{Executor, FrameOutputs, PassTiming, PoolStats};
pub use graph::{Graph, LoadOp, PassBuilder, PassKind};
pub use handle::{Buffer, Handle, Image, ResourceId, ResourceType};
pub use pass_context::{PassContext, ResolvedBuffer, ResolvedImage};
pub use persistent::{Persisted, PersistentImages, PersistentRequest};
pub use plan::{
    CompiledGraph, Plan, PlannedBarrier, PlannedColor, PlannedDepth, PlannedPass, PlannedResource,
    Slot, SlotDesc,
};
pub use resource::{BufferInfo, ImageInfo, ImportedBuffer, ImportedImage};
pub use sync::BarrierSpec;
