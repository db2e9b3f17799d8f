//! One passage of the strip from entry to the end of the observation period: the transient
//! run, its quasi-static reference, the DAFs and the spectrum of the acceleration at
//! X1/L = 0.75. The CLI's `run` and `sweep` and the visualiser all go through here.

use super::dynamic_amplification::{self, Dafs, Distributions};
use super::modal::{self, Mode};
use super::spectrum;
use crate::bridge::prestressed::PrestressedBridge;
use crate::bridge::responses::Sample;
use crate::error::{Error, SolverError};
use crate::solvers::reduced::{self, ReducedModel, ReducedTransient};
use crate::solvers::transient::{
    Method, Recording, StepOutcome, StepRule, Stepper, Transient, TransientSettings,
};
use serde::{Deserialize, Serialize};
use std::cell::OnceCell;
use std::sync::{Arc, Mutex, mpsc};

/// The slot of one cut-off's reduced model: empty until built, locked while it is built.
type Built = Arc<Mutex<Option<Arc<ReducedModel>>>>;

/// The modes a passage needs: the step rule's periods, f1 for α, and the frequencies the
/// spectrum's peaks are matched to.
#[derive(Debug, Clone)]
pub struct ModalFacts {
    /// The lowest modes (at least six).
    pub modes: Vec<Mode>,
    /// The time-step rule's periods.
    pub rule: StepRule,
    /// First vertical frequency f1, Hz.
    pub first_vertical_hz: f64,
    /// The reduced models asked for so far, one slot per cut-off (shared by the clones, so
    /// a sweep builds each once).
    reduced: Arc<Mutex<Vec<(f64, Built)>>>,
}

impl ModalFacts {
    /// [`Self::of`] with the base level's reduced model ([`Self::base_cutoff_hz`]) built
    /// beside the modes, on two threads where there are: its Lanczos run starts at once
    /// and is told its cut-off, once the sixth mode is known, at its first convergence
    /// check ([`ReducedModel::told`]). For a front end that builds the base level next
    /// (the app: its stability limit, then its curves' first points); a failure of the
    /// base level is left to its first use.
    pub fn with_base_level(bridge: &PrestressedBridge) -> Result<Self, Error> {
        let (tell, told) = mpsc::channel();
        let (facts, base) = rayon::join(
            move || {
                let facts = Self::of(bridge);
                // Fails only where the base level's build has ended already (its error).
                let _ = tell.send(facts.as_ref().ok().map(Self::base_cutoff_hz));
                facts
            },
            move || {
                let cutoff = OnceCell::new();
                ReducedModel::told(bridge, &|| {
                    *cutoff.get_or_init(|| told.recv().ok().flatten())
                })
            },
        );
        let facts = facts?;
        if let Ok(base) = base {
            let slot = Arc::new(Mutex::new(Some(Arc::new(base))));
            let mut slots = facts.reduced.lock().unwrap_or_else(|e| e.into_inner());
            slots.push((facts.base_cutoff_hz(), slot));
        }
        Ok(facts)
    }

    /// Computes the twelve lowest modes of the prestressed bridge.
    pub fn of(bridge: &PrestressedBridge) -> Result<Self, Error> {
        let modes = modal::modes(bridge, 12)?;
        let first_vertical_hz = modes
            .iter()
            .find(|m| m.class.is_vertical())
            .or(modes.first())
            .map_or(1.0, |m| m.frequency_hz);
        let sixth = modes.get(5).or(modes.last()).map_or(1.0, |m| m.period_s);
        Ok(Self {
            modes,
            rule: StepRule {
                sixth_period: sixth,
                fundamental_period: 1.0 / first_vertical_hz,
            },
            first_vertical_hz,
            reduced: Arc::default(),
        })
    }

    /// The frequencies of the vertical modes among [`Self::modes`], Hz, lowest first.
    pub fn vertical_frequencies_hz(&self) -> Vec<f64> {
        self.modes
            .iter()
            .filter(|m| m.class.is_vertical())
            .map(|m| m.frequency_hz)
            .collect()
    }

    /// The reduced model on the modes below `cutoff_hz`: built on first use, then shared.
    /// A front end that runs cases at several cut-offs asks for the highest first: the
    /// others are then restricted from it ([`ReducedModel::restricted`]).
    pub fn reduced(
        &self,
        bridge: &PrestressedBridge,
        cutoff_hz: f64,
    ) -> Result<Arc<ReducedModel>, Error> {
        reduced::check_cutoff(cutoff_hz)?;
        let slot = {
            let mut slots = self.reduced.lock().unwrap_or_else(|e| e.into_inner());
            match slots.iter().find(|(c, _)| *c == cutoff_hz) {
                Some((_, slot)) => Arc::clone(slot),
                None => {
                    let slot = Built::default();
                    slots.push((cutoff_hz, Arc::clone(&slot)));
                    slot
                }
            }
        };
        // Held while the model is built, so that parallel cases at this cut-off wait for
        // it while those at another build theirs.
        let mut model = slot.lock().unwrap_or_else(|e| e.into_inner());
        if let Some(m) = model.as_ref() {
            return Ok(Arc::clone(m));
        }
        // From the lowest higher cut-off built so far, where there is one (a slot being
        // built is passed over), without a Lanczos run of its own.
        let higher = {
            let slots = self.reduced.lock().unwrap_or_else(|e| e.into_inner());
            slots
                .iter()
                .filter(|(c, _)| *c > cutoff_hz)
                .filter_map(|(c, s)| Some((*c, s.try_lock().ok()?.as_ref().map(Arc::clone)?)))
                .min_by(|a, b| a.0.total_cmp(&b.0))
                .map(|(_, m)| m)
        };
        let built = Arc::new(match higher {
            Some(m) => m.restricted(bridge, cutoff_hz)?,
            None => ReducedModel::new(bridge, cutoff_hz)?,
        });
        *model = Some(Arc::clone(&built));
        Ok(built)
    }

    /// Builds the reduced model that the runs of `settings` need at the highest cut-off
    /// (those on the reduced model), so that every lower one is restricted from it
    /// instead of running Lanczos on its own ([`Self::reduced`]).
    pub fn prepare_reduced<'a>(
        &self,
        bridge: &PrestressedBridge,
        settings: impl IntoIterator<Item = &'a TransientSettings>,
    ) -> Result<(), Error> {
        let highest = settings
            .into_iter()
            .filter_map(|s| self.cutoff_hz(bridge, s))
            .reduce(f64::max);
        match highest {
            Some(cutoff) => self.reduced(bridge, cutoff).map(drop),
            None => Ok(()),
        }
    }

    /// The cut-off of the reduced model a run of `settings` is integrated on
    /// ([`reduced::cutoff_hz`]); None for the direct method.
    pub fn cutoff_hz(
        &self,
        bridge: &PrestressedBridge,
        settings: &TransientSettings,
    ) -> Option<f64> {
        (settings.method == Method::Modal)
            .then(|| reduced::cutoff_hz(settings, self.rule, bridge.model.span))
    }

    /// The lowest default cut-off, [`reduced::DEFAULT_CUTOFF_OVER_SIXTH`] f6, Hz: the
    /// quickest reduced model built, the one every slow enough passage runs on.
    pub fn base_cutoff_hz(&self) -> f64 {
        reduced::DEFAULT_CUTOFF_OVER_SIXTH / self.rule.sixth_period
    }

    /// The stepper of a run: [`Transient`], or [`ReducedTransient`] on this bridge's
    /// reduced model at the settings' cut-off.
    pub fn stepper(
        &self,
        bridge: &Arc<PrestressedBridge>,
        settings: TransientSettings,
    ) -> Result<Box<dyn Stepper + Send>, Error> {
        Ok(match self.cutoff_hz(bridge, &settings) {
            None => Box::new(Transient::new(Arc::clone(bridge), settings, self.rule)?),
            Some(cutoff) => {
                let model = self.reduced(bridge, cutoff)?;
                Box::new(ReducedTransient::new(
                    Arc::clone(bridge),
                    settings,
                    self.rule,
                    model,
                )?)
            }
        })
    }

    /// The moving mass's stability limit of the whole span loaded with `lambda` kg/m
    /// ([`ReducedModel::stability_limit`]) on the reduced model at the lowest default
    /// cut-off, m/s.
    pub fn stability_limit(
        &self,
        bridge: &PrestressedBridge,
        lambda: f64,
    ) -> Result<Option<f64>, Error> {
        Ok(self
            .reduced(bridge, self.base_cutoff_hz())?
            .stability_limit(lambda))
    }

    /// α = c / (2 f1 L).
    pub fn alpha(&self, speed: f64, span: f64) -> f64 {
        speed / (2.0 * self.first_vertical_hz * span)
    }
}

/// A spectral peak of the acceleration and the mode it matches.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Peak {
    /// Frequency, Hz.
    pub frequency_hz: f64,
    /// Amplitude, m/s².
    pub amplitude: f64,
    /// The nearest mode within the spectrum's resolution (1-based), if any.
    pub mode: Option<usize>,
}

/// Everything a passage produced.
#[derive(Debug, Clone)]
pub struct PassageResult {
    /// Time step, s.
    pub dt: f64,
    /// Steps taken.
    pub steps: usize,
    /// Why it stopped early, if it did.
    pub diverged: Option<SolverError>,
    /// DAFs (None where the run diverged).
    pub dafs: Option<Dafs>,
    /// DAF distributions (None where the run diverged or recorded the scalar probes alone).
    pub distributions: Option<Distributions>,
    /// Peaks of the amplitude spectrum of the girder acceleration at X1/L = 0.75.
    pub peaks: Vec<Peak>,
    /// The recorded responses.
    pub history: Vec<Sample>,
    /// The quasi-static reference at the same load positions.
    pub reference: Vec<Sample>,
    /// Modes superposed (None: the direct method).
    pub modes: Option<usize>,
    /// Wall-clock time, s.
    pub wall_s: f64,
}

impl PassageResult {
    /// A passage that was not run: no step, no DAF.
    pub fn not_run() -> Self {
        Self {
            dt: 0.0,
            steps: 0,
            diverged: None,
            dafs: None,
            distributions: None,
            peaks: Vec::new(),
            history: Vec::new(),
            reference: Vec::new(),
            modes: None,
            wall_s: 0.0,
        }
    }
}

/// Runs a whole passage with the settings' method. `cancel` is polled between steps
/// (Ctrl-C in sweeps).
pub fn run(
    bridge: Arc<PrestressedBridge>,
    facts: &ModalFacts,
    settings: TransientSettings,
    cancel: &dyn Fn() -> bool,
) -> Result<PassageResult, Error> {
    let start = web_time::Instant::now();
    let linearised = settings.linearised;
    let mut stepper = facts.stepper(&bridge, settings)?;
    let diverged = step_to_end(stepper.as_mut(), cancel)?;
    evaluate(
        &bridge,
        facts,
        stepper.as_ref(),
        linearised,
        diverged,
        start,
    )
}

/// Steps a run to the end of its observation period; `Ok(Some(e))` where it diverged,
/// `Err` where `cancel` stopped it (polled between steps).
pub fn step_to_end(
    transient: &mut dyn Stepper,
    cancel: &dyn Fn() -> bool,
) -> Result<Option<SolverError>, Error> {
    loop {
        if cancel() {
            let record = transient.progress().record;
            return Err(SolverError::Cancelled {
                time: record.time,
                step: record.steps,
            }
            .into());
        }
        if let Advance::Ended(diverged) = advance(transient) {
            return Ok(diverged);
        }
    }
}

/// What one step of a run came to.
#[derive(Debug)]
pub enum Advance {
    /// It took a step.
    Stepped,
    /// It has ended: at the end of its observation period (None), or diverged.
    Ended(Option<SolverError>),
}

/// Advances a run by one step.
pub fn advance(transient: &mut dyn Stepper) -> Advance {
    match transient.step() {
        Ok(StepOutcome::Advanced { .. }) => Advance::Stepped,
        Ok(StepOutcome::Finished) => Advance::Ended(None),
        Err(e) => Advance::Ended(Some(e)),
    }
}

/// Evaluates a run that has ended (at the end of its observation period, or `diverged`):
/// its quasi-static reference (linear where `linearised`), DAFs, distributions and
/// spectral peaks; `start` is when the passage's wall-clock time began.
pub fn evaluate(
    bridge: &PrestressedBridge,
    facts: &ModalFacts,
    transient: &dyn Stepper,
    linearised: bool,
    diverged: Option<SolverError>,
    start: web_time::Instant,
) -> Result<PassageResult, Error> {
    let progress = transient.progress();
    let history = progress.record.history.to_vec();
    let (dafs, distributions, reference, peaks) = if diverged.is_none() {
        let times: Vec<f64> = history.iter().map(|s| s.time).collect();
        let reference = transient.quasi_static(bridge, &times, linearised)?;
        let dead = &bridge.dead.hanger_forces;
        let dafs = dynamic_amplification::dafs(&history, &reference, dead);
        // The fields are recorded only where everything is.
        let distributions = (progress.record.settings.record == Recording::All)
            .then(|| dynamic_amplification::distributions(bridge, &history, &reference, dead));
        let acc: Vec<f64> = history.iter().map(|s| s.girder_a3_075).collect();
        let peaks = match spectrum::amplitude_spectrum(&acc, progress.record.dt) {
            Ok(s) => {
                let found = s.peaks(6, 0.05);
                let modal: Vec<f64> = facts.modes.iter().map(|m| m.frequency_hz).collect();
                let matched = spectrum::match_to_modes(&found, &modal, s.resolution_hz);
                found
                    .iter()
                    .zip(matched)
                    .map(|(p, m)| Peak {
                        frequency_hz: p.frequency_hz,
                        amplitude: p.amplitude,
                        mode: m.map(|i| i + 1),
                    })
                    .collect()
            }
            Err(_) => Vec::new(),
        };
        (Some(dafs), distributions, reference, peaks)
    } else {
        (None, None, Vec::new(), Vec::new())
    };
    Ok(PassageResult {
        dt: progress.record.dt,
        steps: progress.record.steps,
        diverged,
        dafs,
        distributions,
        peaks,
        history,
        reference,
        modes: progress.modes,
        wall_s: start.elapsed().as_secs_f64(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scenario::Scenario;

    #[test]
    fn the_base_level_built_beside_the_modes_is_the_one_built_after_them() {
        // Its Lanczos run is told its cut-off at its first convergence check, once the
        // modes are found: it must hold the same model, bit for bit (Debug prints each
        // value's shortest round trip), as a build at that cut-off.
        let scenario = Scenario::load("beam", &[]).unwrap_or_else(|e| panic!("{e}"));
        let bridge = PrestressedBridge::new(&scenario).unwrap_or_else(|e| panic!("{e}"));
        let facts = ModalFacts::with_base_level(&bridge).unwrap_or_else(|e| panic!("{e}"));
        let plain = ModalFacts::of(&bridge).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(format!("{:?}", facts.modes), format!("{:?}", plain.modes));
        let built = |f: &ModalFacts| f.reduced.lock().map_or(0, |slots| slots.len());
        assert_eq!((built(&facts), built(&plain)), (1, 0));
        let cutoff = facts.base_cutoff_hz();
        let [beside, after] = [&facts, &plain].map(|f| {
            let model = f.reduced(&bridge, cutoff).unwrap_or_else(|e| panic!("{e}"));
            format!("{model:?}")
        });
        assert!(beside == after);
    }
}
