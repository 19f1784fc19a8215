//! Typed, versioned handles to the graph's virtual resources.

use std::marker::PhantomData;

/// Marker type for image handles.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Image {}
/// Marker type for buffer handles.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Buffer {}

/// The kind of resource a handle names.
pub trait ResourceType: Copy + 'static {
    /// Whether this is an image (else a buffer).
    const IS_IMAGE: bool;
}
impl ResourceType for Image {
    const IS_IMAGE: bool = true;
}
impl ResourceType for Buffer {
    const IS_IMAGE: bool = false;
}

/// A virtual resource at one version. Every write returns a new handle with the next
/// version; a pass that reads a handle depends on the pass that wrote that version, and a
/// pass that writes depends on every reader of the version it replaces.
pub struct Handle<T> {
    pub(crate) graph: u32,
    pub(crate) index: u32,
    pub(crate) version: u32,
    _kind: PhantomData<T>,
}

impl<T> Handle<T> {
    pub(crate) fn new(graph: u32, index: u32, version: u32) -> Self {
        Self {
            graph,
            index,
            version,
            _kind: PhantomData,
        }
    }

    /// The resource's index in its graph (the same for every version).
    pub fn id(&self) -> ResourceId {
        ResourceId(self.index)
    }

    /// The version this handle names (0: as created or imported).
    pub fn version(&self) -> u32 {
        self.version
    }
}

impl<T> Clone for Handle<T> {
    fn clone(&self) -> Self {
        *self
    }
}
impl<T> Copy for Handle<T> {}
impl<T> PartialEq for Handle<T> {
    fn eq(&self, o: &Self) -> bool {
        (self.graph, self.index, self.version) == (o.graph, o.index, o.version)
    }
}
impl<T> Eq for Handle<T> {}
impl<T> std::hash::Hash for Handle<T> {
    fn hash<H: std::hash::Hasher>(&self, state: &mut H) {
        (self.graph, self.index, self.version).hash(state)
    }
}
impl<T> std::fmt::Debug for Handle<T> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "Handle(#{} v{})", self.index, self.version)
    }
}

/// A resource of a graph, independent of version.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct ResourceId(pub u32);
