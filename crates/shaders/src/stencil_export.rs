//! Fragment shaders that write the stencil reference (`VK_EXT_shader_stencil_export`).
//!
//! WGSL (and naga) have no built-in for SPIR-V's `FragStencilRefEXT`, so ashlight has a
//! convention: a fragment shader's `u32` output at `@location(STENCIL_REF_LOCATION)` is its
//! stencil reference. [`export_stencil`] rewrites the SPIR-V naga writes for such an output:
//! the `Location` decoration becomes `BuiltIn FragStencilRefEXT`, the entry point declares
//! `StencilRefReplacingEXT`, and the module the `StencilExportEXT` capability and its
//! extension. An output at that location of another type than a 32-bit integer is left as
//! it is. Pipelines using such a shader need a device with `VK_EXT_shader_stencil_export`
//! enabled.

/// The fragment output location that carries the stencil reference.
pub const STENCIL_REF_LOCATION: u32 = 7;

const OP_EXTENSION: u32 = 10;
const OP_ENTRY_POINT: u32 = 15;
const OP_EXECUTION_MODE: u32 = 16;
const OP_CAPABILITY: u32 = 17;
const OP_TYPE_INT: u32 = 21;
const OP_TYPE_POINTER: u32 = 32;
const OP_VARIABLE: u32 = 59;
const OP_DECORATE: u32 = 71;
const EXECUTION_MODEL_FRAGMENT: u32 = 4;
const STORAGE_CLASS_OUTPUT: u32 = 3;
const DECORATION_BUILT_IN: u32 = 11;
const DECORATION_LOCATION: u32 = 30;
const BUILT_IN_FRAG_STENCIL_REF: u32 = 5014;
const CAPABILITY_STENCIL_EXPORT: u32 = 5013;
const EXECUTION_MODE_STENCIL_REF_REPLACING: u32 = 5027;
const EXTENSION_NAME: &str = "SPV_EXT_shader_stencil_export";

/// One instruction: its word offset, opcode and operands.
fn instructions(words: &[u32]) -> impl Iterator<Item = (usize, u32, &[u32])> {
    let mut at = 5;
    std::iter::from_fn(move || {
        let head = *words.get(at)?;
        let count = (head >> 16) as usize;
        if count == 0 || at + count > words.len() {
            return None;
        }
        let item = (at, head & 0xffff, &words[at + 1..at + count]);
        at += count;
        Some(item)
    })
}

/// The words of a literal string operand (UTF-8, NUL-terminated, zero-padded).
fn string_words(s: &str) -> Vec<u32> {
    let mut bytes = s.as_bytes().to_vec();
    bytes.push(0);
    bytes.resize(bytes.len().div_ceil(4) * 4, 0);
    bytes
        .chunks(4)
        .map(|c| u32::from_le_bytes([c[0], c[1], c[2], c[3]]))
        .collect()
}

/// Turns the fragment output at [`STENCIL_REF_LOCATION`] of a fragment shader's SPIR-V into
/// its stencil reference; returns whether it did (modules without one are left alone).
pub fn export_stencil(words: &mut Vec<u32>) -> bool {
    let entry = instructions(words)
        .find(|(_, op, o)| *op == OP_ENTRY_POINT && o.first() == Some(&EXECUTION_MODEL_FRAGMENT))
        .and_then(|(_, _, o)| o.get(1).copied());
    let Some(entry) = entry else {
        return false;
    };
    // 32-bit integer types, Output pointers to them, and the Output variables of those.
    let ints: Vec<u32> = instructions(words)
        .filter(|(_, op, o)| *op == OP_TYPE_INT && o.get(1) == Some(&32))
        .map(|(_, _, o)| o[0])
        .collect();
    let int_pointers: Vec<u32> = instructions(words)
        .filter(|(_, op, o)| {
            *op == OP_TYPE_POINTER
                && o.get(1) == Some(&STORAGE_CLASS_OUTPUT)
                && o.get(2).is_some_and(|t| ints.contains(t))
        })
        .map(|(_, _, o)| o[0])
        .collect();
    let outputs: Vec<u32> = instructions(words)
        .filter(|(_, op, o)| {
            *op == OP_VARIABLE
                && o.get(2) == Some(&STORAGE_CLASS_OUTPUT)
                && int_pointers.contains(&o[0])
        })
        .map(|(_, _, o)| o[1])
        .collect();
    let decoration = instructions(words).find(|(_, op, o)| {
        *op == OP_DECORATE
            && o.len() == 3
            && o[1] == DECORATION_LOCATION
            && o[2] == STENCIL_REF_LOCATION
            && outputs.contains(&o[0])
    });
    let Some((at, _, _)) = decoration else {
        return false;
    };
    words[at + 2] = DECORATION_BUILT_IN;
    words[at + 3] = BUILT_IN_FRAG_STENCIL_REF;
    // Execution modes follow the entry points.
    let after_modes = instructions(words)
        .filter(|(_, op, _)| *op == OP_ENTRY_POINT || *op == OP_EXECUTION_MODE)
        .last()
        .map_or(5, |(at, _, o)| at + 1 + o.len());
    let mode = [
        (3 << 16) | OP_EXECUTION_MODE,
        entry,
        EXECUTION_MODE_STENCIL_REF_REPLACING,
    ];
    words.splice(after_modes..after_modes, mode);
    // Capabilities come first in a module, then extensions: insert after the last capability.
    let after_capabilities = instructions(words)
        .take_while(|(_, op, _)| *op == OP_CAPABILITY)
        .last()
        .map_or(5, |(at, _, o)| at + 1 + o.len());
    let name = string_words(EXTENSION_NAME);
    let mut inserted = vec![(2 << 16) | OP_CAPABILITY, CAPABILITY_STENCIL_EXPORT];
    inserted.push(((1 + name.len() as u32) << 16) | OP_EXTENSION);
    inserted.extend(name);
    words.splice(after_capabilities..after_capabilities, inserted);
    true
}

#[cfg(test)]
mod tests {
    use super::*;

    const SHADER: &str = "
struct Out {
    @location(0) color: vec4<f32>,
    @location(7) stencil: u32,
}

@fragment
fn fs_main() -> Out {
    return Out(vec4<f32>(1.0), 5u);
}

@vertex
fn vs_main() -> @builtin(position) vec4<f32> {
    return vec4<f32>(0.0);
}

@fragment
fn fs_colour_only() -> @location(0) vec4<f32> {
    return vec4<f32>(1.0);
}

struct FloatOut {
    @location(0) color: vec4<f32>,
    @location(7) not_a_stencil: f32,
}

@fragment
fn fs_float_at_seven() -> FloatOut {
    return FloatOut(vec4<f32>(1.0), 0.5);
}
";

    fn spirv(stage: &str) -> Vec<u32> {
        let module = crate::compile_wgsl(SHADER, "stencil.wgsl").expect("compiles");
        module.entry_point(stage).expect("entry").spirv.to_vec()
    }

    fn decorations(words: &[u32]) -> Vec<Vec<u32>> {
        instructions(words)
            .filter(|(_, op, _)| *op == OP_DECORATE)
            .map(|(_, _, o)| o.to_vec())
            .collect()
    }

    #[test]
    fn the_output_at_the_stencil_location_becomes_the_stencil_reference() {
        // The compiler applies the rewrite to every fragment shader it writes; a second pass
        // finds nothing left to do.
        let mut words = spirv("fs_main");
        let compiled = words.clone();
        assert!(!export_stencil(&mut words));
        assert_eq!(words, compiled);
        let d = decorations(&words);
        assert!(d
            .iter()
            .any(|o| o[1..] == [DECORATION_BUILT_IN, BUILT_IN_FRAG_STENCIL_REF]));
        assert!(!d
            .iter()
            .any(|o| o[1..] == [DECORATION_LOCATION, STENCIL_REF_LOCATION]));
        // The colour output keeps its location.
        assert!(d.iter().any(|o| o[1..] == [DECORATION_LOCATION, 0]));
        let ops: Vec<(u32, Vec<u32>)> = instructions(&words)
            .map(|(_, op, o)| (op, o.to_vec()))
            .collect();
        let capability = ops
            .iter()
            .position(|(op, o)| *op == OP_CAPABILITY && o[..] == [CAPABILITY_STENCIL_EXPORT])
            .expect("the capability is declared");
        let extension = ops
            .iter()
            .position(|(op, o)| *op == OP_EXTENSION && o[..] == string_words(EXTENSION_NAME)[..])
            .expect("the extension is declared");
        // Every capability precedes every extension, and the module still parses to its end.
        assert!(ops[..capability].iter().all(|(op, _)| *op == OP_CAPABILITY));
        assert!(ops[capability + 1..extension]
            .iter()
            .all(|(op, _)| *op == OP_EXTENSION));
        let parsed: usize = instructions(&words).map(|(_, _, o)| o.len() + 1).sum();
        assert_eq!(parsed + 5, words.len());
        // The entry point declares that it replaces the reference, among its modes.
        let entry = ops
            .iter()
            .position(|(op, _)| *op == OP_ENTRY_POINT)
            .unwrap();
        let mode = ops
            .iter()
            .position(|(op, o)| {
                *op == OP_EXECUTION_MODE
                    && o[0] == ops[entry].1[1]
                    && o[1] == EXECUTION_MODE_STENCIL_REF_REPLACING
            })
            .expect("the execution mode is declared");
        assert!(mode > entry);
        assert!(ops[entry..mode]
            .iter()
            .all(|(op, _)| *op == OP_ENTRY_POINT || *op == OP_EXECUTION_MODE));
    }

    #[test]
    fn shaders_without_the_output_are_left_alone() {
        for entry in ["vs_main", "fs_colour_only", "fs_float_at_seven"] {
            let mut words = spirv(entry);
            let before = words.clone();
            assert!(!export_stencil(&mut words), "{entry}");
            assert_eq!(words, before, "{entry}");
            assert!(
                !decorations(&words)
                    .iter()
                    .any(|o| o[1..] == [DECORATION_BUILT_IN, BUILT_IN_FRAG_STENCIL_REF]),
                "{entry}"
            );
        }
        // The float output keeps its location.
        assert!(decorations(&spirv("fs_float_at_seven"))
            .iter()
            .any(|o| o[1..] == [DECORATION_LOCATION, STENCIL_REF_LOCATION]));
    }

    #[test]
    fn the_extension_name_is_nul_terminated_and_padded() {
        let w = string_words("abcd");
        assert_eq!(w, [u32::from_le_bytes(*b"abcd"), 0]);
        assert_eq!(string_words("abc"), [u32::from_le_bytes(*b"abc\0")]);
    }
}
