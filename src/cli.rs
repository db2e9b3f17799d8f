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
    #[command(subcommand)]
    command: Command,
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
    /// The scenario keys with their units, meanings, ranges and defaults.
    Keys {
        /// As a Markdown table.
        #[arg(long)]
        markdown: bool,
    },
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

fn run(cli: Cli) -> Result<(), Error> {
    match cli.command {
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

/// Runs the CLI and maps errors to exit codes.
pub fn main() -> ExitCode {
    let cli = Cli::parse();
    match run(cli) {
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
