//! Phase 6, barriers: walking the order with every resource's synchronization state, one
//! barrier batch before each pass (a pooled slot's first use in a frame waits for the
//! previous frame's last), which attachments are stored, and the epilogue that leaves
//! imports and exports in their final access.

use super::order::Readers;
use super::validate::Validated;
use crate::graph::{PassNode, ResourceNode};
use crate::handle::ResourceId;
use crate::plan::{PlannedBarrier, PlannedColor, PlannedDepth, PlannedPass, PlannedResource};
use crate::sync::{combine, BarrierSpec, SyncState};
use ash::vk;

/// What the barrier walk reads.
pub(super) struct Walk<'g, 'a> {
    pub(super) passes: &'g [PassNode<'a>],
    pub(super) resources: &'g [ResourceNode],
    pub(super) validated: &'g Validated,
    pub(super) readers: &'g Readers,
    pub(super) needed: &'g [bool],
    pub(super) order: &'g [usize],
}

/// The passes in order with their barriers, and the epilogue; records each resource's
/// state at the end of the frame in `planned`.
pub(super) fn barriers(
    walk: &Walk<'_, '_>,
    planned: &mut [PlannedResource],
    slot_count: usize,
) -> (Vec<PlannedPass>, Vec<PlannedBarrier>) {
    let mut states: Vec<Option<SyncState>> = walk
        .resources
        .iter()
        .map(|r| {
            r.origin
                .import_accesses()
                .map(|(before, _)| SyncState::after(before))
        })
        .collect();
    let mut slot_state: Vec<Option<SyncState>> = vec![None; slot_count];
    let mut passes_out = Vec::with_capacity(walk.order.len());
    for &p in walk.order {
        let barriers = pass_barriers(walk, p, planned, (&mut states, &slot_state));
        // When a transient's lifetime ends, its slot's next occupant starts from here.
        for u in &walk.validated.uses[p] {
            let r = u.resource;
            if let (Some(s), Some((_, last))) = (planned[r].slot, planned[r].lifetime) {
                if walk.order.get(last) == Some(&p) {
                    slot_state[s] = states[r];
                }
            }
        }
        passes_out.push(planned_pass(walk, p, barriers));
    }
    let epilogue = epilogue(walk.resources, &mut states);
    for (r, pr) in planned.iter_mut().enumerate() {
        if let Some(s) = states[r] {
            pr.final_state = s;
        }
    }
    (passes_out, epilogue)
}

/// The barriers before pass `p`, moving `states` to after its accesses. A resource without
/// a state yet starts from its slot's previous occupant, or — a slot's first use in the
/// frame — from the previous frame.
fn pass_barriers(
    walk: &Walk<'_, '_>,
    p: usize,
    planned: &[PlannedResource],
    (states, slot_state): (&mut [Option<SyncState>], &[Option<SyncState>]),
) -> Vec<PlannedBarrier> {
    let mut barriers = Vec::new();
    for u in &walk.validated.uses[p] {
        let r = u.resource;
        let is_image = walk.resources[r].origin.is_image();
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
        // A pooled slot's first use must still wait for the previous frame.
        let first_use = previous_frame.then_some(BarrierSpec {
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
        });
        if let Some(spec) = barrier.or(first_use) {
            barriers.push(PlannedBarrier {
                resource: ResourceId(r as u32),
                name: walk.resources[r].name.clone(),
                spec,
                from_previous_frame: previous_frame,
            });
        }
    }
    barriers
}

/// Pass `p` as the plan holds it: its barriers, its attachments (stored when anything
/// reads them later) and what it reads and writes.
fn planned_pass(walk: &Walk<'_, '_>, p: usize, barriers: Vec<PlannedBarrier>) -> PlannedPass {
    let pass = &walk.passes[p];
    let is_read_later = |r: usize| {
        let node = &walk.resources[r];
        node.origin.is_imported() || node.export.is_some() || {
            // The version this pass wrote is read by a needed pass.
            pass.uses.iter().any(|u| {
                u.resource as usize == r
                    && u.writes.is_some_and(|v| {
                        walk.readers[r][v as usize]
                            .iter()
                            .any(|&q| walk.needed[q] && q != p)
                    })
            })
        }
    };
    PlannedPass {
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
        extent: walk.validated.extents[p],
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
    }
}

/// The barriers after the last pass: imports and exports into their final access.
fn epilogue(resources: &[ResourceNode], states: &mut [Option<SyncState>]) -> Vec<PlannedBarrier> {
    let mut epilogue = Vec::new();
    for (r, node) in resources.iter().enumerate() {
        let after = node
            .origin
            .import_accesses()
            .map(|(_, a)| a)
            .or(node.export);
        let (Some(after), Some(mut state)) = (after, states[r]) else {
            continue;
        };
        let info = after.info();
        if let Some(spec) = state.transition(info, after.is_write(), node.origin.is_image(), false)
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
    epilogue
}

fn dedup(ids: impl Iterator<Item = ResourceId>) -> Vec<ResourceId> {
    let mut v: Vec<ResourceId> = ids.collect();
    v.sort();
    v.dedup();
    v
}
