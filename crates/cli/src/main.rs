//! `ashlight`: the command-line front end.
//!
//! Exit codes: 0 success, 2 usage (clap), 5 no suitable Vulkan device, 1 anything else.

mod devices;

use clap::{Parser, Subcommand};
use std::process::ExitCode;

/// A Vulkan renderer for the classic computer-graphics course.
#[derive(Parser)]
#[command(name = "ashlight", version, about)]
struct Cli {
    /// More log output (repeat for more).
    #[arg(short, long, action = clap::ArgAction::Count, global = true)]
    verbose: u8,
    /// Only errors.
    #[arg(short, long, global = true)]
    quiet: bool,
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// List Vulkan devices: type, driver, API version, and which one ashlight would choose.
    Devices(devices::DevicesArgs),
}

fn init_logging(verbose: u8, quiet: bool) {
    let level = match (quiet, verbose) {
        (true, _) => "error",
        (false, 0) => "warn",
        (false, 1) => "info",
        (false, 2) => "debug",
        _ => "trace",
    };
    let filter = tracing_subscriber::EnvFilter::try_from_default_env()
        .unwrap_or_else(|_| tracing_subscriber::EnvFilter::new(level));
    let _ = tracing_subscriber::fmt()
        .with_env_filter(filter)
        .with_writer(std::io::stderr)
        .try_init();
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    init_logging(cli.verbose, cli.quiet);
    let result = match cli.command {
        Command::Devices(args) => devices::run(&args),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(failure) => {
            eprintln!("ashlight: {}", failure.message);
            ExitCode::from(failure.code)
        }
    }
}

/// A failed command: the one line to print and the exit code.
pub struct Failure {
    /// Exit code (see the crate docs).
    pub code: u8,
    /// One readable line.
    pub message: String,
}

impl From<ashlight_device::DeviceError> for Failure {
    fn from(e: ashlight_device::DeviceError) -> Self {
        use ashlight_device::DeviceError as E;
        let code = match e {
            E::NoVulkanDriver { .. }
            | E::NoMatchingDevice { .. }
            | E::UnsuitableDevice { .. }
            | E::NoGraphicsComputeQueue { .. }
            | E::ValidationLayerMissing => 5,
            _ => 1,
        };
        Failure {
            code,
            message: e.to_string(),
        }
    }
}
