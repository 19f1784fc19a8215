//! WGSL → validated SPIR-V through naga, with `#include` resolution and reflection.
//!
//! This file is compiled twice: into the library (for [`crate::compile_wgsl`]) and into the
//! build script (for the built-in shaders), so both paths translate shaders identically.
//!
//! # The `#include` directive
//! A line `#include "name.wgsl"` is replaced by that file's text. Each file is included at
//! most once per module (later directives for it are dropped), so shared structs can be
//! included from several files; a cycle is an error. Error locations are mapped back to the
//! file and line they came from.
//!
//! # SPIR-V options, chosen deliberately
//! - SPIR-V 1.3 (Vulkan 1.1+), one module per entry point.
//! - **No** `ADJUST_COORDINATE_SPACE`: shaders write Vulkan clip space as it is (y down in
//!   framebuffer terms, depth 0..1); ashlight's projection matrices contain the y flip
//!   (see [`crate::convention`]). `LABEL_VARYINGS` for readable disassembly;
//!   `CLAMP_FRAG_DEPTH` keeps written depth in 0..1; `FORCE_POINT_SIZE` writes a point size
//!   of 1 from every vertex shader (WGSL cannot, and a point-list pipeline must: glTF points
//!   are drawn one pixel wide); `DEBUG` (OpLine/OpName) is off so the SPIR-V is the same in
//!   debug and release builds.
//! - Bounds checks: no out-of-range access from bad input data can touch memory outside a
//!   resource. Indices into arrays, vectors and matrices and `textureLoad` coordinates are
//!   clamped into range (`Restrict`, one of the behaviours WGSL allows): a clamp is a `min`,
//!   where `ReadZeroSkipWrite` puts a branch around every access — the deferred shading's
//!   thirty-odd texel loads a pixel made its pipeline take lavapipe a quarter longer to
//!   create (median of 8: 214 against 158 ms), with the same image. No shader relies on an
//!   out-of-range read returning zero, and writes to local arrays stay in range by
//!   construction (their indices are loop counters below the array's length). Buffer and binding-array accesses read zero and skip writes
//!   (`ReadZeroSkipWrite`): a clamped write to a buffer would land on another element.
//! - Descriptor sets and bindings are the WGSL's own `@group`/`@binding` (no binding map;
//!   `fake_missing_bindings = true` is naga's name for "use the declared numbers"; the
//!   validator already rejects resources without them).

use crate::error::ShaderError;
use crate::reflection::{
    Binding, BindingKind, EntryPoint, ScalarType, ShaderModule, Stage, VertexInput,
};
use naga::back::spv;
use naga::proc::{BoundsCheckPolicies, BoundsCheckPolicy};
use naga::valid::{Capabilities, ValidationFlags, Validator};
use std::borrow::Cow;

/// The push-constant limit every shader is held to: Vulkan's guaranteed minimum, and
/// lavapipe's actual limit.
pub const PUSH_CONSTANT_LIMIT: u32 = 128;

/// Text of the files `#include` may name.
pub trait IncludeResolver {
    /// The contents of `name`, or `None` if there is no such file.
    fn resolve(&self, name: &str) -> Option<String>;
}

impl<F: Fn(&str) -> Option<String>> IncludeResolver for F {
    fn resolve(&self, name: &str) -> Option<String> {
        self(name)
    }
}

/// WGSL with includes resolved, and where each of its lines came from.
pub struct Preprocessed {
    /// The combined source.
    pub source: String,
    /// For each line of `source` (0-based), the file and its 1-based line.
    pub origins: Vec<(String, u32)>,
}

impl Preprocessed {
    /// Maps a 1-based line of the combined source to the file and line it came from.
    pub fn origin(&self, line: u32) -> (String, u32) {
        self.origins
            .get(line.saturating_sub(1) as usize)
            .cloned()
            .unwrap_or_else(|| {
                (
                    self.origins
                        .first()
                        .map(|o| o.0.clone())
                        .unwrap_or_default(),
                    line,
                )
            })
    }
}

/// Resolves `#include` directives in `source` (named `name`).
pub fn preprocess(
    name: &str,
    source: &str,
    resolver: &dyn IncludeResolver,
) -> Result<Preprocessed, ShaderError> {
    let mut out = Preprocessed {
        source: String::with_capacity(source.len()),
        origins: Vec::new(),
    };
    let mut included = vec![name.to_owned()];
    let mut stack = vec![name.to_owned()];
    expand(name, source, resolver, &mut out, &mut included, &mut stack)?;
    Ok(out)
}

fn expand(
    name: &str,
    source: &str,
    resolver: &dyn IncludeResolver,
    out: &mut Preprocessed,
    included: &mut Vec<String>,
    stack: &mut Vec<String>,
) -> Result<(), ShaderError> {
    for (index, line) in source.lines().enumerate() {
        let line_no = index as u32 + 1;
        let trimmed = line.trim();
        if let Some(rest) = trimmed.strip_prefix("#include") {
            let target = rest
                .trim()
                .strip_prefix('"')
                .and_then(|r| r.strip_suffix('"'))
                .ok_or_else(|| ShaderError::Include {
                    file: name.to_owned(),
                    line: line_no,
                    message: format!(
                        "malformed directive {trimmed:?}: expected #include \"file.wgsl\""
                    ),
                })?;
            if stack.iter().any(|s| s == target) {
                return Err(ShaderError::Include {
                    file: name.to_owned(),
                    line: line_no,
                    message: format!("include cycle: {} -> {target}", stack.join(" -> ")),
                });
            }
            // Keep line numbers stable: the directive becomes an empty line.
            out.source.push('\n');
            out.origins.push((name.to_owned(), line_no));
            if included.iter().any(|s| s == target) {
                continue;
            }
            let text = resolver
                .resolve(target)
                .ok_or_else(|| ShaderError::Include {
                    file: name.to_owned(),
                    line: line_no,
                    message: format!("included file {target:?} not found"),
                })?;
            included.push(target.to_owned());
            stack.push(target.to_owned());
            expand(target, &text, resolver, out, included, stack)?;
            stack.pop();
        } else {
            out.source.push_str(line);
            out.source.push('\n');
            out.origins.push((name.to_owned(), line_no));
        }
    }
    Ok(())
}

/// Parses and validates a WGSL module (includes resolved): naga's IR and its validation
/// results, `override` constants still open.
pub fn parse_and_validate(
    name: &str,
    source: &str,
    resolver: &dyn IncludeResolver,
) -> Result<(naga::Module, naga::valid::ModuleInfo), ShaderError> {
    let pre = preprocess(name, source, resolver)?;
    let module = naga::front::wgsl::parse_str(&pre.source).map_err(|e| {
        let (file, line, column) = match e.location(&pre.source) {
            Some(loc) => {
                let (file, line) = pre.origin(loc.line_number);
                (file, line, loc.line_position)
            }
            None => (name.to_owned(), 0, 0),
        };
        ShaderError::Parse {
            file,
            line,
            column,
            message: e.message().to_owned(),
        }
    })?;
    let info = Validator::new(
        ValidationFlags::all(),
        // The primitive index needs `geometryShader` on the device: only visibility.wgsl
        // reads it, and its pipeline is only made where the feature is enabled.
        Capabilities::IMMEDIATES
            | Capabilities::CUBE_ARRAY_TEXTURES
            | Capabilities::PRIMITIVE_INDEX,
    )
    .validate(&module)
    .map_err(|e| {
        let (file, line, column) = match e.location(&pre.source) {
            Some(loc) => {
                let (file, line) = pre.origin(loc.line_number);
                (file, line, loc.line_position)
            }
            None => (name.to_owned(), 0, 0),
        };
        ShaderError::Validation {
            file,
            line,
            column,
            message: error_chain(e.as_inner()),
        }
    })?;
    Ok((module, info))
}

/// An error's message followed by its causes.
fn error_chain(e: &dyn std::error::Error) -> String {
    let mut message = e.to_string();
    let mut cause = e.source();
    while let Some(c) = cause {
        message.push_str(": ");
        message.push_str(&c.to_string());
        cause = c.source();
    }
    message
}

/// Replaces the module's `override` constants by `constants` (name → value; the others keep
/// their WGSL defaults), keeping only `entry_point` when one is given.
pub fn resolve_overrides<'m>(
    name: &str,
    module: &'m naga::Module,
    info: &'m naga::valid::ModuleInfo,
    entry_point: Option<(naga::ShaderStage, &str)>,
    constants: &[(&str, f64)],
) -> Result<(Cow<'m, naga::Module>, Cow<'m, naga::valid::ModuleInfo>), ShaderError> {
    let mut values = naga::back::PipelineConstants::default();
    for (k, v) in constants {
        values.insert((*k).to_owned(), *v);
    }
    naga::back::pipeline_constants::process_overrides(module, info, entry_point, &values).map_err(
        |e| ShaderError::Override {
            file: name.to_owned(),
            message: error_chain(&e),
        },
    )
}

/// The SPIR-V of one entry point of a validated module, with `constants` for its
/// `override`s (see [`resolve_overrides`]).
pub fn entry_point_spirv(
    name: &str,
    module: &naga::Module,
    info: &naga::valid::ModuleInfo,
    stage: naga::ShaderStage,
    entry_point: &str,
    constants: &[(&str, f64)],
) -> Result<Vec<u32>, ShaderError> {
    if !module
        .entry_points
        .iter()
        .any(|e| e.stage == stage && e.name == entry_point)
    {
        return Err(ShaderError::Spirv {
            file: name.to_owned(),
            entry_point: entry_point.to_owned(),
            message: format!("the module has no {stage:?} entry point of that name"),
        });
    }
    let (module, info) =
        resolve_overrides(name, module, info, Some((stage, entry_point)), constants)?;
    write_spirv(name, &module, &info, &spirv_options(), stage, entry_point)
}

/// naga's SPIR-V for one entry point, with ashlight's stencil-reference output convention
/// applied to fragment shaders ([`crate::stencil_export`]).
fn write_spirv(
    name: &str,
    module: &naga::Module,
    info: &naga::valid::ModuleInfo,
    options: &spv::Options<'_>,
    stage: naga::ShaderStage,
    entry_point: &str,
) -> Result<Vec<u32>, ShaderError> {
    let pipeline = spv::PipelineOptions {
        shader_stage: stage,
        entry_point: entry_point.to_owned(),
    };
    let mut words =
        spv::write_vec(module, info, options, Some(&pipeline)).map_err(|e| ShaderError::Spirv {
            file: name.to_owned(),
            entry_point: entry_point.to_owned(),
            message: e.to_string(),
        })?;
    if stage == naga::ShaderStage::Fragment {
        crate::stencil_export::export_stencil(&mut words);
    }
    Ok(words)
}

/// Parses, validates and translates a WGSL module; reflection included. `override`
/// constants take their WGSL defaults (a module whose overrides lack one fails here);
/// [`crate::Specializable`] gives them other values.
pub fn compile(
    name: &str,
    source: &str,
    resolver: &dyn IncludeResolver,
) -> Result<ShaderModule, ShaderError> {
    let (module, info) = parse_and_validate(name, source, resolver)?;
    let (module, info) = resolve_overrides(name, &module, &info, None, &[])?;
    let (module, info) = (module.as_ref(), info.as_ref());

    let options = spirv_options();
    let mut entry_points = Vec::with_capacity(module.entry_points.len());
    for (index, ep) in module.entry_points.iter().enumerate() {
        let stage = match ep.stage {
            naga::ShaderStage::Vertex => Stage::Vertex,
            naga::ShaderStage::Fragment => Stage::Fragment,
            naga::ShaderStage::Compute => Stage::Compute,
            other => {
                return Err(ShaderError::Spirv {
                    file: name.to_owned(),
                    entry_point: ep.name.clone(),
                    message: format!("{other:?} shaders are not supported by ashlight"),
                })
            }
        };
        let spirv = write_spirv(name, module, info, &options, ep.stage, &ep.name)?;
        let usage = info.get_entry_point(index);
        let mut bindings = Vec::new();
        let mut push_constant_size = 0;
        for (handle, var) in module.global_variables.iter() {
            if usage[handle].is_empty() {
                continue;
            }
            if var.space == naga::AddressSpace::Immediate {
                push_constant_size = module.types[var.ty].inner.size(module.to_ctx());
                continue;
            }
            let Some(rb) = &var.binding else { continue };
            if let Some((kind, count)) = binding_kind(module, var) {
                bindings.push(Binding {
                    name: Cow::Owned(var.name.clone().unwrap_or_default()),
                    group: rb.group,
                    binding: rb.binding,
                    kind,
                    count,
                    stages: Cow::Owned(vec![stage]),
                });
            }
        }
        bindings.sort_by_key(|b| (b.group, b.binding));
        if push_constant_size > PUSH_CONSTANT_LIMIT {
            return Err(ShaderError::PushConstantsTooLarge {
                file: name.to_owned(),
                entry_point: ep.name.clone(),
                size: push_constant_size,
                limit: PUSH_CONSTANT_LIMIT,
            });
        }
        let vertex_inputs = if stage == Stage::Vertex {
            vertex_inputs(module, &ep.function)
        } else {
            Vec::new()
        };
        entry_points.push(EntryPoint {
            name: Cow::Owned(ep.name.clone()),
            stage,
            workgroup_size: if stage == Stage::Compute {
                ep.workgroup_size
            } else {
                [0; 3]
            },
            spirv: Cow::Owned(spirv),
            bindings: Cow::Owned(bindings),
            push_constant_size,
            vertex_inputs: Cow::Owned(vertex_inputs),
        });
    }
    Ok(ShaderModule {
        name: Cow::Owned(name.to_owned()),
        entry_points: Cow::Owned(entry_points),
    })
}

/// The naga SPIR-V writer options ashlight uses (see the module docs for why).
pub fn spirv_options() -> spv::Options<'static> {
    spv::Options {
        lang_version: (1, 3),
        flags: spv::WriterFlags::LABEL_VARYINGS
            | spv::WriterFlags::CLAMP_FRAG_DEPTH
            | spv::WriterFlags::FORCE_POINT_SIZE,
        fake_missing_bindings: true,
        bounds_check_policies: BoundsCheckPolicies {
            index: BoundsCheckPolicy::Restrict,
            buffer: BoundsCheckPolicy::ReadZeroSkipWrite,
            image_load: BoundsCheckPolicy::Restrict,
            binding_array: BoundsCheckPolicy::ReadZeroSkipWrite,
        },
        ..spv::Options::default()
    }
}

fn binding_kind(module: &naga::Module, var: &naga::GlobalVariable) -> Option<(BindingKind, u32)> {
    let (inner, count) = match &module.types[var.ty].inner {
        naga::TypeInner::BindingArray { base, size } => (
            &module.types[*base].inner,
            match size {
                naga::ArraySize::Constant(n) => n.get(),
                _ => 0,
            },
        ),
        other => (other, 1),
    };
    let kind = match var.space {
        naga::AddressSpace::Uniform => BindingKind::UniformBuffer,
        naga::AddressSpace::Storage { access } => BindingKind::StorageBuffer {
            read_only: !access.contains(naga::StorageAccess::STORE),
        },
        naga::AddressSpace::Handle => match inner {
            naga::TypeInner::Sampler { comparison } => BindingKind::Sampler {
                comparison: *comparison,
            },
            naga::TypeInner::Image { class, .. } => match class {
                naga::ImageClass::Sampled { multi, .. } => BindingKind::SampledImage {
                    depth: false,
                    multisampled: *multi,
                },
                naga::ImageClass::Depth { multi } => BindingKind::SampledImage {
                    depth: true,
                    multisampled: *multi,
                },
                naga::ImageClass::Storage { access, .. } => BindingKind::StorageImage {
                    read_only: !access.contains(naga::StorageAccess::STORE),
                },
                naga::ImageClass::External => return None,
            },
            _ => return None,
        },
        _ => return None,
    };
    Some((kind, count))
}

fn vertex_inputs(module: &naga::Module, function: &naga::Function) -> Vec<VertexInput> {
    let mut out = Vec::new();
    let mut push = |name: &str, binding: &Option<naga::Binding>, ty: naga::Handle<naga::Type>| {
        if let Some(naga::Binding::Location { location, .. }) = binding {
            let (scalar, components) = match &module.types[ty].inner {
                naga::TypeInner::Scalar(s) => (*s, 1),
                naga::TypeInner::Vector { size, scalar } => (*scalar, *size as u32),
                _ => return,
            };
            let scalar = match scalar.kind {
                naga::ScalarKind::Sint => ScalarType::Sint,
                naga::ScalarKind::Uint => ScalarType::Uint,
                _ => ScalarType::Float,
            };
            out.push(VertexInput {
                location: *location,
                name: Cow::Owned(name.to_owned()),
                scalar,
                components,
            });
        }
    };
    for arg in &function.arguments {
        let arg_name = arg.name.as_deref().unwrap_or("");
        match &module.types[arg.ty].inner {
            naga::TypeInner::Struct { members, .. } if arg.binding.is_none() => {
                for m in members {
                    push(m.name.as_deref().unwrap_or(""), &m.binding, m.ty);
                }
            }
            _ => push(arg_name, &arg.binding, arg.ty),
        }
    }
    out.sort_by_key(|v| v.location);
    out
}
