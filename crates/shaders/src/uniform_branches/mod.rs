//! Branches decided by uniform-buffer data alone — which Debian 12's lavapipe (Mesa 22.3)
//! turns into a shader recompiled, and leaked, every time its buffers are bound.
//!
//! Mesa 22.3's lavapipe "inlines uniforms": when a shader of more than about 100 SSA values
//! has an `if` (or a loop bound, or a `switch`) whose condition is computed only from
//! uniform-buffer or push-constant values read at constant offsets, it clones the shader
//! each time a draw or dispatch rebinds those buffers, replaces the loads by their current
//! values and compiles the clone with LLVM. Neither the clone nor the compiled shader is
//! ever freed, so a frame loop that binds its uniforms every frame grows by hundreds of
//! kilobytes a frame and spends an LLVM compile on each (docs/lavapipe.md). Later Mesa releases cache
//! the variants; ashlight must run on 22.3, so its shaders never give the driver the chance:
//! a condition may depend on pipeline constants (`override`), on storage buffers, textures
//! or shader inputs, but not on uniform data alone. [`uniform_branches`] finds the ones that
//! do, and a test keeps every built-in shader free of them.
//!
//! Every value is classified as a constant (literals, constants and overrides), *uniform*
//! (computed from uniform-buffer or push-constant loads and constants) or *varying*
//! (anything else), through local variables, function arguments and return values, to a
//! fixed point. It looks wider than the driver (any offset, any shader size) but is not a
//! proof: where a uniform and a varying value meet, varying wins (docs/lavapipe.md lists
//! what it misses; the steady-state tests catch those in the loops they run).

use naga::valid::{FunctionInfo, ModuleInfo};
use naga::{AddressSpace, Expression, Function, Handle, Module, Span, Statement};
use value::{Class, Value};

mod value;

/// A branch whose condition is uniform data alone.
#[derive(Clone, Debug, PartialEq)]
pub struct UniformBranch {
    /// The function it is in (an entry point's name for an entry point).
    pub function: String,
    /// Where its condition is in the module's source.
    pub span: Span,
}

/// The facts the fixed point gathers, per function of the module's arena.
struct Facts {
    /// Per function: each argument's value over every call site.
    arguments: Vec<Vec<Value>>,
    /// Per function: the value it returns.
    results: Vec<Value>,
    /// Per function, and per entry point after them: each local variable's value over every
    /// store to it.
    locals: Vec<Vec<Value>>,
}

/// One function being walked: which one, and its place in [`Facts`].
struct Walk<'a> {
    function: &'a Function,
    /// Its validation info (the type of each expression).
    info: &'a FunctionInfo,
    /// Its index in `Facts::locals`.
    slot: usize,
    /// Its handle in the module's arena; `None` for an entry point (inputs are varying).
    handle: Option<Handle<Function>>,
}

/// Every `if`, `switch` and loop exit in `module` (validated: `info`) whose condition is
/// uniform data alone.
///
/// Pipeline constants pick a shader's code paths, and a value is often uniform on one path
/// only (a material's shininess, say, until a texture replaces it). The analysis is made
/// for each entry point on its own (the driver inlines every call, so one entry point's
/// varying argument does not hide another's uniform one), three times: over every path,
/// and assuming every branch on pipeline constants takes its `if` side, then its `else`
/// side; a branch found by any of them is reported.
pub fn uniform_branches(module: &Module, info: &ModuleInfo) -> Vec<UniformBranch> {
    let mut found: Vec<UniformBranch> = Vec::new();
    let first_entry = module.functions.len();
    for entry in first_entry..first_entry + module.entry_points.len() {
        for assume in [Assume::EveryPath, Assume::Accepted, Assume::Rejected] {
            for branch in branches_assuming(module, info, entry, assume) {
                if !found.contains(&branch) {
                    found.push(branch);
                }
            }
        }
    }
    found
}

/// Which sides of a branch on pipeline constants the analysis follows.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Assume {
    /// Both.
    EveryPath,
    /// Only the `if` side.
    Accepted,
    /// Only the `else` side.
    Rejected,
}

/// One function's statements the assumption follows, with the values they see.
struct Followed<'a> {
    walk: Walk<'a>,
    values: Vec<Value>,
    statements: Vec<&'a Statement>,
}

/// What every function follows under the current facts.
fn follow_all<'a>(
    module: &'a Module,
    info: &'a ModuleInfo,
    facts: &Facts,
    assume: Assume,
) -> Vec<Followed<'a>> {
    walks(module, info)
        .map(|walk| {
            let values = evaluate(module, &walk, facts);
            let mut statements = Vec::new();
            follow(&walk.function.body, &values, assume, &mut statements);
            Followed {
                walk,
                values,
                statements,
            }
        })
        .collect()
}

/// Which functions (by [`Walk::slot`]) the entry point in `entry` calls, directly or not,
/// through the statements followed.
fn reached_from(entry: usize, followed: &[Followed<'_>]) -> Vec<bool> {
    let mut reached = vec![false; followed.len()];
    reached[entry] = true;
    let mut more = true;
    while more {
        more = false;
        for f in followed {
            if !reached[f.walk.slot] {
                continue;
            }
            for statement in &f.statements {
                if let Statement::Call { function, .. } = statement {
                    if !reached[function.index()] {
                        reached[function.index()] = true;
                        more = true;
                    }
                }
            }
        }
    }
    reached
}

/// [`uniform_branches`] of the entry point in `entry` (a [`Walk::slot`]) under one
/// assumption.
fn branches_assuming(
    module: &Module,
    info: &ModuleInfo,
    entry: usize,
    assume: Assume,
) -> Vec<UniformBranch> {
    let mut facts = Facts {
        arguments: module
            .functions
            .iter()
            .map(|(_, f)| vec![Value::CONSTANT; f.arguments.len()])
            .collect(),
        results: vec![Value::CONSTANT; module.functions.len()],
        locals: module
            .functions
            .iter()
            .map(|(_, f)| f)
            .chain(module.entry_points.iter().map(|e| &e.function))
            .map(|f| vec![Value::CONSTANT; f.local_variables.len()])
            .collect(),
    };
    // Facts only rise, and there are finitely many: this ends. Only functions the entry
    // point reaches contribute (an unreached caller's arguments are not the driver's).
    let followed = loop {
        let followed = follow_all(module, info, &facts, assume);
        let reached = reached_from(entry, &followed);
        let mut changed = false;
        for f in followed.iter().filter(|f| reached[f.walk.slot]) {
            changed |= propagate(f, &mut facts);
        }
        if !changed {
            break followed;
        }
    };
    let reached = reached_from(entry, &followed);
    let mut found = Vec::new();
    for f in followed.iter().filter(|f| reached[f.walk.slot]) {
        let name = f.walk.function.name.clone().unwrap_or_default();
        for statement in &f.statements {
            let condition = match **statement {
                Statement::If { condition, .. } => condition,
                Statement::Switch { selector, .. } => selector,
                Statement::Loop {
                    break_if: Some(condition),
                    ..
                } => condition,
                _ => continue,
            };
            if f.values[condition.index()].flat() == Class::Uniform {
                found.push(UniformBranch {
                    function: name.clone(),
                    span: f.walk.function.expressions.get_span(condition),
                });
            }
        }
    }
    found
}

/// Every function of the module, arena first, then the entry points.
fn walks<'a>(module: &'a Module, info: &'a ModuleInfo) -> impl Iterator<Item = Walk<'a>> {
    let arena = module.functions.iter().map(|(h, f)| (Some(h), f, &info[h]));
    let entries = module
        .entry_points
        .iter()
        .enumerate()
        .map(|(i, e)| (None, &e.function, info.get_entry_point(i)));
    arena
        .chain(entries)
        .enumerate()
        .map(|(slot, (handle, function, info))| Walk {
            function,
            info,
            slot,
            handle,
        })
}

/// Joins `value` into `place`; whether that changed it.
fn raise(place: &mut Value, value: &Value) -> bool {
    let joined = place.join(value).bounded();
    let changed = joined != *place;
    *place = joined;
    changed
}

/// Raises the facts with what a function's followed statements store, pass and return;
/// whether any rose.
fn propagate(f: &Followed<'_>, facts: &mut Facts) -> bool {
    let (walk, values) = (&f.walk, &f.values);
    let mut changed = false;
    for (local, variable) in walk.function.local_variables.iter() {
        if let Some(init) = variable.init {
            let value = values[init.index()].clone();
            changed |= raise(&mut facts.locals[walk.slot][local.index()], &value);
        }
    }
    for statement in &f.statements {
        match **statement {
            Statement::Store { pointer, value } => {
                let mut path = Vec::new();
                if let Some(local) = local_path(walk.function, pointer, &mut path) {
                    let value = values[value.index()].clone();
                    let place = &mut facts.locals[walk.slot][local.index()];
                    let stored = place.joined_at(&path, &value);
                    changed |= raise(place, &stored);
                }
            }
            Statement::Call {
                function,
                ref arguments,
                ..
            } => {
                for (i, &argument) in arguments.iter().enumerate() {
                    let value = values[argument.index()].clone();
                    if let Some(place) = facts.arguments[function.index()].get_mut(i) {
                        changed |= raise(place, &value);
                    }
                }
            }
            Statement::Return { value: Some(value) } => {
                if let Some(handle) = walk.handle {
                    let value = values[value.index()].clone();
                    changed |= raise(&mut facts.results[handle.index()], &value);
                }
            }
            _ => {}
        }
    }
    changed
}

/// Every statement in `block` and the blocks inside it that the assumption follows: under
/// [`Assume::Accepted`] or [`Assume::Rejected`], a branch on pipeline constants (a condition
/// whose value in `values` is constant) contributes only the side assumed.
fn follow<'a>(
    block: &'a naga::Block,
    values: &[Value],
    assume: Assume,
    out: &mut Vec<&'a Statement>,
) {
    for statement in block.iter() {
        out.push(statement);
        match statement {
            Statement::Block(b) => follow(b, values, assume, out),
            Statement::If {
                condition,
                accept,
                reject,
            } => {
                let constant = values[condition.index()].flat() == Class::Constant;
                if !(constant && assume == Assume::Rejected) {
                    follow(accept, values, assume, out);
                }
                if !(constant && assume == Assume::Accepted) {
                    follow(reject, values, assume, out);
                }
            }
            Statement::Switch { cases, .. } => {
                for case in cases {
                    follow(&case.body, values, assume, out);
                }
            }
            Statement::Loop {
                body, continuing, ..
            } => {
                follow(body, values, assume, out);
                follow(continuing, values, assume, out);
            }
            _ => {}
        }
    }
}

/// The local variable a pointer expression points into, and the components on the way
/// (appended to `path`; `None` for an index known only at run time).
fn local_path(
    function: &Function,
    pointer: Handle<Expression>,
    path: &mut Vec<Option<usize>>,
) -> Option<Handle<naga::LocalVariable>> {
    match function.expressions[pointer] {
        Expression::LocalVariable(local) => Some(local),
        Expression::AccessIndex { base, index } => {
            let local = local_path(function, base, path)?;
            path.push(Some(index as usize));
            Some(local)
        }
        Expression::Access { base, index } => {
            let local = local_path(function, base, path)?;
            path.push(constant_index(function, index));
            Some(local)
        }
        _ => None,
    }
}

/// The value of an index expression that is a literal.
fn constant_index(function: &Function, index: Handle<Expression>) -> Option<usize> {
    match function.expressions[index] {
        Expression::Literal(naga::Literal::U32(i)) => Some(i as usize),
        Expression::Literal(naga::Literal::I32(i)) => usize::try_from(i).ok(),
        _ => None,
    }
}

/// The value of every expression of `walk`'s function under the current facts, by handle
/// index (naga orders an expression after its operands, so one pass in order suffices).
fn evaluate(module: &Module, walk: &Walk<'_>, facts: &Facts) -> Vec<Value> {
    let mut values: Vec<Value> = Vec::with_capacity(walk.function.expressions.len());
    for (_, expression) in walk.function.expressions.iter() {
        let value = value_of(module, walk, facts, &values, expression);
        values.push(value);
    }
    values
}

/// The value of `expression`, its operands' values in `values`.
fn value_of(
    module: &Module,
    walk: &Walk<'_>,
    facts: &Facts,
    values: &[Value],
    expression: &Expression,
) -> Value {
    let varying = Value::Leaf(Class::Varying);
    let of = |e: Handle<Expression>| values.get(e.index()).cloned().unwrap_or(varying.clone());
    let flat = |es: &[Handle<Expression>]| {
        Value::Leaf(
            es.iter()
                .map(|&e| of(e).flat())
                .fold(Class::Constant, Class::max),
        )
    };
    match expression {
        Expression::Literal(_)
        | Expression::Constant(_)
        | Expression::Override(_)
        | Expression::ZeroValue(_) => Value::CONSTANT,
        Expression::Compose { ty, components } => {
            // A vector built from smaller vectors (`vec4(v.xyz, w)`) takes each operand's
            // components in turn.
            let is_vector = matches!(module.types[*ty].inner, naga::TypeInner::Vector { .. });
            let mut fields = Vec::new();
            for &c in components {
                let value = of(c);
                match walk.info[c].ty.inner_with(&module.types) {
                    naga::TypeInner::Vector { size, .. } if is_vector => {
                        fields.extend((0..*size as usize).map(|k| value.field(k)));
                    }
                    _ => fields.push(value),
                }
            }
            Value::Fields {
                fields,
                rest: Class::Constant,
            }
            .bounded()
        }
        Expression::Splat { value, .. } => of(*value),
        Expression::Swizzle {
            size,
            vector,
            pattern,
        } => {
            let v = of(*vector);
            Value::Fields {
                fields: pattern[..*size as usize]
                    .iter()
                    .map(|c| v.field(*c as usize))
                    .collect(),
                rest: Class::Constant,
            }
        }
        Expression::AccessIndex { base, index } => of(*base).field(*index as usize),
        Expression::Access { base, index } => match constant_index(walk.function, *index) {
            Some(i) => of(*base).field(i),
            None => flat(&[*base, *index]),
        },
        Expression::Unary { expr, .. }
        | Expression::As { expr, .. }
        | Expression::Bitcast { expr, .. }
        | Expression::Relational { argument: expr, .. } => flat(&[*expr]),
        Expression::Binary { left, right, .. } => flat(&[*left, *right]),
        Expression::Select {
            condition,
            accept,
            reject,
        } => flat(&[*condition, *accept, *reject]),
        Expression::Math {
            arg,
            arg1,
            arg2,
            arg3,
            ..
        } => flat(
            &[Some(*arg), *arg1, *arg2, *arg3]
                .into_iter()
                .flatten()
                .collect::<Vec<_>>(),
        ),
        Expression::Load { pointer } => load(module, walk, facts, values, *pointer),
        Expression::FunctionArgument(i) => match walk.handle {
            Some(h) => facts.arguments[h.index()]
                .get(*i as usize)
                .cloned()
                .unwrap_or(varying),
            None => varying,
        },
        Expression::CallResult(function) => facts.results[function.index()].clone(),
        _ => varying,
    }
}

/// The value a load through `pointer` reads (index operands' values in `values`).
fn load(
    module: &Module,
    walk: &Walk<'_>,
    facts: &Facts,
    values: &[Value],
    pointer: Handle<Expression>,
) -> Value {
    match &walk.function.expressions[pointer] {
        Expression::GlobalVariable(global) => match module.global_variables[*global].space {
            AddressSpace::Uniform | AddressSpace::Immediate => Value::Leaf(Class::Uniform),
            _ => Value::Leaf(Class::Varying),
        },
        Expression::LocalVariable(local) => facts.locals[walk.slot][local.index()].clone(),
        Expression::AccessIndex { base, index } => {
            load(module, walk, facts, values, *base).field(*index as usize)
        }
        Expression::Access { base, index } => {
            let whole = load(module, walk, facts, values, *base);
            match constant_index(walk.function, *index) {
                Some(i) => whole.field(i),
                None => {
                    let index = values
                        .get(index.index())
                        .map_or(Class::Varying, Value::flat);
                    Value::Leaf(whole.flat().max(index))
                }
            }
        }
        _ => Value::Leaf(Class::Varying),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn branches(source: &str) -> Vec<String> {
        let module = naga::front::wgsl::parse_str(source).expect("test WGSL parses");
        let info = naga::valid::Validator::new(
            naga::valid::ValidationFlags::all(),
            naga::valid::Capabilities::IMMEDIATES,
        )
        .validate(&module)
        .expect("test WGSL validates");
        uniform_branches(&module, &info)
            .into_iter()
            .map(|b| {
                let line = b.span.location(source).line_number;
                format!("{}:{line}", b.function)
            })
            .collect()
    }

    const PRELUDE: &str = "
struct U { a: vec4<f32>, n: u32 }
@group(0) @binding(0) var<uniform> u: U;
@group(0) @binding(1) var<storage, read> s: U;
override K: u32 = 1u;
struct P { op: u32 }
var<immediate> p: P;
";

    #[test]
    fn a_branch_on_a_uniform_is_found_through_locals_arguments_and_results() {
        let source = format!(
            "{PRELUDE}
fn flag(x: f32) -> bool {{ return x > 0.5; }}
fn pick(x: f32) -> f32 {{
    if flag(x) {{ return 1.0; }}
    return 0.0;
}}
@fragment fn main(@location(0) v: f32) -> @location(0) vec4<f32> {{
    var c = u.a.x;
    var r = pick(c);
    if v > c {{ r = 2.0; }}
    switch p.op {{ case 1u: {{ r = 3.0; }} default: {{ }} }}
    return vec4<f32>(r);
}}"
        );
        assert_eq!(branches(&source), ["pick:11", "main:18"]);
    }

    #[test]
    fn branches_on_constants_inputs_storage_and_loop_counters_are_not() {
        let source = format!(
            "{PRELUDE}
@fragment fn main(@location(0) v: f32) -> @location(0) vec4<f32> {{
    var r = 0.0;
    if K == 2u {{ r = 1.0; }}
    if s.a.x > 0.5 {{ r = 2.0; }}
    if v > 0.5 {{ r = 3.0; }}
    if u.a.x > v {{ r = 4.0; }}
    for (var i = 0u; i < K; i = i + 1u) {{ r = r + u.a.y; }}
    return vec4<f32>(r);
}}"
        );
        assert_eq!(branches(&source), Vec::<String>::new());
    }

    #[test]
    fn a_uniform_member_of_a_struct_is_told_from_a_varying_one() {
        let source = format!(
            "{PRELUDE}
struct M {{ a: f32, b: vec4<f32> }}
fn make(v: f32) -> M {{
    var m: M;
    m.a = v;
    m.b = vec4<f32>(vec3<f32>(v), u.a.y);
    return m;
}}
@fragment fn main(@location(0) v: f32) -> @location(0) vec4<f32> {{
    let m = make(v);
    var r = 0.0;
    if m.a > 0.5 {{ r = 1.0; }}
    if m.b.x > 0.5 {{ r = 2.0; }}
    if m.b.w > 0.5 {{ r = 3.0; }}
    return vec4<f32>(r);
}}"
        );
        assert_eq!(branches(&source), ["main:21"]);
    }

    #[test]
    fn a_loop_bounded_by_a_uniform_is_found() {
        let source = format!(
            "{PRELUDE}
@fragment fn main() -> @location(0) vec4<f32> {{
    var r = 0.0;
    for (var i = 0u; i < u.n; i = i + 1u) {{ r = r + 1.0; }}
    return vec4<f32>(r);
}}"
        );
        assert_eq!(branches(&source), ["main:11"]);
    }
}
