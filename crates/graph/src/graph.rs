//! [`Graph`] and [`PassBuilder`]: declaring resources and passes.

use crate::error::GraphError;
use crate::handle::{Buffer, Handle, Image, ResourceType};
use crate::pass_context::PassContext;
use crate::resource::{BufferInfo, ImageInfo, ImportedBuffer, ImportedImage, Origin};
use ash::vk;
use ashlight_device::{Access, ShaderStages};
use std::sync::atomic::{AtomicU32, Ordering};

static NEXT_GRAPH_ID: AtomicU32 = AtomicU32::new(1);

/// What a graphics pass does with an attachment's previous contents.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum LoadOp<T> {
    /// Keep them (the pass reads the previous version).
    Load,
    /// Clear to this value.
    Clear(T),
    /// Discard them.
    DontCare,
}

/// The kind of a pass.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PassKind {
    /// Rasterisation with dynamic rendering begun on its attachments.
    Graphics,
    /// Compute dispatches (and transfers).
    Compute,
}

/// The closure that records a pass.
pub(crate) type ExecuteFn<'a> =
    Box<dyn FnOnce(&mut PassContext<'_>) -> Result<(), GraphError> + 'a>;

/// One declared use of a resource by a pass.
#[derive(Clone, Debug)]
pub(crate) struct Use {
    pub resource: u32,
    pub access: Access,
    /// The version read (for reads and read-modify-writes).
    pub reads: Option<u32>,
    /// The version produced (for writes).
    pub writes: Option<u32>,
}

#[derive(Clone, Debug)]
pub(crate) struct ColorAttachment {
    pub resource: u32,
    pub layer: Option<u32>,
    pub load: LoadOp<[f32; 4]>,
}

#[derive(Clone, Debug)]
pub(crate) struct DepthAttachment {
    pub resource: u32,
    pub layer: Option<u32>,
    pub load: LoadOp<(f32, u32)>,
    pub write: bool,
}

pub(crate) struct PassNode<'a> {
    pub name: String,
    pub kind: PassKind,
    pub uses: Vec<Use>,
    pub colors: Vec<ColorAttachment>,
    pub depth: Option<DepthAttachment>,
    pub side_effect: bool,
    /// Where rendering (and so each attachment's load op) is confined; `None`: everywhere.
    pub render_area: Option<vk::Rect2D>,
    pub execute: Option<ExecuteFn<'a>>,
}

pub(crate) struct ResourceNode {
    pub name: String,
    pub origin: Origin,
    /// `producers[v]`: the pass that wrote version `v` (`None` for version 0).
    pub producers: Vec<Option<usize>>,
    /// Exported: kept after the frame and left in this access.
    pub export: Option<Access>,
}

/// A frame's render graph: virtual resources and the passes that read and write them.
/// `'a` is the lifetime of what pass closures borrow (pipelines, scene buffers).
pub struct Graph<'a> {
    pub(crate) id: u32,
    pub(crate) resources: Vec<ResourceNode>,
    pub(crate) passes: Vec<PassNode<'a>>,
    pub(crate) errors: Vec<GraphError>,
}

impl Default for Graph<'_> {
    fn default() -> Self {
        Self::new()
    }
}

impl<'a> Graph<'a> {
    /// An empty graph.
    pub fn new() -> Self {
        Self {
            id: NEXT_GRAPH_ID.fetch_add(1, Ordering::Relaxed),
            resources: Vec::new(),
            passes: Vec::new(),
            errors: Vec::new(),
        }
    }

    fn add_resource<T>(&mut self, name: String, origin: Origin) -> Handle<T> {
        let index = self.resources.len() as u32;
        self.resources.push(ResourceNode {
            name,
            origin,
            producers: vec![None],
            export: None,
        });
        Handle::new(self.id, index, 0)
    }

    /// A transient image, allocated (or reused from the pool) for the frame.
    pub fn create_image(&mut self, info: ImageInfo) -> Handle<Image> {
        if info.width == 0 || info.height == 0 || info.mip_levels == 0 || info.array_layers == 0 {
            self.errors.push(GraphError::InvalidResource {
                resource: info.name.clone(),
                detail: format!(
                    "zero-sized image {}x{}, {} mips, {} layers",
                    info.width, info.height, info.mip_levels, info.array_layers
                ),
            });
        }
        self.add_resource(info.name.clone(), Origin::TransientImage(info))
    }

    /// A transient buffer.
    pub fn create_buffer(&mut self, info: BufferInfo) -> Handle<Buffer> {
        if info.size == 0 {
            self.errors.push(GraphError::InvalidResource {
                resource: info.name.clone(),
                detail: "zero-sized buffer".into(),
            });
        }
        self.add_resource(info.name.clone(), Origin::TransientBuffer(info))
    }

    /// An image owned elsewhere. Its contents are valid on arrival (version 0 can be read);
    /// the graph starts from `before` and leaves it in `after`.
    pub fn import_image(&mut self, image: ImportedImage) -> Handle<Image> {
        self.add_resource(image.name.clone(), Origin::ImportedImage(image))
    }

    /// A buffer owned elsewhere.
    pub fn import_buffer(&mut self, buffer: ImportedBuffer) -> Handle<Buffer> {
        self.add_resource(buffer.name.clone(), Origin::ImportedBuffer(buffer))
    }

    /// Keeps a transient's `handle` version after the frame, left in `after` (e.g.
    /// [`Access::TransferRead`] for readback). The passes that produce it are never culled.
    pub fn export<T: ResourceType>(&mut self, handle: Handle<T>, after: Access) {
        if handle.graph != self.id || handle.index as usize >= self.resources.len() {
            self.errors.push(GraphError::ForeignHandle {
                pass: "export".into(),
            });
            return;
        }
        self.resources[handle.index as usize].export = Some(after);
    }

    /// Adds a pass; declare its accesses on the returned builder, then give it its closure.
    pub fn add_pass(&mut self, name: &str, kind: PassKind) -> PassBuilder<'_, 'a> {
        self.passes.push(PassNode {
            name: name.into(),
            kind,
            uses: Vec::new(),
            colors: Vec::new(),
            depth: None,
            side_effect: false,
            render_area: None,
            execute: None,
        });
        let pass = self.passes.len() - 1;
        PassBuilder { graph: self, pass }
    }

    /// The name of a resource.
    pub fn resource_name<T>(&self, handle: Handle<T>) -> Option<&str> {
        self.resources
            .get(handle.index as usize)
            .map(|r| r.name.as_str())
    }
}

/// Declares one pass's accesses. Every write returns the resource's next version.
pub struct PassBuilder<'g, 'a> {
    graph: &'g mut Graph<'a>,
    pass: usize,
}

impl<'a> PassBuilder<'_, 'a> {
    fn pass_name(&self) -> String {
        self.graph.passes[self.pass].name.clone()
    }

    fn check<T: ResourceType>(&mut self, h: Handle<T>) -> bool {
        let ok = h.graph == self.graph.id
            && (h.index as usize) < self.graph.resources.len()
            && self.graph.resources[h.index as usize].origin.is_image() == T::IS_IMAGE;
        if !ok {
            let pass = self.pass_name();
            self.graph.errors.push(GraphError::ForeignHandle { pass });
        }
        ok
    }

    fn readable(&mut self, index: u32, version: u32) -> bool {
        let r = &self.graph.resources[index as usize];
        let written = version > 0 || r.origin.is_imported();
        if !written {
            let (pass, resource) = (self.pass_name(), r.name.clone());
            self.graph
                .errors
                .push(GraphError::ReadBeforeWrite { pass, resource });
        }
        written && (version as usize) < r.producers.len()
    }

    fn record(&mut self, u: Use) {
        self.graph.passes[self.pass].uses.push(u);
    }

    /// Declares a read of `h` with `access`.
    pub fn read<T: ResourceType>(&mut self, h: Handle<T>, access: Access) -> &mut Self {
        if self.check(h) && self.readable(h.index, h.version) {
            self.record(Use {
                resource: h.index,
                access,
                reads: Some(h.version),
                writes: None,
            });
        }
        self
    }

    /// Declares a write of `h` with `access` (its previous contents are not read unless
    /// `read_previous`); returns the new version.
    fn write_impl<T: ResourceType>(
        &mut self,
        h: Handle<T>,
        access: Access,
        read_previous: bool,
    ) -> Handle<T> {
        if !self.check(h) {
            return h;
        }
        if read_previous && !self.readable(h.index, h.version) {
            return h;
        }
        let pass = self.pass;
        let r = &mut self.graph.resources[h.index as usize];
        let latest = r.producers.len() as u32 - 1;
        if h.version != latest {
            let (resource, name) = (r.name.clone(), self.pass_name());
            self.graph.errors.push(GraphError::StaleVersion {
                pass: name,
                resource,
                version: h.version,
                latest,
            });
            return h;
        }
        r.producers.push(Some(pass));
        let next = Handle::new(h.graph, h.index, latest + 1);
        self.record(Use {
            resource: h.index,
            access,
            reads: read_previous.then_some(h.version),
            writes: Some(next.version),
        });
        next
    }

    /// Declares a write of `h` that discards its previous contents; returns the new version.
    pub fn write<T: ResourceType>(&mut self, h: Handle<T>, access: Access) -> Handle<T> {
        self.write_impl(h, access, false)
    }

    /// Declares a read-modify-write of `h`; returns the new version.
    pub fn read_write<T: ResourceType>(&mut self, h: Handle<T>, access: Access) -> Handle<T> {
        self.write_impl(h, access, true)
    }

    /// Samples an image in `stages`.
    pub fn sampled(&mut self, h: Handle<Image>, stages: ShaderStages) -> &mut Self {
        self.read(h, Access::SampledRead(stages))
    }

    /// Samples a depth image in `stages` (shadow-map lookups).
    pub fn depth_sampled(&mut self, h: Handle<Image>, stages: ShaderStages) -> &mut Self {
        self.read(h, Access::DepthSampledRead(stages))
    }

    /// Reads a storage image or buffer in `stages`.
    pub fn storage_read<T: ResourceType>(
        &mut self,
        h: Handle<T>,
        stages: ShaderStages,
    ) -> &mut Self {
        self.read(h, Access::StorageRead(stages))
    }

    /// Writes a storage image or buffer in `stages`, discarding what was there.
    pub fn storage_write<T: ResourceType>(
        &mut self,
        h: Handle<T>,
        stages: ShaderStages,
    ) -> Handle<T> {
        self.write(h, Access::StorageWrite(stages))
    }

    /// Reads and writes a storage image or buffer in `stages`.
    pub fn storage_read_write<T: ResourceType>(
        &mut self,
        h: Handle<T>,
        stages: ShaderStages,
    ) -> Handle<T> {
        self.read_write(h, Access::StorageReadWrite(stages))
    }

    /// Reads a uniform buffer in `stages`.
    pub fn uniform(&mut self, h: Handle<Buffer>, stages: ShaderStages) -> &mut Self {
        self.read(h, Access::UniformRead(stages))
    }

    /// Reads a vertex buffer.
    pub fn vertex_buffer(&mut self, h: Handle<Buffer>) -> &mut Self {
        self.read(h, Access::VertexBufferRead)
    }

    /// Reads an index buffer.
    pub fn index_buffer(&mut self, h: Handle<Buffer>) -> &mut Self {
        self.read(h, Access::IndexBufferRead)
    }

    /// Reads indirect arguments.
    pub fn indirect(&mut self, h: Handle<Buffer>) -> &mut Self {
        self.read(h, Access::IndirectRead)
    }

    /// Copies from `h`.
    pub fn transfer_src<T: ResourceType>(&mut self, h: Handle<T>) -> &mut Self {
        self.read(h, Access::TransferRead)
    }

    /// Copies, blits or clears into `h`.
    pub fn transfer_dst<T: ResourceType>(&mut self, h: Handle<T>) -> Handle<T> {
        self.write(h, Access::TransferWrite)
    }

    /// Renders into `h` as a colour attachment.
    pub fn color_attachment(&mut self, h: Handle<Image>, load: LoadOp<[f32; 4]>) -> Handle<Image> {
        let next = if load == LoadOp::Load {
            self.read_write(h, Access::ColorAttachmentReadWrite)
        } else {
            self.write(h, Access::ColorAttachmentWrite)
        };
        if next != h {
            self.graph.passes[self.pass].colors.push(ColorAttachment {
                resource: h.index,
                layer: None,
                load,
            });
        }
        next
    }

    /// Renders with `h` as the depth(/stencil) attachment, testing and writing depth.
    pub fn depth_attachment(
        &mut self,
        h: Handle<Image>,
        load: LoadOp<(f32, u32)>,
    ) -> Handle<Image> {
        self.depth_attachment_impl(h, None, load)
    }

    /// Renders into one array layer of `h` as the depth attachment (one face of a cube
    /// shadow map, one light's layer of a shadow-map array). The whole image gets a new
    /// version: layers are not tracked separately, so such passes run one after another.
    pub fn depth_attachment_layer(
        &mut self,
        h: Handle<Image>,
        layer: u32,
        load: LoadOp<(f32, u32)>,
    ) -> Handle<Image> {
        self.depth_attachment_impl(h, Some(layer), load)
    }

    fn depth_attachment_impl(
        &mut self,
        h: Handle<Image>,
        layer: Option<u32>,
        load: LoadOp<(f32, u32)>,
    ) -> Handle<Image> {
        // Rendering into one layer keeps the others: previous contents, if any, are read.
        let has_contents = self.check(h)
            && (h.version > 0 || self.graph.resources[h.index as usize].origin.is_imported());
        let next = if load == LoadOp::Load || (layer.is_some() && has_contents) {
            self.read_write(h, Access::DepthStencilAttachmentWrite)
        } else {
            self.write(h, Access::DepthStencilAttachmentWrite)
        };
        if next != h {
            self.graph.passes[self.pass].depth = Some(DepthAttachment {
                resource: h.index,
                layer,
                load,
                write: true,
            });
        }
        next
    }

    /// Renders with `h` as a read-only depth attachment (depth test, no writes).
    pub fn depth_read_only(&mut self, h: Handle<Image>) -> &mut Self {
        let before = self.graph.passes[self.pass].uses.len();
        self.read(h, Access::DepthStencilAttachmentRead);
        if self.graph.passes[self.pass].uses.len() > before {
            self.graph.passes[self.pass].depth = Some(DepthAttachment {
                resource: h.index,
                layer: None,
                load: LoadOp::Load,
                write: false,
            });
        }
        self
    }

    /// Marks the pass as having effects outside the graph (never culled).
    pub fn side_effect(&mut self) -> &mut Self {
        self.graph.passes[self.pass].side_effect = true;
        self
    }

    /// Confines a graphics pass's rendering to `area` (clipped to its attachments, at least
    /// one pixel): the load ops clear or load only there, and the pass's scissor starts as
    /// `area`. The graph still counts the pass as writing its attachments whole, so outside
    /// `area` their contents are undefined afterwards: later passes must read them only
    /// inside it.
    pub fn render_area(&mut self, area: vk::Rect2D) -> &mut Self {
        self.graph.passes[self.pass].render_area = Some(area);
        self
    }

    /// Sets the closure that records the pass's commands.
    pub fn execute(
        &mut self,
        record: impl FnOnce(&mut PassContext<'_>) -> Result<(), GraphError> + 'a,
    ) -> &mut Self {
        self.graph.passes[self.pass].execute = Some(Box::new(record));
        self
    }
}
