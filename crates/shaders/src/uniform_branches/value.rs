//! The abstract values of the analysis: a class per component of a value.

/// What a value is computed from, ordered: combining two takes the larger.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub(super) enum Class {
    /// Literals, constants and pipeline constants only.
    Constant,
    /// Uniform-buffer or push-constant loads and constants.
    Uniform,
    /// Anything a draw's inputs, storage buffers or textures decide.
    Varying,
}

/// The class of a value, per component: the driver sees each member of a struct and each
/// component of a vector as a value of its own, so a struct built from a texture sample and
/// a uniform keeps the uniform's class in the uniform's member.
#[derive(Clone, Debug, PartialEq, Eq)]
pub(super) enum Value {
    /// Every component has this class.
    Leaf(Class),
    /// Component `i` is `fields[i]`; those past the end are `rest`.
    Fields { fields: Vec<Value>, rest: Class },
}

impl Value {
    pub(super) const CONSTANT: Value = Value::Leaf(Class::Constant);

    /// The class of the whole value: its largest component's.
    pub(super) fn flat(&self) -> Class {
        match self {
            Value::Leaf(c) => *c,
            Value::Fields { fields, rest } => {
                fields.iter().map(Value::flat).fold(*rest, Class::max)
            }
        }
    }

    /// How deeply components nest in this value.
    fn depth(&self) -> usize {
        match self {
            Value::Leaf(_) => 0,
            Value::Fields { fields, .. } => 1 + fields.iter().map(Value::depth).max().unwrap_or(0),
        }
    }

    /// This value, or its flat class where components nest deeper than any shader's types
    /// do (a safe over-approximation that keeps the fixed point finite).
    pub(super) fn bounded(self) -> Value {
        const MAX_DEPTH: usize = 8;
        if self.depth() > MAX_DEPTH {
            Value::Leaf(self.flat())
        } else {
            self
        }
    }

    /// Component `i`.
    pub(super) fn field(&self, i: usize) -> Value {
        match self {
            Value::Leaf(_) => self.clone(),
            Value::Fields { fields, rest } => fields.get(i).cloned().unwrap_or(Value::Leaf(*rest)),
        }
    }

    /// What either value may be, component by component.
    pub(super) fn join(&self, other: &Value) -> Value {
        match (self, other) {
            (Value::Leaf(a), Value::Leaf(b)) => Value::Leaf(*a.max(b)),
            (Value::Leaf(c), fields @ Value::Fields { .. })
            | (fields @ Value::Fields { .. }, Value::Leaf(c)) => {
                fields.map_leaves(&|leaf| leaf.max(*c))
            }
            (
                Value::Fields {
                    fields: a,
                    rest: ra,
                },
                Value::Fields {
                    fields: b,
                    rest: rb,
                },
            ) => Value::Fields {
                fields: (0..a.len().max(b.len()))
                    .map(|i| self.field(i).join(&other.field(i)))
                    .collect(),
                rest: *ra.max(rb),
            },
        }
    }

    fn map_leaves(&self, f: &dyn Fn(Class) -> Class) -> Value {
        match self {
            Value::Leaf(c) => Value::Leaf(f(*c)),
            Value::Fields { fields, rest } => Value::Fields {
                fields: fields.iter().map(|v| v.map_leaves(f)).collect(),
                rest: f(*rest),
            },
        }
    }

    /// This value with `value` joined into the component at `path` (`None` steps: an index
    /// only known at run time, so every component there).
    pub(super) fn joined_at(&self, path: &[Option<usize>], value: &Value) -> Value {
        let Some((step, deeper)) = path.split_first() else {
            return self.join(value);
        };
        let (mut fields, rest) = match self {
            Value::Leaf(c) => (Vec::new(), *c),
            Value::Fields { fields, rest } => (fields.clone(), *rest),
        };
        match step {
            Some(i) => {
                if fields.len() <= *i {
                    fields.resize(*i + 1, Value::Leaf(rest));
                }
                fields[*i] = fields[*i].joined_at(deeper, value);
                Value::Fields { fields, rest }
            }
            None => {
                let whole = Value::Fields { fields, rest };
                whole.map_leaves(&|c| c.max(value.flat()))
            }
        }
    }
}
