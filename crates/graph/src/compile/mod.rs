//! Compiling a [`Graph`] into a [`CompiledGraph`], in named phases, each in a file of its
//! own: validate (validate.rs), cull and order (order.rs), lifetimes and aliasing
//! (lifetimes.rs), barriers (barriers.rs). None needs a GPU.

mod barriers;
mod lifetimes;
mod order;
mod validate;

use crate::error::GraphError;
use crate::graph::{ExecuteFn, Graph};
use crate::plan::{CompiledGraph, Plan};

impl<'a> Graph<'a> {
    /// Compiles the graph: validates it, culls passes that contribute to nothing, orders
    /// the rest by their data dependencies, derives lifetimes, usage flags, pool slots and
    /// one barrier batch per pass.
    pub fn compile(mut self) -> Result<CompiledGraph<'a>, GraphError> {
        if !self.errors.is_empty() {
            return Err(self.errors.swap_remove(0));
        }
        let (passes, resources) = (&self.passes, &self.resources);
        let validated = validate::validate(passes, resources)?;
        let readers = order::readers(passes, resources);
        let needed = order::cull(passes, resources);
        let order = order::order(passes, resources, &readers, &needed)?;
        let mut planned = lifetimes::lifetimes(resources, &validated.uses, &order);
        let slots = lifetimes::alias(resources, &mut planned);
        let walk = barriers::Walk {
            passes,
            resources,
            validated: &validated,
            readers: &readers,
            needed: &needed,
            order: &order,
        };
        let (passes_out, epilogue) = barriers::barriers(&walk, &mut planned, slots.len());
        let culled = (0..passes.len())
            .filter(|&p| !needed[p])
            .map(|p| passes[p].name.clone())
            .collect();
        let origins = resources.iter().map(|r| r.origin.clone()).collect();
        let mut closures: Vec<Option<ExecuteFn<'a>>> =
            self.passes.iter_mut().map(|p| p.execute.take()).collect();
        let closures = order.iter().map(|&p| closures[p].take()).collect();
        Ok(CompiledGraph {
            graph: self.id,
            plan: Plan {
                passes: passes_out,
                culled,
                resources: planned,
                slots,
                epilogue,
            },
            origins,
            closures,
        })
    }
}
