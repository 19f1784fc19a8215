//! Reflection data read from naga's IR: entry points, bindings, push constants, vertex
//! inputs. The same types describe built-in shaders (static data generated at build time)
//! and shaders compiled at run time (owned data), hence the `Cow`s.
//!
//! This file is compiled twice: into the library and into its build script.

use std::borrow::Cow;

/// A pipeline stage an entry point runs in.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Stage {
    /// Vertex shader.
    Vertex,
    /// Fragment shader.
    Fragment,
    /// Compute shader.
    Compute,
}

/// What a binding holds.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum BindingKind {
    /// `var<uniform>`.
    UniformBuffer,
    /// `var<storage, read>` (`read_only`) or `var<storage, read_write>`.
    StorageBuffer {
        /// Declared `read`.
        read_only: bool,
    },
    /// A sampled texture (`texture_2d<f32>`, `texture_cube<f32>`, `texture_depth_2d`, ...).
    SampledImage {
        /// A depth texture (for comparison sampling).
        depth: bool,
        /// Multisampled.
        multisampled: bool,
    },
    /// A storage texture (`texture_storage_2d<rgba16float, write>`, ...).
    StorageImage {
        /// Declared `read`.
        read_only: bool,
    },
    /// A `sampler` (`comparison`: a `sampler_comparison`).
    Sampler {
        /// A comparison sampler.
        comparison: bool,
    },
}

/// One resource binding of a shader.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub struct Binding {
    /// The WGSL variable's name: what Rust looks a binding up by
    /// ([`ShaderModule::binding_named`]), so that no binding number is copied by hand.
    pub name: Cow<'static, str>,
    /// `@group`: the descriptor set.
    pub group: u32,
    /// `@binding`.
    pub binding: u32,
    /// What it holds.
    pub kind: BindingKind,
    /// Array length (1 for a single resource).
    pub count: u32,
    /// Stages of the module's entry points that use it.
    pub stages: Cow<'static, [Stage]>,
}

/// The scalar type of a vertex input.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum ScalarType {
    /// 32-bit float.
    Float,
    /// 32-bit signed integer.
    Sint,
    /// 32-bit unsigned integer.
    Uint,
}

/// One `@location` input of a vertex entry point.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub struct VertexInput {
    /// The attribute's `@location`.
    pub location: u32,
    /// The argument's (or struct member's) name.
    pub name: Cow<'static, str>,
    /// Scalar type of its components.
    pub scalar: ScalarType,
    /// Number of components (1 to 4).
    pub components: u32,
}

/// One entry point with its own SPIR-V module (naga emits one per entry point).
#[derive(Clone, Debug, PartialEq)]
pub struct EntryPoint {
    /// The WGSL function name.
    pub name: Cow<'static, str>,
    /// Its stage.
    pub stage: Stage,
    /// `@workgroup_size` (compute only; `[0, 0, 0]` otherwise).
    pub workgroup_size: [u32; 3],
    /// SPIR-V words of a module containing just this entry point.
    pub spirv: Cow<'static, [u32]>,
    /// The bindings this entry point uses.
    pub bindings: Cow<'static, [Binding]>,
    /// Bytes of push constants (`var<immediate>`) it uses (0 for none).
    pub push_constant_size: u32,
    /// Vertex inputs (vertex stage only), by location.
    pub vertex_inputs: Cow<'static, [VertexInput]>,
}

/// A compiled WGSL module: every entry point, with reflection.
#[derive(Clone, Debug, PartialEq)]
pub struct ShaderModule {
    /// The module's name (its file name, for built-ins).
    pub name: Cow<'static, str>,
    /// Its entry points, in source order.
    pub entry_points: Cow<'static, [EntryPoint]>,
}

impl ShaderModule {
    /// The entry point called `name`.
    pub fn entry_point(&self, name: &str) -> Option<&EntryPoint> {
        self.entry_points.iter().find(|e| e.name == name)
    }

    /// Every binding of the module, merged over its entry points (stages unioned), sorted by
    /// group then binding.
    pub fn bindings(&self) -> Vec<Binding> {
        let mut out: Vec<Binding> = Vec::new();
        for b in self.entry_points.iter().flat_map(|e| e.bindings.iter()) {
            match out
                .iter_mut()
                .find(|o| o.group == b.group && o.binding == b.binding)
            {
                Some(o) => {
                    let mut stages = o.stages.to_vec();
                    for s in b.stages.iter() {
                        if !stages.contains(s) {
                            stages.push(*s);
                        }
                    }
                    o.stages = Cow::Owned(stages);
                }
                None => out.push(b.clone()),
            }
        }
        out.sort_by_key(|b| (b.group, b.binding));
        out
    }

    /// The binding of the module's variable `name` (in any entry point).
    pub fn binding_named(&self, name: &str) -> Option<&Binding> {
        self.entry_points
            .iter()
            .flat_map(|e| e.bindings.iter())
            .find(|b| b.name == name)
    }

    /// The largest push-constant block of any entry point.
    pub fn push_constant_size(&self) -> u32 {
        self.entry_points
            .iter()
            .map(|e| e.push_constant_size)
            .max()
            .unwrap_or(0)
    }
}
