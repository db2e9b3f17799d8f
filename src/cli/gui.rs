//! The visualiser (`tiedarch gui`, and no subcommand) and `tiedarch snapshot`, the 3D
//! view rendered offscreen.

use super::choices::choice;
use clap::{Args, ValueEnum};
use tiedarch::app::load_choice::LoadChoice;
use tiedarch::app::snapshot::{self, SnapshotRequest};
use tiedarch::app::solver::Until;
use tiedarch::atomic_file::write_atomically;
use tiedarch::error::{Error, InputError};
use tiedarch::loads::moving_strip::MassModel;
use tiedarch::scenario::Scenario;
use tiedarch::solvers::transient::Integration;

/// The moving load of a snapshot.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum Load {
    /// The scenario's strip.
    #[value(name = "strip")]
    Strip,
    /// LM71 (EN 1991-2 6.3.2).
    #[value(name = "lm71")]
    Lm71,
    /// HSLM-A1 (EN 1991-2 Annex E).
    #[value(name = "hslm-a1")]
    HslmA1,
    /// HSLM-A2 (EN 1991-2 Annex E).
    #[value(name = "hslm-a2")]
    HslmA2,
    /// HSLM-A3 (EN 1991-2 Annex E).
    #[value(name = "hslm-a3")]
    HslmA3,
    /// HSLM-A4 (EN 1991-2 Annex E).
    #[value(name = "hslm-a4")]
    HslmA4,
    /// HSLM-A5 (EN 1991-2 Annex E).
    #[value(name = "hslm-a5")]
    HslmA5,
    /// HSLM-A6 (EN 1991-2 Annex E).
    #[value(name = "hslm-a6")]
    HslmA6,
    /// HSLM-A7 (EN 1991-2 Annex E).
    #[value(name = "hslm-a7")]
    HslmA7,
    /// HSLM-A8 (EN 1991-2 Annex E).
    #[value(name = "hslm-a8")]
    HslmA8,
    /// HSLM-A9 (EN 1991-2 Annex E).
    #[value(name = "hslm-a9")]
    HslmA9,
    /// HSLM-A10 (EN 1991-2 Annex E).
    #[value(name = "hslm-a10")]
    HslmA10,
}

impl Load {
    /// The app's load.
    fn choice(self) -> LoadChoice {
        match self {
            Self::Strip => LoadChoice::Strip,
            Self::Lm71 => LoadChoice::Lm71,
            Self::HslmA1 => LoadChoice::HslmA(1),
            Self::HslmA2 => LoadChoice::HslmA(2),
            Self::HslmA3 => LoadChoice::HslmA(3),
            Self::HslmA4 => LoadChoice::HslmA(4),
            Self::HslmA5 => LoadChoice::HslmA(5),
            Self::HslmA6 => LoadChoice::HslmA(6),
            Self::HslmA7 => LoadChoice::HslmA(7),
            Self::HslmA8 => LoadChoice::HslmA(8),
            Self::HslmA9 => LoadChoice::HslmA(9),
            Self::HslmA10 => LoadChoice::HslmA(10),
        }
    }
}

#[derive(Args)]
pub struct SnapshotArgs {
    /// Built-in scenario name (paper-300, beam) or path of a TOML file.
    #[arg(long, default_value = "paper-300")]
    scenario: String,
    /// Mass model: mfm, sa, nsa or nsa-c.
    #[arg(long, default_value = "nsa", ignore_case = true, value_parser = choice::<MassModel>())]
    model: MassModel,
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
    #[arg(long, default_value = "strip", ignore_case = true, value_parser = choice::<Load>())]
    load: Load,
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

/// The snapshot's request, its numbers checked.
fn request(args: &SnapshotArgs) -> Result<SnapshotRequest, Error> {
    if !(args.theta.is_finite() && args.theta > 0.0 && args.theta <= 10.0) {
        return Err(InputError::invalid(
            "--theta",
            args.theta,
            "a number greater than 0 and at most 10",
        )
        .into());
    }
    if !(args.exaggeration.is_finite() && args.exaggeration >= 0.0) {
        return Err(
            InputError::invalid("--exaggeration", args.exaggeration, "a number ≥ 0").into(),
        );
    }
    let scenario = Scenario::load(&args.scenario, &[])?;
    let until = match (args.at_time, args.at_front) {
        (Some(t), _) => Until::Time(t),
        (None, Some(x)) => Until::Front(x),
        (None, None) => Until::Front(0.5 * scenario.bridge.span),
    };
    Ok(SnapshotRequest {
        scenario,
        model: args.model,
        theta: args.theta,
        load: args.load.choice(),
        until,
        width: args.width,
        height: args.height,
        exaggeration: args.exaggeration,
        integration: args.integration,
        quantity: tiedarch::render::geometry::Quantity::AxialForce,
        preset: tiedarch::render::camera::ViewPreset::Perspective,
    })
}

/// `Err` is bad input; `Ok(Err(..))` a rendering failure (exit code 4).
pub fn snapshot(args: SnapshotArgs) -> Result<Result<(), String>, Error> {
    let request = request(&args)?;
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
        return Err(InputError::invalid("--out", "", "a PNG path (or --bench N)").into());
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
        return Err(InputError::invalid(
            "--out",
            out.display(),
            format!("a writable PNG path ({e})"),
        )
        .into());
    }
    println!("wrote {}", out.display());
    Ok(Ok(()))
}

/// `Err` is bad input; `Ok(Err(..))` a window failure (exit code 4).
pub fn gui(scenario: &str) -> Result<Result<(), String>, Error> {
    let mut options = tiedarch::app::AppOptions::paper_300()?;
    options.scenario = Scenario::load(scenario, &[])?;
    Ok(tiedarch::app::run_native(options))
}
