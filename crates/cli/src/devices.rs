//! `ashlight devices`: the Vulkan devices and the one ashlight would choose.

use crate::failure::Failure;
use ashlight_device::{choose, enumerate_adapters, DeviceSelector};

/// Arguments of `ashlight devices`.
#[derive(clap::Args)]
pub struct DevicesArgs {
    /// Print JSON instead of a table.
    #[arg(long)]
    json: bool,
    /// The selector to resolve (defaults to `ASHLIGHT_DEVICE`, else the best device).
    #[arg(long)]
    device: Option<String>,
}

/// Lists the devices.
pub fn run(args: &DevicesArgs) -> Result<(), Failure> {
    let adapters = enumerate_adapters()?;
    let selector = args
        .device
        .as_deref()
        .map(DeviceSelector::parse)
        .unwrap_or_else(DeviceSelector::from_env);
    let chosen = choose(&adapters, &selector).map(|a| a.index);
    if args.json {
        let list: Vec<_> = adapters
            .iter()
            .map(|a| {
                serde_json::json!({
                    "index": a.index,
                    "name": a.name,
                    "type": a.device_type_name(),
                    "driver_name": a.driver_name,
                    "driver_info": a.driver_info,
                    "api_version": a.api_version_string(),
                    "suitable": a.missing.is_empty(),
                    "missing": a.missing,
                    "chosen": chosen.as_ref().ok() == Some(&a.index),
                })
            })
            .collect();
        println!("{}", serde_json::Value::Array(list));
    } else {
        for a in &adapters {
            let mark = if chosen.as_ref().ok() == Some(&a.index) {
                "*"
            } else {
                " "
            };
            let missing = if a.missing.is_empty() {
                String::new()
            } else {
                format!("  (unsuitable: missing {})", a.missing.join(", "))
            };
            println!(
                "{mark} {}: {} [{}] Vulkan {} — {} {}{missing}",
                a.index,
                a.name,
                a.device_type_name(),
                a.api_version_string(),
                a.driver_name,
                a.driver_info
            );
        }
    }
    chosen.map(|_| ()).map_err(Failure::from)
}
