//! [`DriverRecord`]: the Vulkan device and driver goldens were rendered with, kept in
//! `DRIVER.txt` beside them, so a run on another driver says why its images may differ.

use super::SuiteError;
use ashlight::device::AdapterInfo;
use std::path::Path;

/// The file in the goldens folder that records the driver.
pub const DRIVER_FILE: &str = "DRIVER.txt";

/// A device and driver, as Vulkan names them.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct DriverRecord {
    /// `deviceName`, e.g. `llvmpipe (LLVM 15.0.6, 256 bits)`.
    pub device: String,
    /// `driverName`, e.g. `llvmpipe`.
    pub driver: String,
    /// `driverInfo`, e.g. `Mesa 22.3.6 (LLVM 15.0.6)`.
    pub info: String,
}

impl DriverRecord {
    /// The record of an adapter.
    pub fn of(adapter: &AdapterInfo) -> Self {
        Self {
            device: adapter.name.clone(),
            driver: adapter.driver_name.clone(),
            info: adapter.driver_info.clone(),
        }
    }

    /// The file's text: a comment line and `device:`, `driver:`, `info:` lines.
    pub fn to_text(&self) -> String {
        format!(
            "# The Vulkan device and driver the goldens in this folder were rendered with.\n\
             device: {}\ndriver: {}\ninfo: {}\n",
            self.device, self.driver, self.info
        )
    }

    /// Parses [`DriverRecord::to_text`]'s format; `None` when a line is missing.
    pub fn parse(text: &str) -> Option<Self> {
        let field = |key: &str| {
            text.lines()
                .find_map(|l| l.strip_prefix(key).map(|v| v.trim().to_owned()))
        };
        Some(Self {
            device: field("device:")?,
            driver: field("driver:")?,
            info: field("info:")?,
        })
    }

    /// Reads `DRIVER.txt` in `dir`; `Ok(None)` when there is none (or it is unreadable as a
    /// record).
    pub fn read(dir: &Path) -> Result<Option<Self>, SuiteError> {
        let path = dir.join(DRIVER_FILE);
        match std::fs::read_to_string(&path) {
            Ok(text) => Ok(Self::parse(&text)),
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => Ok(None),
            Err(e) => Err(SuiteError::Io { path, source: e }),
        }
    }

    /// Writes `DRIVER.txt` in `dir`.
    pub fn write(&self, dir: &Path) -> Result<(), SuiteError> {
        let path = dir.join(DRIVER_FILE);
        ashlight::write_atomically(&path, |f| {
            std::io::Write::write_all(f, self.to_text().as_bytes())
        })?;
        Ok(())
    }
}

impl std::fmt::Display for DriverRecord {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{} — {} {}", self.device, self.driver, self.info)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_record_round_trips_through_its_text() {
        let r = DriverRecord {
            device: "llvmpipe (LLVM 15.0.6, 256 bits)".into(),
            driver: "llvmpipe".into(),
            info: "Mesa 22.3.6 (LLVM 15.0.6)".into(),
        };
        assert_eq!(DriverRecord::parse(&r.to_text()), Some(r));
        assert_eq!(DriverRecord::parse("device: x\n"), None);
    }
}
