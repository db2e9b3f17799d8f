//! The solver driver: it owns the analysis, takes typed [`Command`]s and publishes
//! immutable [`Snapshot`]s behind an `Arc`, waking the UI through a callback it was handed
//! (the UI passes `ctx.request_repaint`, so this module never names egui). The UI never
//! waits on it: it reads the latest snapshot and sends commands.
//!
//! Two drivers run the same [`Worker::round`] (commands in, then the work that is due
//! within a [`Budget`]): natively a thread named `tiedarch-solver` fed over a channel; on
//! wasm, where there are no threads, [`SolverHandle::pump`] runs one round inside each UI
//! frame with a small time budget and a step cap (the cap matters under a browser's
//! virtual time, where the clock does not advance inside a frame).
//!
//! The run it drives is the load's passage at the chosen speed, on the chosen
//! [`Integration`]: the reduced model by default (`tiedarch::solvers::reduced`), or the
//! whole model with the tangent frozen at the prestressed state or with the full tangent
//! (`tiedarch::solvers::transient`), all behind the same [`Stepper`]. The DAFs are taken
//! against the quasi-static passage of the same load on the same times, computed once per
//! run. Beside it, the DAF-versus-ϑ curves of the four mass models are computed in the
//! background ([`super::curves`]) whenever the bridge or the load changes.

use super::append_only::{Column, ColumnWriter};
use super::curves::{self, Curves};
use super::envelope_job::{EnvelopeInputs, EnvelopeJob, EnvelopeJobs, JobId};
use super::load_choice::LoadChoice;
use crate::analyses::bridge_code;
use crate::analyses::dynamic_amplification::{self, Dafs};
use crate::analyses::modal::Mode;
use crate::analyses::passage::ModalFacts;
use crate::analyses::spectrum::{AmplitudeSpectrum, amplitude_spectrum};
use crate::analyses::sweep::Variant;
use crate::bridge::prestressed::PrestressedBridge;
use crate::bridge::responses::Sample;
use crate::error::{Error, SolverError};
use crate::loads::MovingLoad;
use crate::loads::moving_strip::{InertialForce, MassModel, Terms};
use crate::loads::trains::Train;
use crate::scenario::Scenario;
use crate::solvers::transient::{Integration, State, StepOutcome, Stepper, TransientSettings};
#[cfg(not(target_arch = "wasm32"))]
use std::sync::mpsc::{self, Receiver, RecvTimeoutError, Sender};
use std::sync::{Arc, Mutex};
#[cfg(not(target_arch = "wasm32"))]
use std::thread::JoinHandle;
use std::time::Duration;
use web_time::Instant;

/// Playback rate at start, simulated s per wall s: paper-300's passage at ϑ = 0.38 takes
/// about 5 s, so it is shown at a quarter of real time.
pub const DEFAULT_PLAYBACK_RATE: f64 = 0.25;

/// ϑ at start: near the fundamental's resonance (α ≈ 0.6). With eq. 13's speed scale and
/// the whole span loaded, the models with the centripetal term lose stability near
/// ϑ ≈ 0.55 on paper-300 (λc² exceeds what the loaded bridge can take).
pub const DEFAULT_THETA: f64 = 0.38;

/// Number of modes computed for the mode viewer and the spectrum lines.
pub const MODE_COUNT: usize = 12;

/// The run's settings that the user picks.
#[derive(Debug, Clone, PartialEq)]
pub struct RunSettings {
    /// Mass model preset.
    pub model: MassModel,
    /// Its terms (a preset's, or switched one by one).
    pub terms: Terms,
    /// Speed parameter ϑ (paper eq. 13).
    pub theta: f64,
    /// How the passage is integrated (the reduced model by default; the whole model with
    /// the frozen or the full tangent).
    pub integration: Integration,
    /// The moving load: the scenario's strip or a code train.
    pub load: LoadChoice,
}

impl Default for RunSettings {
    fn default() -> Self {
        Self {
            model: MassModel::Nsa,
            terms: MassModel::Nsa.terms(),
            theta: DEFAULT_THETA,
            integration: Integration::Reduced,
            load: LoadChoice::Strip,
        }
    }
}

/// A command to the solver thread.
#[derive(Debug, Clone, PartialEq)]
pub enum Command {
    /// Build a new bridge from a scenario (restarts from the dead-load state).
    LoadScenario(Box<Scenario>),
    /// Change one scenario key (a key of `tiedarch::scenario::keys::KEYS`, value as TOML
    /// text); the bridge is rebuilt and the run restarts from the dead-load state.
    SetParameter {
        /// Dotted key.
        key: String,
        /// Value, as written in TOML.
        value: String,
    },
    /// Change the run's settings (restarts from the dead-load state).
    SetRun(RunSettings),
    /// Advance in (scaled) real time.
    Play,
    /// Stop advancing.
    Pause,
    /// Advance this many time steps, then pause.
    Step(usize),
    /// Back to the dead-load state at t = 0.
    Reset,
    /// Simulated seconds per wall-clock second.
    SetPlaybackRate(f64),
    /// Run the other mass models beside the chosen one at the same speed, in lockstep (the
    /// teaching comparison); restarts from the dead-load state.
    Compare(bool),
    /// Start the code check's envelope `job` with `inputs` on the current bridge (in place
    /// of a running one, cancelled); it is tagged with that bridge's generation now.
    StartEnvelope {
        /// The job's id (the UI's, upwards).
        job: JobId,
        /// What to run.
        inputs: EnvelopeInputs,
    },
    /// Ask the envelope `job` to stop, where it still runs.
    CancelEnvelope(JobId),
    /// Stop the thread.
    Shutdown,
}

/// What the run is doing.
#[derive(Debug, Clone, PartialEq)]
pub enum RunStatus {
    /// Building the bridge (dead-load state and modes).
    Building,
    /// Ready or paused.
    Paused,
    /// Advancing.
    Playing,
    /// The strip has left and the observation time is over.
    Finished,
    /// The run diverged; the snapshot keeps the last good state.
    Diverged {
        /// Time of the failed step, s.
        time: f64,
        /// Why.
        cause: String,
    },
    /// The scenario could not be built (the previous bridge stays).
    Rejected(String),
}

/// Time series of a run, one entry per step, as published: prefixes of the recording's
/// append-only columns ([`HistoryWriter`]), shared, not copied.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct History {
    /// Time, s.
    pub t: Column,
    /// Strip front X1, m.
    pub front: Column,
    /// Girder U3 at 0.5 L, m (relative to the dead state).
    pub girder_u3_050: Column,
    /// Girder U3 at 0.75 L, m.
    pub girder_u3_075: Column,
    /// Girder vertical acceleration at 0.5 L, m/s².
    pub girder_acc_050: Column,
    /// Girder vertical acceleration at 0.75 L, m/s².
    pub girder_acc_075: Column,
    /// Crown U3 (mean of the ribs), m.
    pub crown_u3: Column,
}

/// The recording side of a [`History`]: a column writer per series, appended to at every
/// step; a publication ([`Self::published`]) costs a pointer per column.
#[derive(Default)]
struct HistoryWriter {
    t: ColumnWriter,
    front: ColumnWriter,
    girder_u3_050: ColumnWriter,
    girder_u3_075: ColumnWriter,
    girder_acc_050: ColumnWriter,
    girder_acc_075: ColumnWriter,
    crown_u3: ColumnWriter,
}

impl HistoryWriter {
    /// The recording of `samples`.
    fn of(samples: &[Sample]) -> Self {
        let mut h = Self::default();
        for s in samples {
            h.push(s);
        }
        h
    }

    /// Appends a sample's recorded scalars.
    fn push(&mut self, s: &Sample) {
        self.t.push(s.time);
        self.front.push(s.front);
        self.girder_u3_050.push(s.girder_u3_050);
        self.girder_u3_075.push(s.girder_u3_075);
        self.girder_acc_050.push(s.girder_a3_050);
        self.girder_acc_075.push(s.girder_a3_075);
        self.crown_u3.push(s.arch_u3_crown);
    }

    /// The history so far, shared.
    fn published(&self) -> History {
        History {
            t: self.t.column(),
            front: self.front.column(),
            girder_u3_050: self.girder_u3_050.column(),
            girder_u3_075: self.girder_u3_075.column(),
            girder_acc_050: self.girder_acc_050.column(),
            girder_acc_075: self.girder_acc_075.column(),
            crown_u3: self.crown_u3.column(),
        }
    }
}

/// One mass model of the side-by-side comparison, as published.
#[derive(Debug, Clone, PartialEq)]
pub struct ComparisonTrack {
    /// The model (its preset terms).
    pub model: MassModel,
    /// Its equation vector relative to the dead-load state (the last good one).
    pub displacement: Arc<Vec<f64>>,
    /// Its history.
    pub history: Arc<History>,
    /// When and why it diverged; it keeps its last good state and stops there.
    pub diverged: Option<(f64, String)>,
}

impl History {
    /// The history as samples (the recorded scalars only), for
    /// [`crate::bridge::responses::history_csv`].
    pub fn samples(&self) -> Vec<Sample> {
        (0..self.t.len())
            .map(|i| {
                let at = |v: &[f64]| v.get(i).copied().unwrap_or(f64::NAN);
                Sample {
                    time: self.t[i],
                    front: at(&self.front),
                    girder_u3_050: at(&self.girder_u3_050),
                    girder_u3_075: at(&self.girder_u3_075),
                    girder_a3_050: at(&self.girder_acc_050),
                    girder_a3_075: at(&self.girder_acc_075),
                    arch_u3_crown: at(&self.crown_u3),
                    ..Sample::default()
                }
            })
            .collect()
    }
}

/// A point of the DAF-versus-ϑ curves: one whole passage.
#[derive(Debug, Clone, PartialEq)]
pub struct DafPoint {
    /// Mass model.
    pub model: MassModel,
    /// ϑ.
    pub theta: f64,
    /// Its DAFs (max dynamic over max quasi-static of each response).
    pub dafs: Dafs,
}

impl DafPoint {
    /// The DAF of the girder's midspan deflection (NaN where it has none).
    pub fn midspan(&self) -> f64 {
        self.dafs.girder_u3_050.unwrap_or(f64::NAN)
    }
}

/// Progress of the curves.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CurveProgress {
    /// Runs done.
    pub done: usize,
    /// Runs in all.
    pub total: usize,
}

/// How often the acceleration views are recomputed while a passage plays, s.
const ACCELERATION_VIEW_INTERVAL_S: f64 = 0.5;

/// The spectrum tab's view of one girder point's acceleration record: computed on the
/// worker thread when the record grows, so the UI thread only draws it.
#[derive(Debug, Clone, Default)]
pub struct AccelerationView {
    /// The record's amplitude spectrum (None below 8 samples).
    pub spectrum: Option<AmplitudeSpectrum>,
    /// The record low-passed to [`Self::band_hz`] (empty without it).
    pub low_passed: Vec<f64>,
    /// The deck-acceleration band of EN 1990 A2 (max(30 Hz, 1.5 f1, f3)), where the
    /// bridge's modal facts are known.
    pub band_hz: Option<f64>,
}

impl AccelerationView {
    /// The view of the record `samples` at time step `dt` with the band `band_hz`.
    fn of(samples: &[f64], dt: f64, band_hz: Option<f64>) -> Self {
        let usable = dt > 0.0 && samples.len() >= 8;
        Self {
            spectrum: usable
                .then(|| amplitude_spectrum(samples, dt).ok())
                .flatten(),
            low_passed: match band_hz {
                Some(band) if usable => bridge_code::low_pass(samples, dt, band),
                _ => Vec::new(),
            },
            band_hz,
        }
    }
}

/// An immutable picture of the solver's state, published after changes.
#[derive(Debug, Clone)]
pub struct Snapshot {
    /// Increases with every publication.
    pub serial: u64,
    /// Increases with every new bridge (the renderer rebuilds its fixed geometry then).
    pub bridge_generation: u64,
    /// The bridge (None until the first one is built).
    pub bridge: Option<Arc<PrestressedBridge>>,
    /// Its lowest modes.
    pub modes: Arc<Vec<Mode>>,
    /// Its modal facts (the frequencies the code checks use; the envelope's input).
    pub facts: Option<Arc<ModalFacts>>,
    /// The run's settings.
    pub settings: RunSettings,
    /// Strip speed c = ϑ · speed_scale, m/s.
    pub speed_mps: f64,
    /// Speed per unit ϑ, m/s.
    pub speed_scale: f64,
    /// Status.
    pub status: RunStatus,
    /// Which analysis drives the passage, in words.
    pub engine: String,
    /// Time, s.
    pub time: f64,
    /// Time at which the run ends, s.
    pub end_time: f64,
    /// Time step, s.
    pub dt: f64,
    /// Strip front X1, m.
    pub strip_front: f64,
    /// Length of the load: the strip's L_p, or the train's first to last axle, m.
    pub strip_length: f64,
    /// The train's coach length D (resonance speeds n·D/i), m, where it has one.
    pub coach_length: Option<f64>,
    /// The train (its axles and vehicles, drawn on the deck); None for the strip.
    pub train: Option<Arc<Train>>,
    /// Equation vector relative to the dead-load state.
    pub displacement: Arc<Vec<f64>>,
    /// Axial force of every beam element in the total state, N.
    pub beam_axial: Arc<Vec<f64>>,
    /// Axial force of every cable element in the total state, N.
    pub cable_axial: Arc<Vec<f64>>,
    /// The run's history.
    pub history: Arc<History>,
    /// The acceleration records' spectra and low-passed records, girder at 0.5 L and
    /// 0.75 L, of [`Self::history`].
    pub accelerations: Arc<[AccelerationView; 2]>,
    /// The quasi-static reference of the same passage, over the same times.
    pub reference: Arc<History>,
    /// The running DAF of each hanger's force increment.
    pub hanger_daf: Arc<Vec<f64>>,
    /// The DAF-versus-ϑ points: the curves' passages and the finished runs'.
    pub daf_curve: Arc<Vec<DafPoint>>,
    /// The curves' progress while they are computed.
    pub curve_progress: Option<CurveProgress>,
    /// Whether the DAF curves are computed in the background (else the curve holds the
    /// finished runs' points only).
    pub curves: bool,
    /// The moving mass's stability limit with the whole span loaded by the scenario's
    /// strip, as ϑ (where the bridge has one).
    pub stability_limit_theta: Option<f64>,
    /// Solver steps per wall-clock second, measured over the last publication interval.
    pub steps_per_second: f64,
    /// Playback rate, simulated s per wall s.
    pub playback_rate: f64,
    /// The strip's vertical inertial force per metre along its loaded part, in parts.
    pub inertial: Arc<Vec<InertialForce>>,
    /// Whether the other models run beside the chosen one.
    pub comparing: bool,
    /// The other models' passages at the same speed (empty unless comparing).
    pub comparison: Arc<Vec<ComparisonTrack>>,
    /// The code check's envelope jobs.
    pub envelope: EnvelopeJobs,
}

impl Snapshot {
    /// The moving mass's stability limit as ϑ where it applies: the strip covering the
    /// whole span (L_p/L ≥ 1).
    pub fn whole_span_limit(&self) -> Option<f64> {
        let whole_span = self.settings.load == LoadChoice::Strip
            && self
                .bridge
                .as_ref()
                .is_some_and(|b| b.scenario.load.lp_ratio >= 1.0);
        self.stability_limit_theta.filter(|_| whole_span)
    }

    /// Drops the results of the passage (its state, forces, histories, times), keeping the
    /// bridge: where the current bridge cannot run the passage asked for, nothing of an
    /// earlier passage, perhaps on an earlier bridge, is shown as its result.
    fn drop_passage(&mut self) {
        let empty = Self::empty();
        self.time = empty.time;
        self.end_time = empty.end_time;
        self.dt = empty.dt;
        self.strip_front = empty.strip_front;
        self.displacement = empty.displacement;
        self.beam_axial = empty.beam_axial;
        self.cable_axial = empty.cable_axial;
        self.history = empty.history;
        self.accelerations = empty.accelerations;
        self.reference = empty.reference;
        self.hanger_daf = empty.hanger_daf;
        self.inertial = empty.inertial;
    }

    /// The snapshot before the first bridge.
    pub(crate) fn empty() -> Self {
        Self {
            serial: 0,
            bridge_generation: 0,
            bridge: None,
            modes: Arc::new(Vec::new()),
            facts: None,
            settings: RunSettings::default(),
            speed_mps: 0.0,
            speed_scale: 0.0,
            status: RunStatus::Building,
            engine: String::new(),
            time: 0.0,
            end_time: 0.0,
            dt: 0.0,
            strip_front: 0.0,
            strip_length: 0.0,
            coach_length: None,
            train: None,
            displacement: Arc::new(Vec::new()),
            beam_axial: Arc::new(Vec::new()),
            cable_axial: Arc::new(Vec::new()),
            history: Arc::new(History::default()),
            accelerations: Arc::default(),
            reference: Arc::new(History::default()),
            hanger_daf: Arc::new(Vec::new()),
            daf_curve: Arc::new(Vec::new()),
            curve_progress: None,
            curves: false,
            stability_limit_theta: None,
            steps_per_second: 0.0,
            playback_rate: DEFAULT_PLAYBACK_RATE,
            inertial: Arc::new(Vec::new()),
            comparing: false,
            comparison: Arc::new(Vec::new()),
            envelope: EnvelopeJobs::default(),
        }
    }
}

/// The words for the analysis that drives a passage (`modes`: the reduced model's).
fn engine(integration: Integration, modes: Option<usize>) -> String {
    match (integration, modes) {
        (Integration::Reduced, Some(r)) => format!(
            "generalized-α on the reduced model: {r} prestressed modes with the static correction"
        ),
        (Integration::Nonlinear, _) => {
            "generalized-α on the whole model, full tangent (Newton)".into()
        }
        _ => "generalized-α on the whole model, tangent frozen at the prestressed state".into(),
    }
}

/// How much work one [`Worker::round`] may do before it publishes and returns.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Budget {
    /// Wall time spent stepping while playing or sweeping.
    pub time: Duration,
    /// Most time steps per round (requested steps included).
    pub max_steps: usize,
    /// Most time steps of the in-frame DAF curves' passages per round (after the
    /// passage's): a curve's step costs tens of microseconds, the passage's drawing far
    /// more.
    pub curve_steps: usize,
}

/// Where the in-frame driver's last round went, ms (the page's frame split).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct RoundTimes {
    /// Handling the commands (building a bridge and its reduced model, restarting).
    pub commands: f32,
    /// Stepping the passage (and its companions).
    pub passage: f32,
    /// Stepping the DAF curves' passages.
    pub curves: f32,
    /// Publishing the snapshot (the current state's forces and views).
    pub publish: f32,
}

impl Budget {
    /// The native solver thread: 20 ms of stepping before it looks at the channel again;
    /// requested steps are done at once.
    pub const THREAD: Self = Self {
        time: Duration::from_millis(20),
        max_steps: usize::MAX,
        curve_steps: usize::MAX,
    };
    /// Inside a browser frame: about half a 60 Hz frame (more in slow frames:
    /// [`Self::in_frame_of`]), and at most this many steps (under chromium's virtual time
    /// the clock stands still within a frame; a passage's step costs about 2 ms in the
    /// page on SwiftShader's 2-core machine, so such a round stays near 0.25 s; in real
    /// time the clock ends it first).
    pub const FRAME: Self = Self {
        time: Duration::from_millis(8),
        max_steps: 128,
        curve_steps: 1024,
    };

    /// The most an in-frame round's time grows to in slow frames.
    pub const SLOW_FRAME_TIME: Duration = Duration::from_millis(100);

    /// This budget for a frame that came `interval` after the last one: its time grows to
    /// a third of the interval, up to [`Self::SLOW_FRAME_TIME`]. On a software rasteriser
    /// (SwiftShader in headless chromium) a frame takes hundreds of ms, most of them spent
    /// waiting for the GPU process, so the fixed 8 ms left the solver a few % of the page's
    /// time; at 60 Hz it stays 8 ms, and the step caps still bound a round.
    pub fn in_frame_of(self, interval: Duration) -> Self {
        Self {
            time: self.time.max((interval / 3).min(Self::SLOW_FRAME_TIME)),
            ..self
        }
    }
}

/// A duration in ms, for the frame statistics.
fn ms(d: Duration) -> f32 {
    d.as_secs_f32() * 1e3
}

/// Who runs the [`Worker`].
enum Driver {
    /// A background thread fed over a channel (native).
    #[cfg(not(target_arch = "wasm32"))]
    Thread {
        commands: Sender<Command>,
        thread: Option<JoinHandle<()>>,
    },
    /// The UI's own frames, through [`SolverHandle::pump`] (wasm, and tests).
    InFrame {
        worker: Box<Worker>,
        queue: Vec<Command>,
        budget: Budget,
        /// When the last round began (the frame interval stretches the budget).
        last_round: Option<Instant>,
        started: bool,
        stopped: bool,
    },
}

/// The handle the UI keeps: a way to send commands and the latest snapshot.
pub struct SolverHandle {
    driver: Driver,
    latest: Arc<Mutex<Arc<Snapshot>>>,
    sent: Vec<Command>,
}

impl std::fmt::Debug for SolverHandle {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("SolverHandle").finish_non_exhaustive()
    }
}

impl SolverHandle {
    /// Starts the solver on `scenario`: natively on the named thread `tiedarch-solver`
    /// (the DAF curves on threads of their own), on wasm in the UI's frames
    /// ([`Self::in_frame`] with [`Budget::FRAME`]). `wake` is called after every
    /// publication. `autoplay` starts the passage at once; `curves` computes the DAF
    /// curves of every bridge and load.
    pub fn spawn(
        scenario: Scenario,
        settings: RunSettings,
        autoplay: bool,
        curves: bool,
        wake: Box<dyn Fn() + Send>,
    ) -> std::io::Result<Self> {
        #[cfg(target_arch = "wasm32")]
        {
            Ok(Self::in_frame(
                scenario,
                settings,
                autoplay,
                curves,
                wake,
                Budget::FRAME,
            ))
        }
        #[cfg(not(target_arch = "wasm32"))]
        {
            let (tx, rx) = mpsc::channel();
            let latest = Arc::new(Mutex::new(Arc::new(Snapshot::empty())));
            let shared = Arc::clone(&latest);
            let thread = std::thread::Builder::new()
                .name("tiedarch-solver".into())
                .spawn(move || {
                    let driver = if curves {
                        CurveDriver::Threads
                    } else {
                        CurveDriver::Off
                    };
                    let mut worker = Worker::new(shared, wake, settings, driver);
                    worker.start(scenario, autoplay);
                    worker.serve(rx);
                })?;
            Ok(Self {
                driver: Driver::Thread {
                    commands: tx,
                    thread: Some(thread),
                },
                latest,
                sent: Vec::new(),
            })
        }
    }

    /// A solver driven by the caller's frames: nothing happens until [`Self::pump`]; the
    /// first pump only publishes the "building" state (so a first frame can be drawn), the
    /// second builds the bridge. The DAF curves (where `curves`) are stepped in the same
    /// rounds, after the passage.
    pub fn in_frame(
        scenario: Scenario,
        settings: RunSettings,
        autoplay: bool,
        curves: bool,
        wake: Box<dyn Fn() + Send>,
        budget: Budget,
    ) -> Self {
        let latest = Arc::new(Mutex::new(Arc::new(Snapshot::empty())));
        let driver = if curves {
            CurveDriver::Rounds
        } else {
            CurveDriver::Off
        };
        let worker = Worker::new(Arc::clone(&latest), wake, settings, driver);
        let mut queue = vec![Command::LoadScenario(Box::new(scenario))];
        if autoplay {
            queue.push(Command::Play);
        }
        Self {
            driver: Driver::InFrame {
                worker: Box::new(worker),
                queue,
                budget,
                last_round: None,
                started: false,
                stopped: false,
            },
            latest,
            sent: Vec::new(),
        }
    }

    /// Sends a command (never blocks). Returns false if the solver has stopped.
    pub fn send(&mut self, command: Command) -> bool {
        self.sent.push(command.clone());
        match &mut self.driver {
            #[cfg(not(target_arch = "wasm32"))]
            Driver::Thread { commands, .. } => commands.send(command).is_ok(),
            Driver::InFrame { queue, stopped, .. } => {
                queue.push(command);
                !*stopped
            }
        }
    }

    /// Runs the in-frame solver for one round (the queued commands, then at most its
    /// budget of stepping) and publishes; the UI calls it at the start of every frame. A
    /// no-op for the thread. While the solver has work it asks for the next frame.
    #[cfg_attr(target_arch = "wasm32", allow(irrefutable_let_patterns))]
    pub fn pump(&mut self) {
        let Driver::InFrame {
            worker,
            queue,
            budget,
            last_round,
            started,
            stopped,
        } = &mut self.driver
        else {
            return;
        };
        if *stopped {
            return;
        }
        if !*started {
            *started = true;
            worker.publish(true);
            return;
        }
        let commands: Vec<Command> = std::mem::take(queue);
        let now = Instant::now();
        let this = last_round
            .replace(now)
            .map_or(*budget, |t| budget.in_frame_of(now.duration_since(t)));
        match worker.round(commands, this) {
            None => *stopped = true,
            Some(changed) => {
                let publishing = Instant::now();
                if changed {
                    worker.publish(false);
                }
                worker.times.publish = ms(publishing.elapsed());
                if worker.busy() {
                    (worker.wake)();
                }
            }
        }
    }

    /// Where the in-frame driver's last round went (zeros for the thread).
    pub fn round_times(&self) -> RoundTimes {
        match &self.driver {
            Driver::InFrame { worker, .. } => worker.times,
            #[cfg(not(target_arch = "wasm32"))]
            Driver::Thread { .. } => RoundTimes::default(),
        }
    }

    /// Every command sent so far (for tests and the debug readout).
    pub fn sent(&self) -> &[Command] {
        &self.sent
    }

    /// The latest snapshot (a cheap clone of an `Arc`).
    pub fn latest(&self) -> Arc<Snapshot> {
        match self.latest.lock() {
            Ok(s) => Arc::clone(&s),
            Err(poisoned) => Arc::clone(&poisoned.into_inner()),
        }
    }

    /// Waits until a snapshot satisfies `done` or `timeout` passes (tests and the headless
    /// snapshot only; the UI never calls it). For the thread: an in-frame solver only moves
    /// in [`Self::pump`].
    pub fn wait_for(&self, timeout: Duration, done: impl Fn(&Snapshot) -> bool) -> Arc<Snapshot> {
        let start = Instant::now();
        loop {
            let s = self.latest();
            if done(&s) || start.elapsed() > timeout {
                return s;
            }
            std::thread::sleep(Duration::from_millis(5));
        }
    }
}

/// How long closing the app waits for the solver thread to stop before leaving it to end
/// with the process: a round that builds a passage (a nonlinear quasi-static reference of a
/// long train) reads no command for a minute.
#[cfg(not(target_arch = "wasm32"))]
const SHUTDOWN_WAIT: Duration = Duration::from_secs(1);

impl Drop for SolverHandle {
    fn drop(&mut self) {
        #[cfg(not(target_arch = "wasm32"))]
        if let Driver::Thread { commands, thread } = &mut self.driver {
            let _ = commands.send(Command::Shutdown);
            if let Some(t) = thread.take() {
                let asked = Instant::now();
                while !t.is_finished() && asked.elapsed() < SHUTDOWN_WAIT {
                    std::thread::sleep(Duration::from_millis(5));
                }
                if t.is_finished() {
                    let _ = t.join();
                }
            }
        }
    }
}

/// The passage the app plays live (beside `analyses::passage`, which runs a passage to its
/// end): the load over the bridge on the chosen integration, advanced one step at a time
/// and recorded in the stepper's blocks, whole before every publication
/// ([`Self::flush`]), with its quasi-static reference computed once at the start.
struct LivePassage {
    bridge: Arc<PrestressedBridge>,
    stepper: Box<dyn Stepper + Send>,
    speed: f64,
    strip_length: f64,
    coach_length: Option<f64>,
    train: Option<Arc<Train>>,
    history: HistoryWriter,
    /// The reference's samples (the run's DAFs at its end) and as a history (the plots).
    reference_samples: Vec<Sample>,
    reference: Arc<History>,
    hanger_dn_max: Vec<f64>,
    hanger_ref_max: Vec<f64>,
}

impl LivePassage {
    fn new(
        bridge: Arc<PrestressedBridge>,
        facts: &ModalFacts,
        settings: &RunSettings,
    ) -> Result<Self, Error> {
        let s = &bridge.scenario;
        let scale = bridge.properties.as_ref().map_or(1.0, |p| p.speed_scale);
        let speed = (settings.theta * scale).max(1e-3);
        let linearised = settings.integration.linearised();
        let train = settings.load.train(&bridge)?.map(Arc::new);
        let (mut ts, strip_length, coach_length) = match train.as_deref() {
            None => (
                TransientSettings::strip(
                    &bridge,
                    settings.terms,
                    speed,
                    s.load.lp_ratio,
                    linearised,
                ),
                s.load.lp_ratio * bridge.model.span,
                None,
            ),
            Some(train) => (
                TransientSettings::train(&bridge, train, settings.terms, speed, linearised),
                train.length(),
                train.coach_length,
            ),
        };
        ts.method = settings.integration.method();
        let stepper = facts.stepper(&bridge, ts)?;
        // The reference on the run's own time grid, once per run.
        let record = stepper.progress().record;
        let (dt, end) = (record.dt, record.end_time);
        let n = (end / dt - 1e-9).ceil().max(0.0) as usize;
        let times: Vec<f64> = (0..=n).map(|k| (k as f64 * dt).min(end)).collect();
        let reference = stepper.quasi_static(&bridge, &times, true)?;
        let dead = &bridge.dead.hanger_forces;
        let mut hanger_ref_max = vec![0.0f64; dead.len()];
        for sample in &reference {
            for ((m, n), d) in hanger_ref_max.iter_mut().zip(&sample.hanger_n).zip(dead) {
                *m = m.max((n - d).abs());
            }
        }
        let history = HistoryWriter::of(&record.history);
        Ok(Self {
            hanger_dn_max: vec![0.0; dead.len()],
            hanger_ref_max,
            reference: Arc::new(HistoryWriter::of(&reference).published()),
            reference_samples: reference,
            history,
            speed,
            strip_length,
            coach_length,
            train,
            stepper,
            bridge,
        })
    }

    fn time(&self) -> f64 {
        self.stepper.progress().record.time
    }

    /// The time a failed step reports (the time reached when it names none).
    fn failure_time(&self, e: &SolverError) -> f64 {
        match e {
            SolverError::Diverged { time, .. } => *time,
            _ => self.time(),
        }
    }

    fn dt(&self) -> f64 {
        self.stepper.progress().record.dt
    }

    fn end_time(&self) -> f64 {
        self.stepper.progress().record.end_time
    }

    /// X1 of the load's front now, m.
    fn front(&self) -> f64 {
        let record = self.stepper.progress().record;
        record.settings.load.front(record.time)
    }

    /// One step; false once the observation period is over.
    fn step(&mut self) -> Result<bool, SolverError> {
        let stepped = self.stepper.step();
        self.take_in();
        Ok(stepped? != StepOutcome::Finished)
    }

    /// Records every step taken (the reduced model records them in blocks), so that the
    /// history, the DAFs and the hangers' ΔN maxima are those of the state drawn; a step
    /// found diverging here fails as in [`Self::step`].
    fn flush(&mut self) -> Result<(), SolverError> {
        let flushed = self.stepper.flush_record();
        self.take_in();
        flushed
    }

    /// Takes in the samples recorded since it last looked: into the history and the
    /// hangers' ΔN maxima.
    fn take_in(&mut self) {
        let recorded = &self.stepper.progress().record.history;
        let dead = &self.bridge.dead.hanger_forces;
        for s in recorded.get(self.history.t.len()..).unwrap_or_default() {
            self.history.push(s);
            for ((m, n), d) in self.hanger_dn_max.iter_mut().zip(&s.hanger_n).zip(dead) {
                let dn = (n - d).abs();
                if dn.is_finite() {
                    *m = m.max(dn);
                }
            }
        }
    }

    fn finished(&self) -> bool {
        self.stepper.progress().record.is_finished()
    }

    /// The DAFs of the run so far against its reference.
    fn dafs(&self) -> Dafs {
        let history = &self.stepper.progress().record.history;
        let reference = &self.reference_samples[..history.len().min(self.reference_samples.len())];
        dynamic_amplification::dafs(history, reference, &self.bridge.dead.hanger_forces)
    }

    /// The strip's inertial force along its loaded part in `state` (40 points).
    fn inertial_forces(&self, state: &State) -> Vec<InertialForce> {
        let record = self.stepper.progress().record;
        match &record.settings.load {
            MovingLoad::Strip(strip) => strip.inertial_forces(
                &self.bridge.model,
                [&state.displacement, &state.velocity, &state.acceleration],
                record.time,
                40,
            ),
            MovingLoad::Axles(_) => Vec::new(),
        }
    }

    /// Axial forces in the total state of live displacement `u`, and the hangers' running
    /// DAFs.
    fn forces(&self, u: &[f64]) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
        let b = &self.bridge;
        let total: Vec<f64> = b
            .dead
            .solution
            .q
            .iter()
            .zip(u)
            .map(|(d, q)| d + q)
            .collect();
        let state = b.assembler.state(&b.model, &total, &b.dead.prestress);
        let daf = self
            .hanger_dn_max
            .iter()
            .zip(&self.hanger_ref_max)
            .map(|(d, r)| if *r > 0.0 { d / r } else { 0.0 })
            .collect();
        (state.beam_axial, state.cable_axial, daf)
    }
}

/// A passage of another mass model beside the chosen one (the teaching comparison).
struct Companion {
    model: MassModel,
    passage: LivePassage,
    diverged: Option<(f64, String)>,
}

impl Companion {
    /// The presets other than the chosen one (all four when the terms are switched one by
    /// one), each at the chosen speed.
    fn all_beside(
        bridge: &Arc<PrestressedBridge>,
        facts: &ModalFacts,
        settings: &RunSettings,
    ) -> Vec<Self> {
        let preset = settings.terms == settings.model.terms();
        MassModel::ALL
            .into_iter()
            .filter(|&m| !(preset && m == settings.model))
            .filter_map(|model| {
                let s = RunSettings {
                    model,
                    terms: model.terms(),
                    ..settings.clone()
                };
                LivePassage::new(Arc::clone(bridge), facts, &s)
                    .ok()
                    .map(|passage| Self {
                        model,
                        passage,
                        diverged: None,
                    })
            })
            .collect()
    }

    /// One step in lockstep with the chosen model; a diverged one stays where it was.
    fn step(&mut self) {
        if self.diverged.is_some() || self.passage.finished() {
            return;
        }
        let stepped = self.passage.step().map(drop);
        self.stop_where_failed(stepped);
    }

    /// Records every step taken ([`LivePassage::flush`]).
    fn flush(&mut self) {
        if self.diverged.is_none() {
            let flushed = self.passage.flush();
            self.stop_where_failed(flushed);
        }
    }

    /// Stops this model where `done` failed (its time and why); it keeps its last state.
    fn stop_where_failed(&mut self, done: Result<(), SolverError>) {
        if let Err(e) = done {
            self.diverged = Some((self.passage.failure_time(&e), e.to_string()));
        }
    }

    fn track(&self) -> ComparisonTrack {
        ComparisonTrack {
            model: self.model,
            displacement: Arc::new(self.passage.stepper.state().displacement),
            history: Arc::new(self.passage.history.published()),
            diverged: self.diverged.clone(),
        }
    }
}

/// Who computes the DAF curves.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum CurveDriver {
    /// Nobody (the headless snapshot).
    Off,
    /// Threads of their own (the native solver thread's curves).
    Threads,
    /// The worker's rounds (the in-frame driver's).
    Rounds,
}

/// The solver's state and its work: owned by the thread natively, by the in-frame driver
/// on wasm; both call [`Worker::round`].
struct Worker {
    shared: Arc<Mutex<Arc<Snapshot>>>,
    wake: Box<dyn Fn() + Send>,
    snapshot: Snapshot,
    settings: RunSettings,
    scenario: Option<Scenario>,
    run: Option<LivePassage>,
    companions: Vec<Companion>,
    compare: bool,
    facts: Option<Arc<ModalFacts>>,
    playing: bool,
    pending_steps: usize,
    rate: f64,
    steps_since_publish: usize,
    last_publish: Instant,
    /// When the acceleration views were last computed, and the history's length then.
    accelerations_at: (Instant, usize),
    /// The DAF curves of the current bridge and load, while they are computed.
    curves: Option<Curves>,
    curve_driver: CurveDriver,
    /// The curves' points so far (the finished runs' are added to these).
    curve_points: Vec<DafPoint>,
    /// Playback clock: wall time of the last round while playing.
    clock: Instant,
    /// Simulated time owed to the playback, s.
    sim_debt: f64,
    /// Where the last round went.
    times: RoundTimes,
    /// The code check's envelope while it runs.
    envelope: Option<EnvelopeJob>,
}

impl Worker {
    fn new(
        shared: Arc<Mutex<Arc<Snapshot>>>,
        wake: Box<dyn Fn() + Send>,
        settings: RunSettings,
        curve_driver: CurveDriver,
    ) -> Self {
        Self {
            shared,
            wake,
            snapshot: Snapshot::empty(),
            settings,
            scenario: None,
            run: None,
            companions: Vec::new(),
            compare: false,
            facts: None,
            playing: false,
            pending_steps: 0,
            rate: DEFAULT_PLAYBACK_RATE,
            steps_since_publish: 0,
            last_publish: Instant::now(),
            accelerations_at: (Instant::now(), 0),
            curves: None,
            curve_driver,
            curve_points: Vec::new(),
            clock: Instant::now(),
            sim_debt: 0.0,
            times: RoundTimes::default(),
            envelope: None,
        }
    }

    /// Builds the first bridge, plays if asked, and publishes.
    #[cfg(not(target_arch = "wasm32"))]
    fn start(&mut self, scenario: Scenario, autoplay: bool) {
        self.load(scenario);
        if autoplay {
            self.playing = self.run.is_some();
        }
        self.publish(true);
    }

    fn load(&mut self, scenario: Scenario) {
        self.snapshot.status = RunStatus::Building;
        self.publish(true);
        // The base level beside the modes: the stability limit below, then the curves'
        // first points, are on it.
        let built = PrestressedBridge::new(&scenario).and_then(|b| {
            let facts = ModalFacts::with_base_level(&b)?;
            Ok::<_, Error>((b, facts))
        });
        match built {
            Ok((bridge, facts)) => {
                let bridge = Arc::new(bridge);
                self.snapshot.bridge = Some(Arc::clone(&bridge));
                self.snapshot.modes =
                    Arc::new(facts.modes.iter().take(MODE_COUNT).cloned().collect());
                let scale = bridge.properties.as_ref().map(|p| p.speed_scale);
                let lambda = bridge.scenario.load.p / bridge.scenario.steel.gravity;
                self.snapshot.stability_limit_theta = facts
                    .stability_limit(&bridge, lambda)
                    .ok()
                    .flatten()
                    .map(|c| c / scale.unwrap_or(1.0));
                let facts = Arc::new(facts);
                self.snapshot.facts = Some(Arc::clone(&facts));
                self.facts = Some(facts);
                self.snapshot.bridge_generation += 1;
                self.scenario = Some(scenario);
                self.restart_curves();
                self.restart();
            }
            Err(e) => {
                self.snapshot.status = RunStatus::Rejected(e.to_string());
                self.playing = false;
            }
        }
    }

    /// Drops the curves of the previous bridge or load and starts those of the current
    /// ones.
    fn restart_curves(&mut self) {
        self.curves = None;
        self.curve_points.clear();
        self.snapshot.daf_curve = Arc::new(Vec::new());
        let (Some(bridge), Some(facts)) = (self.snapshot.bridge.clone(), self.facts.as_ref())
        else {
            return;
        };
        if self.curve_driver == CurveDriver::Off {
            return;
        }
        let Ok(train) = self.settings.load.train(&bridge) else {
            return;
        };
        let scale = bridge.properties.as_ref().map(|p| p.speed_scale);
        let per_alpha = 2.0 * facts.first_vertical_hz * bridge.model.span;
        let thetas = curves::thetas(&self.settings.load, scale, per_alpha);
        let variant = Variant {
            sets: Vec::new(),
            bridge,
            facts: ModalFacts::clone(facts),
        };
        self.curves = Some(Curves::start(
            variant,
            train.map(|t| t.axles),
            &thetas,
            scale.unwrap_or(1.0),
            self.curve_driver == CurveDriver::Threads,
        ));
    }

    fn restart(&mut self) {
        let Some(bridge) = self.snapshot.bridge.clone() else {
            return;
        };
        let Some(facts) = self.facts.as_ref() else {
            return;
        };
        self.companions = if self.compare {
            Companion::all_beside(&bridge, facts, &self.settings)
        } else {
            Vec::new()
        };
        match LivePassage::new(bridge, facts, &self.settings) {
            Ok(run) => {
                self.snapshot.engine =
                    engine(self.settings.integration, run.stepper.progress().modes);
                let (beam_axial, cable_axial, daf) = run.forces(&run.stepper.state().displacement);
                self.snapshot.beam_axial = Arc::new(beam_axial);
                self.snapshot.cable_axial = Arc::new(cable_axial);
                self.snapshot.hanger_daf = Arc::new(daf);
                self.run = Some(run);
                self.snapshot.status = RunStatus::Paused;
            }
            Err(e) => {
                self.run = None;
                self.playing = false;
                self.snapshot.drop_passage();
                self.snapshot.status = RunStatus::Rejected(e.to_string());
            }
        }
    }

    fn handle(&mut self, command: Command) -> bool {
        match command {
            Command::LoadScenario(s) => self.load(*s),
            Command::SetParameter { key, value } => {
                let Some(current) = self.scenario.clone() else {
                    return true;
                };
                let rebuilt = toml::to_string(&current)
                    .map_err(|e| e.to_string())
                    .and_then(|text| {
                        Scenario::from_toml(&current.name, &text, &[format!("{key}={value}")])
                            .map_err(|e| e.to_string())
                    });
                match rebuilt {
                    Ok(s) => {
                        let keep = self.playing;
                        self.load(s);
                        self.playing = keep && self.run.is_some();
                    }
                    Err(e) => self.snapshot.status = RunStatus::Rejected(e),
                }
            }
            Command::SetRun(settings) if !(settings.theta.is_finite() && settings.theta > 0.0) => {
                // The settings stay as they were: no snapshot shows a speed that is no number.
                self.snapshot.status = RunStatus::Rejected(
                    crate::error::InputError::invalid(
                        "ϑ",
                        settings.theta,
                        "a number greater than 0",
                    )
                    .to_string(),
                );
            }
            Command::SetRun(settings) => {
                let new_load = settings.load != self.settings.load;
                self.settings = settings;
                if new_load {
                    self.restart_curves();
                }
                self.restart();
            }
            Command::Play => {
                if self.run.as_ref().is_some_and(LivePassage::finished) {
                    self.restart();
                }
                self.playing = self.run.is_some();
            }
            Command::Pause => self.playing = false,
            Command::Step(n) => {
                self.playing = false;
                self.pending_steps += n;
            }
            Command::Reset => {
                self.playing = false;
                self.pending_steps = 0;
                self.restart();
            }
            Command::SetPlaybackRate(r) => {
                if r.is_finite() && r > 0.0 {
                    self.rate = r;
                }
            }
            Command::Compare(on) => {
                if on != self.compare {
                    self.compare = on;
                    let keep = self.playing;
                    self.restart();
                    self.playing = keep && self.run.is_some();
                }
            }
            Command::StartEnvelope { job, inputs } => self.start_envelope(job, &inputs),
            Command::CancelEnvelope(job) => {
                if let Some(running) = self.envelope.as_ref().filter(|e| e.id() == job) {
                    running.cancel();
                }
            }
            Command::Shutdown => return false,
        }
        true
    }

    /// Starts the envelope `job` on the current bridge, tagged with its generation, in
    /// place of a running one (dropped, so cancelled); a refusal is published at once.
    fn start_envelope(&mut self, job: JobId, inputs: &EnvelopeInputs) {
        self.envelope = None;
        let jobs = &mut self.snapshot.envelope;
        jobs.taken = Some(job);
        jobs.running = None;
        let generation = self.snapshot.bridge_generation;
        let started = match (&self.snapshot.bridge, &self.facts) {
            (Some(bridge), Some(facts)) => {
                EnvelopeJob::start(job, inputs, bridge, facts, generation)
            }
            _ => Err("the bridge is still being built".into()),
        };
        match started {
            Ok(running) => {
                jobs.error = None;
                jobs.running = Some(running.progress());
                self.envelope = Some(running);
            }
            Err(e) => jobs.error = Some((generation, e)),
        }
    }

    /// Takes the envelope's progress and, once it has ended, its outcome; true where
    /// either changed.
    fn poll_envelope(&mut self) -> bool {
        let Some(job) = &self.envelope else {
            return false;
        };
        let jobs = &mut self.snapshot.envelope;
        if job.take_outcome(jobs) {
            self.envelope = None;
            return true;
        }
        let progress = Some(job.progress());
        let changed = jobs.running != progress;
        jobs.running = progress;
        changed
    }

    /// Whether the curves are still being computed.
    fn curves_running(&self) -> bool {
        self.curves.as_ref().is_some_and(|c| c.progress().is_some())
    }

    /// Whether there is work to do without a new command (the thread's curves work on
    /// their own).
    fn busy(&self) -> bool {
        self.playing
            || self.pending_steps > 0
            || (self.curve_driver == CurveDriver::Rounds && self.curves_running())
    }

    /// One round of both drivers: handle `commands` in order, then do the work that is due
    /// within `budget` (requested steps, else playback in scaled real time), then take the
    /// curves' new points (in-frame: step them in what is left of the budget). Returns
    /// None after `Shutdown`, else whether anything changed (the caller then publishes).
    fn round(
        &mut self,
        commands: impl IntoIterator<Item = Command>,
        budget: Budget,
    ) -> Option<bool> {
        let started = Instant::now();
        let mut changed = false;
        for c in commands {
            if !self.handle(c) {
                return None;
            }
            changed = true;
        }
        if changed {
            self.clock = Instant::now();
            self.sim_debt = 0.0;
        }
        let stepping = Instant::now();
        self.times.commands = ms(stepping.duration_since(started));
        if self.pending_steps > 0 {
            let n = self.pending_steps.min(budget.max_steps);
            self.pending_steps -= n;
            self.advance(n);
            changed = true;
        } else if self.playing {
            let now = Instant::now();
            self.sim_debt += now.duration_since(self.clock).as_secs_f64() * self.rate;
            self.clock = now;
            let dt = self.run.as_ref().map_or(1.0, LivePassage::dt);
            let mut n = 0;
            while self.sim_debt >= dt && started.elapsed() < budget.time && n < budget.max_steps {
                self.advance(1);
                self.sim_debt -= dt;
                n += 1;
                if !self.playing {
                    break;
                }
            }
            changed |= n > 0;
            self.sim_debt = self.sim_debt.min(10.0 * dt);
        }
        let curving = Instant::now();
        self.times.passage = ms(curving.duration_since(stepping));
        self.times.curves = 0.0;
        if let Some(curves) = self.curves.as_mut() {
            let left = budget.time.saturating_sub(started.elapsed());
            let (ended, steps) = curves.poll(&mut self.curve_points, left, budget.curve_steps);
            self.steps_since_publish += steps;
            changed |= steps > 0;
            if ended {
                self.curve_points
                    .sort_by(|a, b| a.theta.total_cmp(&b.theta));
                self.snapshot.daf_curve = Arc::new(self.curve_points.clone());
                changed = true;
            }
            self.times.curves = ms(curving.elapsed());
        }
        changed |= self.poll_envelope();
        Some(changed)
    }

    /// The thread's loop: wait for commands while idle (briefly while the curves come in),
    /// take all that are queued, run a round, publish.
    #[cfg(not(target_arch = "wasm32"))]
    fn serve(&mut self, rx: Receiver<Command>) {
        loop {
            let first = if self.busy() {
                rx.try_recv().map_err(|e| match e {
                    mpsc::TryRecvError::Empty => RecvTimeoutError::Timeout,
                    mpsc::TryRecvError::Disconnected => RecvTimeoutError::Disconnected,
                })
            } else {
                let wait = if self.curves_running() || self.envelope.is_some() {
                    5
                } else {
                    100
                };
                rx.recv_timeout(Duration::from_millis(wait))
            };
            let commands: Vec<Command> = match first {
                Ok(c) => std::iter::once(c).chain(rx.try_iter()).collect(),
                Err(RecvTimeoutError::Disconnected) => return,
                Err(RecvTimeoutError::Timeout) => Vec::new(),
            };
            match self.round(commands, Budget::THREAD) {
                None => return,
                Some(true) => self.publish(false),
                Some(false) => {
                    if self.playing {
                        std::thread::sleep(Duration::from_millis(2));
                    }
                }
            }
        }
    }

    fn advance(&mut self, steps: usize) {
        let Some(run) = self.run.as_mut() else {
            return;
        };
        let mut ended = false;
        for _ in 0..steps {
            match run.step() {
                Ok(true) => {
                    self.steps_since_publish += 1;
                    for c in &mut self.companions {
                        c.step();
                    }
                }
                Ok(false) => {
                    ended = true;
                    break;
                }
                Err(e) => {
                    self.stop_diverged(&e);
                    return;
                }
            }
        }
        if ended || run.finished() {
            self.playing = false;
            self.snapshot.status = RunStatus::Finished;
            self.finish_run();
        } else {
            self.snapshot.status = if self.playing {
                RunStatus::Playing
            } else {
                RunStatus::Paused
            };
        }
    }

    /// Stops the run where a step failed with `e`; the snapshot keeps its last state.
    fn stop_diverged(&mut self, e: &SolverError) {
        self.playing = false;
        let time = self.run.as_ref().map_or(0.0, |run| run.failure_time(e));
        self.snapshot.status = RunStatus::Diverged {
            time,
            cause: e.to_string(),
        };
    }

    /// Records every step the passages have taken, before a publication: the record
    /// published is then the drawn state's ([`LivePassage::flush`]).
    fn flush(&mut self) {
        self.companions.iter_mut().for_each(Companion::flush);
        if let Some(Err(e)) = self.run.as_mut().map(LivePassage::flush) {
            self.stop_diverged(&e);
        }
    }

    /// Adds the finished run's point to the DAF curves (a preset's terms only: a curve is
    /// a preset's).
    fn finish_run(&mut self) {
        let Some(run) = &self.run else {
            return;
        };
        let (model, theta) = (self.settings.model, self.settings.theta);
        if self.settings.terms != model.terms() {
            return;
        }
        let point = DafPoint {
            model,
            theta,
            dafs: run.dafs(),
        };
        if !point.midspan().is_finite() {
            return;
        }
        self.curve_points
            .retain(|p| !(p.model == model && (p.theta - theta).abs() < 1e-9));
        self.curve_points.push(point);
        self.curve_points
            .sort_by(|a, b| a.theta.total_cmp(&b.theta));
        self.snapshot.daf_curve = Arc::new(self.curve_points.clone());
    }

    fn publish(&mut self, force: bool) {
        let now = Instant::now();
        let since = now.duration_since(self.last_publish).as_secs_f64();
        if !force && since < 1.0 / 60.0 && self.playing {
            return;
        }
        if since > 0.0 {
            let rate = self.steps_since_publish as f64 / since;
            self.snapshot.steps_per_second = if since < 2.0 { rate } else { 0.0 };
        }
        self.steps_since_publish = 0;
        self.last_publish = now;
        self.flush();
        let s = &mut self.snapshot;
        s.settings = self.settings.clone();
        s.playback_rate = self.rate;
        s.comparing = self.compare;
        s.comparison = Arc::new(self.companions.iter().map(Companion::track).collect());
        s.curve_progress = self.curves.as_ref().and_then(Curves::progress);
        s.curves = self.curve_driver != CurveDriver::Off;
        if let Some(run) = self.run.as_ref() {
            let state = run.stepper.state();
            let (beam_axial, cable_axial, daf) = run.forces(&state.displacement);
            let s = &mut self.snapshot;
            s.beam_axial = Arc::new(beam_axial);
            s.cable_axial = Arc::new(cable_axial);
            s.hanger_daf = Arc::new(daf);
            s.speed_mps = run.speed;
            s.speed_scale = run
                .bridge
                .properties
                .as_ref()
                .map_or(1.0, |p| p.speed_scale);
            s.time = run.time();
            s.end_time = run.end_time();
            s.dt = run.dt();
            s.strip_front = run.front();
            s.strip_length = run.strip_length;
            s.coach_length = run.coach_length;
            s.train = run.train.clone();
            s.inertial = Arc::new(run.inertial_forces(&state));
            s.displacement = Arc::new(state.displacement);
            s.history = Arc::new(run.history.published());
            s.reference = Arc::clone(&run.reference);
            // Four FFTs of the whole record, here rather than in every frame of the UI: at
            // every publication while paused, every ACCELERATION_VIEW_INTERVAL_S while
            // playing (in the browser the worker steps in the frame), and at once for a new
            // record.
            let (at, len) = self.accelerations_at;
            let due = !self.playing
                || s.history.t.len() < len
                || now.duration_since(at).as_secs_f64() >= ACCELERATION_VIEW_INTERVAL_S;
            if due {
                let band_hz = s
                    .facts
                    .as_ref()
                    .map(|f| bridge_code::acceleration_band_hz(&f.vertical_frequencies_hz()));
                let h = &s.history;
                s.accelerations = Arc::new(
                    [&h.girder_acc_050, &h.girder_acc_075]
                        .map(|a| AccelerationView::of(a, s.dt, band_hz)),
                );
                self.accelerations_at = (now, h.t.len());
            }
        }
        let s = &mut self.snapshot;
        s.serial += 1;
        let mut published = Arc::new(s.clone());
        // Only the pointers are swapped under the lock the UI's `latest` takes: the older
        // snapshot is dropped (freed, where the UI holds no copy) after it is released.
        match self.shared.lock() {
            Ok(mut slot) => std::mem::swap(&mut *slot, &mut published),
            Err(poisoned) => std::mem::swap(&mut *poisoned.into_inner(), &mut published),
        }
        drop(published);
        (self.wake)();
    }
}

/// Where a headless run stops.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Until {
    /// At this time, s.
    Time(f64),
    /// When the strip's front reaches this X1, m.
    Front(f64),
}

/// Runs a passage on the calling thread (no solver thread, no UI) up to `until` and
/// returns the snapshot there; for `tiedarch snapshot` and tests. Deterministic: the
/// number of steps follows from the time step alone.
pub fn run_headless(
    scenario: Scenario,
    settings: RunSettings,
    until: Until,
) -> Result<Snapshot, String> {
    let shared = Arc::new(Mutex::new(Arc::new(Snapshot::empty())));
    let mut worker = Worker::new(shared, Box::new(|| {}), settings, CurveDriver::Off);
    worker.load(scenario);
    if let RunStatus::Rejected(why) = &worker.snapshot.status {
        return Err(why.clone());
    }
    let (dt, speed) = worker
        .run
        .as_ref()
        .map_or((1.0, 1.0), |r| (r.dt(), r.speed));
    let time = match until {
        Until::Time(t) => t,
        Until::Front(x) => x / speed,
    };
    if !time.is_finite() || time < 0.0 {
        return Err(format!(
            "the stop time {time} s must be a finite number ≥ 0"
        ));
    }
    let steps = (time / dt - 1e-9).ceil().max(0.0) as usize;
    worker.advance(steps);
    worker.publish(true);
    Ok(worker.snapshot.clone())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn in_frame(budget: Budget) -> SolverHandle {
        let scenario = Scenario::load("beam", &[]).expect("beam");
        // The beam has no speed scale: ϑ is the speed in m/s.
        let settings = RunSettings {
            theta: 40.0,
            ..RunSettings::default()
        };
        SolverHandle::in_frame(scenario, settings, false, true, Box::new(|| {}), budget)
    }

    #[test]
    fn a_slow_frame_stretches_the_round_to_a_third_of_it_up_to_the_cap() {
        let of = |ms| Budget::FRAME.in_frame_of(Duration::from_millis(ms));
        assert_eq!(of(16), Budget::FRAME);
        assert_eq!(of(150).time, Duration::from_millis(50));
        assert_eq!(of(150).max_steps, Budget::FRAME.max_steps);
        assert_eq!(of(2_000).time, Budget::SLOW_FRAME_TIME);
        let long = Budget {
            time: Duration::from_secs(60),
            ..Budget::FRAME
        };
        assert_eq!(long.in_frame_of(Duration::from_millis(500)), long);
    }

    #[test]
    fn in_frame_first_pump_only_publishes_then_builds() {
        let mut h = in_frame(Budget::FRAME);
        h.pump();
        assert_eq!(h.latest().status, RunStatus::Building);
        assert!(h.latest().bridge.is_none());
        h.pump();
        let s = h.latest();
        assert_eq!(s.status, RunStatus::Paused);
        assert!(s.bridge.is_some());
    }

    #[test]
    fn in_frame_steps_are_capped_per_frame() {
        let mut h = in_frame(Budget {
            time: Duration::from_secs(60),
            max_steps: 7,
            curve_steps: 7,
        });
        h.pump();
        h.pump();
        let before = h.latest().history.t.len();
        h.send(Command::Step(20));
        h.pump();
        assert_eq!(h.latest().history.t.len(), before + 7);
        h.pump();
        h.pump();
        assert_eq!(h.latest().history.t.len(), before + 20);
        h.pump();
        assert_eq!(h.latest().history.t.len(), before + 20);
    }

    #[test]
    fn in_frame_curves_fill_progressively_from_the_bridge_on() {
        let mut h = in_frame(Budget {
            time: Duration::from_secs(60),
            max_steps: 100,
            curve_steps: 100,
        });
        h.pump();
        h.pump();
        let mut partial = false;
        for _ in 0..100_000 {
            h.pump();
            let s = h.latest();
            if !s.daf_curve.is_empty() && s.curve_progress.is_some() {
                partial = true;
            }
            if s.curve_progress.is_none() {
                break;
            }
        }
        let s = h.latest();
        assert!(partial, "points appeared while the curves went on");
        assert!(s.curve_progress.is_none(), "the curves ended");
        // The beam has no stability limit in the way: every model at every speed.
        assert_eq!(s.daf_curve.len(), curves::SPEEDS * curves::MODELS.len());
        assert!(
            s.daf_curve
                .iter()
                .all(|p| p.midspan().is_finite() && p.midspan() > 0.5)
        );
        assert!(s.daf_curve.windows(2).all(|w| w[0].theta <= w[1].theta));
    }

    #[test]
    fn a_new_load_drops_the_old_curves() {
        let mut h = in_frame(Budget {
            time: Duration::from_secs(60),
            max_steps: 2_000,
            curve_steps: 2_000,
        });
        h.pump();
        h.pump();
        while h.latest().daf_curve.is_empty() {
            h.pump();
        }
        let settings = RunSettings {
            load: LoadChoice::HslmA(1),
            ..h.latest().settings.clone()
        };
        h.send(Command::SetRun(settings));
        h.pump();
        let s = h.latest();
        assert!(
            s.curve_progress.is_some_and(|p| p.done <= 4),
            "{:?}",
            s.curve_progress
        );
        assert!(s.daf_curve.len() <= 4);
    }

    #[test]
    fn history_csv_of_the_app_history_matches_the_cli_columns() {
        let mut h = in_frame(Budget::FRAME);
        h.pump();
        h.pump();
        h.send(Command::Step(3));
        h.pump();
        let s = h.latest();
        let text =
            crate::bridge::responses::history_csv(&s.history.samples(), &s.reference.samples());
        let lines: Vec<&str> = text.lines().collect();
        assert_eq!(lines[0], crate::bridge::responses::HISTORY_CSV_HEADER);
        assert_eq!(lines.len(), 1 + s.history.t.len());
        assert!(
            lines[1..]
                .iter()
                .all(|l| l.split(',').count() == 10 && !l.ends_with(','))
        );
    }

    /// A headless worker on `scenario` ready to play `settings`' passage.
    fn played(scenario: &str, settings: RunSettings) -> Worker {
        let shared = Arc::new(Mutex::new(Arc::new(Snapshot::empty())));
        let mut worker = Worker::new(shared, Box::new(|| {}), settings, CurveDriver::Off);
        worker.load(Scenario::load(scenario, &[]).expect("a scenario"));
        worker
    }

    /// The batch run of the worker's passage (its record's own settings), not yet stepped.
    fn batch_of(worker: &Worker) -> Box<dyn Stepper + Send> {
        let (run, facts) = (worker.run.as_ref(), worker.facts.as_ref());
        let (run, facts) = run.zip(facts).expect("the passage");
        let record = &run.stepper.progress().record.settings;
        facts
            .stepper(&run.bridge, record.clone())
            .expect("the batch run")
    }

    /// Every number of a sample, in a fixed order.
    fn numbers(s: &Sample) -> Vec<f64> {
        let scalars = [s.time, s.front, s.girder_u3_050, s.girder_u3_075];
        let more = [s.girder_a3_050, s.girder_a3_075, s.arch_u3_crown];
        let fields = [&s.girder_a3, &s.girder_m2, &s.girder_n, &s.arch_m2];
        let fields = fields.into_iter().chain([&s.arch_n, &s.hanger_n]);
        scalars
            .into_iter()
            .chain(more)
            .chain(fields.flatten().copied())
            .collect()
    }

    /// Whether `a` and `b` agree to `1e-12` of their largest magnitude (of each series).
    fn assert_agree(a: &[Vec<f64>], b: &[Vec<f64>], what: &str) {
        assert_eq!(a.len(), b.len(), "{what}: lengths");
        let width = a.first().map_or(0, Vec::len);
        for i in 0..width {
            let size = a.iter().chain(b).map(|x| x[i].abs()).fold(0.0, f64::max);
            for (k, (x, y)) in a.iter().zip(b).enumerate() {
                assert_eq!(x.len(), y.len(), "{what}: widths at {k}");
                let (x, y) = (x[i], y[i]);
                assert!(
                    (x - y).abs() <= 1e-12 * size,
                    "{what}[{k}][{i}]: {x} against {y}"
                );
            }
        }
    }

    /// Issue 12: the played passage records in the reduced model's blocks, whole at every
    /// publication: the published history is as long as the steps taken, the state drawn
    /// is the batch run's after as many steps, and the whole record, the batch run's.
    #[test]
    fn a_played_reduced_passage_records_what_its_batch_run_records() {
        let mut worker = played("paper-300", RunSettings::default());
        let mut batch = batch_of(&worker);
        let mut taken = 0;
        let chunks = [1, 2, 3, 5, 8, 13, 21, 31, 32, 33, 64];
        for n in chunks.into_iter().cycle() {
            worker.advance(n);
            worker.publish(true);
            for _ in 0..n {
                if batch.step().expect("a stable passage") != StepOutcome::Finished {
                    taken += 1;
                }
            }
            let s = &worker.snapshot;
            assert_eq!(s.history.t.len(), taken + 1, "after {taken} steps");
            assert_eq!(s.time, s.history.t[taken]);
            let drawn = [s.displacement.to_vec()];
            assert_agree(&drawn, &[batch.state().displacement], "the drawn state");
            if s.status == RunStatus::Finished {
                break;
            }
        }
        let run = worker.run.as_ref().expect("the passage");
        let played: Vec<Vec<f64>> = run
            .stepper
            .progress()
            .record
            .history
            .iter()
            .map(numbers)
            .collect();
        let recorded = &batch.progress().record.history;
        assert_eq!(recorded.len(), taken + 1);
        assert_agree(
            &played,
            &recorded.iter().map(numbers).collect::<Vec<_>>(),
            "the record",
        );
        let published = worker.snapshot.history.samples();
        let scalars = |s: &Sample| {
            let mut s = s.clone();
            s.keep_scalars();
            numbers(&s)
        };
        assert_agree(
            &published.iter().map(scalars).collect::<Vec<_>>(),
            &recorded.iter().map(scalars).collect::<Vec<_>>(),
            "the published history",
        );
        let dead = &run.bridge.dead.hanger_forces;
        let largest = (0..dead.len())
            .map(|h| {
                recorded
                    .iter()
                    .map(|s| (s.hanger_n[h] - dead[h]).abs())
                    .fold(0.0, f64::max)
            })
            .collect();
        assert_agree(
            std::slice::from_ref(&run.hanger_dn_max),
            &[largest],
            "the hangers' ΔN maxima",
        );
    }

    /// Issue 12: beyond the moving mass's stability limit (NSA at α = 12 on the beam, as
    /// in tests/modal_superposition.rs), the played passage stops where its batch run
    /// does, with its error, though the growth is found in a block of steps.
    #[test]
    fn a_played_reduced_passage_diverges_where_its_batch_run_does() {
        let mut worker = played("beam", RunSettings::default());
        let (bridge, facts) = (worker.snapshot.bridge.clone(), worker.facts.clone());
        let (bridge, facts) = bridge.zip(facts).expect("the beam");
        let settings = RunSettings {
            // The beam has no speed scale: ϑ is the speed in m/s.
            theta: 12.0 * 2.0 * facts.first_vertical_hz * bridge.model.span,
            ..RunSettings::default()
        };
        worker.handle(Command::SetRun(settings));
        let mut batch = batch_of(&worker);
        let error = crate::analyses::passage::step_to_end(batch.as_mut(), &|| false)
            .expect("not cancelled")
            .expect("a passage beyond the stability limit");
        while matches!(
            worker.snapshot.status,
            RunStatus::Paused | RunStatus::Playing
        ) {
            worker.advance(7);
            worker.publish(true);
        }
        let SolverError::Diverged { time, step, .. } = &error else {
            panic!("{error}");
        };
        assert_ne!(step % 7, 0, "step {step} ends a publication's steps");
        let cause = error.to_string();
        assert_eq!(
            worker.snapshot.status,
            RunStatus::Diverged { time: *time, cause }
        );
        assert_eq!(worker.snapshot.history.t.len(), *step);
        assert_agree(
            &[worker.snapshot.displacement.to_vec()],
            &[batch.state().displacement],
            "the state at the failed step",
        );
    }

    /// The in-frame worker's bridge-building pumps, then `commands` and one more round.
    fn pumped(h: &mut SolverHandle, commands: impl IntoIterator<Item = Command>) -> Arc<Snapshot> {
        for c in commands {
            h.send(c);
        }
        h.pump();
        h.latest()
    }

    /// An LM71 envelope at one speed (two passages with its static one).
    fn one_speed(job: u64) -> Command {
        Command::StartEnvelope {
            job: JobId(job),
            inputs: EnvelopeInputs {
                trains: super::super::envelope_job::TrainSet::Lm71,
                from_kmh: 200.0,
                to_kmh: 200.0,
                ..EnvelopeInputs::default()
            },
        }
    }

    /// Rounds until the envelope job has ended.
    fn until_ended(h: &mut SolverHandle, job: u64) -> Arc<Snapshot> {
        let started = Instant::now();
        loop {
            let s = pumped(h, []);
            if !s.envelope.pending(JobId(job)) || started.elapsed().as_secs() > 600 {
                return s;
            }
            std::thread::sleep(Duration::from_millis(10));
        }
    }

    fn rebuild() -> Command {
        Command::SetParameter {
            key: "beam.elements".into(),
            value: "12".into(),
        }
    }

    #[test]
    fn an_envelope_of_an_older_bridge_is_never_shown_as_the_current_ones() {
        // The envelope ends after the bridge was rebuilt: it is tagged with the first
        // bridge's generation, taken when the job started.
        let mut h = in_frame(Budget::FRAME);
        h.pump();
        let first = pumped(&mut h, []).bridge_generation;
        let s = pumped(&mut h, [one_speed(1)]);
        assert!(s.envelope.pending(JobId(1)), "{:?}", s.envelope.error);
        let s = pumped(&mut h, [rebuild()]);
        assert!(s.bridge_generation > first);
        let s = until_ended(&mut h, 1);
        let finished = s.envelope.finished.as_ref().expect("an envelope");
        assert_eq!(finished.generation, first);
        assert_ne!(s.bridge_generation, first);
    }

    /// Found adding the code check to the worker fuzz (issue 14): an envelope that failed or
    /// was cancelled on a bridge since rebuilt showed its error under the new bridge.
    #[test]
    fn issue14_an_envelope_error_of_an_older_bridge_was_shown_as_the_current_ones() {
        let mut h = in_frame(Budget::FRAME);
        h.pump();
        let first = pumped(&mut h, []).bridge_generation;
        pumped(&mut h, [one_speed(1), Command::CancelEnvelope(JobId(1))]);
        let s = until_ended(&mut h, 1);
        let error = s.envelope.error.clone().expect("an error");
        assert!(
            error.0 == first && error.1.starts_with("cancelled"),
            "{error:?}"
        );
        let s = pumped(&mut h, [rebuild()]);
        assert_ne!(s.bridge_generation, first);
        assert_eq!(
            s.envelope.error.as_ref().map(|e| e.0),
            Some(first),
            "the error stays the first bridge's"
        );
    }

    /// Found adding the code check to the worker fuzz (issue 14): an envelope started while
    /// one ran replaced it without cancelling it, and its thread ran on to the end.
    #[test]
    fn issue14_a_restarted_envelope_left_the_older_one_running() {
        let shared = Arc::new(Mutex::new(Arc::new(Snapshot::empty())));
        let mut worker = Worker::new(
            shared,
            Box::new(|| {}),
            RunSettings::default(),
            CurveDriver::Off,
        );
        worker.load(Scenario::load("beam", &[]).expect("beam"));
        worker.handle(one_speed(1));
        let first = worker.envelope.as_ref().expect("started").cancel_flag();
        worker.handle(one_speed(2));
        assert!(
            first.load(std::sync::atomic::Ordering::Relaxed),
            "the first run goes on"
        );
        assert_eq!(
            worker.envelope.as_ref().map(EnvelopeJob::id),
            Some(JobId(2))
        );
        let started = Instant::now();
        while worker.envelope.is_some() && started.elapsed().as_secs() < 600 {
            std::thread::sleep(Duration::from_millis(20));
            worker.poll_envelope();
        }
        let finished = worker.snapshot.envelope.finished.as_ref();
        assert!(finished.is_some(), "{:?}", worker.snapshot.envelope.error);
    }
}
