//! [`SceneInput`]: a scene as one frame's passes read it — the upload, and where the
//! deformation pass moved its vertices this frame, the graph's handle of the vertex buffer it
//! wrote. Every pass that draws declares that it reads it ([`SceneInput::declare_reads`]), so
//! the graph runs the deformation first and puts the barrier between.

use super::GpuScene;
use ashlight_graph::{Buffer, Handle, PassBuilder};

/// A scene as one frame's passes read it (dereferences to the upload).
#[derive(Clone, Copy)]
pub struct SceneInput<'a> {
    scene: &'a GpuScene,
    /// The vertex buffer as the deformation pass left it, when one ran.
    vertices: Option<Handle<Buffer>>,
}

impl<'a> SceneInput<'a> {
    /// `scene` with the vertices the deformation pass wrote into the graph's `vertices`
    /// (`None`: as uploaded).
    pub(crate) fn new(scene: &'a GpuScene, vertices: Option<Handle<Buffer>>) -> Self {
        Self { scene, vertices }
    }

    /// The upload.
    pub fn scene(&self) -> &'a GpuScene {
        self.scene
    }

    /// Declares that `pass` draws the scene's vertices (when a pass of this frame wrote
    /// them).
    pub(crate) fn declare_reads(&self, pass: &mut PassBuilder<'_, '_>) {
        if let Some(v) = self.vertices {
            pass.vertex_buffer(v);
        }
    }
}

impl<'a> From<&'a GpuScene> for SceneInput<'a> {
    /// A scene drawn with its vertices as uploaded (no deformation this frame).
    fn from(scene: &'a GpuScene) -> Self {
        Self::new(scene, None)
    }
}

impl std::ops::Deref for SceneInput<'_> {
    type Target = GpuScene;

    fn deref(&self) -> &GpuScene {
        self.scene
    }
}
