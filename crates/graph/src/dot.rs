//! Graphviz DOT export of a compiled frame: passes as boxes, resources as ellipses, an edge
//! for each read (resource → pass) and write (pass → resource).

use crate::plan::{CompiledGraph, Plan};
use std::fmt::Write;

fn escape(s: &str) -> String {
    s.replace('\\', "\\\\").replace('"', "\\\"")
}

impl CompiledGraph<'_> {
    /// Graphviz DOT of the frame: passes, resources, reads and writes.
    pub fn to_dot(&self) -> String {
        to_dot(self.plan())
    }
}

fn to_dot(plan: &Plan) -> String {
    let mut out =
        String::from("digraph frame {\n  rankdir=LR;\n  node [fontname=\"sans-serif\"];\n");
    for (i, r) in plan.resources.iter().enumerate() {
        if r.lifetime.is_none() {
            continue;
        }
        let style = if r.imported { ", style=bold" } else { "" };
        let slot = r.slot.map(|s| format!("\\nslot {s}")).unwrap_or_default();
        let _ = writeln!(
            out,
            "  r{i} [shape=ellipse, label=\"{}{slot}\"{style}];",
            escape(&r.name)
        );
    }
    for (i, p) in plan.passes.iter().enumerate() {
        let _ = writeln!(
            out,
            "  p{i} [shape=box, label=\"{}\\n{} barrier(s)\"];",
            escape(&p.name),
            p.barriers.len()
        );
    }
    for (i, p) in plan.passes.iter().enumerate() {
        for r in &p.reads {
            let _ = writeln!(out, "  r{} -> p{i};", r.0);
        }
        for r in &p.writes {
            let _ = writeln!(out, "  p{i} -> r{};", r.0);
        }
    }
    out.push_str("}\n");
    out
}
