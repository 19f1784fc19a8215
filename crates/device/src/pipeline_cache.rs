//! The context's pipeline cache: every pipeline ashlight creates goes through one
//! `VkPipelineCache`, so that what the driver compiled can be saved
//! (`Context::pipeline_cache_data`) and given to a later context on the same device and
//! driver (`Context::merge_pipeline_cache_data`), which then creates those pipelines
//! without compiling them again. Where the files live is the caller's business.
//!
//! Drivers must treat data of another device or driver version as an empty cache, but a
//! body corrupted on disk is undefined behaviour to some of them; ashlight checks the
//! header itself (`VkPipelineCacheHeaderVersionOne`: length, version, vendor, device and
//! `pipelineCacheUUID`), and callers that store the data must guard against damage (the
//! graph crate's file carries a checksum — against accidents, not against a crafted file:
//! the cache folder is trusted like the program itself).

use crate::error::{Result, VkResultExt};
use crate::live::{LiveCounters, ObjectKind};
use ash::vk;
use std::sync::{RwLock, RwLockReadGuard};

/// Bytes of `VkPipelineCacheHeaderVersionOne`.
pub const HEADER_LEN: usize = 32;

/// The one `VkPipelineCache` of a context and the lock that guards merging into it.
pub(crate) struct PipelineCache {
    handle: vk::PipelineCache,
    /// Held shared while pipelines are created through the cache, alone while data is merged
    /// into it (`vkMergePipelineCaches` needs its destination externally synchronized).
    lock: RwLock<()>,
}

impl PipelineCache {
    /// Creates an empty pipeline cache on `device`.
    pub(crate) fn new(device: &ash::Device) -> Result<Self> {
        // SAFETY: `device` is live; the cache is destroyed with the context (`destroy`).
        let handle =
            unsafe { device.create_pipeline_cache(&vk::PipelineCacheCreateInfo::default(), None) }
                .vk("vkCreatePipelineCache")?;
        Ok(Self {
            handle,
            lock: RwLock::new(()),
        })
    }

    /// The cache and a shared hold on it to keep while creating pipelines through it
    /// (several threads may create at once; merging data into it waits for them).
    pub(crate) fn hold(&self) -> (vk::PipelineCache, RwLockReadGuard<'_, ()>) {
        let hold = self.lock.read().unwrap_or_else(|p| p.into_inner());
        (self.handle, hold)
    }

    /// What the cache holds now.
    pub(crate) fn data(&self, device: &ash::Device) -> Result<Vec<u8>> {
        let (cache, _hold) = self.hold();
        // SAFETY: the cache is live while `self` is; reading it while pipelines are created
        // through it is allowed (it was not created externally synchronized).
        unsafe { device.get_pipeline_cache_data(cache) }.vk("vkGetPipelineCacheData")
    }

    /// Merges `data` into the cache: `false`, and nothing merged, when its header is not
    /// that of the device and driver `props` describe (the reason is logged).
    pub(crate) fn merge(
        &self,
        device: &ash::Device,
        props: &vk::PhysicalDeviceProperties,
        live: &LiveCounters,
        data: &[u8],
    ) -> Result<bool> {
        if let Some(why) = header_mismatch(data, props) {
            tracing::debug!("pipeline cache data not used: {why}");
            return Ok(false);
        }
        let info = vk::PipelineCacheCreateInfo::default().initial_data(data);
        let _alone = self.lock.write().unwrap_or_else(|p| p.into_inner());
        // SAFETY: `data` outlives the call and its header is this device's; the write lock
        // keeps every other use of the cache out while it is the merge's destination; the
        // temporary cache is destroyed before returning.
        unsafe {
            let loaded = device
                .create_pipeline_cache(&info, None)
                .vk("vkCreatePipelineCache")?;
            live.created(ObjectKind::PipelineCache);
            let merged = device
                .merge_pipeline_caches(self.handle, &[loaded])
                .vk("vkMergePipelineCaches");
            device.destroy_pipeline_cache(loaded, None);
            live.destroyed(ObjectKind::PipelineCache);
            merged?;
        }
        Ok(true)
    }

    /// Destroys the cache.
    ///
    /// # Safety
    /// `device` made it, and no pipeline is being created through it any more.
    pub(crate) unsafe fn destroy(&self, device: &ash::Device) {
        device.destroy_pipeline_cache(self.handle, None);
    }
}

/// Names a device and driver for a cache file: vendor and device IDs and the driver's
/// `pipelineCacheUUID`, in hex (data saved by another pairing does not load).
pub(crate) fn cache_id(props: &vk::PhysicalDeviceProperties) -> String {
    let uuid: String = props
        .pipeline_cache_uuid
        .iter()
        .map(|b| format!("{b:02x}"))
        .collect();
    format!("{:04x}-{:04x}-{uuid}", props.vendor_id, props.device_id)
}

/// Why pipeline-cache data does not suit a device, or `None` when its header is this
/// device's and driver's (`props`).
pub fn header_mismatch(data: &[u8], props: &vk::PhysicalDeviceProperties) -> Option<String> {
    if data.len() < HEADER_LEN {
        return Some(format!("{} bytes, shorter than a header", data.len()));
    }
    let word = |i: usize| u32::from_le_bytes([data[i], data[i + 1], data[i + 2], data[i + 3]]);
    let (length, version, vendor, device) = (word(0), word(4), word(8), word(12));
    if (length as usize) < HEADER_LEN || length as usize > data.len() {
        return Some(format!("header length {length}"));
    }
    if version != vk::PipelineCacheHeaderVersion::ONE.as_raw() as u32 {
        return Some(format!("header version {version}"));
    }
    if vendor != props.vendor_id || device != props.device_id {
        return Some(format!(
            "made for device {vendor:04x}:{device:04x}, this is {:04x}:{:04x}",
            props.vendor_id, props.device_id
        ));
    }
    if data[16..32] != props.pipeline_cache_uuid {
        return Some("made by another driver version (pipelineCacheUUID)".into());
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    fn props() -> vk::PhysicalDeviceProperties {
        vk::PhysicalDeviceProperties {
            vendor_id: 0x10005,
            device_id: 0x42,
            pipeline_cache_uuid: [7; 16],
            ..Default::default()
        }
    }

    fn header(p: &vk::PhysicalDeviceProperties) -> Vec<u8> {
        let mut h = Vec::new();
        for w in [32u32, 1, p.vendor_id, p.device_id] {
            h.extend_from_slice(&w.to_le_bytes());
        }
        h.extend_from_slice(&p.pipeline_cache_uuid);
        h
    }

    #[test]
    fn this_devices_header_matches() {
        let p = props();
        let mut data = header(&p);
        assert_eq!(header_mismatch(&data, &p), None);
        data.extend_from_slice(&[1, 2, 3]);
        assert_eq!(header_mismatch(&data, &p), None);
    }

    #[test]
    fn other_devices_drivers_and_broken_headers_do_not() {
        let p = props();
        let good = header(&p);
        assert!(header_mismatch(&good[..31], &p).is_some());
        let mut cases = Vec::new();
        for (at, value) in [(0, 31u32), (0, 33), (4, 2), (8, 0x1002), (12, 0x43)] {
            let mut d = good.clone();
            d[at..at + 4].copy_from_slice(&value.to_le_bytes());
            cases.push(d);
        }
        let mut d = good.clone();
        d[20] ^= 1;
        cases.push(d);
        for d in cases {
            assert!(header_mismatch(&d, &p).is_some(), "{d:?}");
        }
    }
}
