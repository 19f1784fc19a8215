//! Writes compiled [`ShaderModule`]s as Rust source: static reflection data and SPIR-V words.

use crate::reflection::{BindingKind, ShaderModule};
use std::fmt::Write;

/// A Rust expression of type `ShaderModule` with `'static` borrowed data.
pub fn module_literal(module: &ShaderModule) -> String {
    let mut s = String::new();
    let _ = write!(
        s,
        "ShaderModule {{ name: Cow::Borrowed({:?}), entry_points: Cow::Borrowed(&[",
        module.name
    );
    for ep in module.entry_points.iter() {
        let _ = write!(
            s,
            "EntryPoint {{ name: Cow::Borrowed({:?}), stage: Stage::{:?}, workgroup_size: {:?}, ",
            ep.name, ep.stage, ep.workgroup_size
        );
        s.push_str("spirv: Cow::Borrowed(&[");
        for (i, w) in ep.spirv.iter().enumerate() {
            if i % 16 == 0 {
                s.push('\n');
            }
            let _ = write!(s, "{w:#010x},");
        }
        s.push_str("]), bindings: Cow::Borrowed(&[");
        for b in ep.bindings.iter() {
            let kind = match b.kind {
                BindingKind::UniformBuffer => "BindingKind::UniformBuffer".to_owned(),
                BindingKind::StorageBuffer { read_only } => {
                    format!("BindingKind::StorageBuffer {{ read_only: {read_only} }}")
                }
                BindingKind::SampledImage {
                    depth,
                    multisampled,
                } => format!(
                    "BindingKind::SampledImage {{ depth: {depth}, multisampled: {multisampled} }}"
                ),
                BindingKind::StorageImage { read_only } => {
                    format!("BindingKind::StorageImage {{ read_only: {read_only} }}")
                }
                BindingKind::Sampler { comparison } => {
                    format!("BindingKind::Sampler {{ comparison: {comparison} }}")
                }
            };
            let stages: Vec<String> = b.stages.iter().map(|s| format!("Stage::{s:?}")).collect();
            let _ = write!(
                s,
                "Binding {{ name: Cow::Borrowed({:?}), group: {}, binding: {}, kind: {kind}, count: {}, stages: Cow::Borrowed(&[{}]) }},",
                b.name,
                b.group,
                b.binding,
                b.count,
                stages.join(",")
            );
        }
        let _ = write!(
            s,
            "]), push_constant_size: {}, vertex_inputs: Cow::Borrowed(&[",
            ep.push_constant_size
        );
        for v in ep.vertex_inputs.iter() {
            let _ = write!(
                s,
                "VertexInput {{ location: {}, name: Cow::Borrowed({:?}), scalar: ScalarType::{:?}, components: {} }},",
                v.location, v.name, v.scalar, v.components
            );
        }
        s.push_str("]) },\n");
    }
    s.push_str("]) }");
    s
}
