//! [`Specializable`]: a WGSL module kept as naga IR so that each pipeline can give its
//! `override` constants their own values.
//!
//! Why: a driver compiles constants, not uniforms, out of a shader. On a software
//! rasterizer such as lavapipe (Mesa 22.3) every `if` runs both sides under an execution
//! mask, so an "uber-shader" that branches on uniforms pays for every lighting model, light
//! kind and texture it could use. With those choices as pipeline constants, Mesa folds the
//! branches away and the fragment shader only does what the frame needs.

use crate::compiler::{self, IncludeResolver};
use crate::error::ShaderError;
use crate::reflection::Stage;

/// A parsed and validated WGSL module whose `override` constants are still open.
pub struct Specializable {
    name: String,
    module: naga::Module,
    info: naga::valid::ModuleInfo,
}

impl std::fmt::Debug for Specializable {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Specializable")
            .field("name", &self.name)
            .finish_non_exhaustive()
    }
}

impl Specializable {
    /// Parses and validates `source` (`#include`s resolved by `resolver`).
    pub fn new(
        name: &str,
        source: &str,
        resolver: &dyn IncludeResolver,
    ) -> Result<Self, ShaderError> {
        let (module, info) = compiler::parse_and_validate(name, source, resolver)?;
        Ok(Self {
            name: name.to_owned(),
            module,
            info,
        })
    }

    /// A built-in shader of `shaders/` by file name, includes from `shaders/lib/`.
    pub fn builtin(name: &str) -> Result<Self, ShaderError> {
        let source = crate::builtin::source(name).ok_or_else(|| ShaderError::Include {
            file: name.to_owned(),
            line: 0,
            message: "no built-in shader of that name".into(),
        })?;
        Self::new(name, source, &|n: &str| {
            crate::builtin::library_source(n).map(str::to_owned)
        })
    }

    /// The module's name.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// The names of the module's `override` constants.
    pub fn overrides(&self) -> Vec<&str> {
        self.module
            .overrides
            .iter()
            .filter_map(|(_, o)| o.name.as_deref())
            .collect()
    }

    /// SPIR-V for one entry point with `constants` (override name → value; the others keep
    /// their defaults). A name the module does not declare, or a value its type cannot
    /// hold, is an error.
    pub fn spirv(
        &self,
        stage: Stage,
        entry_point: &str,
        constants: &[(&str, f64)],
    ) -> Result<Vec<u32>, ShaderError> {
        let stage = match stage {
            Stage::Vertex => naga::ShaderStage::Vertex,
            Stage::Fragment => naga::ShaderStage::Fragment,
            Stage::Compute => naga::ShaderStage::Compute,
        };
        compiler::entry_point_spirv(
            &self.name,
            &self.module,
            &self.info,
            stage,
            entry_point,
            constants,
        )
    }
}
