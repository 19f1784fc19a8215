//! Phases 2 and 3, cull and order: the passes that contribute to something (side effects,
//! imports written, exports), and an order of them that respects every read-after-write,
//! write-after-write and write-after-read dependency (the earliest-declared ready pass
//! first, so independent passes keep their declaration order).

use crate::error::GraphError;
use crate::graph::{PassNode, ResourceNode};
use std::cmp::Reverse;
use std::collections::{BTreeSet, BinaryHeap};

/// The passes that read each version of each resource: `readers[resource][version]`.
pub(super) type Readers = Vec<Vec<Vec<usize>>>;

/// Who reads what.
pub(super) fn readers(passes: &[PassNode<'_>], resources: &[ResourceNode]) -> Readers {
    let mut readers: Readers = resources
        .iter()
        .map(|r| vec![Vec::new(); r.producers.len()])
        .collect();
    for (p, pass) in passes.iter().enumerate() {
        for u in &pass.uses {
            if let Some(v) = u.reads {
                readers[u.resource as usize][v as usize].push(p);
            }
        }
    }
    readers
}

/// Which passes are needed: those with side effects, those writing imports or exported
/// versions, and everything they read from.
pub(super) fn cull(passes: &[PassNode<'_>], resources: &[ResourceNode]) -> Vec<bool> {
    let mut needed = vec![false; passes.len()];
    let mut stack: Vec<usize> = Vec::new();
    for (p, pass) in passes.iter().enumerate() {
        let root = pass.side_effect
            || pass.uses.iter().any(|u| {
                u.writes.is_some_and(|v| {
                    let r = &resources[u.resource as usize];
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
        for u in &passes[p].uses {
            let Some(v) = u.reads else { continue };
            if let Some(q) = resources[u.resource as usize].producers[v as usize] {
                if !needed[q] {
                    needed[q] = true;
                    stack.push(q);
                }
            }
        }
    }
    needed
}

/// The needed passes in an order that respects their dependencies; a cycle is an error
/// naming the passes in it.
pub(super) fn order(
    passes: &[PassNode<'_>],
    resources: &[ResourceNode],
    readers: &Readers,
    needed: &[bool],
) -> Result<Vec<usize>, GraphError> {
    let n = passes.len();
    let successors = successors(passes, resources, readers, needed);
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
            .map(|p| passes[p].name.as_str())
            .collect();
        return Err(GraphError::Cycle {
            passes: stuck.join(", "),
        });
    }
    Ok(order)
}

/// Edges between needed passes: producer → reader (RAW), previous producer → writer
/// (WAW), readers of the replaced version → writer (WAR).
fn successors(
    passes: &[PassNode<'_>],
    resources: &[ResourceNode],
    readers: &Readers,
    needed: &[bool],
) -> Vec<BTreeSet<usize>> {
    let mut successors: Vec<BTreeSet<usize>> = vec![BTreeSet::new(); passes.len()];
    for (p, pass) in passes.iter().enumerate().filter(|(p, _)| needed[*p]) {
        for u in &pass.uses {
            let r = &resources[u.resource as usize];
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
    successors
}
