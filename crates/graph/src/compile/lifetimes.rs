//! Phases 4 and 5, lifetimes and aliasing: each resource's first and last pass and the
//! usage flags its accesses need, then pool slots — transients of identical descriptions
//! whose lifetimes do not overlap share one.

use super::validate::PassUse;
use crate::graph::ResourceNode;
use crate::handle::ResourceId;
use crate::plan::{PlannedResource, Slot, SlotDesc};
use crate::resource::Origin;
use crate::sync::SyncState;
use ash::vk;

/// Every resource's lifetime (positions in `order`) and usage; exported ones live to the
/// end of the frame and get their final access's usage too.
pub(super) fn lifetimes(
    resources: &[ResourceNode],
    uses: &[Vec<PassUse>],
    order: &[usize],
) -> Vec<PlannedResource> {
    let mut planned: Vec<PlannedResource> = resources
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
        for u in &uses[p] {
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
    planned
}

/// Assigns the transients of `planned` to pool slots (recorded in each one's `slot`), the
/// earliest-starting first, each into the first compatible slot that is free by then.
pub(super) fn alias(resources: &[ResourceNode], planned: &mut [PlannedResource]) -> Vec<Slot> {
    let mut slots: Vec<Slot> = Vec::new();
    let mut slot_end: Vec<usize> = Vec::new();
    let mut transients: Vec<usize> = (0..resources.len())
        .filter(|&r| !planned[r].imported && planned[r].lifetime.is_some())
        .collect();
    transients.sort_by_key(|&r| (planned[r].lifetime.map(|l| l.0), r));
    for r in transients {
        let (first, last) = planned[r].lifetime.unwrap_or((0, 0));
        let desc = match &resources[r].origin {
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
    slots
}
