//! Recording a compiled graph: physical resources from a pool that persists across frames,
//! one barrier batch per pass, dynamic rendering begun for graphics passes, and per-pass
//! GPU timestamps and CPU record times.

use crate::error::GraphError;
use crate::graph::ExecuteFn;
use crate::handle::{Buffer, Handle, Image};
use crate::pass_context::{PassContext, Resolved, ResolvedBuffer, ResolvedImage};
use crate::plan::{CompiledGraph, Plan, PlannedBarrier, SlotDesc};
use crate::rendering;
use crate::resource::Origin;
use crate::sync::SyncState;
use ash::vk;
use ashlight_device::{aspect_of, BufferDesc, Context, ImageDesc, TimestampPool};
use std::collections::HashMap;
use std::sync::Arc;
use std::time::Instant;

/// How many frames an unused pooled resource is kept before it is freed.
const POOL_KEEP_FRAMES: u64 = 8;

/// A pooled physical resource.
enum Physical {
    Image(Arc<ashlight_device::Image>),
    Buffer(Arc<ashlight_device::Buffer>),
}

impl Physical {
    fn shared_elsewhere(&self) -> bool {
        match self {
            Physical::Image(i) => Arc::strong_count(i) > 1,
            Physical::Buffer(b) => Arc::strong_count(b) > 1,
        }
    }
}

struct PoolEntry {
    desc: SlotDesc,
    physical: Physical,
    /// Pending stages and writes of its last use (the next frame's first barrier waits on
    /// them).
    state: SyncState,
    last_frame: u64,
}

/// Counters of the transient pool.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct PoolStats {
    /// Images and buffers allocated since the executor was made.
    pub allocations: u64,
    /// Resources currently pooled.
    pub pooled: usize,
}

/// GPU and CPU time of one pass.
#[derive(Clone, Debug, PartialEq)]
pub struct PassTiming {
    /// The pass.
    pub name: String,
    /// GPU time in nanoseconds (from timestamps; `None` without timestamp support).
    pub gpu_ns: Option<f64>,
    /// CPU time spent recording it (barriers, rendering setup, its closure).
    pub cpu_record_ns: f64,
}

/// The results of recording one frame.
pub struct FrameOutputs {
    graph: u32,
    images: HashMap<u32, Arc<ashlight_device::Image>>,
    buffers: HashMap<u32, Arc<ashlight_device::Buffer>>,
    /// CPU record time of each pass, in execution order.
    pub cpu_record_ns: Vec<(String, f64)>,
}

impl FrameOutputs {
    /// An exported image (valid once the frame's submission has finished).
    pub fn image(&self, h: Handle<Image>) -> Option<Arc<ashlight_device::Image>> {
        (h.graph == self.graph)
            .then(|| self.images.get(&h.index).cloned())
            .flatten()
    }

    /// An exported buffer.
    pub fn buffer(&self, h: Handle<Buffer>) -> Option<Arc<ashlight_device::Buffer>> {
        (h.graph == self.graph)
            .then(|| self.buffers.get(&h.index).cloned())
            .flatten()
    }
}

/// What every pass of the frame being recorded shares.
struct FrameRecording<'f> {
    cmd: vk::CommandBuffer,
    graph: u32,
    plan: &'f Plan,
    resolved: &'f [Resolved],
    /// Pool index of each of the plan's slots.
    slot_entry: &'f [usize],
    /// The frame slot whose timestamp pool to write, when timing.
    timestamps: Option<usize>,
}

struct TimingSlot {
    pool: Option<TimestampPool>,
    names: Vec<String>,
    cpu: Vec<f64>,
}

/// Records compiled graphs, frame after frame, reusing pooled transients.
pub struct Executor {
    ctx: Context,
    pool: Vec<PoolEntry>,
    frame: u64,
    allocations: u64,
    timing: Vec<TimingSlot>,
}

impl Executor {
    /// An executor for a ring of `frames_in_flight` frames (timestamp queries per frame).
    pub fn new(ctx: &Context, frames_in_flight: usize) -> Self {
        Self {
            ctx: ctx.clone(),
            pool: Vec::new(),
            frame: 0,
            allocations: 0,
            timing: (0..frames_in_flight.max(1))
                .map(|_| TimingSlot {
                    pool: None,
                    names: Vec::new(),
                    cpu: Vec::new(),
                })
                .collect(),
        }
    }

    /// Pool counters.
    pub fn pool_stats(&self) -> PoolStats {
        PoolStats {
            allocations: self.allocations,
            pooled: self.pool.len(),
        }
    }

    fn claim(&mut self, desc: &SlotDesc, claimed: &mut Vec<bool>) -> Result<usize, GraphError> {
        let found = self.pool.iter().enumerate().position(|(i, e)| {
            !claimed[i] && e.desc.compatible(desc) && !e.physical.shared_elsewhere()
        });
        if let Some(i) = found {
            claimed[i] = true;
            return Ok(i);
        }
        let physical = match desc {
            SlotDesc::Image(info, usage) => Physical::Image(Arc::new(ashlight_device::Image::new(
                &self.ctx,
                &ImageDesc {
                    name: info.name.clone(),
                    format: info.format,
                    width: info.width,
                    height: info.height,
                    mip_levels: info.mip_levels,
                    array_layers: info.array_layers,
                    samples: info.samples,
                    usage: *usage,
                    kind: info.kind,
                    mutable_format: false,
                },
            )?)),
            SlotDesc::Buffer(info, usage) => {
                Physical::Buffer(Arc::new(ashlight_device::Buffer::new(
                    &self.ctx,
                    &BufferDesc {
                        name: &info.name,
                        size: info.size,
                        usage: *usage,
                        location: info.location,
                    },
                )?))
            }
        };
        self.allocations += 1;
        self.pool.push(PoolEntry {
            desc: desc.clone(),
            physical,
            state: SyncState::fresh(),
            last_frame: self.frame,
        });
        // The new entry is this slot's: no other slot of the frame may claim it.
        let index = self.pool.len() - 1;
        if claimed.len() <= index {
            claimed.resize(index + 1, false);
        }
        claimed[index] = true;
        Ok(index)
    }

    /// Records `graph` into `cmd` (a command buffer in the recording state) as frame slot
    /// `ring_slot` (`0..frames_in_flight`). Read the slot's GPU timings with
    /// [`Executor::timings`] once its submission has finished.
    pub fn execute(
        &mut self,
        graph: CompiledGraph<'_>,
        cmd: vk::CommandBuffer,
        ring_slot: usize,
    ) -> Result<FrameOutputs, GraphError> {
        self.frame += 1;
        let CompiledGraph {
            graph: graph_id,
            plan,
            origins,
            mut closures,
        } = graph;
        let slot_entry = self.claim_slots(&plan)?;
        let resolved = self.resolve(&plan, &origins, &slot_entry);
        let ring_slot = ring_slot % self.timing.len();
        let timestamps = self.reset_timestamps(cmd, ring_slot, 2 * plan.passes.len() as u32)?;
        let mut names = Vec::with_capacity(plan.passes.len());
        let mut cpu = Vec::with_capacity(plan.passes.len());
        let frame = FrameRecording {
            cmd,
            graph: graph_id,
            plan: &plan,
            resolved: &resolved,
            slot_entry: &slot_entry,
            timestamps: timestamps.then_some(ring_slot),
        };
        for (position, pass) in plan.passes.iter().enumerate() {
            let start = Instant::now();
            self.record_pass(&frame, position, closures[position].take())?;
            names.push(pass.name.clone());
            cpu.push(start.elapsed().as_nanos() as f64);
        }
        self.record_barriers(cmd, &plan.epilogue, &resolved, &plan, &slot_entry);
        self.remember_final_states(&plan, &slot_entry);
        let outputs = FrameOutputs {
            graph: graph_id,
            cpu_record_ns: names.iter().cloned().zip(cpu.iter().copied()).collect(),
            ..self.exports(&plan, &slot_entry)
        };
        let frame = self.frame;
        self.pool
            .retain(|e| frame - e.last_frame <= POOL_KEEP_FRAMES || e.physical.shared_elsewhere());
        let slot = &mut self.timing[ring_slot];
        slot.names = names;
        slot.cpu = cpu;
        if !timestamps {
            slot.pool = None;
        }
        Ok(outputs)
    }

    /// A pooled physical resource for each of the plan's slots (by pool index), marked as
    /// used this frame.
    fn claim_slots(&mut self, plan: &Plan) -> Result<Vec<usize>, GraphError> {
        let mut claimed = vec![false; self.pool.len()];
        let mut slot_entry = Vec::with_capacity(plan.slots.len());
        for slot in &plan.slots {
            let e = self.claim(&slot.desc, &mut claimed)?;
            self.pool[e].last_frame = self.frame;
            slot_entry.push(e);
        }
        Ok(slot_entry)
    }

    /// The Vulkan handles of every resource of the graph: imported ones as given, transient
    /// ones from their slot's pooled resource, `Unused` for those culled.
    fn resolve(&self, plan: &Plan, origins: &[Origin], slot_entry: &[usize]) -> Vec<Resolved> {
        let resolve_one = |r: usize, origin: &Origin| match origin {
            Origin::ImportedImage(i) => Resolved::Image(ResolvedImage {
                image: i.image,
                view: i.view,
                format: i.format,
                extent: i.extent,
            }),
            Origin::ImportedBuffer(b) => Resolved::Buffer(ResolvedBuffer {
                buffer: b.buffer,
                size: b.size,
            }),
            _ => match plan.resources[r]
                .slot
                .map(|s| &self.pool[slot_entry[s]].physical)
            {
                Some(Physical::Image(i)) => Resolved::Image(ResolvedImage {
                    image: i.raw(),
                    view: i.view(),
                    format: i.format(),
                    extent: i.extent(),
                }),
                Some(Physical::Buffer(b)) => Resolved::Buffer(ResolvedBuffer {
                    buffer: b.raw(),
                    size: b.size(),
                }),
                None => Resolved::Unused,
            },
        };
        origins
            .iter()
            .enumerate()
            .map(|(r, origin)| resolve_one(r, origin))
            .collect()
    }

    /// Makes sure frame slot `ring_slot` has a timestamp pool of at least `queries` queries
    /// and resets it in `cmd`; `false` (no timestamps this frame) when the device has none
    /// or there is nothing to time.
    fn reset_timestamps(
        &mut self,
        cmd: vk::CommandBuffer,
        ring_slot: usize,
        queries: u32,
    ) -> Result<bool, GraphError> {
        if !TimestampPool::supported(&self.ctx) || queries == 0 {
            return Ok(false);
        }
        let slot = &mut self.timing[ring_slot];
        if slot.pool.as_ref().is_none_or(|p| p.count() < queries) {
            slot.pool = Some(TimestampPool::new(&self.ctx, queries.next_power_of_two())?);
        }
        if let Some(p) = &slot.pool {
            p.cmd_reset(cmd);
        }
        Ok(true)
    }

    /// Writes timestamp `query` of the frame slot `frame.timestamps` names (if any).
    fn write_timestamp(&self, frame: &FrameRecording<'_>, query: u32) {
        if let Some(p) = frame
            .timestamps
            .and_then(|ring_slot| self.timing[ring_slot].pool.as_ref())
        {
            p.cmd_write(frame.cmd, query);
        }
    }

    /// Records pass `position`: its barriers, a timestamp either side, dynamic rendering
    /// around its closure for graphics passes. A failing closure's error names the pass.
    fn record_pass(
        &self,
        frame: &FrameRecording<'_>,
        position: usize,
        record: Option<ExecuteFn<'_>>,
    ) -> Result<(), GraphError> {
        let (cmd, pass) = (frame.cmd, &frame.plan.passes[position]);
        self.record_barriers(
            cmd,
            &pass.barriers,
            frame.resolved,
            frame.plan,
            frame.slot_entry,
        );
        self.write_timestamp(frame, 2 * position as u32);
        // Kept to the end of the pass; dropping it destroys it once the GPU has finished
        // this frame (deferred destruction).
        let layer_view = match pass.extent {
            Some(_) => {
                let view = rendering::layer_view(&self.ctx, pass, frame.resolved)?;
                let depth_layer = view.as_ref().map(|v| v.raw());
                rendering::begin_rendering(&self.ctx, cmd, pass, frame.resolved, depth_layer);
                view
            }
            None => None,
        };
        let mut context = PassContext {
            cmd,
            ctx: &self.ctx,
            resolved: frame.resolved,
            graph: frame.graph,
            pass: &pass.name,
            extent: pass.extent,
        };
        let result = record.map_or(Ok(()), |record| record(&mut context));
        if pass.extent.is_some() {
            // SAFETY: rendering was begun above on this command buffer.
            unsafe { self.ctx.device().cmd_end_rendering(cmd) };
        }
        result.map_err(|e| match e {
            e @ GraphError::Pass { .. } => e,
            other => GraphError::Pass {
                pass: pass.name.clone(),
                source: Box::new(other),
            },
        })?;
        self.write_timestamp(frame, 2 * position as u32 + 1);
        drop(layer_view);
        Ok(())
    }

    /// The pool remembers each slot's last use for the next frame's first barrier.
    fn remember_final_states(&mut self, plan: &Plan, slot_entry: &[usize]) {
        for (s, slot) in plan.slots.iter().enumerate() {
            if let Some(&last) = slot.resources.last() {
                self.pool[slot_entry[s]].state = plan.resources[last.0 as usize].final_state;
            }
        }
    }

    /// The exported resources of the frame, by resource index.
    fn exports(&self, plan: &Plan, slot_entry: &[usize]) -> FrameOutputs {
        let mut outputs = FrameOutputs {
            graph: 0,
            images: HashMap::new(),
            buffers: HashMap::new(),
            cpu_record_ns: Vec::new(),
        };
        for (r, pr) in plan.resources.iter().enumerate() {
            if let (Some(_), Some(s)) = (pr.export, pr.slot) {
                match &self.pool[slot_entry[s]].physical {
                    Physical::Image(i) => {
                        outputs.images.insert(r as u32, i.clone());
                    }
                    Physical::Buffer(b) => {
                        outputs.buffers.insert(r as u32, b.clone());
                    }
                }
            }
        }
        outputs
    }

    /// Per-pass timings of the frame last recorded in `ring_slot`. Call after its submission
    /// finished.
    pub fn timings(&self, ring_slot: usize) -> Result<Vec<PassTiming>, GraphError> {
        let slot = &self.timing[ring_slot % self.timing.len()];
        let stamps = match &slot.pool {
            Some(p) => p.read_ns(2 * slot.names.len() as u32)?,
            None => vec![None; 2 * slot.names.len()],
        };
        Ok(slot
            .names
            .iter()
            .enumerate()
            .map(|(i, name)| PassTiming {
                name: name.clone(),
                gpu_ns: match (stamps.get(2 * i), stamps.get(2 * i + 1)) {
                    (Some(Some(a)), Some(Some(b))) => Some((b - a).max(0.0)),
                    _ => None,
                },
                cpu_record_ns: slot.cpu[i],
            })
            .collect())
    }

    fn record_barriers(
        &self,
        cmd: vk::CommandBuffer,
        barriers: &[PlannedBarrier],
        resolved: &[Resolved],
        plan: &Plan,
        slot_entry: &[usize],
    ) {
        let mut images = Vec::new();
        let mut buffers = Vec::new();
        for b in barriers {
            let mut spec = b.spec;
            if b.from_previous_frame {
                if let Some(s) = plan.resources[b.resource.0 as usize].slot {
                    let previous = self.pool[slot_entry[s]].state;
                    spec.src_stages = previous.pending_stages();
                    spec.src_access = previous.write.map_or(vk::AccessFlags2::NONE, |w| w.1);
                }
                let layout_change = spec.old_layout != spec.new_layout;
                if spec.src_stages == vk::PipelineStageFlags2::NONE && !layout_change {
                    continue;
                }
            }
            match resolved[b.resource.0 as usize] {
                Resolved::Image(i) => {
                    let (mips, layers) = match &plan.resources[b.resource.0 as usize].slot {
                        Some(s) => match &plan.slots[*s].desc {
                            SlotDesc::Image(info, _) => (info.mip_levels, info.array_layers),
                            SlotDesc::Buffer(..) => (1, 1),
                        },
                        None => (vk::REMAINING_MIP_LEVELS, vk::REMAINING_ARRAY_LAYERS),
                    };
                    images.push(
                        vk::ImageMemoryBarrier2::default()
                            .src_stage_mask(spec.src_stages)
                            .src_access_mask(spec.src_access)
                            .dst_stage_mask(spec.dst_stages)
                            .dst_access_mask(spec.dst_access)
                            .old_layout(spec.old_layout)
                            .new_layout(spec.new_layout)
                            .src_queue_family_index(vk::QUEUE_FAMILY_IGNORED)
                            .dst_queue_family_index(vk::QUEUE_FAMILY_IGNORED)
                            .image(i.image)
                            .subresource_range(vk::ImageSubresourceRange {
                                aspect_mask: aspect_of(i.format),
                                base_mip_level: 0,
                                level_count: mips,
                                base_array_layer: 0,
                                layer_count: layers,
                            }),
                    );
                }
                Resolved::Buffer(buf) => buffers.push(
                    vk::BufferMemoryBarrier2::default()
                        .src_stage_mask(spec.src_stages)
                        .src_access_mask(spec.src_access)
                        .dst_stage_mask(spec.dst_stages)
                        .dst_access_mask(spec.dst_access)
                        .src_queue_family_index(vk::QUEUE_FAMILY_IGNORED)
                        .dst_queue_family_index(vk::QUEUE_FAMILY_IGNORED)
                        .buffer(buf.buffer)
                        .offset(0)
                        .size(vk::WHOLE_SIZE),
                ),
                Resolved::Unused => {}
            }
        }
        self.ctx.cmd_barriers(cmd, &images, &buffers);
    }
}
