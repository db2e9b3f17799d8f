//! Command-line interface (clap). Human output is a table; `--json` prints one JSON object.
//! Exit codes: 0 success, 2 bad input (one line on stderr naming the key, the value and
//! what is allowed), 3 a numerical failure.

use clap::{Args, Parser, Subcommand};
use serde::Serialize;
use std::process::ExitCode;
use tiedarch::analyses::envelope;
use tiedarch::analyses::modal::{self, Mode};
use tiedarch::analyses::static_live;
use tiedarch::analyses::sweep::{self, Case, Row, Speed, Variant};
use tiedarch::atomic_file::write_atomically;
use tiedarch::bridge::prestressed::PrestressedBridge;
use tiedarch::error::{Error, InputError};
use tiedarch::loads::axle_train::AxleTrain;
use tiedarch::loads::moving_strip::MassModel;
use tiedarch::loads::trains::Train;
use tiedarch::scenario::{Scenario, keys};
use tiedarch::shard::{self, Shard, ShardFile};
use tiedarch::solvers::transient::Integration;

/// Writes a line to stdout, ignoring a closed pipe (`tiedarch modal | head` must not panic).
macro_rules! out {
    ($($arg:tt)*) => {{
        use std::io::Write as _;
        let _ = writeln!(std::io::stdout(), $($arg)*);
    }};
}

/// Writes to stdout without a newline, ignoring a closed pipe.
macro_rules! out_raw {
    ($($arg:tt)*) => {{
        use std::io::Write as _;
        let _ = write!(std::io::stdout(), $($arg)*);
    }};
}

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

#[derive(Args, Clone)]
#[group(required = true, multiple = false)]
struct SpeedArgs {
    /// Normalised speed ϑ (paper eq. 13; tied-arch scenarios).
    #[arg(long)]
    theta: Option<f64>,
    /// Speed in m/s.
    #[arg(long)]
    speed: Option<f64>,
    /// Speed in km/h.
    #[arg(long)]
    kmh: Option<f64>,
    /// α = c / (2 f1 L), f1 the first vertical frequency.
    #[arg(long)]
    alpha: Option<f64>,
}

impl SpeedArgs {
    fn speed(&self) -> Speed {
        match (self.theta, self.speed, self.kmh, self.alpha) {
            (Some(t), ..) => Speed::Theta(t),
            (_, Some(v), ..) => Speed::MetresPerSecond(v),
            (_, _, Some(k), _) => Speed::Kmh(k),
            (.., Some(a)) => Speed::Alpha(a),
            _ => Speed::Alpha(0.0),
        }
    }
}

/// How a sweep, envelope or paper run takes part in a study split over machines.
#[derive(Args, Clone)]
struct ShardArgs {
    /// Run one shard of the case list, I of N (1 ≤ I ≤ N): whole bridge variants (for
    /// envelope: whole trains) to each shard, its rows into a shard file for `tiedarch
    /// merge`. `env`, or no flag, takes it from a Slurm job array (SLURM_ARRAY_TASK_ID,
    /// SLURM_ARRAY_TASK_COUNT, SLURM_ARRAY_TASK_MIN) or a Kubernetes Indexed Job
    /// (JOB_COMPLETION_INDEX with the count in TIEDARCH_SHARDS) where one is set.
    #[arg(long, value_name = "I/N|env")]
    shard: Option<String>,
    /// Folder of the shard files (default: shards; for paper: OUT/shards).
    #[arg(long, value_name = "DIR")]
    shard_dir: Option<std::path::PathBuf>,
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
    /// One passage of the strip: generalized-α with Newton, the DAFs and the spectrum.
    Run {
        #[command(flatten)]
        scenario: ScenarioArgs,
        #[command(flatten)]
        speed: SpeedArgs,
        /// Moving-load model: mfm, sa, nsa (the paper's) or nsa-c (consistent moving mass).
        #[arg(long, default_value = "nsa")]
        model: String,
        /// Strip length over span L_p/L (default: the scenario's load.lp_ratio).
        #[arg(long)]
        lp_ratio: Option<f64>,
        /// Time integration: reduced (the prestressed modes the track line reaches, with
        /// the static correction; tangent frozen at the prestressed state), linearised (the
        /// whole model, the same tangent) or nonlinear (the whole model, Newton on the full
        /// tangent).
        #[arg(long, value_enum, default_value_t = Integration::Reduced)]
        integration: Integration,
        /// Write the time histories to this CSV file.
        #[arg(long, value_name = "FILE.csv")]
        history: Option<std::path::PathBuf>,
        /// A train of axles in place of the strip: a TOML file of `[[axle]]` tables with
        /// `position` (m behind the front), `load` (N) and optional `mass` (kg).
        #[arg(long, value_name = "FILE.toml")]
        axles: Option<std::path::PathBuf>,
        /// Write the DAF of every girder and rib element and every hanger to this CSV file.
        #[arg(long, value_name = "FILE.csv")]
        distributions: Option<std::path::PathBuf>,
    },
    /// Many passages in parallel: every combination of models, speeds, strip lengths and
    /// `--set key=v1,v2` values; one row per case.
    Sweep {
        #[command(flatten)]
        cases: SweepFlags,
        /// Write the rows to this CSV file.
        #[arg(long, value_name = "FILE.csv")]
        csv: Option<std::path::PathBuf>,
        /// Print the rows as a JSON array.
        #[arg(long)]
        json: bool,
        /// A study file (TOML: scenario, models, speeds, strip lengths and the `[set]` axes)
        /// in place of the case flags.
        #[arg(long, value_name = "FILE.toml", conflicts_with_all = ["scenario", "models", "theta", "speed", "kmh", "lp_ratio", "sets", "integration"])]
        study: Option<std::path::PathBuf>,
        /// Write 0 for every passage's wall time (wall_s), the one output that differs
        /// between two runs of the same cases, so outputs compare byte for byte.
        #[arg(long)]
        no_wall_time: bool,
        #[command(flatten)]
        shard: ShardArgs,
    },
    /// Reproduce the paper: every study on paper-300, its figures (PNG, SVG, CSV) and
    /// REPORT.md beside the paper's printed numbers; results cached in OUT/cache.
    Paper {
        /// Output folder.
        #[arg(long)]
        out: std::path::PathBuf,
        /// Coarse grids and mesh (CI, under a minute).
        #[arg(long)]
        quick: bool,
        /// Integration of the parameter studies (Figs. 10-14).
        #[arg(long, value_enum, default_value_t = Integration::Reduced)]
        solver: Integration,
        /// Integration of Figs. 5-9.
        #[arg(long, value_enum, default_value_t = Integration::Reduced)]
        solver_fig5: Integration,
        /// Run nothing: draw from the cache only.
        #[arg(long)]
        cache_only: bool,
        #[command(flatten)]
        shard: ShardArgs,
    },
    /// Trains over a speed range (EN 1991-2, 6.4.6): every train at every speed in
    /// parallel, the envelope, the deck-acceleration check and the code's Φ beside the DAFs.
    Envelope {
        #[command(flatten)]
        scenario: ScenarioArgs,
        /// hslm-a (A1 … A10), hslm-a1 … hslm-a10, lm71, or a TOML file of [[axle]]
        /// tables; a comma list.
        #[arg(long, default_value = "hslm-a")]
        trains: String,
        /// Speeds in km/h, A:B:STEP or a list (default: 144 km/h to 1.2 × the line speed
        /// every 5 km/h).
        #[arg(long)]
        kmh: Option<String>,
        /// Line speed in km/h (default: the highest speed / 1.2).
        #[arg(long)]
        line_speed: Option<f64>,
        /// Moving-load model: mfm (the code's forces), sa, nsa or nsa-c.
        #[arg(long, default_value = "mfm")]
        model: String,
        /// Time integration of the (linearised) passages: reduced or linearised.
        #[arg(long, value_enum, default_value_t = Integration::Reduced)]
        integration: Integration,
        /// Write every point to this CSV file.
        #[arg(long, value_name = "FILE.csv")]
        csv: Option<std::path::PathBuf>,
        /// Draw the envelope (accelerations, girder DAF, Φ2, resonance speeds) to this SVG.
        #[arg(long, value_name = "FILE.svg")]
        svg: Option<std::path::PathBuf>,
        /// Write 0 for every passage's wall time (wall_s), so outputs compare byte for byte.
        #[arg(long)]
        no_wall_time: bool,
        #[command(flatten)]
        shard: ShardArgs,
    },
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
    #[arg(long, default_value_t = 0.38)]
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
    /// Time integration: reduced, linearised or nonlinear (as for `run`).
    #[arg(long, value_enum, default_value_t = Integration::Reduced)]
    integration: Integration,
    /// The moving load: strip (the scenario's), lm71 or hslm-a1 … hslm-a10.
    #[arg(long, default_value = "strip")]
    load: String,
    /// Instead of writing a PNG, build and render the view this many times and report
    /// the frame times of the 3D view alone.
    #[arg(long, required_unless_present = "out")]
    bench: Option<usize>,
    /// With --bench: the most MSAA samples per pixel (1: none; the view uses 4 where the
    /// device has them).
    #[arg(long, default_value_t = 4, requires = "bench")]
    msaa: u32,
    /// Output PNG.
    #[arg(long)]
    out: Option<std::path::PathBuf>,
}

#[cfg(feature = "gui")]
/// `Err` is bad input; `Ok(Err(..))` a rendering failure (exit code 4).
fn snapshot(args: SnapshotArgs) -> Result<Result<(), String>, Error> {
    use tiedarch::app::snapshot::{self, SnapshotRequest};
    use tiedarch::app::solver::Until;
    let bad = |key: &str, value: String, allowed: &str| {
        Error::Input(tiedarch::error::InputError::invalid(
            key,
            value,
            allowed.to_string(),
        ))
    };
    let model = parse_model("--model", &args.model)?;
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
    let load = {
        use tiedarch::app::load_choice::LoadChoice;
        let lower = args.load.to_ascii_lowercase();
        let hslm = lower
            .strip_prefix("hslm-a")
            .and_then(|n| n.parse::<u8>().ok())
            .filter(|i| (1..=10).contains(i));
        match (lower.as_str(), hslm) {
            ("strip", _) => LoadChoice::Strip,
            ("lm71", _) => LoadChoice::Lm71,
            (_, Some(i)) => LoadChoice::HslmA(i),
            _ => {
                return Err(bad(
                    "--load",
                    args.load.clone(),
                    "strip, lm71 or hslm-a1 … hslm-a10",
                ));
            }
        }
    };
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
        load,
        until,
        width: args.width,
        height: args.height,
        exaggeration: args.exaggeration,
        integration: args.integration,
        quantity: tiedarch::render::geometry::Quantity::AxialForce,
        preset: tiedarch::render::camera::ViewPreset::Perspective,
    };
    if let Some(frames) = args.bench {
        let t = match snapshot::bench(&request, frames, args.msaa) {
            Ok(t) => t,
            Err(e) => return Ok(Err(e)),
        };
        println!(
            "3D view at {}×{} ({} MSAA samples), {} triangles, {} frames: build {:.2} ms mean, {:.2} ms max; render {:.2} ms mean, {:.2} ms max; together {:.2} ms mean",
            request.width,
            request.height,
            t.samples,
            t.triangles,
            t.frames,
            t.build_ms.0,
            t.build_ms.1,
            t.render_ms.0,
            t.render_ms.1,
            t.build_ms.0 + t.render_ms.0
        );
        return Ok(Ok(()));
    }
    let Some(out) = args.out else {
        return Err(bad("--out", String::new(), "a PNG path (or --bench N)"));
    };
    let image = match snapshot::render(&request) {
        Ok(image) => image,
        Err(e) => return Ok(Err(e)),
    };
    let mut png = std::io::Cursor::new(Vec::new());
    let written = image
        .write_to(&mut png, image::ImageFormat::Png)
        .map_err(|e| e.to_string())
        .and_then(|()| write_atomically(&out, png.get_ref()).map_err(|e| e.to_string()));
    if let Err(e) = written {
        return Err(bad(
            "--out",
            out.display().to_string(),
            &format!("a writable PNG path ({e})"),
        ));
    }
    println!("wrote {}", out.display());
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
        Ok(s) => out!("{s}"),
        Err(e) => eprintln!("error: could not write JSON: {e}"),
    }
}

/// Runs a command; `merged` is a checked set of shard files whose rows a sweep, envelope or
/// paper command takes instead of computing them (`tiedarch merge`).
fn run(command: Command, mut merged: Option<ShardSet>) -> Result<(), Error> {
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
                out!(
                    "{}: {} equations, prestressed modes",
                    bridge.scenario.name,
                    bridge.model.n_equations
                );
                out!("{:>4}  {:>10}  {:>9}  class", "mode", "f [Hz]", "T [s]");
                for m in &found {
                    out!(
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
                out!(
                    "{}: {} equations, dead-load zero configuration",
                    report.scenario,
                    report.dofs
                );
                out!(
                    "post-tensioning Newton iterations {}, largest anchor |U3| {:.3e} m",
                    report.newton_iterations,
                    report.max_anchor_residual_m
                );
                let m = bridge.model.hangers.len() / 2;
                out!(
                    "{:>7}  {:>8}  {:>14}  {:>14}",
                    "hanger",
                    "X1 [m]",
                    "N(-B/2) [kN]",
                    "N(+B/2) [kN]"
                );
                for i in 0..m {
                    out!(
                        "{:>7}  {:>8.2}  {:>14.1}  {:>14.1}",
                        i + 1,
                        bridge.model.hangers[i].x1,
                        report.hanger_forces_n[i] / 1e3,
                        report.hanger_forces_n[m + i] / 1e3
                    );
                }
                out!(
                    "girder axial force at midspan (tie): {:.1} kN",
                    report.girder_axial_midspan_n / 1e3
                );
                out!(
                    "rib axial force at the crown:        {:.1} kN",
                    report.arch_axial_crown_n / 1e3
                );
                let l = &report.live;
                out!("live strip p over the whole span, quasi-static increment:");
                out!("  girder U3 at X1/L = 0.50: {:.4} m", l.girder_u3_050);
                out!("  girder U3 at X1/L = 0.75: {:.4} m", l.girder_u3_075);
                out!("  arch crown U3:            {:.4} m", l.arch_u3_crown_m);
                out!(
                    "  largest hanger ΔN:        {:.1} kN",
                    l.hanger_dn_max_n / 1e3
                );
                out!(
                    "  largest girder |ΔM2|:     {:.1} kN m",
                    l.girder_m2_max_nm / 1e3
                );
            }
        }
        Command::Run {
            scenario,
            speed,
            model,
            lp_ratio,
            integration,
            history,
            axles,
            distributions,
        } => {
            let model = parse_model("--model", &model)?;
            let variant = Variant::new(&scenario.scenario, &scenario.sets)?;
            let case = Case {
                model,
                speed: speed.speed(),
                lp_ratio,
                integration,
            };
            let layout = match &axles {
                Some(path) => {
                    let text = std::fs::read_to_string(path).map_err(|e| {
                        InputError::invalid(
                            "--axles",
                            path.display(),
                            format!("a readable TOML file ({e})"),
                        )
                    })?;
                    Some(AxleTrain::parse_layout(&path.display().to_string(), &text)?)
                }
                None => None,
            };
            let (row, result) =
                sweep::run_case_with(&variant, &case, layout.as_deref(), &|| false)?;
            if let Some(path) = history {
                write_history(&path, &result.history, &result.reference)?;
            }
            if let (Some(path), Some(d)) = (distributions, &result.distributions) {
                write_distributions(&path, &variant, d)?;
            }
            if scenario.json {
                print_json(&row);
            } else {
                print_rows(std::slice::from_ref(&row));
            }
            if let Some(e) = result.diverged {
                return Err(e.into());
            }
        }
        Command::Sweep {
            cases,
            csv,
            json,
            study,
            no_wall_time,
            shard,
        } => {
            let SweepFlags {
                scenario,
                models,
                theta,
                speed,
                kmh,
                lp_ratio,
                sets,
                integration,
            } = match study {
                Some(path) => SweepFlags::of_study(&path)?,
                None => cases,
            };
            let models = models
                .split(',')
                .map(|m| parse_model("--models", m))
                .collect::<Result<Vec<_>, _>>()?;
            let speeds: Vec<Speed> = match (theta, speed, kmh) {
                (Some(t), None, None) => parse_range("--theta", &t)?
                    .into_iter()
                    .map(Speed::Theta)
                    .collect(),
                (None, Some(v), None) => parse_range("--speed", &v)?
                    .into_iter()
                    .map(Speed::MetresPerSecond)
                    .collect(),
                (None, None, Some(k)) => parse_range("--kmh", &k)?
                    .into_iter()
                    .map(Speed::Kmh)
                    .collect(),
                _ => {
                    return Err(InputError::invalid(
                        "--theta/--speed/--kmh",
                        "none or several",
                        "exactly one of them",
                    )
                    .into());
                }
            };
            let lps: Vec<Option<f64>> = match lp_ratio {
                Some(l) => parse_list("--lp-ratio", &l)?
                    .into_iter()
                    .map(Some)
                    .collect(),
                None => vec![None],
            };
            let part = part(&shard, merged.take(), "shards".into())?;
            let (combos, cases) =
                sweep_cases(&sets, &models, &speeds, &lps, integration, shards_of(&part))?;
            let hash = sweep_hash(&scenario, &combos, &cases, no_wall_time)?;
            let rows = match part {
                Part::Whole => {
                    let all: Vec<usize> = (0..cases.len()).collect();
                    sweep_rows(&scenario, &combos, &cases, &all, no_wall_time)?
                }
                Part::Merge(set) => ShardFile::rows_of::<Row>(&set, &hash)?,
                Part::Shard(s, dir) => {
                    // A case's group is its variant: its dead state and modes on one shard.
                    let groups: Vec<usize> = cases.iter().map(|(v, _)| *v).collect();
                    let mine = s.cases(&groups);
                    let rows = sweep_rows(&scenario, &combos, &cases, &mine, no_wall_time)?;
                    let mut variants: Vec<usize> = mine.iter().map(|&c| groups[c]).collect();
                    variants.dedup();
                    let what = format!("{} of {} bridge variants", variants.len(), combos.len());
                    let total = cases.len();
                    let file = ShardFile::new("sweep", &hash, s, total, mine, &rows)?;
                    return write_shard(file, &dir, &what);
                }
            };
            if let Some(path) = csv {
                let mut text = String::from(sweep::CSV_HEADER);
                text.push('\n');
                for r in &rows {
                    text.push_str(&sweep::csv_line(r));
                    text.push('\n');
                }
                write_atomically(&path, text).map_err(|e| {
                    InputError::invalid("--csv", path.display(), format!("a writable path ({e})"))
                })?;
            }
            if json {
                print_json(&rows);
            } else {
                print_rows(&rows);
            }
        }
        Command::Paper {
            out,
            quick,
            solver,
            solver_fig5,
            cache_only,
            shard,
        } => {
            use std::io::IsTerminal;
            use tiedarch::paper;
            let start = std::time::Instant::now();
            let mut options = paper::Options {
                out,
                quick,
                solver,
                solver_fig5,
                progress: std::io::stderr().is_terminal(),
                cache_only,
            };
            match part(&shard, merged.take(), options.out.join("shards"))? {
                Part::Whole => {}
                Part::Shard(s, dir) => {
                    let (list, mine, computed) = paper::run_shard(&options, s)?;
                    let files: Vec<&String> = mine.iter().map(|&i| &list.files[i]).collect();
                    let cache = options.out.join("cache");
                    let what = format!("{computed} computed now into {}", cache.display());
                    let total = list.files.len();
                    let file = ShardFile::new("paper", &list.cases, s, total, mine, &files)?;
                    return write_shard(file, &dir, &what);
                }
                Part::Merge(set) => {
                    let list = paper::cases(&options)?;
                    ShardFile::rows_of::<String>(&set, &list.cases)?;
                    if list.missing > 0 {
                        return Err(InputError::ShardSet {
                            files: options.out.join("cache").display().to_string(),
                            problem: format!("{} of the {} passages of the shards are not in it (written to another --out?)", list.missing, list.files.len()),
                        }
                        .into());
                    }
                    options.cache_only = true;
                }
            }
            let report = paper::reproduce(&options)?;
            out!(
                "wrote {} ({:.1} s)",
                report.display(),
                start.elapsed().as_secs_f64()
            );
        }
        Command::Envelope {
            scenario,
            trains,
            kmh,
            line_speed,
            model,
            integration,
            csv,
            svg,
            no_wall_time,
            shard,
        } => {
            let model = parse_model("--model", &model)?;
            if !integration.linearised() {
                return Err(InputError::invalid(
                    "--integration",
                    integration.name(),
                    "reduced or linearised (the envelope's passages are linearised)",
                )
                .into());
            }
            let method = integration.method();
            let part = part(&shard, merged.take(), "shards".into())?;
            let variant = Variant::new(&scenario.scenario, &scenario.sets)?;
            let gravity = variant.bridge.scenario.steel.gravity;
            let trains = parse_trains(&trains, variant.bridge.model.span, gravity)?;
            if let Some(l) = line_speed.filter(|l| !(l.is_finite() && *l > 0.0)) {
                return Err(
                    InputError::invalid("--line-speed", l, "a speed greater than 0 km/h").into(),
                );
            }
            let speeds_kmh = match (&kmh, line_speed) {
                (Some(k), _) => parse_range("--kmh", k)?,
                (None, Some(l)) => {
                    let top = 1.2 * l;
                    if top < 144.0 {
                        return Err(InputError::invalid(
                            "--line-speed",
                            l,
                            "at least 120 km/h when --kmh is not given (the default range is 144 km/h to 1.2 × the line speed)",
                        )
                        .into());
                    }
                    parse_range("--line-speed", &format!("144:{top}:5"))?
                }
                (None, None) => {
                    return Err(InputError::invalid(
                        "--kmh/--line-speed",
                        "neither",
                        "--kmh A:B:STEP, or --line-speed KMH (then 144 km/h to 1.2 × it)",
                    )
                    .into());
                }
            };
            if let Some(v) = speeds_kmh
                .iter()
                .find(|v| !(v.is_finite() && **v > 0.0 && **v <= 2000.0))
            {
                return Err(InputError::invalid(
                    "--kmh",
                    v,
                    "speeds greater than 0 and at most 2000 km/h",
                )
                .into());
            }
            check_case_count(
                "--trains/--kmh",
                1,
                trains.len() * speeds_kmh.len(),
                shards_of(&part),
            )?;
            let top = speeds_kmh.iter().copied().fold(0.0, f64::max);
            let spec = envelope::EnvelopeSpec {
                trains,
                speeds_mps: speeds_kmh.iter().map(|k| k / 3.6).collect(),
                line_speed_mps: line_speed.unwrap_or(top / 1.2) / 3.6,
                model,
                method,
            };
            let hash = envelope_hash(&variant, &spec, no_wall_time);
            // A case is a train at a speed, trains outer: a train's static reference passage
            // is computed on one shard only.
            let groups: Vec<usize> = (0..spec.trains.len())
                .flat_map(|t| std::iter::repeat_n(t, spec.speeds_mps.len()))
                .collect();
            let points = match part {
                Part::Whole => {
                    let all: Vec<usize> = (0..spec.trains.len()).collect();
                    run_envelope(&variant, &spec, &all, no_wall_time)?
                }
                Part::Merge(set) => ShardFile::rows_of::<envelope::Point>(&set, &hash)?,
                Part::Shard(s, dir) => {
                    let mine = s.cases(&groups);
                    let mut trains: Vec<usize> = mine.iter().map(|&c| groups[c]).collect();
                    trains.dedup();
                    let points = run_envelope(&variant, &spec, &trains, no_wall_time)?;
                    let what = format!("{} of {} trains", trains.len(), spec.trains.len());
                    let total = groups.len();
                    let file = ShardFile::new("envelope", &hash, s, total, mine, &points)?;
                    return write_shard(file, &dir, &what);
                }
            };
            let result = envelope::assemble(&variant, &spec, points)?;
            if let Some(path) = csv {
                let mut text = String::from(envelope::CSV_HEADER);
                text.push('\n');
                for p in result.points.iter().chain(&result.envelope) {
                    text.push_str(&envelope::csv_line(p));
                    text.push('\n');
                }
                write_atomically(&path, text).map_err(|e| {
                    InputError::invalid("--csv", path.display(), format!("a writable path ({e})"))
                })?;
            }
            if let Some(path) = svg {
                write_atomically(&path, envelope::svg(&result)).map_err(|e| {
                    InputError::invalid("--svg", path.display(), format!("a writable path ({e})"))
                })?;
            }
            if scenario.json {
                print_json(&result);
            } else {
                print_envelope(&result);
            }
        }
        Command::Merge { files } => {
            let set = shard::read_set(&files)?;
            shard::check_set(&set)?;
            let (path, first) = &set[0];
            let refuse = |problem: String| InputError::ShardSet {
                files: path.display().to_string(),
                problem,
            };
            let argv = std::iter::once("tiedarch".to_string()).chain(first.args.iter().cloned());
            let command = Cli::try_parse_from(argv)
                .map_err(|e| {
                    let e = e.to_string();
                    refuse(format!(
                        "its command line does not parse here: {}",
                        e.lines().next().unwrap_or_default()
                    ))
                })?
                .command;
            match command {
                Some(
                    c @ (Command::Sweep { .. } | Command::Envelope { .. } | Command::Paper { .. }),
                ) => {
                    eprintln!(
                        "merging {} shards of `tiedarch {}`",
                        set.len(),
                        first.args.join(" ")
                    );
                    return run(c, Some(set));
                }
                _ => {
                    return Err(refuse(format!(
                        "its command line `{}` is not a sharded sweep, envelope or paper run",
                        first.args.join(" ")
                    ))
                    .into());
                }
            }
        }
        Command::Keys { markdown } => {
            if markdown {
                out_raw!("{}", keys::markdown_table());
            } else {
                for k in keys::KEYS {
                    out!(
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

/// A mass model's name given to `flag` (`--model`, or one of `--models`' list).
fn parse_model(flag: &str, name: &str) -> Result<MassModel, InputError> {
    MassModel::parse(name)
        .ok_or_else(|| InputError::invalid(flag, format!("`{name}`"), "one of mfm, sa, nsa, nsa-c"))
}

/// `A:B:STEP` (inclusive of B within a tenth of a step) or a comma list.
fn parse_range(flag: &str, text: &str) -> Result<Vec<f64>, InputError> {
    let bad = || {
        InputError::invalid(
            flag,
            format!("`{text}`"),
            "A:B:STEP with STEP > 0 and A ≤ B, or a comma list of numbers",
        )
    };
    let parts: Vec<&str> = text.split(':').collect();
    if parts.len() == 3 {
        let v: Vec<f64> = parts
            .iter()
            .map(|p| p.trim().parse::<f64>())
            .collect::<Result<_, _>>()
            .map_err(|_| bad())?;
        let (a, b, step) = (v[0], v[1], v[2]);
        if !(step > 0.0 && a <= b && ((b - a) / step) < 10_000.0) {
            return Err(bad());
        }
        return Ok(sweep::grid(a, b, step));
    }
    parse_list(flag, text)
}

fn parse_list(flag: &str, text: &str) -> Result<Vec<f64>, InputError> {
    text.split(',')
        .map(|p| {
            p.trim().parse::<f64>().map_err(|_| {
                InputError::invalid(flag, format!("`{text}`"), "a comma list of numbers")
            })
        })
        .collect()
}

/// The sweep's case flags, from the command line or from a study file (`--study`).
#[derive(Args, Clone)]
struct SweepFlags {
    /// Built-in scenario name or TOML path.
    #[arg(long, default_value = "paper-300")]
    scenario: String,
    /// Models, comma-separated.
    #[arg(long, default_value = "mfm,sa,nsa")]
    models: String,
    /// ϑ range A:B:STEP (inclusive) or a comma list.
    #[arg(long)]
    theta: Option<String>,
    /// Speed range in m/s, A:B:STEP or a list.
    #[arg(long)]
    speed: Option<String>,
    /// Speed range in km/h, A:B:STEP or a list.
    #[arg(long)]
    kmh: Option<String>,
    /// Strip lengths L_p/L, a comma list.
    #[arg(long)]
    lp_ratio: Option<String>,
    /// Override a key with one value or a comma list of values (repeatable).
    #[arg(long = "set", value_name = "KEY=V1,V2")]
    sets: Vec<String>,
    /// Time integration: reduced, linearised or nonlinear (as for `run`).
    #[arg(long, value_enum, default_value_t = Integration::Reduced)]
    integration: Integration,
}

impl SweepFlags {
    /// A study file's values as the flags they stand for (`tiedarch::study`).
    fn of_study(path: &std::path::Path) -> Result<Self, InputError> {
        let study = tiedarch::study::Study::read(path)?;
        let text = |v: &Option<tiedarch::study::Values>| v.as_ref().map(|v| v.text());
        Ok(Self {
            scenario: study.scenario.clone().unwrap_or_else(|| "paper-300".into()),
            models: text(&study.models).unwrap_or_else(|| "mfm,sa,nsa".into()),
            theta: text(&study.theta),
            speed: text(&study.speed),
            kmh: text(&study.kmh),
            lp_ratio: text(&study.lp_ratio),
            sets: study.sets(),
            integration: study.integration.unwrap_or(Integration::Reduced),
        })
    }
}

/// A set of shard files, checked to make one whole run.
type ShardSet = Vec<(std::path::PathBuf, ShardFile)>;

/// How a sweep, envelope or paper run takes part in a sharded study.
enum Part {
    /// The whole case list.
    Whole,
    /// One shard: its cases only, into a shard file in the folder.
    Shard(Shard, std::path::PathBuf),
    /// The rows of a checked set of shard files (`tiedarch merge`).
    Merge(ShardSet),
}

/// The part of this run: the merge's set, else the shard of `--shard` or of the
/// environment (said on stderr), else the whole.
fn part(
    args: &ShardArgs,
    merged: Option<ShardSet>,
    default_dir: std::path::PathBuf,
) -> Result<Part, InputError> {
    if let Some(set) = merged {
        return Ok(Part::Merge(set));
    }
    let env = |key: &str| std::env::var(key).ok();
    Ok(match Shard::resolve(args.shard.as_deref(), &env)? {
        Some((s, from)) => {
            if from != "--shard" {
                eprintln!("shard {s} from {from}");
            }
            Part::Shard(s, args.shard_dir.clone().unwrap_or(default_dir))
        }
        None => Part::Whole,
    })
}

/// Writes a shard's file into `dir` and says on stdout what it holds (`what`).
fn write_shard(file: ShardFile, dir: &std::path::Path, what: &str) -> Result<(), Error> {
    let path = file.write(dir)?;
    out!(
        "shard {}/{}: {} of {} cases ({what}) -> {}",
        file.shard,
        file.shards,
        file.indices.len(),
        file.total,
        path.display()
    );
    Ok(())
}

/// A sweep's case: the index of its variant and the passage.
type SweepCase = (usize, Case);

/// The most cases one sweep process runs (the whole sweep, or one of its shards): 20 000
/// passages take 10 to 20 minutes on the reduced model on 2 cores (0.03 to 0.05 s a later
/// passage of a variant, 0.6 to 1.3 s for each variant's dead state and modes) and hours
/// linearised (about 1.3 s a passage); the paper's whole reproduction is 361.
const MAX_SWEEP_CASES: usize = 20_000;

/// The most bridge variants (`--set` combinations) one sweep process builds: 1 000 dead
/// states with their modes and reduced models take about 10 to 20 minutes on 2 cores.
const MAX_SWEEP_VARIANTS: usize = 1_000;

/// Refuses a study of `variants` bridge variants of `per_variant` passages each (the lists
/// of `flags`) where one process of `shards` would build more than [`MAX_SWEEP_VARIANTS`]
/// variants or run more than [`MAX_SWEEP_CASES`] cases, naming the counts.
fn check_case_count(
    flags: &str,
    variants: usize,
    per_variant: usize,
    shards: usize,
) -> Result<(), InputError> {
    let total = variants.saturating_mul(per_variant);
    let per_shard = total.div_ceil(shards.max(1));
    if variants > MAX_SWEEP_VARIANTS.saturating_mul(shards) || per_shard > MAX_SWEEP_CASES {
        return Err(InputError::invalid(
            flags,
            format!("{variants} bridge variants × {per_variant} passages each = {total} cases"),
            format!(
                "at most {MAX_SWEEP_VARIANTS} variants and {MAX_SWEEP_CASES} cases per process (here {shards} shard(s)); split the study with --shard I/N or shorten the lists"
            ),
        ));
    }
    Ok(())
}

/// How many processes share a study's cases: a shard's count; a merge computes nothing,
/// so no count is too long for it.
fn shards_of(part: &Part) -> usize {
    match part {
        Part::Whole => 1,
        Part::Shard(s, _) => s.count,
        Part::Merge(_) => usize::MAX,
    }
}

/// Every combination of the `--set KEY=V1,V2` lists (a variant each, in order) and the
/// sweep's cases: variants outer, then models, strip lengths and speeds. A study too long
/// for `shards` processes ([`check_case_count`]) is refused before any list is built.
fn sweep_cases(
    sets: &[String],
    models: &[MassModel],
    speeds: &[Speed],
    lps: &[Option<f64>],
    integration: Integration,
    shards: usize,
) -> Result<(Vec<Vec<String>>, Vec<SweepCase>), InputError> {
    let lists = sets
        .iter()
        .map(|set| {
            set.split_once('=')
                .ok_or_else(|| InputError::SetSyntax { arg: set.clone() })
        })
        .collect::<Result<Vec<_>, _>>()?;
    let variants = lists.iter().fold(1_usize, |n, (_, values)| {
        n.saturating_mul(values.split(',').count())
    });
    check_case_count(
        "--set/--models/--theta/--speed/--kmh/--lp-ratio",
        variants,
        models.len() * lps.len() * speeds.len(),
        shards,
    )?;
    let mut combos: Vec<Vec<String>> = vec![Vec::new()];
    for (key, values) in lists {
        combos = combos
            .into_iter()
            .flat_map(|c| {
                values
                    .split(',')
                    .map(move |v| [c.clone(), vec![format!("{key}={}", v.trim())]].concat())
            })
            .collect();
    }
    let cases: Vec<SweepCase> = (0..combos.len())
        .flat_map(|v| {
            models.iter().flat_map(move |&model| {
                lps.iter().flat_map(move |&lp_ratio| {
                    speeds.iter().map(move |&speed| {
                        (
                            v,
                            Case {
                                model,
                                speed,
                                lp_ratio,
                                integration,
                            },
                        )
                    })
                })
            })
        })
        .collect();
    Ok((combos, cases))
}

/// The hash of a sweep's case list: every variant's resolved scenario (so a changed
/// scenario file is another list), every case, and whether wall times are written.
fn sweep_hash(
    scenario: &str,
    combos: &[Vec<String>],
    cases: &[SweepCase],
    no_wall_time: bool,
) -> Result<String, Error> {
    let mut text = format!("no_wall_time={no_wall_time}\n");
    for combo in combos {
        let resolved = Scenario::load(scenario, combo)?;
        text += &serde_json::to_string(&resolved).unwrap_or_default();
        text.push('\n');
    }
    for (v, case) in cases {
        text += &format!("{v} {case:?}\n");
    }
    Ok(shard::case_hash("sweep", &text))
}

/// Runs the cases `selected` (indices into `cases`) of a sweep in parallel, with a progress
/// bar on a terminal, building only the variants they use; Ctrl-C stops cleanly and keeps
/// the finished rows. `no_wall_time` writes 0 for the wall times.
fn sweep_rows(
    scenario: &str,
    combos: &[Vec<String>],
    cases: &[SweepCase],
    selected: &[usize],
    no_wall_time: bool,
) -> Result<Vec<Row>, Error> {
    use rayon::prelude::*;
    use std::io::IsTerminal;
    use std::sync::Arc;
    use std::sync::atomic::{AtomicBool, Ordering};
    // Every variant the selected cases use, built and prestressed once.
    let mut used: Vec<usize> = selected.iter().map(|&c| cases[c].0).collect();
    used.sort_unstable();
    used.dedup();
    let built: Vec<Variant> = used
        .par_iter()
        .map(|&v| Variant::new(scenario, &combos[v]))
        .collect::<Result<_, _>>()?;
    let variant = |v: usize| used.binary_search(&v).map(|i| &built[i]);
    built.par_iter().zip(&used).try_for_each(|(variant, &v)| {
        let of_variant = selected.iter().map(|&c| &cases[c]).filter(|(w, _)| *w == v);
        sweep::prepare(variant, of_variant.map(|(_, case)| (case, None)))
    })?;
    let stop = Arc::new(AtomicBool::new(false));
    let handler_stop = Arc::clone(&stop);
    // A second handler cannot be installed (e.g. in tests); the sweep then just runs on.
    let _ = ctrlc::set_handler(move || handler_stop.store(true, Ordering::SeqCst));
    let bar = if std::io::stderr().is_terminal() {
        indicatif::ProgressBar::new(selected.len() as u64)
    } else {
        indicatif::ProgressBar::hidden()
    };
    let cancel = || stop.load(Ordering::SeqCst);
    let results: Vec<Option<Result<Row, Error>>> = selected
        .par_iter()
        .map(|&c| {
            let (v, case) = &cases[c];
            if cancel() {
                return None;
            }
            let out = match variant(*v) {
                Ok(variant) => sweep::run_case(variant, case, &cancel).map(|(row, _)| row),
                Err(_) => return None,
            };
            bar.inc(1);
            (!cancel()).then_some(out)
        })
        .collect();
    bar.finish_and_clear();
    let mut rows = Vec::new();
    for r in results.into_iter().flatten() {
        let mut row = r?;
        if no_wall_time {
            row.wall_s = 0.0;
        }
        rows.push(row);
    }
    if cancel() {
        eprintln!(
            "interrupted: {} of {} cases finished",
            rows.len(),
            selected.len()
        );
    }
    Ok(rows)
}

/// `hslm-a`, `hslm-aN`, `lm71` or a TOML path, comma-separated.
fn parse_trains(text: &str, span: f64, gravity: f64) -> Result<Vec<Train>, InputError> {
    let mut out = Vec::new();
    for item in text.split(',').map(str::trim) {
        let lower = item.to_ascii_lowercase();
        if lower == "hslm-a" {
            out.extend(Train::hslm_a_all(gravity));
        } else if let Some(n) = lower.strip_prefix("hslm-a") {
            let i = n.parse::<usize>().ok().filter(|i| (1..=10).contains(i));
            let i = i.ok_or_else(|| {
                InputError::invalid(
                    "--trains",
                    format!("`{item}`"),
                    "hslm-a, hslm-a1 … hslm-a10, lm71 or a TOML file of [[axle]] tables",
                )
            })?;
            out.push(Train::hslm_a(i, gravity)?);
        } else if lower == "lm71" {
            out.push(Train::lm71_for_span(span, gravity)?);
        } else {
            let path = std::path::Path::new(item);
            let text = std::fs::read_to_string(path).map_err(|e| {
                InputError::invalid(
                    "--trains",
                    format!("`{item}`"),
                    format!("hslm-a, hslm-a1 … hslm-a10, lm71 or a readable TOML file of [[axle]] tables ({e})"),
                )
            })?;
            let name = path
                .file_stem()
                .map_or(item.to_string(), |s| s.to_string_lossy().into_owned());
            out.push(Train::from_toml(&name, item, &text)?);
        }
    }
    Ok(out)
}

/// The hash of an envelope's case list: the resolved scenario, the trains (their axles),
/// the speeds, the line speed, model and method, and whether wall times are written.
fn envelope_hash(variant: &Variant, spec: &envelope::EnvelopeSpec, no_wall_time: bool) -> String {
    let scenario = serde_json::to_string(&variant.bridge.scenario).unwrap_or_default();
    let text = format!(
        "no_wall_time={no_wall_time}\n{scenario}\n{:?}\n{:?}\n{:?} {:?} {:?}",
        spec.trains, spec.speeds_mps, spec.line_speed_mps, spec.model, spec.method
    );
    shard::case_hash("envelope", &text)
}

/// Runs the points of the trains `trains` (indices into the spec's) with a progress bar on
/// a terminal; Ctrl-C stops it. `no_wall_time` writes 0 for the wall times.
fn run_envelope(
    variant: &Variant,
    spec: &envelope::EnvelopeSpec,
    trains: &[usize],
    no_wall_time: bool,
) -> Result<Vec<envelope::Point>, Error> {
    use std::io::IsTerminal;
    use std::sync::Arc;
    use std::sync::atomic::{AtomicBool, Ordering};
    let stop = Arc::new(AtomicBool::new(false));
    let handler_stop = Arc::clone(&stop);
    let _ = ctrlc::set_handler(move || handler_stop.store(true, Ordering::SeqCst));
    let total = (trains.len() * spec.speeds_mps.len()) as u64;
    let bar = if std::io::stderr().is_terminal() {
        indicatif::ProgressBar::new(total)
    } else {
        indicatif::ProgressBar::hidden()
    };
    let result = envelope::run_points(variant, spec, trains, &|| bar.inc(1), &|| {
        stop.load(Ordering::SeqCst)
    });
    bar.finish_and_clear();
    let mut points = result?;
    if no_wall_time {
        points.iter_mut().for_each(|p| p.wall_s = 0.0);
    }
    Ok(points)
}

fn print_envelope(e: &envelope::Envelope) {
    out!(
        "{}: model {}, line speed {:.0} km/h, vertical modes {} Hz; acceleration band up to {:.1} Hz (time step resolves {:.1} Hz)",
        e.scenario,
        e.model,
        e.line_kmh,
        e.vertical_hz
            .iter()
            .map(|f| format!("{f:.3}"))
            .collect::<Vec<_>>()
            .join(", "),
        e.band_hz,
        e.resolved_hz
    );
    out!(
        "{:<10} {:>7} {:>8} {:>8} {:>8} {:>8} {:>8} {:>9} {:>9}",
        "train",
        "km/h",
        "u3 .50",
        "M2 gird",
        "M2 arch",
        "dN hang",
        "dN each",
        "a [m/s2]",
        "a raw"
    );
    for p in e.points.iter().chain(&e.envelope) {
        let f = |x: Option<f64>| x.map_or("-".to_string(), |v| format!("{v:.3}"));
        let dafs = p.main_dafs().map(f);
        out!(
            "{:<10} {:>7.1} {:>8} {:>8} {:>8} {:>8} {:>8} {:>9.3} {:>9.3}  {}",
            p.train,
            p.kmh,
            dafs[0],
            dafs[1],
            dafs[2],
            dafs[3],
            f(p.daf.hanger_dn_per_hanger_max),
            p.acceleration_mps2,
            p.acceleration_unfiltered_mps2,
            p.message.as_deref().unwrap_or_default()
        );
    }
    out!("code factors (EN 1991-2 6.4.5 and Annex C at the line speed):");
    for m in &e.members {
        out!(
            "  {:<7} LΦ = {:>7.2} m  Φ2 = {:.3}  Φ3 = {:.3}  1+φ'+φ''/2 = {:.3}  LM71 static {:.4e}",
            m.member.name(),
            m.determinant_length_m,
            m.phi2,
            m.phi3,
            m.real_train.careful,
            m.lm71_static
        );
    }
    for (train, r) in &e.resonances {
        if !r.is_empty() {
            out!(
                "  resonance speeds {train}: {}",
                r.iter()
                    .map(|s| format!(
                        "{:.0} km/h (f = {:.3} Hz, i = {})",
                        s.kmh, s.frequency_hz, s.order
                    ))
                    .collect::<Vec<_>>()
                    .join(", ")
            );
        }
    }
    if !e.cancellations.is_empty() {
        out!(
            "  cancellation speeds 2 f1 L / (2i - 1): {}",
            e.cancellations
                .iter()
                .map(|s| format!("{:.0} km/h (i = {})", s.kmh, s.order))
                .collect::<Vec<_>>()
                .join(", ")
        );
    }
    out!("checks (utilisation, the governing first):");
    for c in &e.checks {
        out!(
            "  {:<60} {:>7.3}  at {} {:.0} km/h",
            c.what,
            c.ratio,
            c.train,
            c.kmh
        );
    }
}

fn print_rows(rows: &[Row]) {
    out!(
        "{:<6} {:>6} {:>8} {:>6} {:>6} {:>8} {:>8} {:>8} {:>8} {:>8} {:>8} {:>8} {:>8} {:>8} {:>6} {:>7}",
        "model",
        "theta",
        "c [m/s]",
        "Lp/L",
        "alpha",
        "u3 .50",
        "u3 .75",
        "crown",
        "M2 gird",
        "M2 arch",
        "N hang",
        "dN hang",
        "N each",
        "dN each",
        "steps",
        "wall s"
    );
    let f = |x: Option<f64>| x.map_or("-".to_string(), |v| format!("{v:.3}"));
    for r in rows {
        out!(
            "{:<6} {:>6} {:>8.2} {:>6.2} {:>6.3} {:>8} {:>8} {:>8} {:>8} {:>8} {:>8} {:>8} {:>8} {:>8} {:>6} {:>7.3}{}",
            r.model,
            r.theta.map_or("-".into(), |t| format!("{t:.3}")),
            r.speed_mps,
            r.lp_ratio,
            r.alpha,
            f(r.daf.girder_u3_050),
            f(r.daf.girder_u3_075),
            f(r.daf.arch_u3_crown),
            f(r.daf.girder_m2_max),
            f(r.daf.arch_m2_max),
            f(r.daf.hanger_n_max),
            f(r.daf.hanger_dn_max),
            f(r.daf.hanger_n_per_hanger_max),
            f(r.daf.hanger_dn_per_hanger_max),
            r.steps,
            r.wall_s,
            r.message
                .as_ref()
                .map_or(String::new(), |m| format!("  {m}"))
        );
    }
    out!(
        "hangers: N, dN the largest force (total, increment) over all hangers over the largest \
         static one; N each, dN each the largest per-hanger DAF (the paper's Fig. 9)"
    );
}

fn write_history(
    path: &std::path::Path,
    history: &[tiedarch::bridge::responses::Sample],
    reference: &[tiedarch::bridge::responses::Sample],
) -> Result<(), Error> {
    let text = tiedarch::bridge::responses::history_csv(history, reference);
    write_atomically(path, text).map_err(|e| {
        InputError::invalid(
            "--history",
            path.display(),
            format!("a writable path ({e})"),
        )
        .into()
    })
}

fn write_distributions(
    path: &std::path::Path,
    variant: &Variant,
    d: &tiedarch::analyses::dynamic_amplification::Distributions,
) -> Result<(), Error> {
    let o = |x: &Option<f64>| x.map_or(String::new(), |v| format!("{v:.6}"));
    let mut text = String::from("member,at,index,x1_m,daf_m2,daf_n,daf_n_total\n");
    let mut rows = |member: &dyn Fn(usize) -> (&'static str, usize),
                    at: &str,
                    x: &[f64],
                    m2: Option<&[Option<f64>]>,
                    n: Option<&[Option<f64>]>| {
        for (i, x) in x.iter().enumerate() {
            let (member, index) = member(i);
            let daf = |v: Option<&[Option<f64>]>| v.map_or(String::new(), |v| o(&v[i]));
            text.push_str(&format!(
                "{member},{at},{index},{x:.4},{},{},\n",
                daf(m2),
                daf(n)
            ));
        }
    };
    let girder = |i: usize| ("girder", i);
    rows(&girder, "node", &d.girder_nodes_x, Some(&d.girder_m2), None);
    rows(&girder, "element", &d.girder_x, None, Some(&d.girder_n));
    let rib = |count: usize| {
        let per_rib = (count / 2).max(1);
        move |i: usize| (if i < per_rib { "rib-" } else { "rib+" }, i % per_rib)
    };
    rows(
        &rib(d.rib_nodes_x.len()),
        "node",
        &d.rib_nodes_x,
        Some(&d.rib_m2),
        None,
    );
    rows(
        &rib(d.rib_x.len()),
        "element",
        &d.rib_x,
        None,
        Some(&d.rib_n),
    );
    let hangers = &variant.bridge.model.hangers;
    let per_plane = hangers.len() / 2;
    for (i, h) in hangers.iter().enumerate() {
        let plane = if h.plane == 0 { "hanger-" } else { "hanger+" };
        text.push_str(&format!(
            "{plane},hanger,{},{:.4},,{},{}\n",
            i % per_plane.max(1),
            h.x1,
            o(&d.hanger_dn[i]),
            o(&d.hanger_n[i])
        ));
    }
    write_atomically(path, text).map_err(|e| {
        InputError::invalid(
            "--distributions",
            path.display(),
            format!("a writable path ({e})"),
        )
        .into()
    })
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
        Some(command) => report(run(command, None)),
    }
}
