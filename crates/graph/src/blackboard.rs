//! A typed blackboard: one pass publishes handles (a struct of them), a later pass reads them,
//! without the two knowing each other's code.

use std::any::{Any, TypeId};
use std::collections::HashMap;

/// Values keyed by their type: at most one value of each type.
#[derive(Default)]
pub struct Blackboard {
    values: HashMap<TypeId, Box<dyn Any>>,
}

impl Blackboard {
    /// Publishes `value`, replacing any earlier value of the same type.
    pub fn insert<T: 'static>(&mut self, value: T) {
        self.values.insert(TypeId::of::<T>(), Box::new(value));
    }

    /// The published value of type `T`.
    pub fn get<T: 'static>(&self) -> Option<&T> {
        self.values
            .get(&TypeId::of::<T>())
            .and_then(|v| v.downcast_ref())
    }

    /// Whether a value of type `T` was published.
    pub fn contains<T: 'static>(&self) -> bool {
        self.values.contains_key(&TypeId::of::<T>())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[derive(Debug, PartialEq)]
    struct ShadowOutputs(u32);

    #[test]
    fn values_are_found_by_type() {
        let mut b = Blackboard::default();
        assert!(b.get::<ShadowOutputs>().is_none());
        b.insert(ShadowOutputs(3));
        b.insert(7u64);
        assert_eq!(b.get::<ShadowOutputs>(), Some(&ShadowOutputs(3)));
        assert_eq!(b.get::<u64>(), Some(&7));
        b.insert(ShadowOutputs(4));
        assert_eq!(b.get::<ShadowOutputs>(), Some(&ShadowOutputs(4)));
        assert!(!b.contains::<u8>());
    }
}
