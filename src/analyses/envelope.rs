//! Envelopes of trains over a speed range (EN 1991-2, 6.4.6): every train at every speed,
//! the largest responses, DAFs and filtered deck accelerations, their envelope over the
//! trains, the resonance and cancellation speeds, and the code checks beside them:
//! - the deck acceleration (low-passed to [`bridge_code::acceleration_band_hz`]) against
//!   3.5 m/s² (ballasted) and 5 m/s² (direct fastening);
//! - for each member, the dynamic HSLM effect (1 + φ''/2) · max|X_dyn| against the static
//!   LM71 effect times the member's Φ2 (6.4.6.5(3)); a ratio above 1 means the dynamic
//!   analysis governs over Φ2 · LM71.
//!
//! Passages are linearised (the prestressed tangent), with the scenario's run settings
//! (`run.dt`, `run.free_vibration_s`, `run.rho_inf`). The quasi-static reference of each
//! train is solved once, at front positions every half girder element, not per speed.

use super::bridge_code::{self, MarkedSpeed, Member, RealTrain};
use super::dynamic_amplification::{Dafs, Peaks};
use super::passage;
use super::sweep::{CaseStatus, Variant};
use crate::bridge::responses::Sample;
use crate::error::{Error, InputError, shown};
use crate::loads::moving_strip::MassModel;
use crate::loads::trains::Train;
use crate::scenario::Method;
use crate::solvers::reduced;
use crate::solvers::transient::{self, Recording, TransientSettings};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

/// What to run.
#[derive(Debug, Clone)]
pub struct EnvelopeSpec {
    /// The trains.
    pub trains: Vec<Train>,
    /// Speeds, m/s.
    pub speeds_mps: Vec<f64>,
    /// The line speed, m/s (the real-train factor is evaluated there).
    pub line_speed_mps: f64,
    /// The moving-load model (the code's HSLM is a train of forces: `mfm`).
    pub model: MassModel,
    /// Direct or modal integration (modal: the scenario's `run.modal_cutoff_hz`).
    pub method: Method,
}

/// The largest absolute values of the responses the checks use.
#[derive(Debug, Clone, Copy, Default, Serialize, Deserialize)]
pub struct Maxima {
    /// Girder U3 at midspan, m.
    pub girder_u3_mid_m: f64,
    /// Girder |M2| anywhere, N m.
    pub girder_m2_nm: f64,
    /// Rib |M2| anywhere, N m.
    pub arch_m2_nm: f64,
    /// Hanger |ΔN| anywhere, N.
    pub hanger_dn_n: f64,
}

impl Maxima {
    /// The maxima among a passage's peaks.
    fn of(peaks: &Peaks) -> Self {
        Self {
            girder_u3_mid_m: peaks.girder_u3_050,
            girder_m2_nm: peaks.girder_m2,
            arch_m2_nm: peaks.arch_m2,
            hanger_dn_n: peaks.hanger_dn,
        }
    }

    /// The value for a member's check: girder M2, rib M2, hanger ΔN.
    pub fn member(&self, member: Member) -> f64 {
        match member {
            Member::Girder => self.girder_m2_nm,
            Member::Arch => self.arch_m2_nm,
            Member::Hanger => self.hanger_dn_n,
        }
    }
}

/// One train at one speed (read back from shard files).
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Point {
    /// Train name.
    pub train: String,
    /// Speed, m/s.
    pub speed_mps: f64,
    /// km/h.
    pub kmh: f64,
    /// How its passage ended (ok or diverged).
    pub status: CaseStatus,
    /// Why it diverged.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub message: Option<String>,
    /// DAFs against the train's own quasi-static passage.
    pub daf: Dafs,
    /// The dynamic maxima.
    pub dynamic: Maxima,
    /// Largest girder vertical acceleration, low-passed to the check's band, m/s² (NaN
    /// where diverged).
    #[serde(deserialize_with = "super::read_back::number_or_nan")]
    pub acceleration_mps2: f64,
    /// The same without the filter, m/s².
    #[serde(deserialize_with = "super::read_back::number_or_nan")]
    pub acceleration_unfiltered_mps2: f64,
    /// Steps and time step.
    pub steps: usize,
    /// dt, s.
    pub dt_s: f64,
    /// Modes superposed (None: the direct method).
    pub modes: Option<usize>,
    /// The modal cut-off, Hz (None: the direct method).
    pub cutoff_hz: Option<f64>,
    /// Wall time, s.
    pub wall_s: f64,
}

impl Point {
    /// The DAFs of the table and CSV: girder U3 at midspan, girder M2, rib M2, hanger ΔN.
    pub fn main_dafs(&self) -> [Option<f64>; 4] {
        let d = &self.daf;
        [
            d.girder_u3_050,
            d.girder_m2_max,
            d.arch_m2_max,
            d.hanger_dn_max,
        ]
    }
}

/// A member's code factors and LM71 reference.
#[derive(Debug, Clone, Serialize)]
pub struct MemberCode {
    /// Which member.
    pub member: Member,
    /// LΦ, m.
    pub determinant_length_m: f64,
    /// Φ2.
    pub phi2: f64,
    /// Φ3.
    pub phi3: f64,
    /// Annex C at the line speed (n0 the first vertical frequency).
    pub real_train: RealTrain,
    /// LM71's static maximum of the member's response (M2 or ΔN).
    pub lm71_static: f64,
}

/// The governing check.
#[derive(Debug, Clone, Serialize)]
pub struct Check {
    /// What is checked.
    pub what: String,
    /// Utilisation (value over limit).
    pub ratio: f64,
    /// Where it peaks: train and speed.
    pub train: String,
    /// km/h.
    pub kmh: f64,
}

/// The whole envelope.
#[derive(Debug, Clone, Serialize)]
pub struct Envelope {
    /// Scenario name.
    pub scenario: String,
    /// Model.
    pub model: &'static str,
    /// The first vertical frequencies, Hz.
    pub vertical_hz: Vec<f64>,
    /// The acceleration check's band, Hz.
    pub band_hz: f64,
    /// The highest frequency the passages resolve: 10 steps per period, and the modal
    /// cut-off where modal, Hz.
    pub resolved_hz: f64,
    /// Line speed, km/h.
    pub line_kmh: f64,
    /// Every point, trains in order, speeds ascending.
    pub points: Vec<Point>,
    /// Per speed: the largest over the trains (the envelope) of the filtered acceleration
    /// and of each DAF and maximum.
    pub envelope: Vec<Point>,
    /// Resonance speeds n_k D / i per train with a coach length.
    pub resonances: Vec<(String, Vec<MarkedSpeed>)>,
    /// Cancellation speeds 2 n1 L / (2i − 1).
    pub cancellations: Vec<MarkedSpeed>,
    /// The members' code factors.
    pub members: Vec<MemberCode>,
    /// Every check's worst utilisation, the governing one first.
    pub checks: Vec<Check>,
}

/// A train's static passage (weight only, linear about the prestressed state) at front
/// positions every half girder element: on the reduced model's static response matrices
/// P K_T0⁻¹ E for the modal method (the same linear statics, without a solve per
/// position), on the whole model for the direct one.
pub fn static_passage(
    variant: &Variant,
    train: &Train,
    method: Method,
) -> Result<Vec<Sample>, Error> {
    let bridge = &variant.bridge;
    let model = &bridge.model;
    let element = model
        .girder_elements
        .iter()
        .map(|&e| model.beams[e].length)
        .fold(f64::INFINITY, f64::min);
    let step = 0.5 * element;
    let end = model.span + train.length();
    let count = (end / step).ceil() as usize;
    let times: Vec<f64> = (0..=count).map(|k| k as f64 * step).collect();
    let settings = TransientSettings::train(bridge, train, MassModel::Mfm.terms(), 1.0, true);
    match method {
        Method::Modal => {
            let cutoff = reduced::cutoff_hz(&settings, variant.facts.rule, model.span);
            let reduced = variant.facts.reduced(bridge, cutoff)?;
            Ok(reduced.quasi_static(bridge, &settings.load, &times, Recording::All))
        }
        Method::Direct => Ok(transient::quasi_static(
            bridge,
            &settings.load,
            &times,
            true,
        )?),
    }
}

/// The settings of a linearised passage of a train at `speed` m/s with the spec's model
/// and method.
fn point_settings(
    variant: &Variant,
    train: &Train,
    speed: f64,
    spec: &EnvelopeSpec,
) -> TransientSettings {
    TransientSettings {
        method: spec.method,
        ..TransientSettings::train(&variant.bridge, train, spec.model.terms(), speed, true)
    }
}

/// One linearised passage of a train at `speed` m/s with the spec's model and method, and
/// its evaluation against the peaks `reference` of the train's static passage.
pub fn run_point(
    variant: &Variant,
    train: &Train,
    speed: f64,
    spec: &EnvelopeSpec,
    reference: &Peaks,
    band_hz: f64,
    cancel: &dyn Fn() -> bool,
) -> Result<Point, Error> {
    let start = web_time::Instant::now();
    let settings = point_settings(variant, train, speed, spec);
    let cutoff = (spec.method == Method::Modal)
        .then(|| reduced::cutoff_hz(&settings, variant.facts.rule, variant.bridge.model.span));
    let mut stepper = variant.facts.stepper(&variant.bridge, settings)?;
    let diverged = passage::step_to_end(stepper.as_mut(), cancel)?;
    let progress = stepper.progress();
    let record = progress.record;
    let history = &record.history[..];
    let dt = record.dt;
    let dead = &variant.bridge.dead.hanger_forces;
    let (daf, dynamic, filtered, raw) = if diverged.is_none() {
        let nodes = history.first().map_or(0, |h| h.girder_a3.len());
        let (mut filtered, mut raw) = (0.0_f64, 0.0_f64);
        let filter = bridge_code::LowPass::new(history.len(), dt, band_hz);
        for j in 0..nodes {
            let series: Vec<f64> = history.iter().map(|h| h.girder_a3[j]).collect();
            raw = series.iter().fold(raw, |m, a| m.max(a.abs()));
            filtered = filter
                .apply(&series)
                .iter()
                .fold(filtered, |m, a| m.max(a.abs()));
        }
        let peaks = Peaks::of(history, dead);
        (peaks.dafs(reference), Maxima::of(&peaks), filtered, raw)
    } else {
        (Dafs::default(), Maxima::default(), f64::NAN, f64::NAN)
    };
    Ok(Point {
        train: train.name.clone(),
        speed_mps: speed,
        kmh: speed * 3.6,
        status: if diverged.is_some() {
            CaseStatus::Diverged
        } else {
            CaseStatus::Ok
        },
        message: diverged.map(|e| e.to_string()),
        daf,
        dynamic,
        acceleration_mps2: filtered,
        acceleration_unfiltered_mps2: raw,
        steps: record.steps,
        dt_s: dt,
        modes: progress.modes,
        cutoff_hz: cutoff,
        wall_s: start.elapsed().as_secs_f64(),
    })
}

/// The fastest speed an envelope runs or takes as its line speed, km/h (a train at
/// Mach 1.6; beyond it a number is a typing error, not a study).
pub const MAX_SPEED_KMH: f64 = 2000.0;

/// Whether `kmh` is a speed an envelope takes: 0 < v ≤ [`MAX_SPEED_KMH`].
pub fn speed_allowed(kmh: f64) -> bool {
    kmh.is_finite() && kmh > 0.0 && kmh <= MAX_SPEED_KMH
}

/// Checks the spec: at least one train and one speed, speeds and the line speed in
/// 0 < v ≤ [`MAX_SPEED_KMH`].
pub fn check_spec(spec: &EnvelopeSpec) -> Result<(), InputError> {
    if spec.trains.is_empty() {
        return Err(InputError::invalid(
            "trains",
            "none",
            "hslm-a, lm71, or a TOML file of [[axle]] tables",
        ));
    }
    let allowed = format!("speeds greater than 0 and at most {MAX_SPEED_KMH} km/h");
    if let Some(v) = spec.speeds_mps.iter().find(|v| !speed_allowed(**v * 3.6)) {
        return Err(InputError::invalid("speeds_mps", shown(v * 3.6), allowed));
    }
    if spec.speeds_mps.is_empty() {
        return Err(InputError::invalid(
            "speeds_mps",
            "none",
            "at least one speed",
        ));
    }
    if !speed_allowed(spec.line_speed_mps * 3.6) {
        return Err(InputError::invalid(
            "line_speed_mps",
            shown(spec.line_speed_mps * 3.6),
            format!("a speed greater than 0 and at most {MAX_SPEED_KMH} km/h"),
        ));
    }
    Ok(())
}

/// The members a scenario has: the girder always, the arch and hangers on a tied arch.
pub fn members(variant: &Variant) -> Vec<Member> {
    if variant.bridge.model.hangers.is_empty() {
        vec![Member::Girder]
    } else {
        vec![Member::Girder, Member::Arch, Member::Hanger]
    }
}

/// Runs every train at every speed in parallel (rayon); `tick` is called after each point
/// (a progress bar) and `cancel` polled between steps.
pub fn run(
    variant: &Variant,
    spec: &EnvelopeSpec,
    tick: &(dyn Fn() + Sync),
    cancel: &(dyn Fn() -> bool + Sync),
) -> Result<Envelope, Error> {
    let all: Vec<usize> = (0..spec.trains.len()).collect();
    let points = run_points(variant, spec, &all, tick, cancel)?;
    assemble(variant, spec, points)
}

/// The points of the trains `trains` (indices into the spec's) at every speed, trains in
/// that order, speeds ascending, in parallel (rayon): each train's static reference
/// passage and its peaks once, then its passages.
pub fn run_points(
    variant: &Variant,
    spec: &EnvelopeSpec,
    trains: &[usize],
    tick: &(dyn Fn() + Sync),
    cancel: &(dyn Fn() -> bool + Sync),
) -> Result<Vec<Point>, Error> {
    check_spec(spec)?;
    let band_hz = bridge_code::acceleration_band_hz(&variant.facts.vertical_frequencies_hz());
    let cases: Vec<(usize, f64)> = (0..trains.len())
        .flat_map(|t| spec.speeds_mps.iter().map(move |&v| (t, v)))
        .collect();
    let settings: Vec<TransientSettings> = cases
        .iter()
        .map(|&(t, v)| point_settings(variant, &spec.trains[trains[t]], v, spec))
        .collect();
    variant.facts.prepare_reduced(&variant.bridge, &settings)?;
    let dead = &variant.bridge.dead.hanger_forces;
    let references: Vec<Peaks> = trains
        .par_iter()
        .map(|&t| {
            let passage = static_passage(variant, &spec.trains[t], spec.method)?;
            Ok::<_, Error>(Peaks::of(&passage, dead))
        })
        .collect::<Result<_, _>>()?;
    let results: Vec<Result<Point, Error>> = cases
        .par_iter()
        .map(|&(t, v)| {
            let out = run_point(
                variant,
                &spec.trains[trains[t]],
                v,
                spec,
                &references[t],
                band_hz,
                cancel,
            );
            tick();
            out
        })
        .collect();
    results.into_iter().collect()
}

/// The envelope of the points of every train at every speed ([`run_points`] of all the
/// trains, in order): the envelope over the trains, the code's factors with the static
/// LM71 reference, the resonance and cancellation speeds and the checks.
pub fn assemble(
    variant: &Variant,
    spec: &EnvelopeSpec,
    points: Vec<Point>,
) -> Result<Envelope, Error> {
    check_spec(spec)?;
    let bridge = &variant.bridge;
    let model = &bridge.model;
    let span = model.span;
    let vertical_hz = variant.facts.vertical_frequencies_hz();
    let band_hz = bridge_code::acceleration_band_hz(&vertical_hz);
    let envelope = envelope_of(&points, &spec.speeds_mps);
    // The code's factors and the static LM71 reference.
    let n0 = variant.facts.first_vertical_hz;
    let lm71 = Train::lm71_for_span(span, bridge.scenario.steel.gravity)?;
    let lm71_static = Maxima::of(&Peaks::of(
        &static_passage(variant, &lm71, spec.method)?,
        &bridge.dead.hanger_forces,
    ));
    let members: Vec<MemberCode> = members(variant)
        .into_iter()
        .map(|m| {
            let l_phi = m.determinant_length_of(bridge);
            MemberCode {
                member: m,
                determinant_length_m: l_phi,
                phi2: bridge_code::phi2(l_phi),
                phi3: bridge_code::phi3(l_phi),
                real_train: bridge_code::real_train(spec.line_speed_mps, l_phi, n0),
                lm71_static: lm71_static.member(m),
            }
        })
        .collect();
    let in_band: Vec<f64> = vertical_hz
        .iter()
        .copied()
        .filter(|&f| f <= band_hz)
        .collect();
    let resonances = spec
        .trains
        .iter()
        .filter_map(|t| {
            let d = t.coach_length?;
            let (lo, hi) = range(&spec.speeds_mps);
            Some((
                t.name.clone(),
                bridge_code::resonance_speeds(&in_band, d, lo, hi),
            ))
        })
        .collect();
    let (lo, hi) = range(&spec.speeds_mps);
    let cancellations =
        bridge_code::cancellation_speeds(&vertical_hz[..1.min(vertical_hz.len())], span, lo, hi);
    let checks = checks(&points, &members);
    let resolved_hz = points
        .iter()
        .map(|p| (0.1 / p.dt_s).min(p.cutoff_hz.unwrap_or(f64::INFINITY)))
        .fold(f64::INFINITY, f64::min);
    Ok(Envelope {
        scenario: bridge.scenario.name.clone(),
        model: spec.model.name(),
        vertical_hz,
        band_hz,
        resolved_hz,
        line_kmh: spec.line_speed_mps * 3.6,
        points,
        envelope,
        resonances,
        cancellations,
        members,
        checks,
    })
}

fn range(v: &[f64]) -> (f64, f64) {
    v.iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &x| {
            (lo.min(x), hi.max(x))
        })
}

fn max_opt(a: Option<f64>, b: Option<f64>) -> Option<f64> {
    match (a, b) {
        (Some(x), Some(y)) => Some(x.max(y)),
        (x, None) => x,
        (None, y) => y,
    }
}

/// Per speed, the largest value over the trains of every field.
fn envelope_of(points: &[Point], speeds: &[f64]) -> Vec<Point> {
    speeds
        .iter()
        .map(|&v| {
            let at: Vec<&Point> = points
                .iter()
                .filter(|p| p.speed_mps == v && p.status == CaseStatus::Ok)
                .collect();
            let mut e = Point {
                train: "envelope".into(),
                speed_mps: v,
                kmh: v * 3.6,
                status: if at.is_empty() {
                    CaseStatus::Diverged
                } else {
                    CaseStatus::Ok
                },
                message: None,
                daf: Dafs::default(),
                dynamic: Maxima::default(),
                acceleration_mps2: 0.0,
                acceleration_unfiltered_mps2: 0.0,
                steps: 0,
                dt_s: 0.0,
                modes: None,
                cutoff_hz: None,
                wall_s: 0.0,
            };
            for p in at {
                let (d, q) = (&mut e.daf, &p.daf);
                d.girder_u3_050 = max_opt(d.girder_u3_050, q.girder_u3_050);
                d.girder_u3_075 = max_opt(d.girder_u3_075, q.girder_u3_075);
                d.arch_u3_crown = max_opt(d.arch_u3_crown, q.arch_u3_crown);
                d.girder_m2_max = max_opt(d.girder_m2_max, q.girder_m2_max);
                d.girder_n_max = max_opt(d.girder_n_max, q.girder_n_max);
                d.arch_m2_max = max_opt(d.arch_m2_max, q.arch_m2_max);
                d.arch_n_max = max_opt(d.arch_n_max, q.arch_n_max);
                d.hanger_n_max = max_opt(d.hanger_n_max, q.hanger_n_max);
                d.hanger_dn_max = max_opt(d.hanger_dn_max, q.hanger_dn_max);
                d.hanger_n_per_hanger_max =
                    max_opt(d.hanger_n_per_hanger_max, q.hanger_n_per_hanger_max);
                d.hanger_dn_per_hanger_max =
                    max_opt(d.hanger_dn_per_hanger_max, q.hanger_dn_per_hanger_max);
                let (m, n) = (&mut e.dynamic, &p.dynamic);
                m.girder_u3_mid_m = m.girder_u3_mid_m.max(n.girder_u3_mid_m);
                m.girder_m2_nm = m.girder_m2_nm.max(n.girder_m2_nm);
                m.arch_m2_nm = m.arch_m2_nm.max(n.arch_m2_nm);
                m.hanger_dn_n = m.hanger_dn_n.max(n.hanger_dn_n);
                e.acceleration_mps2 = e.acceleration_mps2.max(p.acceleration_mps2);
                e.acceleration_unfiltered_mps2 = e
                    .acceleration_unfiltered_mps2
                    .max(p.acceleration_unfiltered_mps2);
                e.steps += p.steps;
                e.wall_s += p.wall_s;
            }
            e
        })
        .collect()
}

/// Every check's worst utilisation over the points, the largest first.
fn checks(points: &[Point], members: &[MemberCode]) -> Vec<Check> {
    let ok: Vec<&Point> = points
        .iter()
        .filter(|p| p.status == CaseStatus::Ok)
        .collect();
    let worst = |what: String, f: &dyn Fn(&Point) -> f64| -> Option<Check> {
        ok.iter()
            .map(|p| (f(p), *p))
            .filter(|(r, _)| r.is_finite())
            .max_by(|a, b| a.0.total_cmp(&b.0))
            .map(|(ratio, p)| Check {
                what,
                ratio,
                train: p.train.clone(),
                kmh: p.kmh,
            })
    };
    let mut out: Vec<Check> = Vec::new();
    out.extend(worst(
        format!(
            "deck acceleration / {} m/s² (ballasted)",
            bridge_code::BALLASTED_LIMIT
        ),
        &|p| p.acceleration_mps2 / bridge_code::BALLASTED_LIMIT,
    ));
    out.extend(worst(
        format!(
            "deck acceleration / {} m/s² (direct fastening)",
            bridge_code::DIRECT_FASTENING_LIMIT
        ),
        &|p| p.acceleration_mps2 / bridge_code::DIRECT_FASTENING_LIMIT,
    ));
    for m in members {
        let code = m.phi2 * m.lm71_static;
        if code <= 0.0 {
            continue;
        }
        let factor = 1.0 + 0.5 * m.real_train.phi_double_prime;
        out.extend(worst(
            format!(
                "{} (1 + φ''/2)·dynamic / (Φ2 = {:.3})·LM71",
                m.member.name(),
                m.phi2
            ),
            &|p| factor * p.dynamic.member(m.member) / code,
        ));
    }
    out.sort_by(|a, b| b.ratio.total_cmp(&a.ratio));
    out
}

/// The CSV header of [`csv`].
pub const CSV_HEADER: &str = "train,speed_mps,kmh,status,daf_girder_u3_0.50,daf_girder_m2_max,daf_arch_m2_max,daf_hanger_dn_max,daf_hanger_n_max,daf_hanger_n_per_hanger_max,daf_hanger_dn_per_hanger_max,girder_u3_mid_m,girder_m2_nm,arch_m2_nm,hanger_dn_n,acceleration_mps2,acceleration_unfiltered_mps2,steps,dt_s,wall_s";

/// Every point and then the envelope as CSV, one line each under [`CSV_HEADER`].
pub fn csv(e: &Envelope) -> String {
    let points = e.points.iter().chain(&e.envelope);
    crate::csv_text::text(CSV_HEADER, points.map(csv_fields))
}

/// The CSV fields of a point.
fn csv_fields(p: &Point) -> Vec<String> {
    let m = &p.dynamic;
    let d = &p.daf;
    let dafs = p
        .main_dafs()
        .into_iter()
        .chain([
            d.hanger_n_max,
            d.hanger_n_per_hanger_max,
            d.hanger_dn_per_hanger_max,
        ])
        .map(|x| x.map_or(String::new(), |v| format!("{v:.6}")))
        .collect::<Vec<_>>();
    let maxima = [
        m.girder_u3_mid_m,
        m.girder_m2_nm,
        m.arch_m2_nm,
        m.hanger_dn_n,
    ]
    .map(|v| format!("{v:.6e}"));
    let head = [
        p.train.clone(),
        format!("{:.4}", p.speed_mps),
        format!("{:.3}", p.kmh),
        p.status.name().to_string(),
    ];
    let tail = [
        format!("{:.5}", p.acceleration_mps2),
        format!("{:.5}", p.acceleration_unfiltered_mps2),
        p.steps.to_string(),
        format!("{:.6}", p.dt_s),
        format!("{:.4}", p.wall_s),
    ];
    [&head[..], &dafs, &maxima, &tail].concat()
}
