//! The code check's envelope as a typed job of the solver worker: the UI sends
//! [`super::solver::Command::StartEnvelope`] with a [`JobId`] of its own and the tab's
//! [`EnvelopeInputs`], and [`super::solver::Command::CancelEnvelope`] with that id; the
//! worker starts the envelope (`tiedarch::analyses::envelope::run`, the same as `tiedarch
//! envelope`) on a thread of its own (rayon inside) on the bridge it holds at that moment,
//! tags the job with that bridge's generation, and publishes its progress and its outcome
//! in the snapshot ([`EnvelopeJobs`]). An envelope is therefore always the bridge's it was
//! started on, whatever bridge is current when it ends.
//!
//! A page has no threads: there the start is refused (the tab does not offer it).

use crate::analyses::envelope::{self, Envelope, EnvelopeSpec};
use crate::analyses::passage::ModalFacts;
use crate::analyses::sweep::{Variant, grid};
use crate::bridge::prestressed::PrestressedBridge;
use crate::loads::moving_strip::MassModel;
use crate::loads::trains::{HSLM_A, Train};
use crate::scenario::Method;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::mpsc::{self, Receiver};
use web_time::Instant;

/// Which trains the envelope runs.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TrainSet {
    /// HSLM-A1 … A10.
    HslmA,
    /// LM71 alone.
    Lm71,
}

impl TrainSet {
    /// The set in words.
    pub fn label(self) -> &'static str {
        match self {
            Self::HslmA => "HSLM-A1 … A10",
            Self::Lm71 => "LM71",
        }
    }

    /// How many trains the set holds.
    pub fn count(self) -> usize {
        match self {
            Self::HslmA => HSLM_A.len(),
            Self::Lm71 => 1,
        }
    }

    fn trains(self, span: f64, gravity: f64) -> Result<Vec<Train>, String> {
        match self {
            Self::HslmA => Ok(Train::hslm_a_all(gravity)),
            Self::Lm71 => Train::lm71_for_span(span, gravity)
                .map(|t| vec![t])
                .map_err(|e| e.to_string()),
        }
    }
}

/// The envelope's inputs as the tab edits them.
#[derive(Debug, Clone, PartialEq)]
pub struct EnvelopeInputs {
    /// Trains.
    pub trains: TrainSet,
    /// Lowest speed, km/h.
    pub from_kmh: f64,
    /// Highest speed, km/h.
    pub to_kmh: f64,
    /// Speed step, km/h.
    pub step_kmh: f64,
    /// Line speed, km/h (Annex C's factor is taken there).
    pub line_kmh: f64,
    /// Modal superposition (fast) or the direct solver.
    pub method: Method,
}

impl Default for EnvelopeInputs {
    /// The README's envelope, coarser: 150 … 420 km/h every 10 km/h, line speed 350 km/h.
    fn default() -> Self {
        Self {
            trains: TrainSet::HslmA,
            from_kmh: 150.0,
            to_kmh: 420.0,
            step_kmh: 10.0,
            line_kmh: 350.0,
            method: Method::Modal,
        }
    }
}

impl EnvelopeInputs {
    /// The speeds, m/s, or what is wrong with the range (field, value, what is allowed).
    pub fn speeds_mps(&self) -> Result<Vec<f64>, String> {
        let ok = envelope::speed_allowed;
        if !ok(self.from_kmh) || !ok(self.to_kmh) || self.to_kmh < self.from_kmh {
            return Err(format!(
                "speeds {} … {} km/h: allowed 0 < from ≤ to ≤ {} km/h",
                self.from_kmh,
                self.to_kmh,
                envelope::MAX_SPEED_KMH
            ));
        }
        if !(self.step_kmh.is_finite() && self.step_kmh >= 1.0) {
            return Err(format!(
                "step {} km/h: allowed at least 1 km/h",
                self.step_kmh
            ));
        }
        let kmh = grid(self.from_kmh, self.to_kmh, self.step_kmh);
        if kmh.len() > 200 {
            return Err(format!("{} speeds: allowed at most 200", kmh.len()));
        }
        Ok(kmh.into_iter().map(|v| v / 3.6).collect())
    }

    /// The envelope's specification on the bridge `bridge`, or why it is refused.
    fn spec(&self, bridge: &PrestressedBridge) -> Result<EnvelopeSpec, String> {
        let speeds_mps = self.speeds_mps()?;
        let trains = self
            .trains
            .trains(bridge.model.span, bridge.scenario.steel.gravity)?;
        let spec = EnvelopeSpec {
            trains,
            speeds_mps,
            line_speed_mps: self.line_kmh / 3.6,
            model: MassModel::Mfm,
            method: self.method,
        };
        envelope::check_spec(&spec).map_err(|e| e.to_string())?;
        Ok(spec)
    }
}

/// A job's id: the UI numbers the jobs it asks for, upwards.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Default)]
pub struct JobId(pub u64);

/// A running envelope as published.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct EnvelopeProgress {
    /// The job.
    pub job: JobId,
    /// Passages done.
    pub done: usize,
    /// Passages in all.
    pub total: usize,
}

/// A finished envelope as published.
#[derive(Debug, Clone)]
pub struct FinishedEnvelope {
    /// The bridge it was run on (`Snapshot::bridge_generation` when it was started).
    pub generation: u64,
    /// The envelope.
    pub envelope: Arc<Envelope>,
    /// Its wall time, s.
    pub wall_s: f64,
}

/// The code check's jobs as the worker publishes them in every snapshot.
#[derive(Debug, Clone, Default)]
pub struct EnvelopeJobs {
    /// The newest job the worker has taken (started, or refused at once).
    pub taken: Option<JobId>,
    /// The job running now.
    pub running: Option<EnvelopeProgress>,
    /// The last finished envelope.
    pub finished: Option<FinishedEnvelope>,
    /// The last refusal or failure (a cancelled run's included), and the bridge
    /// generation it was of.
    pub error: Option<(u64, String)>,
}

impl EnvelopeJobs {
    /// Whether the job `job` is still to be taken or still running.
    pub fn pending(&self, job: JobId) -> bool {
        self.taken < Some(job) || self.running.is_some_and(|r| r.job == job)
    }
}

/// The worker's side of a running envelope: its thread's progress, cancel flag and
/// outcome. Dropping it cancels the run.
pub(super) struct EnvelopeJob {
    id: JobId,
    /// The bridge it runs on ([`crate::app::solver::Snapshot::bridge_generation`] when it
    /// was started).
    generation: u64,
    total: usize,
    done: Arc<AtomicUsize>,
    cancel: Arc<AtomicBool>,
    outcome: Receiver<Result<Envelope, String>>,
    started: Instant,
}

impl EnvelopeJob {
    /// Starts the job `id` with `inputs` on `bridge` (of generation `generation`) and its
    /// modal facts, on a thread of its own; or says why not.
    pub(super) fn start(
        id: JobId,
        inputs: &EnvelopeInputs,
        bridge: &Arc<PrestressedBridge>,
        facts: &ModalFacts,
        generation: u64,
    ) -> Result<Self, String> {
        let spec = inputs.spec(bridge)?;
        let (sender, outcome) = mpsc::channel();
        let job = Self {
            id,
            generation,
            total: spec.trains.len() * spec.speeds_mps.len(),
            done: Arc::new(AtomicUsize::new(0)),
            cancel: Arc::new(AtomicBool::new(false)),
            outcome,
            started: Instant::now(),
        };
        let (done, cancel) = (Arc::clone(&job.done), Arc::clone(&job.cancel));
        let variant = Variant {
            sets: Vec::new(),
            bridge: Arc::clone(bridge),
            facts: facts.clone(),
        };
        std::thread::Builder::new()
            .name("tiedarch-envelope".into())
            .spawn(move || {
                let tick = || {
                    done.fetch_add(1, Ordering::Relaxed);
                };
                let stop = || cancel.load(Ordering::Relaxed);
                let result = match envelope::run(&variant, &spec, &tick, &stop) {
                    Ok(_) if stop() => Err("cancelled".to_string()),
                    r => r.map_err(|e| e.to_string()),
                };
                // The worker may have dropped the job (and the receiver) by now.
                let _ = sender.send(result);
            })
            .map_err(|e| format!("could not start the envelope thread: {e}"))?;
        Ok(job)
    }

    /// The job's id.
    pub(super) fn id(&self) -> JobId {
        self.id
    }

    /// Asks the run to stop (it ends as "cancelled" at its next step).
    pub(super) fn cancel(&self) {
        self.cancel.store(true, Ordering::Relaxed);
    }

    /// Its progress now.
    pub(super) fn progress(&self) -> EnvelopeProgress {
        EnvelopeProgress {
            job: self.id,
            done: self.done.load(Ordering::Relaxed),
            total: self.total,
        }
    }

    /// Its outcome once it has ended, written into `jobs` (tagged with the generation it
    /// was started on); true then.
    pub(super) fn take_outcome(&self, jobs: &mut EnvelopeJobs) -> bool {
        let outcome = match self.outcome.try_recv() {
            Ok(outcome) => outcome,
            Err(mpsc::TryRecvError::Empty) => return false,
            Err(mpsc::TryRecvError::Disconnected) => Err("the envelope thread ended".into()),
        };
        match outcome {
            Ok(envelope) => {
                jobs.finished = Some(FinishedEnvelope {
                    generation: self.generation,
                    envelope: Arc::new(envelope),
                    wall_s: self.started.elapsed().as_secs_f64(),
                });
            }
            Err(e) => jobs.error = Some((self.generation, e)),
        }
        jobs.running = None;
        true
    }
}

#[cfg(test)]
impl EnvelopeJob {
    /// Its cancel flag (set where it was asked to stop or dropped).
    pub(super) fn cancel_flag(&self) -> Arc<AtomicBool> {
        Arc::clone(&self.cancel)
    }
}

impl Drop for EnvelopeJob {
    fn drop(&mut self) {
        self.cancel();
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_envelope_of_an_older_bridge_keeps_the_generation_it_was_started_on() {
        // The envelope ends after the bridge was rebuilt (generation 1 → 2): it is the
        // first bridge's, tagged when it was started, not when it was taken.
        let variant = Variant::new("beam", &[]).unwrap();
        let inputs = EnvelopeInputs {
            trains: TrainSet::Lm71,
            from_kmh: 200.0,
            to_kmh: 200.0,
            ..EnvelopeInputs::default()
        };
        let job = EnvelopeJob::start(JobId(1), &inputs, &variant.bridge, &variant.facts, 1)
            .expect("started");
        let mut jobs = EnvelopeJobs {
            taken: Some(JobId(1)),
            running: Some(job.progress()),
            ..EnvelopeJobs::default()
        };
        assert!(jobs.pending(JobId(1)) && jobs.pending(JobId(2)));
        let started = Instant::now();
        while !job.take_outcome(&mut jobs) && started.elapsed().as_secs() < 600 {
            std::thread::sleep(std::time::Duration::from_millis(20));
        }
        assert!(!jobs.pending(JobId(1)));
        let finished = jobs.finished.expect("an envelope");
        assert_eq!(finished.generation, 1);
        assert_eq!(finished.envelope.points.len(), 1);
    }

    #[test]
    fn a_dropped_job_is_cancelled() {
        let variant = Variant::new("beam", &[]).unwrap();
        let job = EnvelopeJob::start(
            JobId(1),
            &EnvelopeInputs::default(),
            &variant.bridge,
            &variant.facts,
            1,
        )
        .expect("started");
        let cancel = job.cancel_flag();
        drop(job);
        assert!(cancel.load(Ordering::Relaxed));
    }
}
