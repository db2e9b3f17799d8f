//! `tiedarch run`: one passage, its DAFs, and optionally its time histories and the DAF
//! of every member.

use super::choices::choice;
use super::sweep::print_rows;
use super::{ScenarioArgs, print_json, write_output};
use clap::Args;
use tiedarch::analyses::dynamic_amplification::Distributions;
use tiedarch::analyses::sweep::{self, Case, Speed, Variant};
use tiedarch::bridge::responses;
use tiedarch::error::{Error, InputError};
use tiedarch::loads::axle_train::AxleTrain;
use tiedarch::loads::moving_strip::MassModel;
use tiedarch::solvers::transient::Integration;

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

#[derive(Args)]
pub struct RunArgs {
    #[command(flatten)]
    scenario: ScenarioArgs,
    #[command(flatten)]
    speed: SpeedArgs,
    /// Moving-load model: mfm, sa, nsa (the paper's) or nsa-c (consistent moving mass).
    #[arg(long, default_value = "nsa", ignore_case = true, value_parser = choice::<MassModel>())]
    model: MassModel,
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
}

/// One passage: its row as a table or JSON, the files asked for; a diverged passage is
/// a numerical failure after its row.
pub fn run(args: RunArgs) -> Result<(), Error> {
    let variant = Variant::new(&args.scenario.scenario, &args.scenario.sets)?;
    let case = Case {
        model: args.model,
        speed: args.speed.speed(),
        lp_ratio: args.lp_ratio,
        integration: args.integration,
    };
    let layout = match &args.axles {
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
    let (row, result) = sweep::run_case_with(&variant, &case, layout.as_deref(), &|| false)?;
    if let Some(path) = &args.history {
        let text = responses::history_csv(&result.history, &result.reference);
        write_output("--history", path, text)?;
    }
    if let (Some(path), Some(d)) = (&args.distributions, &result.distributions) {
        write_output("--distributions", path, distributions_csv(&variant, d))?;
    }
    if args.scenario.json {
        print_json(&row);
    } else {
        print_rows(std::slice::from_ref(&row));
    }
    match result.diverged {
        Some(e) => Err(e.into()),
        None => Ok(()),
    }
}

/// The DAF of every girder and rib node (M2) and element (N) and every hanger (ΔN, N), one
/// line each.
fn distributions_csv(variant: &Variant, d: &Distributions) -> String {
    let o = |x: &Option<f64>| x.map_or(String::new(), |v| format!("{v:.6}"));
    let mut rows: Vec<[String; 7]> = Vec::new();
    let mut add = |member: &dyn Fn(usize) -> (&'static str, usize),
                   at: &str,
                   x: &[f64],
                   m2: Option<&[Option<f64>]>,
                   n: Option<&[Option<f64>]>| {
        for (i, x) in x.iter().enumerate() {
            let (member, index) = member(i);
            let daf = |v: Option<&[Option<f64>]>| v.map_or(String::new(), |v| o(&v[i]));
            rows.push([
                member.to_string(),
                at.to_string(),
                index.to_string(),
                format!("{x:.4}"),
                daf(m2),
                daf(n),
                String::new(),
            ]);
        }
    };
    let girder = |i: usize| ("girder", i);
    add(&girder, "node", &d.girder_nodes_x, Some(&d.girder_m2), None);
    add(&girder, "element", &d.girder_x, None, Some(&d.girder_n));
    let rib = |count: usize| {
        let per_rib = (count / 2).max(1);
        move |i: usize| (if i < per_rib { "rib-" } else { "rib+" }, i % per_rib)
    };
    let rib_nodes = rib(d.rib_nodes_x.len());
    add(&rib_nodes, "node", &d.rib_nodes_x, Some(&d.arch_m2), None);
    add(
        &rib(d.rib_x.len()),
        "element",
        &d.rib_x,
        None,
        Some(&d.arch_n),
    );
    let hangers = &variant.bridge.model.hangers;
    let per_plane = hangers.len() / 2;
    for (i, h) in hangers.iter().enumerate() {
        let plane = if h.plane == 0 { "hanger-" } else { "hanger+" };
        rows.push([
            plane.to_string(),
            "hanger".to_string(),
            (i % per_plane.max(1)).to_string(),
            format!("{:.4}", h.x1),
            String::new(),
            o(&d.hanger_dn[i]),
            o(&d.hanger_n[i]),
        ]);
    }
    tiedarch::csv_text::text(DISTRIBUTIONS_HEADER, rows)
}

/// The header of [`distributions_csv`].
const DISTRIBUTIONS_HEADER: &str = "member,at,index,x1_m,daf_m2,daf_n,daf_n_total";
