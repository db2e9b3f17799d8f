//! `tiedarch envelope`: trains over a speed range (EN 1991-2, 6.4.6), the envelope, the
//! code's factors and checks, as a table, JSON, CSV and an SVG figure.

use super::choices::{choice, parse_range};
use super::shards::{Part, ShardArgs, ShardSet, part, shards_of, write_shard};
use super::sweep::check_case_count;
use super::{ScenarioArgs, out, print_json, write_output};
use clap::Args;
use plotters::style::{BLACK, Color, HSLColor, RGBColor};
use tiedarch::analyses::bridge_code;
use tiedarch::analyses::envelope::{self, Envelope, EnvelopeSpec, Point};
use tiedarch::analyses::sweep::Variant;
use tiedarch::error::{Error, InputError};
use tiedarch::loads::moving_strip::MassModel;
use tiedarch::loads::trains::Train;
use tiedarch::paper::plot::{Figure, Mark, Panel, Series};
use tiedarch::progress::Progress;
use tiedarch::shard::{self, ShardFile};
use tiedarch::solvers::transient::Integration;

#[derive(Args)]
pub struct EnvelopeArgs {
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
    #[arg(long, default_value = "mfm", ignore_case = true, value_parser = choice::<MassModel>())]
    model: MassModel,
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
}

/// The envelope: its points computed (all, or one shard's trains into a shard file) or
/// merged, then assembled, written and printed.
pub fn run(args: EnvelopeArgs, merged: Option<ShardSet>) -> Result<(), Error> {
    if !args.integration.linearised() {
        return Err(InputError::invalid(
            "--integration",
            args.integration.name(),
            "reduced or linearised (the envelope's passages are linearised)",
        )
        .into());
    }
    let part = part(&args.shard, merged, "shards".into())?;
    let variant = Variant::with_base_level(&args.scenario.scenario, &args.scenario.sets)?;
    let gravity = variant.bridge.scenario.steel.gravity;
    let trains = parse_trains(&args.trains, variant.bridge.model.span, gravity)?;
    let speeds_kmh = speeds_kmh(args.kmh.as_deref(), args.line_speed)?;
    check_case_count(
        "--trains/--kmh",
        1,
        trains.len() * speeds_kmh.len(),
        shards_of(&part),
    )?;
    let top = speeds_kmh.iter().copied().fold(0.0, f64::max);
    let spec = EnvelopeSpec {
        trains,
        speeds_mps: speeds_kmh.iter().map(|k| k / 3.6).collect(),
        line_speed_mps: args.line_speed.unwrap_or(top / 1.2) / 3.6,
        model: args.model,
        method: args.integration.method(),
    };
    let hash = envelope_hash(&variant, &spec, args.no_wall_time);
    // A case is a train at a speed, trains outer: a train's static reference passage is
    // computed on one shard only.
    let groups: Vec<usize> = (0..spec.trains.len())
        .flat_map(|t| std::iter::repeat_n(t, spec.speeds_mps.len()))
        .collect();
    let points = match part {
        Part::Whole => {
            let all: Vec<usize> = (0..spec.trains.len()).collect();
            run_envelope(&variant, &spec, &all, args.no_wall_time)?
        }
        Part::Merge(set) => ShardFile::rows_of::<Point>(&set, &hash)?,
        Part::Shard(s, dir) => {
            let mine = s.cases(&groups);
            let mut trains: Vec<usize> = mine.iter().map(|&c| groups[c]).collect();
            trains.dedup();
            let points = run_envelope(&variant, &spec, &trains, args.no_wall_time)?;
            let what = format!("{} of {} trains", trains.len(), spec.trains.len());
            let total = groups.len();
            let file = ShardFile::new("envelope", &hash, s, total, mine, &points)?;
            return write_shard(file, &dir, &what);
        }
    };
    let result = envelope::assemble(&variant, &spec, points)?;
    if let Some(path) = &args.csv {
        write_output("--csv", path, envelope::csv(&result))?;
    }
    if let Some(path) = &args.svg {
        tiedarch::paper::plot::register_font();
        let svg = figure(&result)
            .svg()
            .map_err(|e| InputError::invalid("--svg", path.display(), format!("a figure ({e})")))?;
        write_output("--svg", path, svg)?;
    }
    if args.scenario.json {
        print_json(&result);
    } else {
        print_envelope(&result);
    }
    Ok(())
}

/// The speeds in km/h: `--kmh`, else 144 km/h to 1.2 × `--line-speed` every 5 km/h.
fn speeds_kmh(kmh: Option<&str>, line_speed: Option<f64>) -> Result<Vec<f64>, InputError> {
    if let Some(l) = line_speed.filter(|l| !envelope::speed_allowed(*l)) {
        return Err(InputError::invalid(
            "--line-speed",
            tiedarch::error::shown(l),
            format!(
                "a speed greater than 0 and at most {} km/h",
                envelope::MAX_SPEED_KMH
            ),
        ));
    }
    let speeds = match (kmh, line_speed) {
        (Some(k), _) => parse_range("--kmh", k)?,
        (None, Some(l)) => {
            let top = 1.2 * l;
            if top < 144.0 {
                return Err(InputError::invalid(
                    "--line-speed",
                    l,
                    "at least 120 km/h when --kmh is not given (the default range is 144 km/h to 1.2 × the line speed)",
                ));
            }
            parse_range("--line-speed", &format!("144:{top}:5"))?
        }
        (None, None) => {
            return Err(InputError::invalid(
                "--kmh/--line-speed",
                "neither",
                "--kmh A:B:STEP, or --line-speed KMH (then 144 km/h to 1.2 × it)",
            ));
        }
    };
    if let Some(v) = speeds.iter().find(|v| !envelope::speed_allowed(**v)) {
        return Err(InputError::invalid(
            "--kmh",
            tiedarch::error::shown(*v),
            format!(
                "speeds greater than 0 and at most {} km/h",
                envelope::MAX_SPEED_KMH
            ),
        ));
    }
    Ok(speeds)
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
fn envelope_hash(variant: &Variant, spec: &EnvelopeSpec, no_wall_time: bool) -> String {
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
    spec: &EnvelopeSpec,
    trains: &[usize],
    no_wall_time: bool,
) -> Result<Vec<Point>, Error> {
    let progress = Progress::on_terminal(trains.len() * spec.speeds_mps.len()).interruptible();
    let result = envelope::run_points(variant, spec, trains, &|| progress.tick(), &|| {
        progress.cancelled()
    });
    progress.finish();
    let mut points = result?;
    if no_wall_time {
        points.iter_mut().for_each(|p| p.wall_s = 0.0);
    }
    Ok(points)
}

/// The envelope as a table, the code's factors, the resonance speeds and the checks.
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

/// The envelope as a figure (drawn by [`tiedarch::paper::plot`], the paper's figures'
/// plotter): above, the filtered deck acceleration of every train against speed with the
/// two limits; below, the girder-moment DAF with Φ2 of the girder and the real-train
/// factor 1 + φ' + φ''/2; the envelope over the trains in black, the trains' first-mode
/// resonance speeds (i = 1 … 3) as ticks along the top, the cancellation speeds as dashed
/// lines.
fn figure(e: &Envelope) -> Figure {
    let acceleration = |p: &Point| Some(p.acceleration_mps2).filter(|a| a.is_finite());
    let daf = |p: &Point| p.daf.girder_m2_max;
    let acc_top = e
        .envelope
        .iter()
        .filter_map(acceleration)
        .fold(bridge_code::DIRECT_FASTENING_LIMIT, f64::max)
        * 1.1;
    let phi = e.members.first();
    let daf_top = e
        .envelope
        .iter()
        .filter_map(daf)
        .chain(phi.map(|m| m.phi2.max(m.real_train.careful)))
        .fold(1.0, f64::max)
        * 1.1;
    let limits = [
        (bridge_code::BALLASTED_LIMIT, "3.5 ballasted".to_string()),
        (
            bridge_code::DIRECT_FASTENING_LIMIT,
            "5 direct fastening".to_string(),
        ),
    ];
    let factors: Vec<(f64, String)> = phi
        .map(|m| {
            vec![
                (m.phi2, format!("Φ2 = {:.3}", m.phi2)),
                (
                    m.real_train.careful,
                    format!("1+φ'+φ''/2 = {:.3}", m.real_train.careful),
                ),
            ]
        })
        .unwrap_or_default();
    let f1 = e.vertical_hz.first().copied().unwrap_or(0.0);
    let accelerations = PanelSpec {
        title: "deck acceleration, filtered",
        y_label: "a [m/s²]",
        top: acc_top,
        value: &acceleration,
        lines: &limits,
        // The trains are named in the upper panel's legend, right of the curves.
        named: true,
    };
    let moments = PanelSpec {
        title: "DAF of the girder moment",
        y_label: "DAF M2",
        top: daf_top,
        value: &daf,
        lines: &factors,
        named: false,
    };
    Figure {
        stem: "envelope".into(),
        title: format!(
            "{} ({}); ticks: resonance v = f1·D/i at f1 = {f1:.3} Hz; dashed: cancellation 2·f1·L/(2i−1)",
            e.scenario, e.model
        ),
        panels: vec![panel(e, &accelerations), panel(e, &moments)],
        cols: 1,
        panel_size: (1000, 400),
    }
}

/// What one panel of [`figure`] draws.
struct PanelSpec<'a> {
    title: &'a str,
    y_label: &'a str,
    /// The top of the y axis (the bottom is 0).
    top: f64,
    /// The value of a point drawn.
    value: &'a Value,
    /// Dashed horizontal lines: the limits or the code's factors, with their labels.
    lines: &'a [(f64, String)],
    /// Whether the trains are named in the legend.
    named: bool,
}

/// A panel of [`figure`]: every train's curve, the envelope, the dashed lines, the
/// first-mode resonance ticks of each train and the cancellation speeds.
fn panel(e: &Envelope, spec: &PanelSpec) -> Panel {
    let trains: Vec<&str> = e.points.iter().fold(Vec::new(), |mut t, p| {
        if !t.contains(&p.train.as_str()) {
            t.push(&p.train);
        }
        t
    });
    let (lo, hi) = e
        .envelope
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), p| {
            (a.min(p.kmh), b.max(p.kmh))
        });
    let curve = |points: &mut dyn Iterator<Item = &Point>| -> Vec<(f64, f64)> {
        points
            .filter_map(|p| (spec.value)(p).map(|v| (p.kmh, v)))
            .collect()
    };
    let mut series: Vec<Series> = trains
        .iter()
        .enumerate()
        .map(|(i, name)| {
            let own = curve(&mut e.points.iter().filter(|p| p.train == *name));
            let label = if spec.named { *name } else { "" };
            let mut s = Series::new(label, train_colour(i), Mark::Line, own);
            s.width = 1;
            s
        })
        .collect();
    let mut envelope = Series::new("envelope", BLACK, Mark::Line, curve(&mut e.envelope.iter()));
    envelope.width = 3;
    series.push(envelope);
    for (v, label) in spec.lines {
        let line = vec![(lo, *v), (hi, *v)];
        series.push(Series::new(label.clone(), BLACK, Mark::Dashed, line));
    }
    // The first-mode resonance speeds: ticks down from the top edge.
    let f1 = e.vertical_hz.first().copied().unwrap_or(0.0);
    for (i, name) in trains.iter().enumerate() {
        let resonances = e.resonances.iter().filter(|(t, _)| t == name);
        for s in resonances
            .flat_map(|(_, r)| r)
            .filter(|s| s.frequency_hz == f1)
        {
            let tick = vec![(s.kmh, spec.top), (s.kmh, 0.93 * spec.top)];
            series.push(Series::new("", train_colour(i), Mark::Line, tick));
        }
    }
    Panel {
        title: spec.title.to_string(),
        x_label: "speed [km/h]".into(),
        y_label: spec.y_label.to_string(),
        series,
        x_range: Some((lo, hi + LEGEND_ROOM * (hi - lo))),
        y_range: Some((0.0, spec.top)),
        vlines: e
            .cancellations
            .iter()
            .map(|c| (c.kmh, String::new()))
            .collect(),
        ..Panel::default()
    }
}

/// The room right of the curves for the legend, a fraction of the speed range.
const LEGEND_ROOM: f64 = 0.3;

/// What a panel of [`figure`] draws of a point.
type Value = dyn Fn(&Point) -> Option<f64>;

/// The colour of the i-th train: hues 36° apart.
fn train_colour(i: usize) -> RGBColor {
    let hue = ((i * 36) % 360) as f64 / 360.0;
    let (r, g, b) = HSLColor(hue, 0.7, 0.42).to_backend_color().rgb;
    RGBColor(r, g, b)
}
