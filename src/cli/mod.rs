//! Command-line interface (clap). Human output is a table; `--json` prints one JSON object.
//! Exit codes: 0 success, 2 bad input (one line on stderr naming the key, the value and
//! what is allowed), 3 a numerical failure.
//!
//! One file per group of subcommands; each subcommand is one function taking its parsed
//! arguments: [`inspect`] (modal, static, keys), [`passage`] (run), [`sweep`],
//! [`envelope`], [`paper`], [`shards`] (the sharding flags and merge), `gui` (the
//! visualiser and snapshot). [`choices`] holds the parsers of the flags' values.

mod choices;
mod envelope;
#[cfg(feature = "gui")]
mod gui;
mod inspect;
mod paper;
mod passage;
mod shards;
mod sweep;

use clap::{Args, Parser, Subcommand};
use serde::Serialize;
use shards::ShardSet;
use std::process::ExitCode;
use tiedarch::bridge::prestressed::PrestressedBridge;
use tiedarch::error::{Error, InputError};
use tiedarch::scenario::Scenario;

/// Writes a line to stdout, ignoring a closed pipe (`tiedarch modal | head` must not panic).
macro_rules! out {
    ($($arg:tt)*) => {{
        use std::io::Write as _;
        let _ = writeln!(std::io::stdout(), $($arg)*);
    }};
}
pub(crate) use out;

/// Writes to stdout without a newline, ignoring a closed pipe.
macro_rules! out_raw {
    ($($arg:tt)*) => {{
        use std::io::Write as _;
        let _ = write!(std::io::stdout(), $($arg)*);
    }};
}
pub(crate) use out_raw;

#[derive(Parser)]
#[command(
    name = "tiedarch",
    version,
    about = "Tied-arch railway bridges under moving loads: modes, dead-load state, DAFs"
)]
struct Cli {
    /// With no subcommand the visualiser opens (when built with the `gui` feature).
    #[command(subcommand)]
    command: Option<Command>,
}

#[derive(Args, Clone)]
struct ScenarioArgs {
    /// Built-in scenario name (paper-300, beam) or path of a TOML file.
    #[arg(long, default_value = "paper-300")]
    scenario: String,
    /// Override any scenario key, e.g. --set bridge.eps_f=0.15 (repeatable).
    #[arg(long = "set", value_name = "KEY=VALUE")]
    sets: Vec<String>,
    /// Print one JSON object instead of a table.
    #[arg(long)]
    json: bool,
}

#[derive(Subcommand)]
enum Command {
    /// Prestressed modal analysis: the lowest modes about the dead-load state.
    Modal(inspect::ModalArgs),
    /// The dead-load zero configuration and the quasi-static live increment of the strip.
    Static {
        #[command(flatten)]
        scenario: ScenarioArgs,
    },
    /// Open the interactive visualiser (the default with no subcommand).
    #[cfg(feature = "gui")]
    Gui {
        /// Built-in scenario name (paper-300, beam) or path of a TOML file.
        #[arg(long, default_value = "paper-300")]
        scenario: String,
    },
    /// Render the 3D view offscreen (same wgpu pipeline, no window) to a PNG.
    #[cfg(feature = "gui")]
    Snapshot(gui::SnapshotArgs),
    /// One passage of the strip: generalized-α with Newton, the DAFs and the spectrum.
    Run(passage::RunArgs),
    /// Many passages in parallel: every combination of models, speeds, strip lengths and
    /// `--set key=v1,v2` values; one row per case.
    Sweep(sweep::SweepArgs),
    /// Reproduce the paper: every study on paper-300, its figures (PNG, SVG, CSV) and
    /// REPORT.md beside the paper's printed numbers; results cached in OUT/cache.
    Paper(paper::PaperArgs),
    /// Trains over a speed range (EN 1991-2, 6.4.6): every train at every speed in
    /// parallel, the envelope, the deck-acceleration check and the code's Φ beside the DAFs.
    Envelope(envelope::EnvelopeArgs),
    /// Merge the shard files of a sharded sweep, envelope or paper run into the outputs its
    /// command line names, exactly as the unsharded run writes them; refuses a set with a
    /// shard missing or twice, or made from another case list or program version.
    Merge {
        /// Shard files, or folders of them.
        #[arg(required = true, value_name = "SHARD.json|DIR")]
        files: Vec<std::path::PathBuf>,
    },
    /// The scenario keys with their units, meanings, ranges and defaults.
    Keys {
        /// As a Markdown table.
        #[arg(long)]
        markdown: bool,
    },
}

fn load(args: &ScenarioArgs) -> Result<PrestressedBridge, Error> {
    let scenario = Scenario::load(&args.scenario, &args.sets)?;
    PrestressedBridge::new(&scenario)
}

fn print_json(value: &impl Serialize) {
    match serde_json::to_string_pretty(value) {
        Ok(s) => out!("{s}"),
        Err(e) => eprintln!("error: could not write JSON: {e}"),
    }
}

/// Writes `text` to the file given to `flag`, an unwritable path being bad input.
fn write_output(flag: &str, path: &std::path::Path, text: impl AsRef<[u8]>) -> Result<(), Error> {
    tiedarch::atomic_file::write_atomically(path, text).map_err(|e| {
        InputError::invalid(flag, path.display(), format!("a writable path ({e})")).into()
    })
}

/// Runs a command; `merged` is a checked set of shard files whose rows a sweep, envelope or
/// paper command takes instead of computing them (`tiedarch merge`).
fn run(command: Command, merged: Option<ShardSet>) -> Result<(), Error> {
    match command {
        #[cfg(feature = "gui")]
        Command::Gui { .. } | Command::Snapshot(_) => Ok(()),
        Command::Modal(args) => inspect::modal(&args),
        Command::Static { scenario } => inspect::static_state(&scenario),
        Command::Run(args) => passage::run(args),
        Command::Sweep(args) => sweep::run(args, merged),
        Command::Paper(args) => paper::run(args, merged),
        Command::Envelope(args) => envelope::run(args, merged),
        Command::Merge { files } => shards::merge(&files),
        Command::Keys { markdown } => {
            inspect::keys(markdown);
            Ok(())
        }
    }
}

/// The flags that stand for the core's input fields: an input error naming one names
/// the flag instead.
const FLAGS: [(&str, &str); 5] = [
    ("theta", "--theta"),
    ("lp_ratio", "--lp-ratio"),
    ("trains", "--trains"),
    ("speeds_mps", "--kmh"),
    ("line_speed_mps", "--line-speed"),
];

/// `e` with the core's field names of [`FLAGS`] as the flags the user gave.
fn with_flags(e: InputError) -> InputError {
    match e {
        InputError::InvalidValue {
            key,
            value,
            allowed,
        } => {
            let flag = FLAGS.iter().find(|(field, _)| *field == key);
            let key = flag.map_or(key, |(_, flag)| flag.to_string());
            InputError::InvalidValue {
                key,
                value,
                allowed,
            }
        }
        e => e,
    }
}

fn report(result: Result<(), Error>) -> ExitCode {
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(Error::Input(e)) => {
            eprintln!("error: {}", with_flags(e));
            ExitCode::from(2)
        }
        Err(Error::Solver(e)) => {
            eprintln!("error: {e}");
            ExitCode::from(3)
        }
    }
}

/// Reports the visualiser's commands: input errors as usual, display failures with 4.
#[cfg(feature = "gui")]
fn report_gui(result: Result<Result<(), String>, Error>) -> ExitCode {
    match result {
        Ok(Err(e)) => {
            eprintln!("error: {e}");
            ExitCode::from(4)
        }
        Ok(Ok(())) => ExitCode::SUCCESS,
        Err(e) => report(Err(e)),
    }
}

/// Parses the command line; a value outside a flag's choices is reported on one line like
/// every other bad input ([`choices::invalid_choice`]), the rest as clap reports them.
fn parse() -> Cli {
    Cli::try_parse().unwrap_or_else(|e| match choices::invalid_choice(&e) {
        Some(input) => {
            eprintln!("error: {input}");
            std::process::exit(2)
        }
        None => e.exit(),
    })
}

/// Runs the CLI and maps errors to exit codes (4: the window or the offscreen renderer
/// failed).
pub fn main() -> ExitCode {
    match parse().command {
        #[cfg(feature = "gui")]
        None => report_gui(gui::gui("paper-300")),
        #[cfg(not(feature = "gui"))]
        None => {
            eprintln!("error: give a subcommand (see --help); this build has no visualiser");
            ExitCode::from(2)
        }
        #[cfg(feature = "gui")]
        Some(Command::Gui { scenario }) => report_gui(gui::gui(&scenario)),
        #[cfg(feature = "gui")]
        Some(Command::Snapshot(args)) => report_gui(gui::snapshot(args)),
        Some(command) => report(run(command, None)),
    }
}
