//! `ashlight`: render the course's scenes and glTF 2.0 models with Vulkan.
//!
//! Exit codes: 0 success; 2 usage (clap); 3 `compare` over its threshold (or `test`
//! failures); 4 bad input or an unsupported required extension; 5 no suitable Vulkan
//! device; 1 anything else.

mod bench;
mod compare;
mod devices;
mod failure;
mod inspect;
mod parse;
mod render;
mod test;
#[cfg(feature = "window")]
mod view;
#[cfg(feature = "window")]
mod view_player;

use clap::{Parser, Subcommand};
use std::process::ExitCode;

/// A Vulkan renderer for the classic computer-graphics course: Phong and Cook-Torrance
/// lighting, shadow maps and planar shadows, glTF 2.0 scenes.
#[derive(Parser)]
#[command(name = "ashlight", version, about, propagate_version = true)]
struct Cli {
    /// More log output (-v info and error causes, -vv debug, -vvv trace).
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
    /// Render scenes (glTF files or built-ins) to PNG or EXR.
    Render(Box<render::RenderCommand>),
    /// Describe a glTF file without rendering it.
    Inspect(inspect::InspectArgs),
    /// List Vulkan devices: type, driver, API version, and which one ashlight would choose.
    Devices(devices::DevicesArgs),
    /// Measure per-pass GPU time, CPU time and memory against a trivial-pipeline floor.
    Bench(Box<bench::BenchArgs>),
    /// Compare two images with the FLIP metric.
    Compare(compare::CompareArgs),
    /// Run a render-test manifest: render each test, compare it with its golden by FLIP.
    Test(test::TestArgs),
    /// Show a scene in a window: orbit/pan/zoom with the mouse, L/M/S/W switch lighting
    /// model, Phong mode, shadows and wireframe (built with the `window` feature).
    #[cfg(feature = "window")]
    View(view::ViewArgs),
}

fn init_logging(verbose: u8, quiet: bool) {
    let level = match (quiet, verbose) {
        (true, _) => "error",
        (false, 0) => "warn",
        (false, 1) => "info",
        (false, 2) => "debug",
        _ => "trace",
    };
    // naga logs every expression it resolves at debug level: thousands of lines per shader
    // that bury ashlight's own; RUST_LOG=naga=debug still shows them.
    let filter = tracing_subscriber::EnvFilter::try_from_default_env()
        .unwrap_or_else(|_| tracing_subscriber::EnvFilter::new(format!("{level},naga=warn")));
    let _ = tracing_subscriber::fmt()
        .with_env_filter(filter)
        .with_writer(std::io::stderr)
        .with_ansi(colour_on_stderr())
        .try_init();
}

/// A panic while a scene imports comes back as the file's error (exit 4, one line): the
/// default hook's report (and backtrace) is left out then; any other panic is reported as
/// before.
fn quiet_import_panics() {
    let default = std::panic::take_hook();
    std::panic::set_hook(Box::new(move |info| {
        if !ashlight::scene::importing() {
            default(info);
        }
    }));
}

/// Whether log lines may carry colour escapes: only on a terminal, and never with a
/// non-empty `NO_COLOR` (<https://no-color.org>).
fn colour_on_stderr() -> bool {
    std::io::IsTerminal::is_terminal(&std::io::stderr())
        && std::env::var_os("NO_COLOR").is_none_or(|v| v.is_empty())
}

fn main() -> ExitCode {
    let started = std::time::Instant::now();
    let cli = Cli::parse();
    init_logging(cli.verbose, cli.quiet);
    quiet_import_panics();
    let result = match cli.command {
        Command::Render(args) => render::run(&args, cli.quiet),
        Command::Inspect(args) => inspect::run(&args),
        Command::Devices(args) => devices::run(&args),
        Command::Compare(args) => compare::run(&args),
        Command::Bench(args) => bench::run(&args, started),
        Command::Test(args) => test::run(&args),
        #[cfg(feature = "window")]
        Command::View(args) => view::run(&args),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(failure) => {
            eprintln!("ashlight: error: {}", failure.message);
            if cli.verbose > 0 {
                for cause in &failure.causes {
                    eprintln!("  caused by: {cause}");
                }
            }
            ExitCode::from(failure.code)
        }
    }
}
