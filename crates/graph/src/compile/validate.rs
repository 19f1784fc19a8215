//! Phase 1, validate: each pass's declarations merged per resource (conflicting layouts
//! are errors) and its attachments checked to agree in size and samples.

use crate::error::GraphError;
use crate::graph::{PassKind, PassNode, ResourceNode};
use ash::vk;
use ashlight_device::Access;

/// What validation found of every pass, by declaration index.
pub(super) struct Validated {
    /// Each pass's uses, one per resource.
    pub(super) uses: Vec<Vec<PassUse>>,
    /// Each pass's attachment extent (none for passes without attachments).
    pub(super) extents: Vec<Option<vk::Extent2D>>,
}

/// Validates every pass of `passes`.
pub(super) fn validate(
    passes: &[PassNode<'_>],
    resources: &[ResourceNode],
) -> Result<Validated, GraphError> {
    let mut uses = Vec::with_capacity(passes.len());
    let mut extents = Vec::with_capacity(passes.len());
    for pass in passes {
        uses.push(merge_uses(pass, resources)?);
        extents.push(check_attachments(pass, resources)?);
    }
    Ok(Validated { uses, extents })
}

/// How one pass uses one resource, merged over its declarations.
pub(super) struct PassUse {
    pub(super) resource: usize,
    pub(super) accesses: Vec<Access>,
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
