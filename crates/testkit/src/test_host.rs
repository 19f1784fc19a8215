//! A minimal host application for embedding tests and examples: it creates its own instance
//! (with the Khronos validation layer, synchronization validation and `VK_EXT_debug_utils`
//! with its **own** messenger, independent of ashlight's), its own device with what
//! [`ashlight_device::Context::requirements`] lists, images, a command pool and readback — everything a
//! host does before handing its handles to [`ashlight_device::Context::from_external`].
//!
//! It deliberately uses none of ashlight's helpers for its own objects, so that what its
//! messenger reports is the host's view of the validation layer.

use ash::vk;
use ashlight_device::{DeviceFeatures, ExternalDevice, Requirements};
use std::ffi::{c_void, CStr, CString};
use std::sync::atomic::{AtomicU32, Ordering};
use std::sync::Mutex;

mod setup;

/// What the host's messenger received: validation errors and the first messages.
#[derive(Debug, Default)]
pub struct HostMessages {
    errors: AtomicU32,
    kept: Mutex<Vec<String>>,
}

impl HostMessages {
    /// Validation errors (and warnings other than performance warnings) received so far.
    pub fn errors(&self) -> u32 {
        self.errors.load(Ordering::SeqCst)
    }

    /// The first messages, for a failure report.
    pub fn messages(&self) -> Vec<String> {
        self.kept.lock().map(|k| k.clone()).unwrap_or_default()
    }
}

unsafe extern "system" fn host_callback(
    severity: vk::DebugUtilsMessageSeverityFlagsEXT,
    kind: vk::DebugUtilsMessageTypeFlagsEXT,
    data: *const vk::DebugUtilsMessengerCallbackDataEXT<'_>,
    user_data: *mut c_void,
) -> vk::Bool32 {
    let counted = severity.intersects(
        vk::DebugUtilsMessageSeverityFlagsEXT::ERROR
            | vk::DebugUtilsMessageSeverityFlagsEXT::WARNING,
    ) && !kind.contains(vk::DebugUtilsMessageTypeFlagsEXT::PERFORMANCE);
    // SAFETY: the user data is the `HostMessages` boxed in `TestHost`, alive until after the
    // messenger and the instance are destroyed; the layer passes valid data for the call.
    if let (true, Some(messages)) = (counted, (user_data as *const HostMessages).as_ref()) {
        let text = data
            .as_ref()
            .and_then(|d| (!d.p_message.is_null()).then(|| CStr::from_ptr(d.p_message)))
            .map(|m| m.to_string_lossy().into_owned())
            .unwrap_or_default();
        messages.errors.fetch_add(1, Ordering::SeqCst);
        if let Ok(mut kept) = messages.kept.lock() {
            if kept.len() < 16 {
                kept.push(text);
            }
        }
    }
    vk::FALSE
}

/// An image the host made, with its own memory.
#[derive(Clone, Copy, Debug)]
pub struct HostImage {
    /// The image.
    pub image: vk::Image,
    /// A view of it (null for an image whose usage allows no view, e.g. transfer only).
    pub view: vk::ImageView,
    /// Its memory.
    pub memory: vk::DeviceMemory,
    /// Its format.
    pub format: vk::Format,
    /// Its extent.
    pub extent: vk::Extent2D,
}

/// The host: instance, messenger, device, one queue, a command pool.
pub struct TestHost {
    /// The loader.
    pub entry: ash::Entry,
    /// The host's instance.
    pub instance: ash::Instance,
    /// The chosen physical device (llvmpipe when present).
    pub physical_device: vk::PhysicalDevice,
    /// The host's device.
    pub device: ash::Device,
    /// The queue family of [`TestHost::queue`].
    pub queue_family: u32,
    /// The host's queue, shared with ashlight.
    pub queue: vk::Queue,
    /// The device extensions enabled.
    pub enabled_extensions: Vec<CString>,
    /// The features enabled.
    pub enabled_features: DeviceFeatures,
    debug: ash::ext::debug_utils::Instance,
    messenger: vk::DebugUtilsMessengerEXT,
    messages: Box<HostMessages>,
    pool: vk::CommandPool,
    /// Command buffers [`TestHost::submit_and_wait`] finished with, reset for the next
    /// [`TestHost::begin`]: reused rather than freed, as a host's frame loop does (the
    /// validation layer of Vulkan SDK 1.3.239 keeps state of every command buffer ever
    /// freed, which a loop allocating one per frame would count as its own growth).
    spare: std::sync::Mutex<Vec<vk::CommandBuffer>>,
}

/// What a failed host set-up step says.
pub type HostResult<T> = Result<T, String>;

fn vk_err(call: &str) -> impl Fn(vk::Result) -> String + '_ {
    move |e| format!("{call} failed: {e}")
}

impl TestHost {
    /// Creates the host. `device_extensions` are enabled on the device (pass
    /// `Requirements::get().renderer_extensions` for a host that follows the requirements);
    /// `features` are enabled as given (pass `None` for the requirements' required features
    /// plus the supported optional ones).
    pub fn new(device_extensions: &[&CStr], features: Option<DeviceFeatures>) -> HostResult<Self> {
        // SAFETY: loading the system loader; the entry outlives every handle made here.
        let entry = unsafe { ash::Entry::load() }.map_err(|e| format!("no Vulkan loader: {e}"))?;
        let messages = Box::new(HostMessages::default());
        let user_data = &*messages as *const HostMessages as *mut c_void;
        let requirements = Requirements::get();
        let instance = setup::create_instance(&entry, &requirements, user_data)?;
        let debug = ash::ext::debug_utils::Instance::new(&entry, &instance);
        let messenger_info = setup::messenger_info(user_data);
        // SAFETY: the user data outlives the messenger (both belong to the host).
        let messenger = match unsafe { debug.create_debug_utils_messenger(&messenger_info, None) } {
            Ok(m) => m,
            Err(e) => {
                // SAFETY: nothing else uses the instance yet.
                unsafe { instance.destroy_instance(None) };
                return Err(format!("vkCreateDebugUtilsMessengerEXT failed: {e}"));
            }
        };
        let fail = |message: String| {
            // SAFETY: nothing else uses the instance or the messenger yet.
            unsafe {
                debug.destroy_debug_utils_messenger(messenger, None);
                instance.destroy_instance(None);
            }
            message
        };
        let (physical_device, queue_family) =
            setup::choose_physical_device(&instance, &requirements).map_err(&fail)?;
        // SAFETY: the physical device belongs to the instance.
        let supported = unsafe { DeviceFeatures::supported(&instance, physical_device) };
        let enabled_features =
            features.unwrap_or_else(|| requirements.features_to_enable(&supported));
        let device = setup::create_device(
            &instance,
            physical_device,
            queue_family,
            device_extensions,
            &enabled_features,
        )
        .map_err(&fail)?;
        // SAFETY: the device was created with one queue of this family.
        let queue = unsafe { device.get_device_queue(queue_family, 0) };
        let pool = setup::create_command_pool(&device, queue_family).map_err(|message| {
            // SAFETY: nothing else uses the device yet.
            unsafe { device.destroy_device(None) };
            fail(message)
        })?;
        Ok(Self {
            entry,
            instance,
            physical_device,
            device,
            queue_family,
            queue,
            enabled_extensions: device_extensions.iter().map(|e| (*e).to_owned()).collect(),
            enabled_features,
            debug,
            messenger,
            messages,
            pool,
            spare: std::sync::Mutex::new(Vec::new()),
        })
    }

    /// The host's handles, for [`ashlight_device::Context::from_external`].
    pub fn external(&self) -> ExternalDevice {
        ExternalDevice {
            entry: self.entry.clone(),
            instance: self.instance.handle(),
            physical_device: self.physical_device,
            device: self.device.handle(),
            queue_family: self.queue_family,
            queue: self.queue,
            api_version: Requirements::get().api_version,
            enabled_instance_extensions: vec![ash::ext::debug_utils::NAME.to_owned()],
            enabled_extensions: self.enabled_extensions.clone(),
            enabled_features: self.enabled_features,
        }
    }

    /// What the host's own messenger received.
    pub fn messages(&self) -> &HostMessages {
        &self.messages
    }

    /// Takes a primary command buffer of the host's pool (a spare one, or a new one) and
    /// begins it.
    pub fn begin(&self) -> HostResult<vk::CommandBuffer> {
        let spare = self.spare.lock().unwrap_or_else(|p| p.into_inner()).pop();
        let cmd = match spare {
            Some(cmd) => cmd,
            None => {
                let alloc = vk::CommandBufferAllocateInfo::default()
                    .command_pool(self.pool)
                    .level(vk::CommandBufferLevel::PRIMARY)
                    .command_buffer_count(1);
                // SAFETY: the pool is the host's; the host is used from one thread at a time
                // (its methods are not meant to be called concurrently).
                unsafe { self.device.allocate_command_buffers(&alloc) }
                    .map_err(vk_err("vkAllocateCommandBuffers"))?[0]
            }
        };
        let begin = vk::CommandBufferBeginInfo::default()
            .flags(vk::CommandBufferUsageFlags::ONE_TIME_SUBMIT);
        unsafe { self.device.begin_command_buffer(cmd, &begin) }
            .map_err(vk_err("vkBeginCommandBuffer"))?;
        Ok(cmd)
    }

    /// Ends `cmd`, submits it with `waits` and `signals`, waits on a fence, and keeps it,
    /// reset, for the next [`TestHost::begin`].
    pub fn submit_and_wait(
        &self,
        cmd: vk::CommandBuffer,
        waits: &[vk::SemaphoreSubmitInfo<'_>],
        signals: &[vk::SemaphoreSubmitInfo<'_>],
    ) -> HostResult<()> {
        // SAFETY: `cmd` came from `begin` and is recording; the fence is waited on before it
        // and the command buffer are destroyed.
        unsafe {
            self.device
                .end_command_buffer(cmd)
                .map_err(vk_err("vkEndCommandBuffer"))?;
            let fence = self
                .device
                .create_fence(&vk::FenceCreateInfo::default(), None)
                .map_err(vk_err("vkCreateFence"))?;
            let cmds = [vk::CommandBufferSubmitInfo::default().command_buffer(cmd)];
            let submit = vk::SubmitInfo2::default()
                .wait_semaphore_infos(waits)
                .command_buffer_infos(&cmds)
                .signal_semaphore_infos(signals);
            let result = self
                .device
                .queue_submit2(self.queue, &[submit], fence)
                .map_err(vk_err("vkQueueSubmit2"))
                .and_then(|()| {
                    self.device
                        .wait_for_fences(&[fence], true, 60_000_000_000)
                        .map_err(vk_err("vkWaitForFences"))
                });
            self.device.destroy_fence(fence, None);
            // After a failure it may still be pending: the pool frees it with the host.
            if result.is_ok() {
                self.device
                    .reset_command_buffer(cmd, vk::CommandBufferResetFlags::empty())
                    .map_err(vk_err("vkResetCommandBuffer"))?;
                self.spare
                    .lock()
                    .unwrap_or_else(|p| p.into_inner())
                    .push(cmd);
            }
            result
        }
    }

    fn memory_type(&self, bits: u32, flags: vk::MemoryPropertyFlags) -> HostResult<u32> {
        // SAFETY: a plain query on the host's physical device.
        let props = unsafe {
            self.instance
                .get_physical_device_memory_properties(self.physical_device)
        };
        (0..props.memory_type_count)
            .find(|&i| {
                bits & (1 << i) != 0
                    && props.memory_types[i as usize]
                        .property_flags
                        .contains(flags)
            })
            .ok_or_else(|| format!("no memory type with {flags:?}"))
    }

    /// Creates a 2D colour image with its own memory and, when its usage allows one, a view.
    pub fn create_image(
        &self,
        format: vk::Format,
        extent: vk::Extent2D,
        usage: vk::ImageUsageFlags,
    ) -> HostResult<HostImage> {
        let info = vk::ImageCreateInfo::default()
            .image_type(vk::ImageType::TYPE_2D)
            .format(format)
            .extent(vk::Extent3D {
                width: extent.width,
                height: extent.height,
                depth: 1,
            })
            .mip_levels(1)
            .array_layers(1)
            .samples(vk::SampleCountFlags::TYPE_1)
            .tiling(vk::ImageTiling::OPTIMAL)
            .usage(usage)
            .initial_layout(vk::ImageLayout::UNDEFINED);
        // SAFETY: valid create infos; the objects are destroyed in `destroy_image`.
        unsafe {
            let image = self
                .device
                .create_image(&info, None)
                .map_err(vk_err("vkCreateImage"))?;
            let req = self.device.get_image_memory_requirements(image);
            let alloc = vk::MemoryAllocateInfo::default()
                .allocation_size(req.size)
                .memory_type_index(
                    self.memory_type(req.memory_type_bits, vk::MemoryPropertyFlags::DEVICE_LOCAL)?,
                );
            let memory = self
                .device
                .allocate_memory(&alloc, None)
                .map_err(vk_err("vkAllocateMemory"))?;
            self.device
                .bind_image_memory(image, memory, 0)
                .map_err(vk_err("vkBindImageMemory"))?;
            let view_info = vk::ImageViewCreateInfo::default()
                .image(image)
                .view_type(vk::ImageViewType::TYPE_2D)
                .format(format)
                .subresource_range(COLOUR_RANGE);
            let viewable = vk::ImageUsageFlags::SAMPLED
                | vk::ImageUsageFlags::STORAGE
                | vk::ImageUsageFlags::COLOR_ATTACHMENT
                | vk::ImageUsageFlags::INPUT_ATTACHMENT;
            let view = if usage.intersects(viewable) {
                self.device
                    .create_image_view(&view_info, None)
                    .map_err(vk_err("vkCreateImageView"))?
            } else {
                vk::ImageView::null()
            };
            Ok(HostImage {
                image,
                view,
                memory,
                format,
                extent,
            })
        }
    }

    /// Destroys an image made by [`TestHost::create_image`] (the GPU must be done with it).
    pub fn destroy_image(&self, image: HostImage) {
        // SAFETY: the host's own objects, no longer in use.
        unsafe {
            if image.view != vk::ImageView::null() {
                self.device.destroy_image_view(image.view, None);
            }
            self.device.destroy_image(image.image, None);
            self.device.free_memory(image.memory, None);
        }
    }

    /// Records a barrier of the whole colour image from `(old, src stage/access)` to
    /// `(new, dst stage/access)`.
    pub fn barrier(
        &self,
        cmd: vk::CommandBuffer,
        image: vk::Image,
        old: vk::ImageLayout,
        new: vk::ImageLayout,
        src: (vk::PipelineStageFlags2, vk::AccessFlags2),
        dst: (vk::PipelineStageFlags2, vk::AccessFlags2),
    ) {
        let barrier = [vk::ImageMemoryBarrier2::default()
            .src_stage_mask(src.0)
            .src_access_mask(src.1)
            .dst_stage_mask(dst.0)
            .dst_access_mask(dst.1)
            .old_layout(old)
            .new_layout(new)
            .src_queue_family_index(vk::QUEUE_FAMILY_IGNORED)
            .dst_queue_family_index(vk::QUEUE_FAMILY_IGNORED)
            .image(image)
            .subresource_range(COLOUR_RANGE)];
        let dep = vk::DependencyInfo::default().image_memory_barriers(&barrier);
        // SAFETY: `cmd` is recording; the image is live.
        unsafe { self.device.cmd_pipeline_barrier2(cmd, &dep) };
    }

    /// Records a clear of the whole colour image to `colour`, first moving it from `old`
    /// (its layout and the stage and access of its last use) to `TRANSFER_DST_OPTIMAL`,
    /// where it stays.
    pub fn cmd_clear(
        &self,
        cmd: vk::CommandBuffer,
        image: vk::Image,
        old: (vk::ImageLayout, (vk::PipelineStageFlags2, vk::AccessFlags2)),
        colour: [f32; 4],
    ) {
        let dst = vk::ImageLayout::TRANSFER_DST_OPTIMAL;
        let clear = (
            vk::PipelineStageFlags2::CLEAR,
            vk::AccessFlags2::TRANSFER_WRITE,
        );
        self.barrier(cmd, image, old.0, dst, old.1, clear);
        // SAFETY: `cmd` is recording; the image is live, in TRANSFER_DST_OPTIMAL after the
        // barrier, and a host image has TRANSFER_DST usage.
        unsafe {
            self.device.cmd_clear_color_image(
                cmd,
                image,
                dst,
                &vk::ClearColorValue { float32: colour },
                &[COLOUR_RANGE],
            )
        };
    }

    /// Clears the whole colour image to `colour` with the host's own commands (from `old`,
    /// as [`TestHost::cmd_clear`]), waits, and reads it back with [`TestHost::read_back`];
    /// leaves it in `TRANSFER_SRC_OPTIMAL`.
    pub fn clear_and_read(
        &self,
        image: &HostImage,
        old: (vk::ImageLayout, (vk::PipelineStageFlags2, vk::AccessFlags2)),
        colour: [f32; 4],
    ) -> HostResult<Vec<[u8; 4]>> {
        let cmd = self.begin()?;
        self.cmd_clear(cmd, image.image, old, colour);
        self.barrier(
            cmd,
            image.image,
            vk::ImageLayout::TRANSFER_DST_OPTIMAL,
            vk::ImageLayout::TRANSFER_SRC_OPTIMAL,
            (
                vk::PipelineStageFlags2::CLEAR,
                vk::AccessFlags2::TRANSFER_WRITE,
            ),
            (
                vk::PipelineStageFlags2::COPY,
                vk::AccessFlags2::TRANSFER_READ,
            ),
        );
        self.submit_and_wait(cmd, &[], &[])?;
        self.read_back(image)
    }

    /// Copies a 4-byte-per-texel image, in `TRANSFER_SRC_OPTIMAL` with its writes made
    /// available to transfers, into host memory with the host's own buffer; returns the texels
    /// row by row.
    pub fn read_back(&self, image: &HostImage) -> HostResult<Vec<[u8; 4]>> {
        let (w, h) = (image.extent.width, image.extent.height);
        let size = u64::from(w * h * 4);
        // SAFETY: the host's own buffer and memory, destroyed before returning; the copy is
        // waited for with a fence before the memory is mapped and read.
        unsafe {
            let buffer = self
                .device
                .create_buffer(
                    &vk::BufferCreateInfo::default()
                        .size(size)
                        .usage(vk::BufferUsageFlags::TRANSFER_DST),
                    None,
                )
                .map_err(vk_err("vkCreateBuffer"))?;
            let req = self.device.get_buffer_memory_requirements(buffer);
            let memory = self
                .device
                .allocate_memory(
                    &vk::MemoryAllocateInfo::default()
                        .allocation_size(req.size)
                        .memory_type_index(self.memory_type(
                            req.memory_type_bits,
                            vk::MemoryPropertyFlags::HOST_VISIBLE
                                | vk::MemoryPropertyFlags::HOST_COHERENT,
                        )?),
                    None,
                )
                .map_err(vk_err("vkAllocateMemory"))?;
            self.device
                .bind_buffer_memory(buffer, memory, 0)
                .map_err(vk_err("vkBindBufferMemory"))?;
            let cmd = self.begin()?;
            let region = vk::BufferImageCopy::default()
                .image_subresource(vk::ImageSubresourceLayers {
                    aspect_mask: vk::ImageAspectFlags::COLOR,
                    mip_level: 0,
                    base_array_layer: 0,
                    layer_count: 1,
                })
                .image_extent(vk::Extent3D {
                    width: w,
                    height: h,
                    depth: 1,
                });
            self.device.cmd_copy_image_to_buffer(
                cmd,
                image.image,
                vk::ImageLayout::TRANSFER_SRC_OPTIMAL,
                buffer,
                &[region],
            );
            let to_host = [vk::BufferMemoryBarrier2::default()
                .src_stage_mask(vk::PipelineStageFlags2::COPY)
                .src_access_mask(vk::AccessFlags2::TRANSFER_WRITE)
                .dst_stage_mask(vk::PipelineStageFlags2::HOST)
                .dst_access_mask(vk::AccessFlags2::HOST_READ)
                .src_queue_family_index(vk::QUEUE_FAMILY_IGNORED)
                .dst_queue_family_index(vk::QUEUE_FAMILY_IGNORED)
                .buffer(buffer)
                .size(vk::WHOLE_SIZE)];
            self.device.cmd_pipeline_barrier2(
                cmd,
                &vk::DependencyInfo::default().buffer_memory_barriers(&to_host),
            );
            let submitted = self.submit_and_wait(cmd, &[], &[]);
            let texels = submitted.and_then(|()| {
                let ptr = self
                    .device
                    .map_memory(memory, 0, size, vk::MemoryMapFlags::empty())
                    .map_err(vk_err("vkMapMemory"))?;
                let bytes = std::slice::from_raw_parts(ptr as *const u8, size as usize);
                let texels = bytes
                    .chunks_exact(4)
                    .map(|c| [c[0], c[1], c[2], c[3]])
                    .collect();
                self.device.unmap_memory(memory);
                Ok(texels)
            });
            self.device.destroy_buffer(buffer, None);
            self.device.free_memory(memory, None);
            texels
        }
    }

    /// Destroys the host's pool and device with its messenger still alive (so that objects
    /// the validation layer finds leaked at `vkDestroyDevice` are reported), then the
    /// messenger and the instance (whose destruction the messenger chained at instance
    /// creation still reports on); returns what the host received over its lifetime.
    pub fn destroy(self) -> HostMessages {
        // SAFETY: the caller has dropped every user of the device (ashlight's context
        // included) and waited for its work; the handles are the host's own.
        unsafe {
            let _ = self.device.device_wait_idle();
            self.device.destroy_command_pool(self.pool, None);
            self.device.destroy_device(None);
            self.debug
                .destroy_debug_utils_messenger(self.messenger, None);
            self.instance.destroy_instance(None);
        }
        let messages = self.messages;
        *messages
    }
}

/// The whole colour subresource of a single-level, single-layer image.
pub const COLOUR_RANGE: vk::ImageSubresourceRange = vk::ImageSubresourceRange {
    aspect_mask: vk::ImageAspectFlags::COLOR,
    base_mip_level: 0,
    level_count: 1,
    base_array_layer: 0,
    layer_count: 1,
};
