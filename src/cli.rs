//! Command-line interface (clap). Human output is a table; `--json` prints one JSON object.
//! Exit codes: 0 success, 2 bad input (one line on stderr naming the key, the value and
//! what is allowed), 3 a numerical failure.

use clap::{Args, Parser, Subcommand};
use serde::Serialize;
use std::process::ExitCode;
use tiedarch::analyses::modal::{self, Mode};
use tiedarch::analyses::prestressed::PrestressedBridge;
use tiedarch::analyses::static_live;
use tiedarch::error::Error;
use tiedarch::scenario::{Scenario, keys};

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
    Modal {
        #[command(flatten)]
        scenario: ScenarioArgs,
        /// Number of modes.
        #[arg(long, default_value_t = 12, value_parser = clap::value_parser!(u32).range(1..=200))]
        modes: u32,
    },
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
    Snapshot(SnapshotArgs),
    /// The scenario keys with their units, meanings, ranges and defaults.
    Keys {
        /// As a Markdown table.
        #[arg(long)]
        markdown: bool,
    },
}

#[cfg(feature = "gui")]
#[derive(Args)]
struct SnapshotArgs {
    /// Built-in scenario name (paper-300, beam) or path of a TOML file.
    #[arg(long, default_value = "paper-300")]
    scenario: String,
    /// Mass model: mfm, sa, nsa or nsa-c.
    #[arg(long, default_value = "nsa")]
    model: String,
    /// Speed parameter ϑ.
    #[arg(long, default_value_t = 1.52)]
    theta: f64,
    /// Stop at this time, s.
    #[arg(long, conflicts_with = "at_front")]
    at_time: Option<f64>,
    /// Stop when the strip's front reaches this X1, m (default: midspan).
    #[arg(long)]
    at_front: Option<f64>,
    /// Image width, px.
    #[arg(long, default_value_t = 1280)]
    width: u32,
    /// Image height, px.
    #[arg(long, default_value_t = 720)]
    height: u32,
    /// Displacement exaggeration.
    #[arg(long, default_value_t = 20.0)]
    exaggeration: f64,
    /// Output PNG.
    #[arg(long)]
    out: std::path::PathBuf,
}

#[cfg(feature = "gui")]
/// `Err` is bad input; `Ok(Err(..))` a rendering failure (exit code 4).
fn snapshot(args: SnapshotArgs) -> Result<Result<(), String>, Error> {
    use tiedarch::app::model_choice::MassModel;
    use tiedarch::app::snapshot::{self, SnapshotRequest};
    use tiedarch::app::solver::Until;
    let bad = |key: &str, value: String, allowed: &str| {
        Error::Input(tiedarch::error::InputError::invalid(
            key,
            value,
            allowed.to_string(),
        ))
    };
    let model = match args.model.to_ascii_lowercase().as_str() {
        "mfm" => MassModel::Mfm,
        "sa" => MassModel::Sa,
        "nsa" => MassModel::Nsa,
        "nsa-c" | "nsac" => MassModel::NsaC,
        _ => return Err(bad("--model", args.model, "one of mfm, sa, nsa, nsa-c")),
    };
    if !(args.theta.is_finite() && args.theta > 0.0 && args.theta <= 10.0) {
        return Err(bad(
            "--theta",
            args.theta.to_string(),
            "a number greater than 0 and at most 10",
        ));
    }
    if !(args.exaggeration.is_finite() && args.exaggeration >= 0.0) {
        return Err(bad(
            "--exaggeration",
            args.exaggeration.to_string(),
            "a number ≥ 0",
        ));
    }
    let scenario = Scenario::load(&args.scenario, &[])?;
    let until = match (args.at_time, args.at_front) {
        (Some(t), _) => Until::Time(t),
        (None, Some(x)) => Until::Front(x),
        (None, None) => Until::Front(0.5 * scenario.bridge.span),
    };
    let request = SnapshotRequest {
        scenario,
        model,
        theta: args.theta,
        until,
        width: args.width,
        height: args.height,
        exaggeration: args.exaggeration,
        quantity: tiedarch::render::geometry::Quantity::AxialForce,
        preset: tiedarch::render::camera::ViewPreset::Perspective,
    };
    let image = match snapshot::render(&request) {
        Ok(image) => image,
        Err(e) => return Ok(Err(e)),
    };
    if let Err(e) = image.save(&args.out) {
        return Err(bad(
            "--out",
            args.out.display().to_string(),
            &format!("a writable PNG path ({e})"),
        ));
    }
    println!("wrote {}", args.out.display());
    Ok(Ok(()))
}

#[derive(Serialize)]
struct ModalReport<'a> {
    scenario: &'a str,
    dofs: usize,
    modes: &'a [Mode],
}

fn load(args: &ScenarioArgs) -> Result<PrestressedBridge, Error> {
    let scenario = Scenario::load(&args.scenario, &args.sets)?;
    PrestressedBridge::new(&scenario)
}

fn print_json(value: &impl Serialize) {
    match serde_json::to_string_pretty(value) {
        Ok(s) => println!("{s}"),
        Err(e) => eprintln!("error: could not write JSON: {e}"),
    }
}

fn run(command: Command) -> Result<(), Error> {
    match command {
        #[cfg(feature = "gui")]
        Command::Gui { .. } | Command::Snapshot(_) => {}
        Command::Modal { scenario, modes } => {
            let bridge = load(&scenario)?;
            let found = modal::modes(&bridge, modes as usize)?;
            if scenario.json {
                print_json(&ModalReport {
                    scenario: &bridge.scenario.name,
                    dofs: bridge.model.n_equations,
                    modes: &found,
                });
            } else {
                println!(
                    "{}: {} equations, prestressed modes",
                    bridge.scenario.name, bridge.model.n_equations
                );
                println!("{:>4}  {:>10}  {:>9}  class", "mode", "f [Hz]", "T [s]");
                for m in &found {
                    println!(
                        "{:>4}  {:>10.4}  {:>9.4}  {}",
                        m.index,
                        m.frequency_hz,
                        m.period_s,
                        m.class.name()
                    );
                }
            }
        }
        Command::Static { scenario } => {
            let mut bridge = load(&scenario)?;
            let report = static_live::report(&mut bridge)?;
            if scenario.json {
                print_json(&report);
            } else {
                println!(
                    "{}: {} equations, dead-load zero configuration",
                    report.scenario, report.dofs
                );
                println!(
                    "post-tensioning Newton iterations {}, largest anchor |U3| {:.3e} m",
                    report.newton_iterations, report.max_anchor_residual_m
                );
                let m = bridge.model.hangers.len() / 2;
                println!(
                    "{:>7}  {:>8}  {:>14}  {:>14}",
                    "hanger", "X1 [m]", "N(-B/2) [kN]", "N(+B/2) [kN]"
                );
                for i in 0..m {
                    println!(
                        "{:>7}  {:>8.2}  {:>14.1}  {:>14.1}",
                        i + 1,
                        bridge.model.hangers[i].x1,
                        report.hanger_forces_n[i] / 1e3,
                        report.hanger_forces_n[m + i] / 1e3
                    );
                }
                println!(
                    "girder axial force at midspan (tie): {:.1} kN",
                    report.girder_axial_midspan_n / 1e3
                );
                println!(
                    "rib axial force at the crown:        {:.1} kN",
                    report.arch_axial_crown_n / 1e3
                );
                let l = &report.live;
                println!("live strip p over the whole span, quasi-static increment:");
                println!("  girder U3 at X1/L = 0.50: {:.4} m", l.girder_u3_050);
                println!("  girder U3 at X1/L = 0.75: {:.4} m", l.girder_u3_075);
                println!("  arch crown U3:            {:.4} m", l.arch_u3_crown_m);
                println!(
                    "  largest hanger ΔN:        {:.1} kN",
                    l.hanger_dn_max_n / 1e3
                );
                println!(
                    "  largest girder |ΔM2|:     {:.1} kN m",
                    l.girder_m2_max_nm / 1e3
                );
            }
        }
        Command::Keys { markdown } => {
            if markdown {
                print!("{}", keys::markdown_table());
            } else {
                for k in keys::KEYS {
                    println!(
                        "{:<32} {:<10} {} [{}; default {}]",
                        k.key,
                        k.unit,
                        k.meaning,
                        keys::allowed(k),
                        k.default
                    );
                }
            }
        }
    }
    Ok(())
}

/// `Err` is bad input; `Ok(Err(..))` a window failure (exit code 4).
#[cfg(feature = "gui")]
fn gui(scenario: &str) -> Result<Result<(), String>, Error> {
    let mut options = tiedarch::app::AppOptions::paper_300()?;
    options.scenario = Scenario::load(scenario, &[])?;
    Ok(tiedarch::app::run_native(options))
}

fn report(result: Result<(), Error>) -> ExitCode {
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(Error::Input(e)) => {
            eprintln!("error: {e}");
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

/// Runs the CLI and maps errors to exit codes (4: the window or the offscreen renderer
/// failed).
pub fn main() -> ExitCode {
    let cli = Cli::parse();
    match cli.command {
        #[cfg(feature = "gui")]
        None => report_gui(gui("paper-300")),
        #[cfg(not(feature = "gui"))]
        None => {
            eprintln!("error: give a subcommand (see --help); this build has no visualiser");
            ExitCode::from(2)
        }
        #[cfg(feature = "gui")]
        Some(Command::Gui { scenario }) => report_gui(gui(&scenario)),
        #[cfg(feature = "gui")]
        Some(Command::Snapshot(args)) => report_gui(snapshot(args)),
        Some(command) => report(run(command)),
    }
}
