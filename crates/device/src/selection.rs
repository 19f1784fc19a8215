//! Choosing a physical device: discrete > integrated > virtual > CPU, overridable by index
//! or by a substring of the device's name (`ASHLIGHT_DEVICE`). The choice itself is a pure
//! function over [`AdapterInfo`]s, so it is unit-tested without a GPU.

use crate::error::{DeviceError, Result};
use ash::vk;

/// What ashlight knows about one physical device.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct AdapterInfo {
    /// Index in `vkEnumeratePhysicalDevices` order.
    pub index: usize,
    /// `deviceName`, e.g. `llvmpipe (LLVM 15.0.6, 256 bits)`.
    pub name: String,
    /// Discrete, integrated, virtual, CPU or other.
    pub device_type: vk::PhysicalDeviceType,
    /// The Vulkan version the device supports.
    pub api_version: u32,
    /// `driverName` (e.g. `llvmpipe`).
    pub driver_name: String,
    /// `driverInfo` (e.g. `Mesa 22.3.6 (LLVM 15.0.6)`).
    pub driver_info: String,
    /// What the device lacks of ashlight's requirements (empty when it is suitable).
    pub missing: Vec<String>,
}

impl AdapterInfo {
    /// The API version as `major.minor.patch`.
    pub fn api_version_string(&self) -> String {
        format!(
            "{}.{}.{}",
            vk::api_version_major(self.api_version),
            vk::api_version_minor(self.api_version),
            vk::api_version_patch(self.api_version)
        )
    }

    /// A short name of the device type.
    pub fn device_type_name(&self) -> &'static str {
        match self.device_type {
            vk::PhysicalDeviceType::DISCRETE_GPU => "discrete",
            vk::PhysicalDeviceType::INTEGRATED_GPU => "integrated",
            vk::PhysicalDeviceType::VIRTUAL_GPU => "virtual",
            vk::PhysicalDeviceType::CPU => "cpu",
            _ => "other",
        }
    }
}

/// Which device to use.
#[derive(Clone, Debug, PartialEq, Eq, Default)]
pub enum DeviceSelector {
    /// The best suitable device by type.
    #[default]
    Best,
    /// The device at this index.
    Index(usize),
    /// The first device whose name contains this text (case-insensitive).
    Name(String),
}

impl DeviceSelector {
    /// Parses the `ASHLIGHT_DEVICE` / `--device` form: a number is an index, anything else a
    /// name substring; empty means [`DeviceSelector::Best`].
    pub fn parse(text: &str) -> Self {
        let text = text.trim();
        if text.is_empty() {
            DeviceSelector::Best
        } else if let Ok(index) = text.parse() {
            DeviceSelector::Index(index)
        } else {
            DeviceSelector::Name(text.to_owned())
        }
    }

    /// The selector from `ASHLIGHT_DEVICE`, or [`DeviceSelector::Best`] when it is unset.
    pub fn from_env() -> Self {
        std::env::var("ASHLIGHT_DEVICE")
            .map(|v| Self::parse(&v))
            .unwrap_or_default()
    }

    fn describe(&self) -> String {
        match self {
            DeviceSelector::Best => "the best device".into(),
            DeviceSelector::Index(i) => format!("index {i}"),
            DeviceSelector::Name(n) => n.clone(),
        }
    }
}

fn type_rank(t: vk::PhysicalDeviceType) -> u8 {
    match t {
        vk::PhysicalDeviceType::DISCRETE_GPU => 0,
        vk::PhysicalDeviceType::INTEGRATED_GPU => 1,
        vk::PhysicalDeviceType::VIRTUAL_GPU => 2,
        vk::PhysicalDeviceType::CPU => 3,
        _ => 4,
    }
}

/// Picks the adapter the selector names (or the best suitable one). An explicitly selected
/// device that is unsuitable is an error naming what it lacks.
pub fn choose<'a>(
    adapters: &'a [AdapterInfo],
    selector: &DeviceSelector,
) -> Result<&'a AdapterInfo> {
    let available = || {
        adapters
            .iter()
            .map(|a| format!("{}: {}", a.index, a.name))
            .collect::<Vec<_>>()
            .join(", ")
    };
    let no_match = || DeviceError::NoMatchingDevice {
        selector: selector.describe(),
        available: if adapters.is_empty() {
            "none".into()
        } else {
            available()
        },
    };
    let chosen = match selector {
        DeviceSelector::Best => {
            let best = adapters
                .iter()
                .filter(|a| a.missing.is_empty())
                .min_by_key(|a| (type_rank(a.device_type), a.index));
            match best {
                Some(a) => a,
                None => {
                    return Err(match adapters.first() {
                        Some(a) => DeviceError::UnsuitableDevice {
                            device: a.name.clone(),
                            missing: a.missing.join(", "),
                        },
                        None => DeviceError::NoVulkanDriver {
                            detail: "the loader reports no physical device".into(),
                        },
                    })
                }
            }
        }
        DeviceSelector::Index(i) => adapters
            .iter()
            .find(|a| a.index == *i)
            .ok_or_else(no_match)?,
        DeviceSelector::Name(n) => {
            let needle = n.to_lowercase();
            adapters
                .iter()
                .find(|a| a.name.to_lowercase().contains(&needle))
                .ok_or_else(no_match)?
        }
    };
    if !chosen.missing.is_empty() {
        return Err(DeviceError::UnsuitableDevice {
            device: chosen.name.clone(),
            missing: chosen.missing.join(", "),
        });
    }
    Ok(chosen)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn adapter(index: usize, name: &str, t: vk::PhysicalDeviceType) -> AdapterInfo {
        AdapterInfo {
            index,
            name: name.into(),
            device_type: t,
            api_version: vk::API_VERSION_1_3,
            driver_name: String::new(),
            driver_info: String::new(),
            missing: vec![],
        }
    }

    #[test]
    fn prefers_discrete_then_integrated_then_virtual_then_cpu() {
        let list = vec![
            adapter(0, "llvmpipe", vk::PhysicalDeviceType::CPU),
            adapter(1, "virgl", vk::PhysicalDeviceType::VIRTUAL_GPU),
            adapter(2, "Intel", vk::PhysicalDeviceType::INTEGRATED_GPU),
            adapter(3, "NVIDIA", vk::PhysicalDeviceType::DISCRETE_GPU),
        ];
        assert_eq!(choose(&list, &DeviceSelector::Best).unwrap().index, 3);
        assert_eq!(choose(&list[..3], &DeviceSelector::Best).unwrap().index, 2);
        assert_eq!(choose(&list[..2], &DeviceSelector::Best).unwrap().index, 1);
        assert_eq!(choose(&list[..1], &DeviceSelector::Best).unwrap().index, 0);
    }

    #[test]
    fn skips_unsuitable_devices_unless_named() {
        let mut list = vec![
            adapter(0, "old GPU", vk::PhysicalDeviceType::DISCRETE_GPU),
            adapter(1, "llvmpipe", vk::PhysicalDeviceType::CPU),
        ];
        list[0].missing = vec!["Vulkan 1.3".into()];
        assert_eq!(choose(&list, &DeviceSelector::Best).unwrap().index, 1);
        let err = choose(&list, &DeviceSelector::parse("old")).unwrap_err();
        assert!(matches!(err, DeviceError::UnsuitableDevice { .. }));
        assert!(err.to_string().contains("Vulkan 1.3"), "{err}");
    }

    #[test]
    fn selects_by_index_or_case_insensitive_name() {
        let list = vec![
            adapter(0, "NVIDIA RTX", vk::PhysicalDeviceType::DISCRETE_GPU),
            adapter(1, "llvmpipe (LLVM 15)", vk::PhysicalDeviceType::CPU),
        ];
        assert_eq!(choose(&list, &DeviceSelector::parse("1")).unwrap().index, 1);
        assert_eq!(
            choose(&list, &DeviceSelector::parse("LLVMPIPE"))
                .unwrap()
                .index,
            1
        );
        assert_eq!(choose(&list, &DeviceSelector::parse("")).unwrap().index, 0);
    }

    #[test]
    fn a_selector_matching_nothing_is_a_typed_error() {
        let list = vec![adapter(0, "llvmpipe", vk::PhysicalDeviceType::CPU)];
        let err = choose(&list, &DeviceSelector::parse("no-such-gpu")).unwrap_err();
        assert!(matches!(err, DeviceError::NoMatchingDevice { .. }), "{err}");
        assert!(err.to_string().contains("0: llvmpipe"), "{err}");
        let err = choose(&list, &DeviceSelector::Index(7)).unwrap_err();
        assert!(matches!(err, DeviceError::NoMatchingDevice { .. }));
    }
}
