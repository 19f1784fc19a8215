//! Compiling a [`Graph`]: cull, order, lifetimes, usage flags, pool slots and one barrier
//! batch per pass — all without a GPU, so the result can be inspected and tested.

use crate::error::GraphError;
use crate::graph::{ExecuteFn, Graph, LoadOp, PassKind, PassNode, ResourceNode};
use crate::handle::ResourceId;
use crate::resource::{BufferInfo, ImageInfo, Origin};
use crate::sync::{combine, BarrierSpec, SyncState};
use ash::vk;
use ashlight_device::Access;
use std::cmp::Reverse;
use std::collections::{BTreeSet, BinaryHeap};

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

/// How one pass uses one resource, merged over its declarations.
struct PassUse {
    resource: usize,
    accesses: Vec<Access>,
}

fn dedup(ids: impl Iterator<Item = ResourceId>) -> Vec<ResourceId> {
    let mut v: Vec<ResourceId> = ids.collect();
    v.sort();
    v.dedup();
    v
}

fn describe(a: &Access) -> String {
    format!("{a:?}")
}

/// Merges a pass's declarations per resource; conflicting layouts are errors.
fn merge_uses(pass: &PassNode<'_>, resources: &[ResourceNode]) -> Result<Vec<PassUse>, GraphError> {
    let mut out: Vec<PassUse> = Vec::new();
    for u in &pass.uses {
        let r = u.resource as usize;
        match out.iter_mut().find(|p| p.resource == r) {
            None => out.push(PassUse {
                resource: r,
                accesses: vec![u.access],
            }),
            Some(p) => {
                let first = p.accesses[0];
                let attachment = |a: &Access| {
                    matches!(
                        a,
                        Access::ColorAttachmentWrite
                            | Access::ColorAttachmentReadWrite
                            | Access::DepthStencilAttachmentWrite
                            | Access::DepthStencilAttachmentRead
                    )
                };
                let shader = |a: &Access| {
                    matches!(
                        a,
                        Access::SampledRead(_)
                            | Access::DepthSampledRead(_)
                            | Access::StorageRead(_)
                            | Access::StorageWrite(_)
                            | Access::StorageReadWrite(_)
                    )
                };
                if resources[r].origin.is_image()
                    && ((attachment(&first) && shader(&u.access))
                        || (shader(&first) && attachment(&u.access)))
                {
                    return Err(GraphError::AttachmentAndSampled {
                        pass: pass.name.clone(),
                        resource: resources[r].name.clone(),
                    });
                }
                let same_layout = !resources[r].origin.is_image()
                    || first.info().layout == u.access.info().layout;
                let writes = p
                    .accesses
                    .iter()
                    .chain([&u.access])
                    .filter(|a| a.is_write())
                    .count();
                let storage_rw = p.accesses.iter().chain([&u.access]).all(|a| {
                    matches!(
                        a,
                        Access::StorageRead(_)
                            | Access::StorageWrite(_)
                            | Access::StorageReadWrite(_)
                    )
                });
                if !same_layout || (writes > 0 && !storage_rw) {
                    return Err(GraphError::ConflictingAccess {
                        pass: pass.name.clone(),
                        resource: resources[r].name.clone(),
                        first: describe(&first),
                        second: describe(&u.access),
                    });
                }
                p.accesses.push(u.access);
            }
        }
    }
    Ok(out)
}

/// Checks that a graphics pass's attachments agree; returns the render area.
fn check_attachments(
    pass: &PassNode<'_>,
    resources: &[ResourceNode],
) -> Result<Option<vk::Extent2D>, GraphError> {
    // (resource, renders into one layer)
    let mut ids: Vec<(usize, bool)> = pass
        .colors
        .iter()
        .map(|c| (c.resource as usize, c.layer.is_some()))
        .collect();
    if let Some(d) = &pass.depth {
        ids.push((d.resource as usize, d.layer.is_some()));
    }
    if ids.is_empty() {
        return Ok(None);
    }
    if pass.kind == PassKind::Compute {
        return Err(GraphError::ComputeAttachment {
            pass: pass.name.clone(),
            resource: resources[ids[0].0].name.clone(),
        });
    }
    let mut extent: Option<vk::Extent2D> = None;
    let mut samples: Option<u32> = None;
    for (r, layered) in ids {
        let node = &resources[r];
        let Some((_, e, s, mips, layers)) = node.origin.image_shape() else {
            continue;
        };
        if mips != 1 || (layers != 1 && !layered) {
            return Err(GraphError::UnsupportedAttachment {
                pass: pass.name.clone(),
                resource: node.name.clone(),
                mips,
                layers,
            });
        }
        let conflict = |detail: String| GraphError::AttachmentConflict {
            pass: pass.name.clone(),
            resource: node.name.clone(),
            detail,
        };
        match extent {
            Some(x) if x != e => {
                return Err(conflict(format!(
                    "extent {}x{} differs from {}x{}",
                    e.width, e.height, x.width, x.height
                )))
            }
            _ => extent = Some(e),
        }
        match samples {
            Some(x) if x != s => return Err(conflict(format!("{s} samples differ from {x}"))),
            _ => samples = Some(s),
        }
    }
    Ok(extent)
}

impl<'a> Graph<'a> {
    /// Compiles the graph: validates it, culls passes that contribute to nothing, orders
    /// the rest by their data dependencies, derives lifetimes, usage flags, pool slots and
    /// one barrier batch per pass.
    pub fn compile(mut self) -> Result<CompiledGraph<'a>, GraphError> {
        if !self.errors.is_empty() {
            return Err(self.errors.swap_remove(0));
        }
        let n = self.passes.len();
        let mut merged = Vec::with_capacity(n);
        let mut extents = Vec::with_capacity(n);
        for pass in &self.passes {
            merged.push(merge_uses(pass, &self.resources)?);
            extents.push(check_attachments(pass, &self.resources)?);
        }

        // Readers of each (resource, version).
        let mut readers: Vec<Vec<Vec<usize>>> = self
            .resources
            .iter()
            .map(|r| vec![Vec::new(); r.producers.len()])
            .collect();
        for (p, pass) in self.passes.iter().enumerate() {
            for u in &pass.uses {
                if let Some(v) = u.reads {
                    readers[u.resource as usize][v as usize].push(p);
                }
            }
        }

        // Cull: keep passes with side effects, passes writing imports or exported
        // versions, and everything they read from.
        let mut needed = vec![false; n];
        let mut stack: Vec<usize> = Vec::new();
        for (p, pass) in self.passes.iter().enumerate() {
            let root = pass.side_effect
                || pass.uses.iter().any(|u| {
                    u.writes.is_some_and(|v| {
                        let r = &self.resources[u.resource as usize];
                        r.origin.is_imported()
                            || (r.export.is_some() && v as usize == r.producers.len() - 1)
                    })
                });
            if root {
                needed[p] = true;
                stack.push(p);
            }
        }
        while let Some(p) = stack.pop() {
            for u in &self.passes[p].uses {
                if let Some(v) = u.reads {
                    if let Some(q) = self.resources[u.resource as usize].producers[v as usize] {
                        if !needed[q] {
                            needed[q] = true;
                            stack.push(q);
                        }
                    }
                }
            }
        }

        // Edges: producer → reader (RAW), previous producer → writer (WAW), readers of the
        // replaced version → writer (WAR).
        let mut successors: Vec<BTreeSet<usize>> = vec![BTreeSet::new(); n];
        for (p, pass) in self.passes.iter().enumerate().filter(|(p, _)| needed[*p]) {
            for u in &pass.uses {
                let r = &self.resources[u.resource as usize];
                if let Some(v) = u.reads {
                    if let Some(q) = r.producers[v as usize] {
                        successors[q].insert(p);
                    }
                }
                if let Some(v) = u.writes {
                    let previous = v as usize - 1;
                    if let Some(q) = r.producers[previous] {
                        if needed[q] {
                            successors[q].insert(p);
                        }
                    }
                    for &q in &readers[u.resource as usize][previous] {
                        if q != p && needed[q] {
                            successors[q].insert(p);
                        }
                    }
                }
            }
        }
        successors.iter_mut().for_each(|s| {
            s.retain(|&q| needed[q]);
        });
        let mut indegree = vec![0usize; n];
        for s in &successors {
            for &q in s {
                indegree[q] += 1;
            }
        }
        let mut ready: BinaryHeap<Reverse<usize>> = (0..n)
            .filter(|&p| needed[p] && indegree[p] == 0)
            .map(Reverse)
            .collect();
        let mut order = Vec::with_capacity(n);
        while let Some(Reverse(p)) = ready.pop() {
            order.push(p);
            for &q in &successors[p] {
                indegree[q] -= 1;
                if indegree[q] == 0 {
                    ready.push(Reverse(q));
                }
            }
        }
        let needed_count = needed.iter().filter(|&&x| x).count();
        if order.len() != needed_count {
            let stuck: Vec<&str> = (0..n)
                .filter(|&p| needed[p] && indegree[p] > 0)
                .map(|p| self.passes[p].name.as_str())
                .collect();
            return Err(GraphError::Cycle {
                passes: stuck.join(", "),
            });
        }

        // Lifetimes and usage.
        let mut planned: Vec<PlannedResource> = self
            .resources
            .iter()
            .map(|r| PlannedResource {
                name: r.name.clone(),
                lifetime: None,
                image_usage: vk::ImageUsageFlags::empty(),
                buffer_usage: vk::BufferUsageFlags::empty(),
                slot: None,
                imported: r.origin.is_imported(),
                export: r.export,
                final_state: SyncState::fresh(),
            })
            .collect();
        for (position, &p) in order.iter().enumerate() {
            for u in &merged[p] {
                let pr = &mut planned[u.resource];
                pr.lifetime = Some(match pr.lifetime {
                    None => (position, position),
                    Some((first, _)) => (first, position),
                });
                for a in &u.accesses {
                    pr.image_usage |= a.image_usage();
                    pr.buffer_usage |= a.buffer_usage();
                }
            }
        }
        for pr in planned.iter_mut() {
            if let (Some(after), Some((first, _))) = (pr.export, pr.lifetime) {
                pr.image_usage |= after.image_usage();
                pr.buffer_usage |= after.buffer_usage();
                pr.lifetime = Some((first, order.len()));
            }
        }

        // Pool slots: identical descriptions with disjoint lifetimes share one.
        let mut slots: Vec<Slot> = Vec::new();
        let mut slot_end: Vec<usize> = Vec::new();
        let mut transients: Vec<usize> = (0..self.resources.len())
            .filter(|&r| !planned[r].imported && planned[r].lifetime.is_some())
            .collect();
        transients.sort_by_key(|&r| (planned[r].lifetime.map(|l| l.0), r));
        for r in transients {
            let (first, last) = planned[r].lifetime.unwrap_or((0, 0));
            let desc = match &self.resources[r].origin {
                Origin::TransientImage(i) => SlotDesc::Image(i.clone(), planned[r].image_usage),
                Origin::TransientBuffer(b) => SlotDesc::Buffer(b.clone(), planned[r].buffer_usage),
                _ => continue,
            };
            let reusable =
                (0..slots.len()).find(|&s| slots[s].desc.compatible(&desc) && slot_end[s] < first);
            let s = match reusable {
                Some(s) => s,
                None => {
                    slots.push(Slot {
                        desc,
                        resources: Vec::new(),
                    });
                    slot_end.push(0);
                    slots.len() - 1
                }
            };
            slots[s].resources.push(ResourceId(r as u32));
            slot_end[s] = last;
            planned[r].slot = Some(s);
        }

        // Barriers: walk the order with each resource's state.
        let mut states: Vec<Option<SyncState>> = self
            .resources
            .iter()
            .map(|r| {
                r.origin
                    .import_accesses()
                    .map(|(before, _)| SyncState::after(before))
            })
            .collect();
        let mut slot_state: Vec<Option<SyncState>> = vec![None; slots.len()];
        let mut passes_out = Vec::with_capacity(order.len());
        for &p in &order {
            let pass = &self.passes[p];
            let mut barriers = Vec::new();
            for u in &merged[p] {
                let r = u.resource;
                let is_image = self.resources[r].origin.is_image();
                let (info, write) = combine(&u.accesses);
                let (mut state, discard, previous_frame) = match states[r] {
                    Some(s) => (s, false, false),
                    None => match planned[r].slot.and_then(|s| slot_state[s]) {
                        Some(previous_occupant) => (previous_occupant, true, false),
                        None => (SyncState::fresh(), true, true),
                    },
                };
                let barrier = state.transition(info, write, is_image, discard);
                states[r] = Some(state);
                if let Some(spec) = barrier.or_else(|| {
                    // A pooled slot's first use must still wait for the previous frame.
                    previous_frame.then_some(BarrierSpec {
                        src_stages: vk::PipelineStageFlags2::NONE,
                        src_access: vk::AccessFlags2::NONE,
                        dst_stages: info.stages,
                        dst_access: info.access,
                        old_layout: vk::ImageLayout::UNDEFINED,
                        new_layout: if is_image {
                            info.layout
                        } else {
                            vk::ImageLayout::UNDEFINED
                        },
                    })
                }) {
                    barriers.push(PlannedBarrier {
                        resource: ResourceId(r as u32),
                        name: self.resources[r].name.clone(),
                        spec,
                        from_previous_frame: previous_frame,
                    });
                }
            }
            // When a transient's lifetime ends, its slot's next occupant starts from here.
            for u in &merged[p] {
                let r = u.resource;
                if let (Some(s), Some((_, last))) = (planned[r].slot, planned[r].lifetime) {
                    if order.get(last) == Some(&p) {
                        slot_state[s] = states[r];
                    }
                }
            }
            let is_read_later = |r: usize| {
                let node = &self.resources[r];
                node.origin.is_imported() || node.export.is_some() || {
                    // The version this pass wrote is read by a needed pass.
                    pass.uses.iter().any(|u| {
                        u.resource as usize == r
                            && u.writes.is_some_and(|v| {
                                readers[r][v as usize].iter().any(|&q| needed[q] && q != p)
                            })
                    })
                }
            };
            passes_out.push(PlannedPass {
                name: pass.name.clone(),
                kind: pass.kind,
                declared: p,
                barriers,
                colors: pass
                    .colors
                    .iter()
                    .map(|c| PlannedColor {
                        resource: ResourceId(c.resource),
                        load: c.load,
                        store: is_read_later(c.resource as usize),
                    })
                    .collect(),
                depth: pass.depth.as_ref().map(|d| PlannedDepth {
                    resource: ResourceId(d.resource),
                    layer: d.layer,
                    load: d.load,
                    write: d.write,
                    store: d.write && is_read_later(d.resource as usize),
                }),
                extent: extents[p],
                render_area: pass.render_area,
                reads: dedup(
                    pass.uses
                        .iter()
                        .filter(|u| u.reads.is_some())
                        .map(|u| ResourceId(u.resource)),
                ),
                writes: dedup(
                    pass.uses
                        .iter()
                        .filter(|u| u.writes.is_some())
                        .map(|u| ResourceId(u.resource)),
                ),
            });
        }

        // Epilogue: imports and exports into their final access.
        let mut epilogue = Vec::new();
        for (r, node) in self.resources.iter().enumerate() {
            let after = node
                .origin
                .import_accesses()
                .map(|(_, a)| a)
                .or(node.export);
            let (Some(after), Some(mut state)) = (after, states[r]) else {
                continue;
            };
            let info = after.info();
            if let Some(spec) =
                state.transition(info, after.is_write(), node.origin.is_image(), false)
            {
                epilogue.push(PlannedBarrier {
                    resource: ResourceId(r as u32),
                    name: node.name.clone(),
                    spec,
                    from_previous_frame: false,
                });
            }
            states[r] = Some(state);
        }
        for (r, pr) in planned.iter_mut().enumerate() {
            if let Some(s) = states[r] {
                pr.final_state = s;
            }
        }

        let culled = (0..n)
            .filter(|&p| !needed[p])
            .map(|p| self.passes[p].name.clone())
            .collect();
        let origins = self.resources.iter().map(|r| r.origin.clone()).collect();
        let mut closures: Vec<Option<ExecuteFn<'a>>> =
            self.passes.iter_mut().map(|p| p.execute.take()).collect();
        let closures = order.iter().map(|&p| closures[p].take()).collect();
        Ok(CompiledGraph {
            graph: self.id,
            plan: Plan {
                passes: passes_out,
                culled,
                resources: planned,
                slots,
                epilogue,
            },
            origins,
            closures,
        })
    }
}
