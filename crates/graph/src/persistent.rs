//! Persistent images: images a graph keeps from frame to frame, with what they hold. A pass
//! that would write the same contents as the last finished frame of its slot samples those
//! instead (the shadow maps of a static scene under static lights are drawn once).
//!
//! A [`PersistentImages`] keeps one set of images per frame slot: frames in flight at once
//! use different slots, and a slot is reused only once its previous frame has finished, so
//! a frame that rewrites a slot's images overwrites nothing still in use. What the images
//! hold is a key the pass chooses ([`Graph::import_persistent`]): it becomes valid when the
//! frame that wrote it has finished ([`PersistentImages::frame_finished`]).

use crate::error::GraphError;
use crate::graph::Graph;
use crate::handle::{Handle, Image};
use crate::resource::ImportedImage;
use ashlight_device::Access;
use std::sync::{Mutex, MutexGuard};

/// The images kept for each frame slot, what they hold (keys of type `K`) and their shape
/// (of type `S`: what the maker makes them from).
pub struct PersistentImages<K, S> {
    slots: Vec<Mutex<Kept<K, S>>>,
}

/// One slot's images.
struct Kept<K, S> {
    images: Vec<ashlight_device::Image>,
    /// The shape they were made for.
    shape: Option<S>,
    /// What they hold: set once the frame that wrote it has finished.
    valid: Option<K>,
    /// What the last recorded frame writes into them.
    pending: Option<K>,
    /// The graph that last imported them: a graph imports a slot's images once.
    graph: Option<u32>,
}

impl<K, S> Default for Kept<K, S> {
    fn default() -> Self {
        Self {
            images: Vec::new(),
            shape: None,
            valid: None,
            pending: None,
            graph: None,
        }
    }
}

/// What [`Graph::import_persistent`] asks for: the slot, what the images are to hold, and
/// their shape.
#[derive(Clone, Debug)]
pub struct PersistentRequest<K, S> {
    /// The frame slot.
    pub slot: usize,
    /// What this frame's images are to hold.
    pub key: K,
    /// Their shape: images of another shape are made anew (and hold nothing).
    pub shape: S,
    /// The access they are left in, and found in when kept.
    pub access: Access,
}

/// The imported images of a slot.
#[derive(Clone, Debug)]
pub struct Persisted {
    /// The images, in the maker's order.
    pub images: Vec<Handle<Image>>,
    /// They already hold the requested key (left by a finished frame): nothing need write
    /// them. Otherwise they hold nothing and this frame must write them.
    pub kept: bool,
}

impl<K: PartialEq, S: PartialEq> PersistentImages<K, S> {
    /// Keeps images for `slots` frame slots.
    pub fn new(slots: usize) -> Self {
        Self {
            slots: (0..slots.max(1)).map(|_| Mutex::default()).collect(),
        }
    }

    fn lock(&self, slot: usize) -> MutexGuard<'_, Kept<K, S>> {
        // A panic elsewhere with the lock held leaves nothing half-written that matters:
        // the keys are replaced whole.
        self.slots[slot % self.slots.len()]
            .lock()
            .unwrap_or_else(|poisoned| poisoned.into_inner())
    }

    /// The last frame recorded for `slot` has finished on the GPU: what it wrote can be
    /// reused (a frame that wrote nothing leaves what the images hold as it was).
    pub fn frame_finished(&self, slot: usize) {
        let mut kept = self.lock(slot);
        if let Some(written) = kept.pending.take() {
            kept.valid = Some(written);
        }
    }

    /// Forgets what every slot's images hold (`release`: and frees the images, once no
    /// frame in flight uses them); the next frames write them anew.
    pub fn forget(&self, release: bool) {
        for slot in 0..self.slots.len() {
            let mut kept = self.lock(slot);
            kept.valid = None;
            kept.pending = None;
            if release {
                kept.images.clear();
                kept.shape = None;
            }
        }
    }
}

impl<'a> Graph<'a> {
    /// Imports `store`'s images of `request.slot`, made by `make` when the slot has none of
    /// `request.shape`. When they hold `request.key` they come in `request.access`, ready to
    /// read ([`Persisted::kept`]); otherwise they come holding nothing, this frame must
    /// write them, and they hold the key once it has finished. Errors when this graph has
    /// imported the slot's images already (one frame per graph and slot).
    pub fn import_persistent<K: PartialEq, S: PartialEq>(
        &mut self,
        store: &PersistentImages<K, S>,
        request: PersistentRequest<K, S>,
        make: impl FnOnce() -> Result<Vec<ashlight_device::Image>, GraphError>,
    ) -> Result<Persisted, GraphError> {
        let mut kept = store.lock(request.slot);
        if kept.graph == Some(self.id) {
            return Err(GraphError::OutOfOrder {
                what: "persistent images".into(),
                detail: "a graph imports a frame slot's persistent images once".into(),
            });
        }
        kept.graph = Some(self.id);
        if kept.shape.as_ref() != Some(&request.shape) {
            // Images a frame in flight still uses are destroyed once it has finished.
            kept.images = make()?;
            kept.shape = Some(request.shape);
            kept.valid = None;
        }
        let reuse = kept.valid.as_ref() == Some(&request.key);
        let before = if reuse {
            request.access
        } else {
            Access::Nothing
        };
        let images = kept
            .images
            .iter()
            .map(|i| self.import_image(ImportedImage::from_image(i, before, request.access)))
            .collect();
        if !reuse {
            // Until this frame has finished, the images hold nothing anyone can reuse.
            kept.valid = None;
            kept.pending = Some(request.key);
        }
        Ok(Persisted {
            images,
            kept: reuse,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Imports slot `slot`'s images (none: the bookkeeping needs no GPU) into a new graph;
    /// returns whether they were kept, counting makes in `made`.
    fn import(
        store: &PersistentImages<u32, u32>,
        (slot, key, shape): (usize, u32, u32),
        made: &mut u32,
    ) -> bool {
        let request = PersistentRequest {
            slot,
            key,
            shape,
            access: Access::Nothing,
        };
        let mut graph = Graph::new();
        let persisted = graph
            .import_persistent(store, request, || {
                *made += 1;
                Ok(Vec::new())
            })
            .expect("import");
        persisted.kept
    }

    #[test]
    fn images_are_kept_for_the_same_key_once_the_frame_that_wrote_it_has_finished() {
        let store = PersistentImages::new(2);
        let mut made = 0;
        assert!(
            !import(&store, (0, 1, 7), &mut made),
            "new images hold nothing"
        );
        assert!(
            !import(&store, (0, 1, 7), &mut made),
            "its frame has not finished"
        );
        store.frame_finished(0);
        assert!(import(&store, (0, 1, 7), &mut made), "finished: kept");
        assert!(
            !import(&store, (1, 1, 7), &mut made),
            "another slot has its own"
        );
        assert!(
            !import(&store, (0, 2, 7), &mut made),
            "another key is written anew"
        );
        store.frame_finished(0);
        assert!(import(&store, (0, 2, 7), &mut made));
        assert_eq!(made, 2, "one set of images per slot");
        assert!(
            !import(&store, (0, 2, 8), &mut made),
            "another shape: new images"
        );
        assert_eq!(made, 3);
        store.frame_finished(0);
        store.forget(false);
        assert!(!import(&store, (0, 2, 8), &mut made), "forgotten");
        assert_eq!(made, 3, "forget(false) keeps the images");
        store.forget(true);
        import(&store, (0, 2, 8), &mut made);
        assert_eq!(made, 4, "forget(true) frees them");
    }

    #[test]
    fn a_graph_imports_a_slots_images_once() {
        let store: PersistentImages<u32, u32> = PersistentImages::new(1);
        let request = || PersistentRequest {
            slot: 0,
            key: 1,
            shape: 1,
            access: Access::Nothing,
        };
        let mut graph = Graph::new();
        graph
            .import_persistent(&store, request(), || Ok(Vec::new()))
            .unwrap();
        let again = graph.import_persistent(&store, request(), || Ok(Vec::new()));
        assert!(matches!(again, Err(GraphError::OutOfOrder { .. })));
    }
}
