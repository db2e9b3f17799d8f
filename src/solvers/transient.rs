//! The transient run: implicit generalized-α (Chung-Hulbert) with Newton-Raphson in every
//! step, from the prestressed dead-load state, under the moving strip.
//!
//! The balance at the shifted instants (see [`super::generalized_alpha`]) is
//!
//! (M + M_ns) a_{n+1−αm} + (C + C_ns) v_{n+1−αf} + f_int(q_dead + u_{n+1−αf}) + K_ns u_{n+1−αf}
//!   = F_dead + F_ns,
//!
//! with u the displacement from the dead-load state, C = aM + bK_T0 (Rayleigh, with the
//! prestressed tangent), and the strip's matrices taken with its position at t_{n+1−αf}.
//! The Newton tangent is c_m (M + M_ns) + c_c (C + C_ns) + c_k (K_T + K_ns); it is not
//! symmetric (C_ns, K_ns), so it is factorised by sparse LU, the symbolic analysis reused.
//! The linearised option freezes K_T at the prestressed state and f_int at
//! f_int(q_dead) + K_T0 u: each step is then one linear solve.
//!
//! [`Transient::step`] advances one step and returns; the CLI, a background thread and a
//! browser frame loop all drive the same object.

use super::generalized_alpha::GeneralizedAlpha;
use crate::assembly::{Assembler, SparseMatrix};
use crate::bridge::prestressed::PrestressedBridge;
use crate::bridge::responses::{self, Sample};
use crate::elements::beam;
use crate::error::{Error, InputError, SolverError};
use crate::loads::MovingLoad;
use crate::loads::axle_train::AxleTrain;
use crate::loads::moving_strip::{ElementLoad, MovingStrip, Terms};
use crate::loads::trains::Train;
use crate::numerics::linear::{Factorization, LinearSolver, multiply};
use crate::numerics::static_newton::norm;
pub use crate::scenario::Method;
use serde::{Deserialize, Serialize};
use std::sync::Arc;

/// Newton tolerance on the out-of-balance force, relative to the strip's whole weight.
pub const TOLERANCE: f64 = 1e-8;
/// Newton iterations allowed per step.
pub const MAX_ITERATIONS: usize = 25;
/// A girder displacement more than this many times the largest static deflection under
/// the load (linear, over its positions) is taken as unbounded growth: no train-bridge
/// resonance of a damped bridge comes near it, while an unstable moving mass passes it
/// within a few steps.
pub const GROWTH_LIMIT: f64 = 10.0;

/// What a run needs besides the bridge.
#[derive(Debug, Clone, PartialEq)]
pub struct TransientSettings {
    /// What moves, at which speed, with which terms.
    pub load: MovingLoad,
    /// Time step, s (None: the spec's rule).
    pub dt: Option<f64>,
    /// Free vibration after the tail leaves, s (None: one fundamental vertical period).
    pub free_vibration_s: Option<f64>,
    /// Generalized-α ρ∞.
    pub rho_inf: f64,
    /// Freeze the tangent at the prestressed state.
    pub linearised: bool,
    /// Direct integration of the whole model, or modal superposition (linearised only).
    pub method: Method,
    /// Modal superposition's cut-off, Hz (None: [`super::reduced::cutoff_hz`]'s rule).
    pub modal_cutoff_hz: Option<f64>,
    /// What every step records.
    pub record: Recording,
}

/// What a run records at every step (and its quasi-static reference at every position).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub enum Recording {
    /// Every response of a [`Sample`].
    #[default]
    All,
    /// Its scalar probes alone ([`responses::Probes::scalars`]: girder U3 and acceleration
    /// at 0.5 L and 0.75 L, the crown's U3): the per-node, per-element and per-hanger
    /// fields stay empty, and so the DAFs of those are None. For a DAF-versus-speed curve
    /// of the midspan deflection, whose passages need nothing else.
    Probes,
}

impl TransientSettings {
    /// The scenario's strip (load.p, load.eccentricity, the given L_p/L) at `speed` m/s with
    /// `terms`, and the scenario's run settings.
    pub fn strip(
        bridge: &PrestressedBridge,
        terms: Terms,
        speed: f64,
        lp_ratio: f64,
        linearised: bool,
    ) -> Self {
        let s = &bridge.scenario;
        let load = MovingLoad::Strip(MovingStrip {
            weight: s.load.p,
            mass: s.load.p / s.steel.gravity,
            length: lp_ratio * bridge.model.span,
            speed,
            eccentricity: s.load.eccentricity,
            terms,
        });
        Self::with_load(bridge, load, linearised)
    }

    /// `train`'s axles at `speed` m/s on the scenario's track line (load.eccentricity) with
    /// `terms` (the axles' masses where the terms keep them), and the scenario's run
    /// settings.
    pub fn train(
        bridge: &PrestressedBridge,
        train: &Train,
        terms: Terms,
        speed: f64,
        linearised: bool,
    ) -> Self {
        let s = &bridge.scenario;
        let load = MovingLoad::Axles(AxleTrain {
            axles: train.axles.clone(),
            speed,
            eccentricity: s.load.eccentricity,
            gravity: s.steel.gravity,
            terms,
        });
        Self::with_load(bridge, load, linearised)
    }

    fn with_load(bridge: &PrestressedBridge, load: MovingLoad, linearised: bool) -> Self {
        let run = &bridge.scenario.run;
        Self {
            load,
            dt: run.dt,
            free_vibration_s: run.free_vibration_s,
            rho_inf: run.rho_inf,
            linearised,
            // The reduced model is of the linearised models: the full tangent is direct.
            method: if linearised {
                run.method
            } else {
                Method::Direct
            },
            modal_cutoff_hz: run.modal_cutoff_hz,
            record: Recording::All,
        }
    }
}

/// How a passage is integrated: one choice, so that no invalid combination of tangent and
/// solver can be asked for.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize, clap::ValueEnum)]
pub enum Integration {
    /// The reduced model ([`super::reduced`]): the prestressed modes the track line
    /// reaches with the static correction, tangent frozen at the prestressed state.
    #[serde(rename = "reduced")]
    Reduced,
    /// The whole model by sparse LU, tangent frozen at the prestressed state (one linear
    /// solve per step).
    #[serde(rename = "linearised")]
    Linearised,
    /// The whole model, Newton on the full nonlinear tangent in every step.
    #[serde(rename = "nonlinear")]
    Nonlinear,
}

impl Integration {
    /// Every choice.
    pub const ALL: [Integration; 3] = [Self::Reduced, Self::Linearised, Self::Nonlinear];

    /// The name used on the command line, in cache keys and in outputs.
    pub fn name(self) -> &'static str {
        match self {
            Self::Reduced => "reduced",
            Self::Linearised => "linearised",
            Self::Nonlinear => "nonlinear",
        }
    }

    /// Whether the tangent is frozen at the prestressed state.
    pub fn linearised(self) -> bool {
        !matches!(self, Self::Nonlinear)
    }

    /// The method that integrates it.
    pub fn method(self) -> Method {
        match self {
            Self::Reduced => Method::Modal,
            _ => Method::Direct,
        }
    }
}

/// The generalized-α integrator of a run's ρ∞ (`run.rho_inf`).
pub fn integrator(rho_inf: f64) -> Result<GeneralizedAlpha, InputError> {
    GeneralizedAlpha::new(rho_inf)
        .map_err(|_| InputError::invalid("run.rho_inf", rho_inf, "a number from 0 to 1"))
}

/// A run's time step and the end of its observation period (spec "Damping and time
/// integration"): dt = min(T6/20, shortest girder element / c) unless `run.dt` is set; the
/// run lasts until the tail leaves plus one fundamental period (or `run.free_vibration_s`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Schedule {
    /// Time step, s.
    pub dt: f64,
    /// End of the observation period, s.
    pub end_time: f64,
}

impl Schedule {
    /// The schedule of `settings` on `bridge`; a speed that is not positive is refused, and
    /// so is a passage of more steps than `run.max_steps` (named by what sets the count:
    /// `run.dt` where it is given, else the speed), before anything is computed.
    pub fn new(
        bridge: &PrestressedBridge,
        settings: &TransientSettings,
        rule: StepRule,
    ) -> Result<Self, InputError> {
        let model = &bridge.model;
        let speed = settings.load.speed();
        if !(speed.is_finite() && speed > 0.0) {
            return Err(InputError::invalid(
                "speed",
                speed,
                "a speed greater than 0 m/s",
            ));
        }
        let element = model
            .girder_elements
            .iter()
            .map(|&e| model.beams[e].length)
            .fold(f64::INFINITY, f64::min);
        let dt = settings
            .dt
            .unwrap_or((rule.sixth_period / 20.0).min(element / speed));
        let end_time = (model.span + settings.load.length()) / speed
            + settings.free_vibration_s.unwrap_or(rule.fundamental_period);
        let steps = (end_time / dt).ceil();
        let limit = bridge.scenario.run.max_steps;
        if steps > limit as f64 {
            let (key, value) = match settings.dt {
                Some(dt) => ("run.dt", format!("{dt:?} s")),
                None => ("speed", format!("{speed:?} m/s")),
            };
            return Err(InputError::invalid(
                key,
                value,
                format!(
                    "a passage of at most run.max_steps = {limit} time steps: this one lasts {end_time:.4e} s at dt = {dt:.4e} s, {steps:.4e} steps; raise run.dt or the speed, or run.max_steps"
                ),
            ));
        }
        Ok(Self { dt, end_time })
    }
}

/// The growth check of a run: the largest linear static deflection under the load's weight
/// over its positions, and the weight's size (the Newton tolerance's scale).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Growth {
    /// The largest norm of the load's weight vector over its positions, N (at least 1).
    pub reference_force: f64,
    /// The largest girder |U3| of the linear static solution over its positions, m.
    pub static_deflection: f64,
    /// Whether the load carries a moving mass (any term beyond its weight): without one, a
    /// growth can only come from the structure itself.
    pub moving_mass: bool,
}

impl Growth {
    /// The load's weight on the girder at [`Self::POSITIONS`] positions over the
    /// observation period, solved on the whole model.
    pub fn new(bridge: &PrestressedBridge, load: &MovingLoad, end_time: f64) -> Self {
        let weight = load.weight_only();
        Self::over_positions(load, end_time, |t| {
            let mut f = weight_vector(&bridge.model, &weight, t);
            let whole = norm(&f);
            bridge.dead.solution.factorization.solve_in_place(&mut f);
            (whole, max_girder_u3(&bridge.model, &f))
        })
    }

    /// Positions of the load's front at which the static deflection is taken.
    pub const POSITIONS: usize = 64;

    /// The check of `load` from `at(t)`: the norm of its weight vector and the largest
    /// girder |U3| of its linear static solution with the front at c t, at
    /// [`Self::POSITIONS`] instants evenly spread over the observation period.
    pub fn over_positions(
        load: &MovingLoad,
        end_time: f64,
        mut at: impl FnMut(f64) -> (f64, f64),
    ) -> Self {
        let (mut whole, mut deflection) = (0.0_f64, 0.0_f64);
        for k in 0..Self::POSITIONS {
            let (f, u3) = at(end_time * k as f64 / Self::POSITIONS as f64);
            whole = whole.max(f);
            deflection = deflection.max(u3);
        }
        Self {
            reference_force: whole.max(1.0),
            static_deflection: deflection,
            moving_mass: load.terms().moves_mass(),
        }
    }

    /// Refuses a displacement `u` (from the dead-load state) reached at `time`, step `step`,
    /// that is not finite or grows past [`GROWTH_LIMIT`] times the static deflection.
    pub fn check(
        &self,
        model: &crate::model::Model,
        u: &[f64],
        time: f64,
        step: usize,
    ) -> Result<(), SolverError> {
        self.check_largest(max_girder_u3(model, u), time, step)
    }

    /// Refuses a state at `time`, step `step`, whose largest girder |U3| is `largest`
    /// (NaN where a displacement is not finite): see [`Self::check`].
    pub fn check_largest(&self, largest: f64, time: f64, step: usize) -> Result<(), SolverError> {
        if !largest.is_finite() {
            return Err(diverged(
                time,
                step,
                "a non-finite displacement (NaN)".into(),
            ));
        }
        if largest > GROWTH_LIMIT * self.static_deflection {
            let likely = if self.moving_mass {
                "likely the centripetal term λc² acting as a compressive force beyond the loaded girder's buckling speed"
            } else {
                "a moving force cannot destabilise a stable structure, so the prestressed state itself must be unstable (K_T0 not positive definite)"
            };
            return Err(diverged(
                time,
                step,
                format!(
                    "the girder displacement grows without bound ({largest:.3} m, more than {GROWTH_LIMIT} times the largest static deflection {:.3} m); {likely}",
                    self.static_deflection
                ),
            ));
        }
        Ok(())
    }
}

/// What every run records: its settings, clock and responses.
#[derive(Debug, Clone)]
pub struct Record {
    /// The settings.
    pub settings: TransientSettings,
    /// Time step, s.
    pub dt: f64,
    /// End of the observation period, s.
    pub end_time: f64,
    /// Time reached, s.
    pub time: f64,
    /// Steps taken.
    pub steps: usize,
    /// The recorded responses, one sample per step (the first at t = 0).
    pub history: Vec<Sample>,
}

impl Record {
    /// A run at t = 0 with its first sample (the responses of the settings' [`Recording`]
    /// kept).
    pub fn new(settings: TransientSettings, schedule: Schedule, mut first: Sample) -> Self {
        if settings.record == Recording::Probes {
            first.keep_scalars();
        }
        Self {
            settings,
            dt: schedule.dt,
            end_time: schedule.end_time,
            time: 0.0,
            steps: 0,
            history: vec![first],
        }
    }

    /// Whether the observation period is over.
    pub fn is_finished(&self) -> bool {
        self.is_finished_at(self.time)
    }

    /// Whether a run at `time` is past the observation period.
    pub fn is_finished_at(&self, time: f64) -> bool {
        time >= self.end_time - 1e-9 * self.dt
    }

    /// Takes one step: the clock advances and the responses measured at the new state
    /// (live displacement `u`, acceleration `a`) are kept, those of the settings'
    /// [`Recording`].
    pub fn advance(&mut self, bridge: &PrestressedBridge, u: &[f64], a: &[f64]) {
        let record = self.settings.record;
        self.advance_with(|time, front| match record {
            Recording::All => bridge.measure(u, a, time, front),
            Recording::Probes => {
                let probes = &bridge.probes;
                let d = &probes.displacement[..probes.scalar_rows()];
                probes.scalars(
                    &responses::Probes::read(d, u),
                    &responses::Probes::read(&probes.acceleration[..2], a),
                    time,
                    front,
                )
            }
        });
    }

    /// Takes one step, keeping the sample that `measure` gives for the new time and the
    /// load's front then.
    pub fn advance_with(&mut self, measure: impl FnOnce(f64, f64) -> Sample) {
        self.time += self.dt;
        self.steps += 1;
        let front = self.settings.load.front(self.time);
        self.history.push(measure(self.time, front));
    }
}

/// Where a run stands.
#[derive(Debug, Clone, Copy)]
pub struct Progress<'a> {
    /// Settings, clock and responses.
    pub record: &'a Record,
    /// Modes superposed (None: the direct method).
    pub modes: Option<usize>,
}

/// A run's live state (from the dead-load state, equation vectors) at its clock.
#[derive(Debug, Clone, PartialEq)]
pub struct State {
    /// Displacement.
    pub displacement: Vec<f64>,
    /// Velocity.
    pub velocity: Vec<f64>,
    /// Acceleration.
    pub acceleration: Vec<f64>,
}

/// What [`crate::analyses::passage::run`] and the visualiser drive: a resumable run,
/// direct or reduced.
pub trait Stepper {
    /// Advances one time step.
    fn step(&mut self) -> Result<StepOutcome, SolverError>;
    /// Where the run stands.
    fn progress(&self) -> Progress<'_>;
    /// The live state at the integration's clock, for drawing (the reduced run expands
    /// its modal coordinates here, so it is not for every step of a batch run).
    fn state(&self) -> State;
    /// Records every step taken so far, so that the record is the [`Self::state`]'s (a
    /// live view calls it before it shows them): a run may record in blocks (the reduced
    /// one does), and then its record lags its state until the block is full. A step
    /// found diverging here is returned as [`Self::step`] returns it.
    fn flush_record(&mut self) -> Result<(), SolverError> {
        Ok(())
    }
    /// The quasi-static reference of the run's load with its front at c t for each of
    /// `times` (linear about the prestressed state where `linearised`), measured as the run
    /// measures: on the whole model, solved again for every position, the responses of
    /// the run's [`Recording`] kept.
    fn quasi_static(
        &self,
        bridge: &PrestressedBridge,
        times: &[f64],
        linearised: bool,
    ) -> Result<Vec<Sample>, SolverError> {
        let settings = &self.progress().record.settings;
        let mut samples = quasi_static(bridge, &settings.load, times, linearised)?;
        if settings.record == Recording::Probes {
            samples.iter_mut().for_each(Sample::keep_scalars);
        }
        Ok(samples)
    }
}

impl Stepper for Transient {
    fn step(&mut self) -> Result<StepOutcome, SolverError> {
        Transient::step(self)
    }
    fn progress(&self) -> Progress<'_> {
        Progress {
            record: &self.record,
            modes: None,
        }
    }
    fn state(&self) -> State {
        State {
            displacement: self.u.clone(),
            velocity: self.v.clone(),
            acceleration: self.a.clone(),
        }
    }
}

/// The modal facts the time-step rule needs (spec "Damping and time integration").
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepRule {
    /// Period of the sixth mode, s.
    pub sixth_period: f64,
    /// Period of the first vertical mode (the "fundamental"), s.
    pub fundamental_period: f64,
}

/// What one call of [`Transient::step`] did.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum StepOutcome {
    /// One step was taken.
    Advanced {
        /// Newton iterations it took.
        iterations: usize,
    },
    /// The observation period is over; nothing was done.
    Finished,
}

/// A resumable transient run.
#[derive(Debug)]
pub struct Transient {
    bridge: Arc<PrestressedBridge>,
    record: Record,
    integrator: GeneralizedAlpha,
    damping: SparseMatrix,
    solver: LinearSolver,
    /// The effective matrix's factorisation where it is the same every step.
    effective: Option<Arc<Factorization>>,
    u: Vec<f64>,
    v: Vec<f64>,
    a: Vec<f64>,
    growth: Growth,
}

impl Transient {
    /// Prepares a run at rest in the dead-load state, the strip's front at X1 = 0.
    pub fn new(
        bridge: Arc<PrestressedBridge>,
        settings: TransientSettings,
        rule: StepRule,
    ) -> Result<Self, Error> {
        let integrator = integrator(settings.rho_inf)?;
        let model = &bridge.model;
        let schedule = Schedule::new(&bridge, &settings, rule)?;
        let d = &bridge.scenario.damping;
        let damping = {
            let mut c = bridge.mass.clone();
            for ((ci, mi), ki) in c
                .val_mut()
                .iter_mut()
                .zip(bridge.mass.val())
                .zip(bridge.tangent().val())
            {
                *ci = d.rayleigh_a * mi + d.rayleigh_b * ki;
            }
            c
        };
        let growth = Growth::new(&bridge, &settings.load, schedule.end_time);
        let n = model.n_equations;
        let first = bridge.measure(&vec![0.0; n], &vec![0.0; n], 0.0, 0.0);
        Ok(Self {
            bridge,
            record: Record::new(settings, schedule, first),
            integrator,
            damping,
            solver: LinearSolver::new(),
            effective: None,
            u: vec![0.0; n],
            v: vec![0.0; n],
            a: vec![0.0; n],
            growth,
        })
    }

    /// The bridge.
    pub fn bridge(&self) -> &Arc<PrestressedBridge> {
        &self.bridge
    }

    /// The settings.
    pub fn settings(&self) -> &TransientSettings {
        &self.record.settings
    }

    /// What moves.
    pub fn load(&self) -> &MovingLoad {
        &self.record.settings.load
    }

    /// The generalized-α parameters.
    pub fn integrator(&self) -> &GeneralizedAlpha {
        &self.integrator
    }

    /// Time reached, s.
    pub fn time(&self) -> f64 {
        self.record.time
    }

    /// End of the observation period, s.
    pub fn end_time(&self) -> f64 {
        self.record.end_time
    }

    /// Time step, s.
    pub fn dt(&self) -> f64 {
        self.record.dt
    }

    /// Steps taken.
    pub fn steps(&self) -> usize {
        self.record.steps
    }

    /// X1 of the load's front now, m.
    pub fn strip_front(&self) -> f64 {
        self.record.settings.load.front(self.record.time)
    }

    /// Velocity (equation vector).
    pub fn velocity(&self) -> &[f64] {
        &self.v
    }

    /// Displacement from the dead-load state (equation vector).
    pub fn displacement(&self) -> &[f64] {
        &self.u
    }

    /// Acceleration (equation vector).
    pub fn acceleration(&self) -> &[f64] {
        &self.a
    }

    /// The recorded responses, one sample per step (the first at t = 0).
    pub fn history(&self) -> &[Sample] {
        &self.record.history
    }

    /// Whether the observation period is over.
    pub fn is_finished(&self) -> bool {
        self.record.is_finished()
    }

    fn diverged(&self, cause: String) -> SolverError {
        diverged(
            self.record.time + self.record.dt,
            self.record.steps + 1,
            cause,
        )
    }

    /// Advances one time step.
    pub fn step(&mut self) -> Result<StepOutcome, SolverError> {
        if self.is_finished() {
            return Ok(StepOutcome::Finished);
        }
        let bridge = Arc::clone(&self.bridge);
        let model = &bridge.model;
        let ga = self.integrator;
        let dt = self.record.dt;
        let t_alpha = self.record.time + (1.0 - ga.alpha_f) * dt;
        let loads = self.record.settings.load.element_loads(model, t_alpha);
        // The dead state is taken as exact equilibrium: its round-off residual is removed.
        let mut external: Vec<f64> = bridge.dead.solution.state.force.clone();
        add_element_forces(model, &loads, &mut external);
        let n = self.u.len();
        let (t_next, step_next) = (self.record.time + dt, self.record.steps + 1);
        let bad = |e| diverged(t_next, step_next, format!("invalid integrator state ({e})"));
        let mut u1 = vec![0.0; n];
        let (mut v1, mut a1) = (vec![0.0; n], vec![0.0; n]);
        let (mut um, mut vm, mut am) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
        ga.predictor(dt, &self.u, &self.v, &self.a, &mut u1)
            .map_err(bad)?;
        let (c_m, c_c, c_k) = ga.effective_coefficients(dt);
        // Linearised without a moving mass, the effective matrix is the same every step:
        // factorised once per passage.
        let constant = self.record.settings.linearised && !self.growth.moving_mass;
        let mut factorization = if constant {
            self.effective.clone()
        } else {
            None
        };
        let mut last = f64::INFINITY;
        for iteration in 0..MAX_ITERATIONS {
            ga.newmark_update(dt, &self.u, &self.v, &self.a, &u1, &mut v1, &mut a1)
                .map_err(bad)?;
            ga.mid(ga.alpha_f, &self.u, &u1, &mut um).map_err(bad)?;
            ga.mid(ga.alpha_f, &self.v, &v1, &mut vm).map_err(bad)?;
            ga.mid(ga.alpha_m, &self.a, &a1, &mut am).map_err(bad)?;
            // Internal force and tangent of the structure at u_{n+1−αf}.
            let (internal, tangent) = internal_force(&bridge, self.record.settings.linearised, &um);
            let inertia = multiply(&bridge.mass, &am);
            let damping = multiply(&self.damping, &vm);
            let mut residual: Vec<f64> = (0..n)
                .map(|i| external[i] - inertia[i] - damping[i] - internal[i])
                .collect();
            for l in &loads {
                let t = beam::transformation(&model.beams[l.element].rotation);
                let local = |x: &[f64]| t * model.beam_global_displacements(l.element, x);
                let f = l.mass * local(&am) + l.damping * local(&vm) + l.stiffness * local(&um);
                let global = -(t.transpose() * f);
                Assembler::add_beam_load(model, l.element, global.as_slice(), &mut residual);
            }
            let r = norm(&residual);
            if !r.is_finite() {
                return Err(self
                    .diverged("a non-finite residual (NaN): the Newton iteration blew up".into()));
            }
            if r <= TOLERANCE * self.growth.reference_force {
                return self.commit(u1, v1, a1, iteration);
            }
            if iteration > 3 && r > 1e6 * last {
                return Err(self.diverged(format!(
                    "the Newton iteration diverges (residual {r:.3e} N)"
                )));
            }
            last = r;
            if factorization.is_none() || tangent.is_some() {
                let k = tangent.as_ref().unwrap_or(bridge.tangent());
                let j = effective_matrix(&bridge, &self.damping, k, &loads, [c_m, c_c, c_k]);
                let f = Arc::new(self.solver.lu(&j, "generalized-α effective matrix").map_err(|e| {
                    diverged(t_next, step_next, format!("{e}; likely the centripetal term λc² buckling the loaded girder"))
                })?);
                if constant {
                    self.effective = Some(Arc::clone(&f));
                }
                factorization = Some(f);
            }
            if let Some(f) = &factorization {
                f.solve_in_place(&mut residual);
            }
            let size = u1.iter().fold(1e-6_f64, |m, x| m.max(x.abs()));
            let step = residual.iter().fold(0.0_f64, |m, x| m.max(x.abs()));
            u1.iter_mut().zip(&residual).for_each(|(x, d)| *x += d);
            if step <= 1e-12 * size {
                ga.newmark_update(dt, &self.u, &self.v, &self.a, &u1, &mut v1, &mut a1)
                    .map_err(bad)?;
                return self.commit(u1, v1, a1, iteration + 1);
            }
        }
        Err(self.diverged(format!(
            "Newton did not converge in {MAX_ITERATIONS} iterations (residual {last:.3e} N); likely the moving mass destabilising the girder"
        )))
    }

    fn commit(
        &mut self,
        u: Vec<f64>,
        v: Vec<f64>,
        a: Vec<f64>,
        iterations: usize,
    ) -> Result<StepOutcome, SolverError> {
        let bridge = Arc::clone(&self.bridge);
        let model = &bridge.model;
        self.growth.check(
            model,
            &u,
            self.record.time + self.record.dt,
            self.record.steps + 1,
        )?;
        self.u = u;
        self.v = v;
        self.a = a;
        self.record.advance(&bridge, &self.u, &self.a);
        Ok(StepOutcome::Advanced { iterations })
    }

    /// The element loads at time t (for drawing the load's forces).
    pub fn element_loads(&self, t: f64) -> Vec<ElementLoad> {
        self.record
            .settings
            .load
            .element_loads(&self.bridge.model, t)
    }
}

fn diverged(time: f64, step: usize, cause: String) -> SolverError {
    SolverError::Diverged { time, step, cause }
}

/// Modified-Newton iterations allowed per load position of the nonlinear reference.
pub const QUASI_STATIC_ITERATIONS: usize = 60;

/// The quasi-static reference of the DAFs (paper eq. 9): the responses with the load's front
/// at c·t for each of `times`, its weight only, solved linearly about the prestressed state (`linearised`) or with
/// the members' geometric nonlinearity (modified Newton on the prestressed tangent).
pub fn quasi_static(
    bridge: &PrestressedBridge,
    load: &MovingLoad,
    times: &[f64],
    linearised: bool,
) -> Result<Vec<Sample>, SolverError> {
    let model = &bridge.model;
    let dead = &bridge.dead.solution;
    let n = model.n_equations;
    let zero = vec![0.0; n];
    let mut u = vec![0.0; n];
    let weight = load.weight_only();
    let lives: Vec<Vec<f64>> = times
        .iter()
        .map(|&t| weight_vector(model, &weight, t))
        .collect();
    let scale = lives.iter().map(|f| norm(f)).fold(0.0, f64::max).max(1.0);
    let dead_residual = bridge.dead_residual();
    let mut solver = LinearSolver::new();
    let mut factor: Option<Factorization> = None;
    let mut out = Vec::with_capacity(times.len());
    for (&t, live) in times.iter().zip(lives) {
        let front = load.front(t);
        if linearised {
            u = live;
            dead.factorization.solve_in_place(&mut u);
        } else {
            // Newton with the tangent refreshed only when the iteration slows: the
            // factorisation is carried from one load position to the next.
            let mut converged = false;
            let mut last = f64::INFINITY;
            for _ in 0..QUASI_STATIC_ITERATIONS {
                let total: Vec<f64> = dead.q.iter().zip(&u).map(|(d, x)| d + x).collect();
                let state = bridge
                    .assembler
                    .forces(model, &total, &bridge.dead.prestress);
                let mut r: Vec<f64> = (0..n)
                    .map(|i| bridge.dead_load[i] + live[i] - state.force[i] - dead_residual[i])
                    .collect();
                let size = norm(&r);
                if size <= 1e-8 * scale {
                    converged = true;
                    break;
                }
                if size > 0.25 * last {
                    let tangent = bridge
                        .assembler
                        .state(model, &total, &bridge.dead.prestress)
                        .tangent;
                    factor = Some(solver.factor_symmetric(&tangent, "quasi-static tangent")?);
                }
                last = size;
                match &factor {
                    Some(f) => f.solve_in_place(&mut r),
                    None => dead.factorization.solve_in_place(&mut r),
                }
                u.iter_mut().zip(&r).for_each(|(x, d)| *x += d);
            }
            if !converged {
                return Err(SolverError::NoConvergence {
                    what: format!("quasi-static reference with the front at {front:.2} m"),
                    iterations: QUASI_STATIC_ITERATIONS,
                    residual: f64::NAN,
                    tolerance: 1e-9,
                });
            }
        }
        out.push(bridge.measure(&u, &zero, t, front));
    }
    Ok(out)
}

/// The global load vector of a load's element forces at time t (for the weight alone, the
/// moving force).
pub fn weight_vector(model: &crate::model::Model, load: &MovingLoad, t: f64) -> Vec<f64> {
    let mut f = vec![0.0; model.n_equations];
    add_element_forces(model, &load.element_loads(model, t), &mut f);
    f
}

/// Adds the element loads' force vectors F_ns into a global vector.
fn add_element_forces(model: &crate::model::Model, loads: &[ElementLoad], f: &mut [f64]) {
    for l in loads {
        let global = beam::transformation(&model.beams[l.element].rotation).transpose() * l.force;
        Assembler::add_beam_load(model, l.element, global.as_slice(), f);
    }
}

/// The largest |U3| over the girder's nodes.
fn max_girder_u3(model: &crate::model::Model, u: &[f64]) -> f64 {
    model
        .girder_nodes
        .iter()
        .map(|&k| model.node_displacement(u, k)[2].abs())
        .fold(0.0, f64::max)
}

/// The internal force of the structure at the displacement increment `um` from the
/// dead state, and its tangent where not `linearised` (linearised: f_0 + K_T0 u, the
/// tangent frozen).
fn internal_force(
    bridge: &PrestressedBridge,
    linearised: bool,
    um: &[f64],
) -> (Vec<f64>, Option<SparseMatrix>) {
    if linearised {
        let k0u = multiply(bridge.tangent(), um);
        (
            bridge
                .dead
                .solution
                .state
                .force
                .iter()
                .zip(&k0u)
                .map(|(f, k)| f + k)
                .collect::<Vec<f64>>(),
            None,
        )
    } else {
        let total: Vec<f64> = bridge
            .dead
            .solution
            .q
            .iter()
            .zip(um)
            .map(|(d, x)| d + x)
            .collect();
        let model = &bridge.model;
        let state = bridge
            .assembler
            .state(model, &total, &bridge.dead.prestress);
        (state.force, Some(state.tangent))
    }
}

/// The generalized-α effective matrix c_m M + c_c C + c_k K of the structure with tangent
/// `k`, plus the moving load's element matrices.
fn effective_matrix(
    bridge: &PrestressedBridge,
    damping: &SparseMatrix,
    k: &SparseMatrix,
    loads: &[ElementLoad],
    [c_m, c_c, c_k]: [f64; 3],
) -> SparseMatrix {
    let model = &bridge.model;
    let mut j = bridge.mass.clone();
    let values = j.val_mut();
    for (((x, m), c), k) in values
        .iter_mut()
        .zip(bridge.mass.val())
        .zip(damping.val())
        .zip(k.val())
    {
        *x = c_m * m + c_c * c + c_k * k;
    }
    for l in loads {
        let local = c_m * l.mass + c_c * l.damping + c_k * l.stiffness;
        bridge
            .assembler
            .add_beam_local_matrix(model, values, l.element, &local, 1.0);
    }
    j
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scenario::Scenario;

    #[test]
    fn growth_without_a_moving_mass_blames_the_structure_not_the_centripetal_term() {
        // A moving force cannot destabilise a stable structure: a growth under one can only
        // mean an unstable prestressed state, and the message must say so.
        let bridge = PrestressedBridge::new(&Scenario::load("beam", &[]).unwrap()).unwrap();
        let model = &bridge.model;
        let mut u = vec![0.0; model.n_equations];
        let mid = model.girder_nodes[model.girder_nodes.len() / 2];
        u[model.equations[mid][2].unwrap()] = 1.0;
        for (moving_mass, says) in [(false, "prestressed state"), (true, "centripetal")] {
            let growth = Growth {
                reference_force: 1.0,
                static_deflection: 0.01,
                moving_mass,
            };
            let message = growth.check(model, &u, 1.0, 10).unwrap_err().to_string();
            assert!(message.contains(says), "{message}");
        }
    }
}
