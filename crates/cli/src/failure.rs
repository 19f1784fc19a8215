//! [`Failure`]: a failed command as one readable line and an exit code.

/// Exit code of a usage error (clap uses it too).
pub const USAGE: u8 = 2;
/// Exit code of a comparison over its threshold.
pub const OVER_THRESHOLD: u8 = 3;
/// Exit code of bad input (an unreadable or invalid file, an unsupported required extension).
pub const BAD_INPUT: u8 = 4;
/// Exit code when no suitable Vulkan device exists.
pub const NO_DEVICE: u8 = 5;
/// Exit code of anything else.
pub const OTHER: u8 = 1;

/// A failed command.
#[derive(Debug)]
pub struct Failure {
    /// The exit code.
    pub code: u8,
    /// One line.
    pub message: String,
    /// The chain of causes, for `-v`.
    pub causes: Vec<String>,
}

impl Failure {
    /// A failure with a message and no causes.
    pub fn new(code: u8, message: impl Into<String>) -> Self {
        Self {
            code,
            message: message.into(),
            causes: Vec::new(),
        }
    }
}

fn causes(e: &dyn std::error::Error) -> Vec<String> {
    let mut out = Vec::new();
    let mut cause = e.source();
    while let Some(c) = cause {
        out.push(c.to_string());
        cause = c.source();
    }
    out
}

impl From<ashlight::Error> for Failure {
    fn from(e: ashlight::Error) -> Self {
        let code = if e.is_no_device() {
            NO_DEVICE
        } else if e.is_bad_input() {
            BAD_INPUT
        } else if matches!(
            e,
            ashlight::Error::InvalidOption(_)
                | ashlight::Error::UnknownBuiltin { .. }
                | ashlight::Error::UnknownAnimation { .. }
        ) {
            USAGE
        } else {
            OTHER
        };
        Failure {
            code,
            message: e.to_string(),
            causes: causes(&e),
        }
    }
}

impl From<ashlight_device::DeviceError> for Failure {
    fn from(e: ashlight_device::DeviceError) -> Self {
        ashlight::Error::from(e).into()
    }
}
