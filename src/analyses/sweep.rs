//! Cases and sweeps: a case is one passage (mass model, speed, strip length) on one
//! variant of a scenario (its `--set` overrides); a sweep is many cases, run in parallel.

use super::dynamic_amplification::Dafs;
use super::passage::{self, Advance, ModalFacts, PassageResult, Peak};
use crate::bridge::prestressed::PrestressedBridge;
use crate::error::SolverError;
use crate::error::{Error, InputError};
use crate::loads::MovingLoad;
use crate::loads::axle_train::{Axle, AxleTrain};
use crate::loads::moving_strip::MassModel;
use crate::scenario::Scenario;
use crate::solvers::transient::{self, Integration, Recording, Stepper, TransientSettings};
use serde::{Deserialize, Serialize};
use std::sync::Arc;

/// How a speed is given.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Speed {
    /// Normalised speed ϑ (paper eq. 13), tied-arch scenarios only.
    Theta(f64),
    /// m/s.
    MetresPerSecond(f64),
    /// km/h.
    Kmh(f64),
    /// α = c / (2 f1 L), f1 the first vertical frequency.
    Alpha(f64),
}

/// A built, prestressed variant of a scenario with its modes.
#[derive(Debug, Clone)]
pub struct Variant {
    /// The `--set` overrides that make this variant.
    pub sets: Vec<String>,
    /// The prestressed bridge.
    pub bridge: Arc<PrestressedBridge>,
    /// Its modes.
    pub facts: ModalFacts,
}

impl Variant {
    /// Loads, builds and prestresses a scenario with overrides, and finds its modes.
    pub fn new(scenario: &str, sets: &[String]) -> Result<Self, Error> {
        Self::built(scenario, sets, ModalFacts::of)
    }

    /// [`Self::new`] with the base level's reduced model built beside the modes
    /// ([`ModalFacts::with_base_level`]), for a study of many cases: its stability check
    /// and its slowest cases are on that level.
    pub fn with_base_level(scenario: &str, sets: &[String]) -> Result<Self, Error> {
        Self::built(scenario, sets, ModalFacts::with_base_level)
    }

    fn built(
        scenario: &str,
        sets: &[String],
        facts: fn(&PrestressedBridge) -> Result<ModalFacts, Error>,
    ) -> Result<Self, Error> {
        let s = Scenario::load(scenario, sets)?;
        let bridge = PrestressedBridge::new(&s)?;
        let facts = facts(&bridge)?;
        Ok(Self {
            sets: sets.to_vec(),
            bridge: Arc::new(bridge),
            facts,
        })
    }

    /// The speed in m/s and ϑ (where the scenario defines it).
    pub fn speed(&self, speed: Speed) -> Result<(f64, Option<f64>), InputError> {
        let scale = self.bridge.properties.as_ref().map(|p| p.speed_scale);
        let span = self.bridge.model.span;
        let c = match speed {
            Speed::Theta(t) => {
                let s = scale.ok_or_else(|| {
                    InputError::invalid("theta", t, "a tied-arch scenario (ϑ of eq. 13 needs the hangers); otherwise a speed in m/s or km/h, or α")
                })?;
                t * s
            }
            Speed::MetresPerSecond(v) => v,
            Speed::Kmh(k) => k / 3.6,
            Speed::Alpha(a) => a * 2.0 * self.facts.first_vertical_hz * span,
        };
        if !(c.is_finite() && c > 0.0) {
            return Err(InputError::invalid(
                "speed",
                c,
                "a speed greater than 0 m/s",
            ));
        }
        Ok((c, scale.map(|s| c / s)))
    }
}

/// One passage to run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Case {
    /// The moving-load model.
    pub model: MassModel,
    /// The speed.
    pub speed: Speed,
    /// L_p / L (None: the scenario's).
    pub lp_ratio: Option<f64>,
    /// How it is integrated.
    pub integration: Integration,
}

/// What a case runs: its transient settings, speed (m/s), ϑ (where the scenario has
/// one) and L_p / L (the train's length over the span for a train).
struct CaseSettings {
    settings: TransientSettings,
    speed: f64,
    theta: Option<f64>,
    lp_ratio: f64,
}

impl Case {
    /// Its settings on `variant`, with the scenario's strip or a train of `axles`.
    fn settings(&self, variant: &Variant, axles: Option<&[Axle]>) -> Result<CaseSettings, Error> {
        let scenario = &variant.bridge.scenario;
        let (speed, theta) = variant.speed(self.speed)?;
        let lp_ratio = self.lp_ratio.unwrap_or(scenario.load.lp_ratio);
        if !(lp_ratio.is_finite() && lp_ratio > 0.0 && lp_ratio <= 10.0) {
            return Err(InputError::invalid(
                "lp_ratio",
                lp_ratio,
                "a number greater than 0 and at most 10",
            )
            .into());
        }
        let mut settings = TransientSettings::strip(
            &variant.bridge,
            self.model.terms(),
            speed,
            lp_ratio,
            self.integration.linearised(),
        );
        settings.method = self.integration.method();
        let mut lp_ratio = lp_ratio;
        if let Some(axles) = axles {
            let train = AxleTrain {
                axles: axles.to_vec(),
                speed,
                eccentricity: scenario.load.eccentricity,
                gravity: scenario.steel.gravity,
                terms: self.model.terms(),
            };
            lp_ratio = train.length() / variant.bridge.model.span;
            settings.load = MovingLoad::Axles(train);
        }
        Ok(CaseSettings {
            settings,
            speed,
            theta,
            lp_ratio,
        })
    }
}

impl CaseSettings {
    /// The moving mass's stability limit with the whole span loaded, m/s (a strip with the
    /// centripetal term, [`ModalFacts::stability_limit`]), and the same limit again where
    /// this case's strip covers the whole span and runs faster: past it no DAF is a design
    /// value, and the case is not run.
    fn stability(&self, variant: &Variant) -> Result<(Option<f64>, Option<f64>), Error> {
        let limit = match &self.settings.load {
            MovingLoad::Strip(strip) if strip.terms.centripetal => {
                variant.facts.stability_limit(&variant.bridge, strip.mass)?
            }
            _ => None,
        };
        let unstable = limit.filter(|&c| self.lp_ratio >= 1.0 && self.settings.load.speed() > c);
        Ok((limit, unstable))
    }
}

/// Builds the reduced model the `cases` (on `variant`, each with the strip or a train of
/// its axles) need at the highest cut-off ([`ModalFacts::prepare_reduced`]). A case past
/// the moving mass's stability limit is not run ([`CaseRun::start`]), so its cut-off does
/// not count; a case that cannot be set up is passed over (it fails with its own error when
/// run).
pub fn prepare<'a>(
    variant: &Variant,
    cases: impl IntoIterator<Item = (&'a Case, Option<&'a [Axle]>)>,
) -> Result<(), Error> {
    let settings: Vec<TransientSettings> = cases
        .into_iter()
        .filter_map(|(case, axles)| {
            let settings = case.settings(variant, axles).ok()?;
            let (_, unstable) = settings.stability(variant).ok()?;
            unstable.is_none().then_some(settings.settings)
        })
        .collect();
    variant.facts.prepare_reduced(&variant.bridge, &settings)
}

/// The cut-off of the reduced model `case` (on `variant`, with the strip or a train of
/// `axles`) runs on ([`ModalFacts::cutoff_hz`]); None where it is integrated on the full
/// model or cannot be set up (it fails with its own error when run).
pub fn cutoff_hz(variant: &Variant, case: &Case, axles: Option<&[Axle]>) -> Option<f64> {
    let settings = case.settings(variant, axles).ok()?.settings;
    variant.facts.cutoff_hz(&variant.bridge, &settings)
}

/// A case's result row: the fields of `tiedarch run --json` (read back from shard files).
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Row {
    /// Scenario name.
    pub scenario: String,
    /// The variant's overrides.
    pub sets: Vec<String>,
    /// Mass model.
    #[serde(deserialize_with = "super::read_back::interned")]
    pub model: super::read_back::Name,
    /// ϑ (tied-arch scenarios).
    pub theta: Option<f64>,
    /// Speed, m/s.
    pub speed_mps: f64,
    /// Speed, km/h.
    pub kmh: f64,
    /// L_p / L.
    pub lp_ratio: f64,
    /// Steps taken.
    pub steps: usize,
    /// Time step, s.
    pub dt_s: f64,
    /// Generalized-α ρ∞ and its derived parameters.
    pub rho_inf: f64,
    /// αm.
    pub alpha_m: f64,
    /// αf.
    pub alpha_f: f64,
    /// β.
    pub beta: f64,
    /// γ.
    pub gamma: f64,
    /// Whether the tangent was frozen.
    pub linearised: bool,
    /// "direct" or "modal".
    #[serde(deserialize_with = "super::read_back::interned")]
    pub method: super::read_back::Name,
    /// Modes superposed (modal method only).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub modes: Option<usize>,
    /// The DAFs (empty where diverged).
    pub daf: Dafs,
    /// α = c / (2 f1 L).
    pub alpha: f64,
    /// Peaks of the spectrum of the acceleration at X1/L = 0.75, Hz.
    pub peak_frequencies_hz: Vec<f64>,
    /// The same peaks with their amplitudes and the modes they match.
    pub peaks: Vec<Peak>,
    /// The moving mass's stability limit with the whole span loaded, m/s (strips with the
    /// centripetal term).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub stability_limit_mps: Option<f64>,
    /// The same as ϑ (tied-arch scenarios).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub stability_limit_theta: Option<f64>,
    /// How the case ended.
    pub status: CaseStatus,
    /// Why it diverged.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub message: Option<String>,
    /// Wall-clock time of the passage, s.
    pub wall_s: f64,
}

/// How a case (a passage of a sweep or an envelope) ended; written as `ok`, `diverged`
/// or `unstable` in the CSV and JSON.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum CaseStatus {
    /// It ran to its end: its DAFs are results.
    Ok,
    /// Its response diverged (the row's message says where and why).
    Diverged,
    /// A whole-span strip past the moving mass's stability limit: not run.
    Unstable,
}

impl CaseStatus {
    /// Its name in the CSV and JSON.
    pub fn name(self) -> &'static str {
        match self {
            Self::Ok => "ok",
            Self::Diverged => "diverged",
            Self::Unstable => "unstable",
        }
    }
}

/// The grid A, A + STEP, … up to B (B included where the steps reach it within a tenth
/// of a step), for the A:B:STEP ranges of the CLI and the app.
pub fn grid(from: f64, to: f64, step: f64) -> Vec<f64> {
    let count = ((to - from) / step + 0.1).floor().max(0.0) as usize;
    (0..=count).map(|i| from + step * i as f64).collect()
}

/// Runs one case with the scenario's strip.
pub fn run_case(
    variant: &Variant,
    case: &Case,
    cancel: &dyn Fn() -> bool,
) -> Result<(Row, PassageResult), Error> {
    run_case_with(variant, case, None, cancel)
}

/// Runs one case with the scenario's strip, or with a train of axles in its place (L_p/L
/// is then the train's length over the span).
pub fn run_case_with(
    variant: &Variant,
    case: &Case,
    axles: Option<&[Axle]>,
    cancel: &dyn Fn() -> bool,
) -> Result<(Row, PassageResult), Error> {
    let mut run = CaseRun::start(variant, case, axles, Recording::All)?;
    run.run_to_end(cancel)?;
    run.finish(variant)
}

/// A case under way: its passage is stepped by the caller (a sweep to the end, the
/// visualiser's curves a frame's budget at a time), then evaluated into its row.
pub struct CaseRun {
    /// The row so far: everything but the passage's results.
    row: Row,
    /// The passage (None: not run, past the stability limit).
    stepper: Option<Box<dyn Stepper + Send>>,
    /// The stability limit it is past, m/s.
    unstable: Option<f64>,
    /// Whether the passage has ended.
    ended: bool,
    /// Why it stopped early.
    diverged: Option<SolverError>,
    start: web_time::Instant,
}

impl CaseRun {
    /// Prepares a case recording `record`: its settings, the stability check, the stepper
    /// at rest.
    pub fn start(
        variant: &Variant,
        case: &Case,
        axles: Option<&[Axle]>,
        record: Recording,
    ) -> Result<Self, Error> {
        let start = web_time::Instant::now();
        let scenario = &variant.bridge.scenario;
        let case_settings = case.settings(variant, axles)?;
        let (stability_limit, unstable) = case_settings.stability(variant)?;
        let CaseSettings {
            mut settings,
            speed,
            theta,
            lp_ratio,
        } = case_settings;
        let linearised = settings.linearised;
        settings.record = record;
        let ga = transient::integrator(settings.rho_inf)?;
        let method = settings.method;
        let stepper = match unstable {
            Some(_) => None,
            None => Some(variant.facts.stepper(&variant.bridge, settings)?),
        };
        let speed_scale = variant.bridge.properties.as_ref().map(|p| p.speed_scale);
        let row = Row {
            scenario: scenario.name.clone(),
            sets: variant.sets.clone(),
            model: case.model.name(),
            theta,
            speed_mps: speed,
            kmh: speed * 3.6,
            lp_ratio,
            steps: 0,
            dt_s: 0.0,
            rho_inf: ga.rho_inf,
            alpha_m: ga.alpha_m,
            alpha_f: ga.alpha_f,
            beta: ga.beta,
            gamma: ga.gamma,
            linearised,
            method: method.name(),
            modes: None,
            daf: Dafs::default(),
            alpha: variant.facts.alpha(speed, variant.bridge.model.span),
            peak_frequencies_hz: Vec::new(),
            peaks: Vec::new(),
            stability_limit_mps: stability_limit,
            stability_limit_theta: stability_limit.zip(speed_scale).map(|(c, s)| c / s),
            status: if unstable.is_some() {
                CaseStatus::Unstable
            } else {
                CaseStatus::Ok
            },
            message: unstable.map(|c| format!(
                "beyond the moving mass's stability limit with the whole span loaded, c = {c:.1} m/s{}: past it the centripetal term λc² leaves the loaded bridge no stable equilibrium, so no DAF is a design value (none computed)",
                speed_scale.map_or(String::new(), |s| format!(" (ϑ = {:.3})", c / s))
            )),
            wall_s: 0.0,
        };
        Ok(Self {
            ended: stepper.is_none(),
            row,
            stepper,
            unstable,
            diverged: None,
            start,
        })
    }

    /// Steps the passage to its end; `Err` where `cancel` stopped it (polled between
    /// steps).
    pub fn run_to_end(&mut self, cancel: &dyn Fn() -> bool) -> Result<(), Error> {
        if let Some(stepper) = self.stepper.as_mut().filter(|_| !self.ended) {
            self.diverged = passage::step_to_end(stepper.as_mut(), cancel)?;
            self.ended = true;
        }
        Ok(())
    }

    /// Advances the passage by one step; false once it has ended (or was never run).
    pub fn step(&mut self) -> bool {
        let Some(stepper) = self.stepper.as_mut().filter(|_| !self.ended) else {
            return false;
        };
        match passage::advance(stepper.as_mut()) {
            Advance::Stepped => true,
            Advance::Ended(diverged) => {
                self.diverged = diverged;
                self.ended = true;
                false
            }
        }
    }

    /// Evaluates the ended passage into the case's row and result (a passage not yet
    /// ended is evaluated where it stands).
    pub fn finish(self, variant: &Variant) -> Result<(Row, PassageResult), Error> {
        let mut row = self.row;
        let result = match self.stepper {
            None => PassageResult::not_run(),
            Some(stepper) => passage::evaluate(
                &variant.bridge,
                &variant.facts,
                stepper.as_ref(),
                row.linearised,
                self.diverged,
                self.start,
            )?,
        };
        row.steps = result.steps;
        row.dt_s = result.dt;
        row.modes = result.modes;
        row.daf = result.dafs.clone().unwrap_or_default();
        row.peak_frequencies_hz = result.peaks.iter().map(|p| p.frequency_hz).collect();
        row.peaks = result.peaks.clone();
        if self.unstable.is_none()
            && let Some(e) = &result.diverged
        {
            row.status = CaseStatus::Diverged;
            row.message = Some(e.to_string());
        }
        row.wall_s = result.wall_s;
        Ok((row, result))
    }
}

/// The CSV header of [`csv`].
pub const CSV_HEADER: &str = "scenario,sets,model,theta,speed_mps,kmh,lp_ratio,alpha,status,daf_girder_u3_0.50,daf_girder_u3_0.75,daf_arch_u3_crown,daf_girder_m2_max,daf_girder_n_max,daf_arch_m2_max,daf_arch_n_max,daf_hanger_n_max,daf_hanger_dn_max,daf_hanger_n_per_hanger_max,daf_hanger_dn_per_hanger_max,steps,dt_s,wall_s,method,modes";

/// The rows as CSV, one line each under [`CSV_HEADER`].
pub fn csv(rows: &[Row]) -> String {
    crate::csv_text::text(CSV_HEADER, rows.iter().map(csv_fields))
}

/// The CSV fields of a row (empty where a value is missing).
fn csv_fields(r: &Row) -> [String; 25] {
    let o = |x: Option<f64>| x.map_or(String::new(), |v| format!("{v:.6}"));
    let d = &r.daf;
    [
        r.scenario.clone(),
        r.sets.join(" "),
        r.model.to_string(),
        o(r.theta),
        format!("{:.4}", r.speed_mps),
        format!("{:.3}", r.kmh),
        format!("{}", r.lp_ratio),
        format!("{:.5}", r.alpha),
        r.status.name().to_string(),
        o(d.girder_u3_050),
        o(d.girder_u3_075),
        o(d.arch_u3_crown),
        o(d.girder_m2_max),
        o(d.girder_n_max),
        o(d.arch_m2_max),
        o(d.arch_n_max),
        o(d.hanger_n_max),
        o(d.hanger_dn_max),
        o(d.hanger_n_per_hanger_max),
        o(d.hanger_dn_per_hanger_max),
        r.steps.to_string(),
        format!("{:.6}", r.dt_s),
        format!("{:.4}", r.wall_s),
        r.method.to_string(),
        r.modes.map_or(String::new(), |m| m.to_string()),
    ]
}

#[cfg(test)]
mod tests {
    use super::CaseStatus;

    #[test]
    fn a_case_status_is_written_by_the_same_name_in_the_csv_and_the_json() {
        for status in [CaseStatus::Ok, CaseStatus::Diverged, CaseStatus::Unstable] {
            let json = serde_json::to_string(&status).unwrap();
            assert_eq!(json, format!("\"{}\"", status.name()));
            assert_eq!(serde_json::from_str::<CaseStatus>(&json).unwrap(), status);
        }
    }
}
