//! Modal superposition of the linearised models: the same generalized-α balance as
//! [`super::transient`] with the tangent frozen at the prestressed state, written in the
//! coordinates q of the lowest prestressed modes, u = Φ q.
//!
//! The modes of K_T0 φ = ω² M φ are M-orthonormal, so the structure's matrices become
//! Φᵀ M Φ = I, Φᵀ K_T0 Φ = Ω² and, with Rayleigh damping C = aM + bK_T0, Φᵀ C Φ =
//! diag(a + b ω²). The moving load's matrices and force are projected from the few girder
//! elements it covers, Φ_eᵀ M_ns Φ_e and so on, with Φ_e the modes' local displacements on
//! element e (computed once). Without a moving mass (MFM) the step is diagonal; with one
//! the small dense effective matrix changes every step and is factorised by LU.
//!
//! The truncated modes' quasi-static part enters through the static correction (the
//! mode-acceleration method): u = Φ q + K_T0⁻¹ F − Φ Ω⁻² Φᵀ F, with F the load's force on
//! the girder at that instant (its weight and the moving mass's interaction forces).
//!
//! The time step, the observation period, the load's terms and the growth check are those
//! of [`super::transient::Transient`]; the responses are recovered from u and a = Φ q̈ by
//! the same [`responses::measure`]. The modal equations need nothing of u, so u and a are
//! recovered [`RECOVERY_BLOCK`] steps at a time (dense matrix products and one sparse solve
//! with as many right-hand sides, several times cheaper per step than one by one) and then
//! checked and recorded step by step, as if each had been recovered on its own.

use super::generalized_alpha::GeneralizedAlpha;
use super::transient::{
    Growth, Progress, Record, Schedule, StepOutcome, StepRule, Stepper, TransientSettings,
    integrator,
};
use crate::analyses::modal;
use crate::analyses::prestressed::PrestressedBridge;
use crate::analyses::responses;
use crate::assembly::Assembler;
use crate::elements::beam;
use crate::error::{Error, InputError, SolverError};
use crate::loads::moving_strip::ElementLoad;
use faer::linalg::matmul::matmul;
use faer::{Accum, MatMut, MatRef, Par};
use nalgebra::{DMatrix, DVector};
use std::sync::Arc;

/// The default cut-off of the modal basis over the sixth mode's frequency f6 (the mode
/// whose period sets the time step, dt ≤ T6/20): 4.76 Hz, 155 modes, on paper-300. Lower
/// cut-offs converge unevenly for the moving-mass models (SA at ϑ = 0.38: crown DAF +0.35 %
/// at 1.98 Hz, −0.65 % at 2.38 Hz; see the README's "Modal superposition").
pub const DEFAULT_CUTOFF_OVER_SIXTH: f64 = 6.0;

/// The largest cut-off accepted, Hz.
pub const MAX_CUTOFF_HZ: f64 = 1e6;

/// The cut-off of a run: `run.modal_cutoff_hz`, or [`DEFAULT_CUTOFF_OVER_SIXTH`] f6.
pub fn cutoff_hz(settings: &TransientSettings, rule: StepRule) -> f64 {
    settings
        .modal_cutoff_hz
        .unwrap_or(DEFAULT_CUTOFF_OVER_SIXTH / rule.sixth_period)
}

/// The prestressed modes below a cut-off frequency, with their local displacements on the
/// girder elements.
#[derive(Debug, Clone)]
pub struct ModalBasis {
    /// The cut-off, Hz.
    pub cutoff_hz: f64,
    /// ω² of every mode kept, ascending, (rad/s)².
    pub omega2: Vec<f64>,
    /// Mass-normalised shapes, one column per mode (equations × modes).
    pub shapes: DMatrix<f64>,
    /// For every beam element on the girder: its local displacements (12 × modes).
    girder: Vec<Option<DMatrix<f64>>>,
    /// The equations of the girder elements' nodes, ascending: where the record reads
    /// accelerations ([`crate::analyses::responses::measure`]).
    deck_rows: Vec<usize>,
    /// Those rows of `shapes`.
    deck_shapes: DMatrix<f64>,
}

/// Checks a modal cut-off frequency.
pub fn check_cutoff(cutoff_hz: f64) -> Result<(), InputError> {
    if cutoff_hz.is_finite() && cutoff_hz > 0.0 && cutoff_hz <= MAX_CUTOFF_HZ {
        Ok(())
    } else {
        Err(InputError::invalid(
            "run.modal_cutoff_hz",
            cutoff_hz,
            "a frequency greater than 0 and at most 1000000 Hz",
        ))
    }
}

impl ModalBasis {
    /// Every prestressed mode below `cutoff_hz` (shift-invert Lanczos, asked for more
    /// modes until the highest found passes the cut-off).
    pub fn new(bridge: &PrestressedBridge, cutoff_hz: f64) -> Result<Self, Error> {
        check_cutoff(cutoff_hz)?;
        let n = bridge.model.n_equations;
        let mut count = 32.min(n);
        let modes = loop {
            let modes = modal::modes(bridge, count)?;
            let highest = modes.last().map_or(0.0, |m| m.frequency_hz);
            if highest >= cutoff_hz || count >= n {
                break modes;
            }
            // Mode counts grow about in proportion to frequency here (girder, ribs and
            // hanger strings): aim past the cut-off.
            let aim = (count as f64 * 1.2 * cutoff_hz / highest.max(1e-9)).ceil() as usize;
            count = aim.clamp(count + 16, 2 * count).min(n);
        };
        let kept: Vec<&modal::Mode> = modes
            .iter()
            .filter(|m| m.frequency_hz < cutoff_hz)
            .collect();
        if kept.is_empty() {
            return Err(InputError::invalid(
                "run.modal_cutoff_hz",
                cutoff_hz,
                format!(
                    "a frequency above the first mode's {:.4} Hz",
                    modes.first().map_or(0.0, |m| m.frequency_hz)
                ),
            )
            .into());
        }
        let omega2 = kept
            .iter()
            .map(|m| (2.0 * std::f64::consts::PI * m.frequency_hz).powi(2))
            .collect();
        let shapes = DMatrix::from_fn(n, kept.len(), |i, j| kept[j].shape[i]);
        Ok(Self::with_shapes(bridge, cutoff_hz, omega2, shapes))
    }

    fn with_shapes(
        bridge: &PrestressedBridge,
        cutoff_hz: f64,
        omega2: Vec<f64>,
        shapes: DMatrix<f64>,
    ) -> Self {
        let model = &bridge.model;
        let mut girder = vec![None; model.beams.len()];
        for &e in &model.girder_elements {
            let t = beam::transformation(&model.beams[e].rotation);
            let mut local = DMatrix::zeros(12, shapes.ncols());
            for (j, column) in shapes.column_iter().enumerate() {
                let d = t * model.beam_global_displacements(e, column.as_slice());
                local.column_mut(j).copy_from_slice(d.as_slice());
            }
            girder[e] = Some(local);
        }
        let mut deck_rows: Vec<usize> = model
            .girder_elements
            .iter()
            .flat_map(|&e| model.beam_scatter[e].equations.iter().copied())
            .collect();
        deck_rows.sort_unstable();
        deck_rows.dedup();
        let deck_shapes = shapes.select_rows(deck_rows.iter());
        Self {
            cutoff_hz,
            omega2,
            shapes,
            girder,
            deck_rows,
            deck_shapes,
        }
    }

    /// The modes of this basis below a lower cut-off (the same modes, fewer of them).
    pub fn below(&self, cutoff_hz: f64) -> Result<Self, InputError> {
        check_cutoff(cutoff_hz)?;
        let limit = (2.0 * std::f64::consts::PI * cutoff_hz).powi(2);
        let r = self.omega2.iter().take_while(|&&w2| w2 < limit).count();
        if r == 0 {
            return Err(InputError::invalid(
                "run.modal_cutoff_hz",
                cutoff_hz,
                format!(
                    "a frequency above the first mode's {:.4} Hz",
                    self.omega2[0].sqrt() / (2.0 * std::f64::consts::PI)
                ),
            ));
        }
        Ok(Self {
            cutoff_hz,
            omega2: self.omega2[..r].to_vec(),
            shapes: self.shapes.columns(0, r).into_owned(),
            girder: self
                .girder
                .iter()
                .map(|g| g.as_ref().map(|m| m.columns(0, r).into_owned()))
                .collect(),
            deck_rows: self.deck_rows.clone(),
            deck_shapes: self.deck_shapes.columns(0, r).into_owned(),
        })
    }

    /// Number of modes.
    pub fn len(&self) -> usize {
        self.omega2.len()
    }

    /// Whether the basis is empty (never, once built).
    pub fn is_empty(&self) -> bool {
        self.omega2.is_empty()
    }

    fn local(&self, element: usize) -> &DMatrix<f64> {
        self.girder[element]
            .as_ref()
            .expect("moving loads act on girder elements only")
    }

    /// Φᵀ of the loads' element forces F_ns.
    fn force(&self, loads: &[ElementLoad]) -> DVector<f64> {
        let mut f = DVector::zeros(self.len());
        for l in loads {
            f.gemv_tr(
                1.0,
                self.local(l.element),
                &DVector::from_column_slice(l.force.as_slice()),
                1.0,
            );
        }
        f
    }

    /// Φ Q for the columns of `q` (modes × steps, column-major), zero off the girder's
    /// equations: all that the record reads of the accelerations, at a fraction of the
    /// whole product's cost. Column-major, equations × steps.
    fn expand_on_deck(&self, q: &[f64], steps: usize) -> Vec<f64> {
        let (n, r, d) = (self.shapes.nrows(), self.len(), self.deck_rows.len());
        let mut deck = vec![0.0; d * steps];
        matmul(
            MatMut::from_column_major_slice_mut(&mut deck, d, steps),
            Accum::Replace,
            MatRef::from_column_major_slice(self.deck_shapes.as_slice(), d, r),
            MatRef::from_column_major_slice(q, r, steps),
            1.0,
            Par::Seq,
        );
        let mut out = vec![0.0; n * steps];
        for (column, values) in out.chunks_exact_mut(n).zip(deck.chunks_exact(d)) {
            for (&row, x) in self.deck_rows.iter().zip(values) {
                column[row] = *x;
            }
        }
        out
    }
}

/// The block of steps recovered together: [`ModalTransient`] integrates the modal
/// coordinates step by step (they need nothing else), and recovers the displacements
/// and accelerations of up to this many steps at once, as two matrix products and one
/// sparse solve with as many right-hand sides, before recording them in order.
pub const RECOVERY_BLOCK: usize = 32;

/// Steps integrated and not yet recorded (column-major blocks, one column per step).
#[derive(Debug, Default)]
struct Pending {
    /// q − Ω⁻² Φᵀ F with the static correction, q without (modes × steps).
    corrected: Vec<f64>,
    /// The load's force on the girder F, with the static correction (equations × steps).
    forces: Vec<f64>,
    /// q̈ (modes × steps).
    accelerations: Vec<f64>,
    /// Time and step number of every column.
    steps: Vec<(f64, usize)>,
}

/// A resumable modal-superposition run, the counterpart of
/// [`super::transient::Transient`] for the linearised models.
#[derive(Debug)]
pub struct ModalTransient {
    bridge: Arc<PrestressedBridge>,
    record: Record,
    basis: Arc<ModalBasis>,
    static_correction: bool,
    integrator: GeneralizedAlpha,
    /// Modal damping a + b ω².
    damping: Vec<f64>,
    q: DVector<f64>,
    v: DVector<f64>,
    a: DVector<f64>,
    /// The integration's clock (the record's lags by the steps pending).
    time: f64,
    steps: usize,
    pending: Pending,
    growth: Growth,
}

impl ModalTransient {
    /// Prepares a run at rest in the dead-load state on the modes of `basis`, with the
    /// static correction for the truncated modes where `static_correction`.
    pub fn new(
        bridge: Arc<PrestressedBridge>,
        settings: TransientSettings,
        rule: StepRule,
        basis: Arc<ModalBasis>,
        static_correction: bool,
    ) -> Result<Self, Error> {
        if !settings.linearised {
            return Err(InputError::invalid(
                "run.method",
                "modal",
                "direct for the full tangent; modal superposition is for the linearised models (--linearised)",
            )
            .into());
        }
        let integrator = integrator(settings.rho_inf)?;
        let schedule = Schedule::new(&bridge.model, &settings, rule)?;
        let end_time = schedule.end_time;
        let growth = Growth::new(&bridge, &settings.load, end_time);
        let d = &bridge.scenario.damping;
        let damping = basis
            .omega2
            .iter()
            .map(|w2| d.rayleigh_a + d.rayleigh_b * w2)
            .collect();
        let n = bridge.model.n_equations;
        let r = basis.len();
        let first = responses::measure(&bridge, &vec![0.0; n], &vec![0.0; n], 0.0, 0.0);
        Ok(Self {
            bridge,
            record: Record::new(settings, schedule, first),
            basis,
            static_correction,
            integrator,
            damping,
            q: DVector::zeros(r),
            v: DVector::zeros(r),
            a: DVector::zeros(r),
            time: 0.0,
            steps: 0,
            pending: Pending::default(),
            growth,
        })
    }

    /// The modal basis.
    pub fn basis(&self) -> &ModalBasis {
        &self.basis
    }

    /// End of the observation period, s.
    pub fn end_time(&self) -> f64 {
        self.record.end_time
    }

    /// Modal coordinates q.
    pub fn coordinates(&self) -> &DVector<f64> {
        &self.q
    }

    /// Whether the observation period is over (and every step recorded).
    pub fn is_finished(&self) -> bool {
        self.record.is_finished()
    }

    /// Adds the state (q, v, a) at `time`, step `step`, to the pending block: q, or with
    /// the static correction q − Ω⁻² Φᵀ F and F itself, F the load's force on the girder
    /// at `time`: its weight and, for a moving mass, its interaction forces
    /// −(M_ns ä + C_ns u̇ + K_ns u) at the modal state.
    fn pend(
        &mut self,
        q: &DVector<f64>,
        v: &DVector<f64>,
        a: &DVector<f64>,
        time: f64,
        step: usize,
    ) {
        let pending = &mut self.pending;
        pending.steps.push((time, step));
        pending.accelerations.extend(a.iter());
        if !self.static_correction {
            pending.corrected.extend(q.iter());
            return;
        }
        let model = &self.bridge.model;
        let start = pending.forces.len();
        pending.forces.resize(start + model.n_equations, 0.0);
        let f = &mut pending.forces[start..];
        let mut modal = DVector::zeros(self.basis.len());
        for l in self.record.settings.load.element_loads(model, time) {
            let p = self.basis.local(l.element);
            let force: beam::Vec12 = l.force
                - l.mass * as12(&(p * a))
                - l.damping * as12(&(p * v))
                - l.stiffness * as12(&(p * q));
            modal.gemv_tr(1.0, p, &DVector::from_column_slice(force.as_slice()), 1.0);
            let t = beam::transformation(&model.beams[l.element].rotation);
            Assembler::add_beam_load(model, l.element, (t.transpose() * force).as_slice(), f);
        }
        pending.corrected.extend(
            q.iter()
                .zip(modal.iter().zip(&self.basis.omega2))
                .map(|(q, (f, w2))| q - f / w2),
        );
    }

    /// Recovers the pending steps, u = Φ (q − Ω⁻² Φᵀ F) + K_T0⁻¹ F (the mode-acceleration
    /// method) and the girder's accelerations Φ q̈, checks their growth and records them
    /// in order.
    fn flush(&mut self) -> Result<(), SolverError> {
        let Pending {
            corrected,
            forces,
            accelerations,
            steps,
        } = std::mem::take(&mut self.pending);
        let k = steps.len();
        if k == 0 {
            return Ok(());
        }
        let (n, r) = (self.bridge.model.n_equations, self.basis.len());
        let (mut u, accumulate) = if self.static_correction {
            let mut u = forces;
            self.bridge
                .dead
                .solution
                .factorization
                .solve_mat_in_place(MatMut::from_column_major_slice_mut(&mut u, n, k));
            (u, Accum::Add)
        } else {
            (vec![0.0; n * k], Accum::Replace)
        };
        matmul(
            MatMut::from_column_major_slice_mut(&mut u, n, k),
            accumulate,
            MatRef::from_column_major_slice(self.basis.shapes.as_slice(), n, r),
            MatRef::from_column_major_slice(&corrected, r, k),
            1.0,
            Par::Seq,
        );
        let acceleration = self.basis.expand_on_deck(&accelerations, k);
        for ((u, a), &(time, step)) in u
            .chunks_exact(n)
            .zip(acceleration.chunks_exact(n))
            .zip(&steps)
        {
            self.growth.check(&self.bridge.model, u, time, step)?;
            self.record.advance(&self.bridge, u, a);
        }
        Ok(())
    }

    /// Advances one time step.
    pub fn step(&mut self) -> Result<StepOutcome, SolverError> {
        if self.is_finished() {
            return Ok(StepOutcome::Finished);
        }
        let ga = self.integrator;
        let dt = self.record.dt;
        let (t_next, step_next) = (self.time + dt, self.steps + 1);
        let bad = |e| SolverError::Diverged {
            time: t_next,
            step: step_next,
            cause: format!("invalid integrator state ({e})"),
        };
        let t_alpha = self.time + (1.0 - ga.alpha_f) * dt;
        let loads = self
            .record
            .settings
            .load
            .element_loads(&self.bridge.model, t_alpha);
        let r = self.basis.len();
        let (q0, v0, a0) = (self.q.as_slice(), self.v.as_slice(), self.a.as_slice());
        // Newmark's v_{n+1}, a_{n+1} of a trial q_{n+1}.
        let update = |q1: &DVector<f64>| -> Result<(DVector<f64>, DVector<f64>), SolverError> {
            let (mut v1, mut a1) = (DVector::zeros(r), DVector::zeros(r));
            ga.newmark_update(
                dt,
                q0,
                v0,
                a0,
                q1.as_slice(),
                v1.as_mut_slice(),
                a1.as_mut_slice(),
            )
            .map_err(bad)?;
            Ok((v1, a1))
        };
        let mut q1 = DVector::zeros(r);
        ga.predictor(dt, q0, v0, a0, q1.as_mut_slice())
            .map_err(bad)?;
        let (v1, a1) = update(&q1)?;
        let (mut qm, mut vm, mut am) = (DVector::zeros(r), DVector::zeros(r), DVector::zeros(r));
        ga.mid(ga.alpha_f, q0, q1.as_slice(), qm.as_mut_slice())
            .map_err(bad)?;
        ga.mid(ga.alpha_f, v0, v1.as_slice(), vm.as_mut_slice())
            .map_err(bad)?;
        ga.mid(ga.alpha_m, a0, a1.as_slice(), am.as_mut_slice())
            .map_err(bad)?;
        let (c_m, c_c, c_k) = ga.effective_coefficients(dt);
        // Residual of the balance at the predictor, and the effective matrix.
        let mut residual = self.basis.force(&loads);
        let mut diagonal = DVector::zeros(r);
        for i in 0..r {
            let (w2, c) = (self.basis.omega2[i], self.damping[i]);
            residual[i] -= am[i] + c * vm[i] + w2 * qm[i];
            diagonal[i] = c_m + c_c * c + c_k * w2;
        }
        let correction = if self.growth.moving_mass {
            // Σ_e P_eᵀ E_e P_e as one product: the rows of every loaded element's P_e on
            // the degrees of freedom its E_e touches, stacked, against E_e P_e on those.
            let mut touched = Vec::with_capacity(loads.len());
            for l in &loads {
                let p = self.basis.local(l.element);
                let local = |x: &DVector<f64>| p * x;
                let force = l.mass * as12(&local(&am))
                    + l.damping * as12(&local(&vm))
                    + l.stiffness * as12(&local(&qm));
                residual.gemv_tr(-1.0, p, &DVector::from_column_slice(force.as_slice()), 1.0);
                let e: beam::Mat12 = l.mass * c_m + l.damping * c_c + l.stiffness * c_k;
                let dofs: Vec<usize> = (0..12)
                    .filter(|&i| (0..12).any(|j| e[(i, j)] != 0.0 || e[(j, i)] != 0.0))
                    .collect();
                touched.push((p, e, dofs));
            }
            let k: usize = touched.iter().map(|(_, _, dofs)| dofs.len()).sum();
            let (mut rows, mut weighted) = (vec![0.0; k * r], vec![0.0; k * r]);
            let mut at = 0;
            for (p, e, dofs) in &touched {
                for (a, &i) in dofs.iter().enumerate() {
                    for j in 0..r {
                        rows[j * k + at + a] = p[(i, j)];
                        weighted[j * k + at + a] =
                            dofs.iter().map(|&b| e[(i, b)] * p[(b, j)]).sum();
                    }
                }
                at += dofs.len();
            }
            let mut effective = DMatrix::from_diagonal(&diagonal);
            matmul(
                MatMut::from_column_major_slice_mut(effective.as_mut_slice(), r, r),
                Accum::Add,
                MatRef::from_column_major_slice(&rows, k, r).transpose(),
                MatRef::from_column_major_slice(&weighted, k, r),
                1.0,
                Par::Seq,
            );
            effective.lu().solve(&residual).ok_or_else(|| SolverError::Diverged {
                time: t_next,
                step: step_next,
                cause: "the modal effective matrix is singular; likely the centripetal term λc² buckling the loaded girder".into(),
            })?
        } else {
            residual.component_div(&diagonal)
        };
        q1 += correction;
        let (v1, a1) = update(&q1)?;
        if q1.iter().any(|x| !x.is_finite()) {
            return Err(SolverError::Diverged {
                time: t_next,
                step: step_next,
                cause: "a non-finite modal coordinate (NaN)".into(),
            });
        }
        self.pend(&q1, &v1, &a1, t_next, step_next);
        self.q = q1;
        self.v = v1;
        self.a = a1;
        self.time = t_next;
        self.steps = step_next;
        if self.pending.steps.len() == RECOVERY_BLOCK || self.record.is_finished_at(self.time) {
            self.flush()?;
        }
        Ok(StepOutcome::Advanced { iterations: 1 })
    }
}

fn as12(x: &DVector<f64>) -> beam::Vec12 {
    beam::Vec12::from_column_slice(x.as_slice())
}

impl Stepper for ModalTransient {
    fn step(&mut self) -> Result<StepOutcome, SolverError> {
        ModalTransient::step(self)
    }
    fn progress(&self) -> Progress<'_> {
        Progress {
            record: &self.record,
            modes: Some(self.basis.len()),
        }
    }
}
