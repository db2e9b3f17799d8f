//! The reduced model of the prestressed bridge and its transient run: the generalized-α
//! balance of [`super::transient`] with the tangent frozen at the prestressed state,
//! written in the coordinates q of the prestressed modes that the track line reaches,
//! u = Φ q, plus the static correction of the modes left out (the mode-acceleration
//! method).
//!
//! Built once per bridge and cut-off ([`ReducedModel::new`]), immutable and shared behind an
//! `Arc` by every passage, thread and sweep of that bridge, it holds everything a step
//! needs, so that a step's cost does not grow with the mesh:
//!
//! - the modes of K_T0 φ = ω² M φ below the cut-off, M-orthonormal, so that Φᵀ M Φ = I,
//!   Φᵀ K_T0 Φ = Ω² and, with Rayleigh damping C = aM + bK_T0, Φᵀ C Φ = diag(a + b ω²);
//!   of those, the modes the moving load can excite: those with a displacement along the
//!   track line in the direction of gravity, and those coupled to them through a direction
//!   of the track line they share (the moving mass's matrices act direction by direction,
//!   spec "Moving system"). The others stay at rest under any load of the track line;
//! - the strip's projected matrices Φᵀ M_ns Φ, Φᵀ C_ns Φ, Φᵀ K_ns Φ (paper Appendix eq.
//!   A.6 in the spec's consistent form) and its modal weight Φᵀ F_ns as running sums of
//!   whole girder elements along X1: a strip covering elements i..j costs the difference
//!   of two sums, and only the (at most two) partly covered elements and the ∂λ/∂t point
//!   terms at its ends are integrated in the step, as rank-one terms n_iᵀ n_k of the track
//!   rows at their Gauss points; an axle is one such term;
//! - every recorded response (the linear functionals of
//!   [`crate::bridge::responses::Probes`]) as a matrix over the modes, P Φ, and over
//!   the static correction's load columns, P (K_T0⁻¹ − Φ Ω⁻² Φᵀ) E, with E the girder
//!   equations a track-line load reaches: a record costs two dense products over a block
//!   of steps, and the full displacement vector is formed only when asked for
//!   ([`ReducedTransient::displacement`]);
//! - the quasi-static reference's responses P K_T0⁻¹ E on the same columns.
//!
//! The static correction: u = Φ (q − Ω⁻² Φᵀ F) + K_T0⁻¹ F with F the load's force on the
//! girder at that instant, its weight and the moving mass's interaction forces
//! −(M_ns ä + C_ns u̇ + K_ns u) at the modal state.

use super::generalized_alpha::GeneralizedAlpha;
use super::transient::{
    Growth, Progress, Record, Recording, Schedule, State, StepOutcome, StepRule, Stepper,
    TransientSettings, integrator,
};
use crate::bridge::prestressed::PrestressedBridge;
use crate::bridge::responses::{Probe, Reading, Sample, mirror_readings};
use crate::elements::beam;
use crate::elements::shape::{BeamShape, Row12, gauss_01};
use crate::error::{Error, InputError, SolverError};
use crate::loads::MovingLoad;
use crate::loads::axle_train::AxleTrain;
use crate::loads::moving_strip::MovingStrip;
use crate::loads::moving_strip::{track_rows, vertical_track_row};
use crate::model::Model;
use crate::model::symmetry::Mirror;
use crate::numerics::eigen::{self, Subspace, Wanted};
use crate::numerics::linear::{dot, multiply};
use faer::dyn_stack::{MemBuffer, MemStack, StackReq};
use faer::linalg::cholesky::llt;
use faer::linalg::lu::partial_pivoting;
use faer::linalg::matmul::matmul;
use faer::perm::PermRef;
use faer::reborrow::{Reborrow, ReborrowMut};
use faer::{Accum, Conj, Mat, MatMut, MatRef, Par};
use nalgebra::{DMatrix, DVector};
use std::ops::Range;
use std::sync::Arc;

/// The lowest default cut-off of the modal basis over the sixth mode's frequency f6 (the
/// mode whose period sets the time step, dt ≤ T6/20): 4.76 Hz on paper-300. Lower cut-offs
/// converge unevenly for the moving-mass models (SA at ϑ = 0.38: crown DAF +0.35 % at
/// 1.98 Hz, −0.65 % at 2.38 Hz; see the README's "Reduced model").
pub const DEFAULT_CUTOFF_OVER_SIXTH: f64 = 6.0;

/// Modes up to this multiple of the load's crossing frequency c/L respond to it
/// dynamically: the default cut-off is at least this high. Measured on paper-300, MFM,
/// whole-span strip, against the direct linearised solver: at ϑ = 1.71 (c/L = 1.78 Hz)
/// the hanger force DAF is 4.0 % off at 4.76 Hz, 0.05 % at 8 Hz; at ϑ = 2.66 (2.78 Hz),
/// 1.0 % at 4.76 Hz, 0.02 % at 15 Hz.
pub const CROSSING_MULTIPLE: f64 = 6.5;

/// [`CROSSING_MULTIPLE`] for a load that carries a moving mass (its inertia and the mass
/// flux at its ends respond higher). Measured on paper-300, SA, whole-span strip, rib M2
/// DAF recorded at the nodes, against the direct linearised solver: at ϑ = 2.28 it is
/// +4.58 % off at 19 Hz (6.5 c/L's level), 0.00 % at 38 Hz; at ϑ = 2.47, +6.42 % and
/// +0.27 %; at ϑ = 2.66, +5.49 % and +1.8 % (still short: the test excepts it). At
/// ϑ = 0.38 both multiples give the base level.
pub const MASS_CROSSING_MULTIPLE: f64 = 10.0;

/// The stiffness and the mass commute with the bridge's mirror to this round-off,
/// relative to their products' size.
pub const SYMMETRY_TOLERANCE: f64 = 1e-9;

/// nalgebra (0.35) multiplies dynamic matrices whose factors have more rows and columns
/// than this with matrixmultiply's kernel, each entry of the product the same whatever the
/// factors' sizes, and smaller ones column by column, with another round-off: a model on
/// this many modes or fewer builds its running sums ([`RunningSums::build`]) bit for bit
/// other than a higher cut-off's leading blocks, and does not share them.
const SMALL_PRODUCT: usize = 5;

/// The largest cut-off accepted, Hz.
pub const MAX_CUTOFF_HZ: f64 = 1e6;

/// A mode whose track-line participation ∫ Φ̄_i² dX1 in a direction i is at most this
/// fraction of the largest vertical one is left out in that direction: the load reaches it
/// by at most √10⁻⁷ ≈ 3 × 10⁻⁴ of the amplitude of the mode it reaches most, and the static
/// correction keeps its quasi-static response exactly, so only its dynamic part, of that
/// order again, is lost. On paper-300 about 40 % of the modes below a cut-off are such
/// (a continuum of participations from 10⁻¹⁵ to 10⁻⁸, with no gap to cut at),
/// and the passages converge as the threshold drops, against keeping every mode above
/// 10⁻¹²: NSA's strip at ϑ = 0.38 (162 modes) every DAF within 1.2 × 10⁻³ (relative) at 10⁻³
/// (49 modes), 1.2 × 10⁻⁵ at 10⁻⁴ (80), 1.7 × 10⁻⁷ at 10⁻⁵ (92), 4 × 10⁻¹⁰ at 10⁻⁶ (94). At
/// this value, every DAF of `tiedarch paper` (361 passages, distributions included) within
/// 2.2 × 10⁻⁸, of the Fig. 5 sweep within 5.7 × 10⁻⁷, of a strip 3 m off the axis on 11 and 15
/// hangers (lateral and torsional modes do reach it) within 6.3 × 10⁻⁷; the HSLM-A envelope's
/// CSV unchanged. Test
/// `the_modes_the_track_line_barely_reaches_change_no_recorded_response`.
pub const TRACK_PARTICIPATION: f64 = 1e-7;

/// The block of steps recorded together: [`ReducedTransient`] integrates the modal
/// coordinates step by step (they need nothing else), and recovers the responses of up
/// to this many steps at once, as dense matrix products, before recording them in order.
/// Each product packs its response matrix (about 1.6 MB on paper-300) afresh, so a
/// longer block spreads that over more steps: `envelope --trains hslm-a --kmh
/// 150:420:5` spent 38 % of its time in the products with blocks of 32 steps, and about
/// 10 % less CPU time in all with 128 (a passage there is 100 to 320 steps).
pub const RECOVERY_BLOCK: usize = 128;

/// [`CROSSING_MULTIPLE`] for a strip with the convective ∂λ/∂t point terms at its ends
/// (NSA), whose jumps respond higher still. Measured on paper-300, whole-span strip,
/// every recorded DAF against the direct linearised solver: at ϑ = 0.30 the base level
/// (4.76 Hz, 15.2 c/L) is 0.12 % off at most, at ϑ = 0.38 (12.0 c/L) 0.75 % (the
/// per-hanger ΔN) and 0.24 % at the next level (24 c/L).
pub const POINT_TERMS_CROSSING_MULTIPLE: f64 = 15.0;

/// The cut-off of a run on a span of `span` m: `run.modal_cutoff_hz`, or the lowest of
/// [`DEFAULT_CUTOFF_OVER_SIXTH`] f6 × 2^k (k = 0, 1, …) that reaches
/// [`CROSSING_MULTIPLE`] c/L ([`MASS_CROSSING_MULTIPLE`] c/L for a moving mass,
/// [`POINT_TERMS_CROSSING_MULTIPLE`] c/L for a strip with the point terms): a few levels,
/// each reduced model built once per bridge.
pub fn cutoff_hz(settings: &TransientSettings, rule: StepRule, span: f64) -> f64 {
    settings.modal_cutoff_hz.unwrap_or_else(|| {
        let terms = settings.load.terms();
        let point_terms = matches!(settings.load, MovingLoad::Strip(_)) && terms.convective_flux;
        let multiple = if point_terms {
            POINT_TERMS_CROSSING_MULTIPLE
        } else if terms.moves_mass() {
            MASS_CROSSING_MULTIPLE
        } else {
            CROSSING_MULTIPLE
        };
        let needed = multiple * settings.load.speed() / span;
        let mut cutoff = DEFAULT_CUTOFF_OVER_SIXTH / rule.sixth_period;
        // A speed past any bridge's (the speed itself is checked later) stays at the base.
        while cutoff < needed && cutoff < MAX_CUTOFF_HZ / 2.0 && needed.is_finite() {
            cutoff *= 2.0;
        }
        cutoff
    })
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

/// ω² at `cutoff_hz`, (rad/s)².
fn omega2_at(cutoff_hz: f64) -> f64 {
    (2.0 * std::f64::consts::PI * cutoff_hz).powi(2)
}

/// One girder element as the reduced model sees it.
#[derive(Debug, Clone)]
struct TrackElement {
    /// X1 of its start, m.
    x0: f64,
    /// Its length, m.
    length: f64,
    /// The modes' track-line displacement Φ̄_i(ξ) = n_i(ξ) P_e of each direction i the
    /// modes move in, as the coefficients of a cubic in ξ (modes × 4, ξ⁰ first; empty for
    /// the other directions): a point's rows and their X1-derivatives cost 4 columns.
    cubics: [DMatrix<f64>; 3],
    /// Its share of the static-correction columns: (column, the row that takes a local
    /// force vector to that column's global force).
    columns: Vec<(usize, Row12)>,
    /// Those rows applied to the whole-element unit matrices ∫ Σ n_iᵀ n_i, ∫ Σ n_iᵀ n_i′,
    /// ∫ Σ n_iᵀ n_i″ and then to P_e: the column forces of a covering strip per unit of
    /// q̈, q̇, q (modes × columns of this element, one matrix each: a column's force is a
    /// dot product with a contiguous column).
    column_matrices: [DMatrix<f64>; 3],
}

/// Running sums over whole girder elements in X1 order, index k the sum over the first k.
#[derive(Debug, Clone)]
struct RunningSums {
    /// Φᵀ ∫ n_3 dX1: the modal weight of a unit strip (modes).
    weight: Vec<DVector<f64>>,
    /// ∫ n_3 dX1 on the static-correction columns (columns).
    weight_columns: Vec<DVector<f64>>,
    /// Φᵀ (∫ Σ n_iᵀ n_i) Φ, Φᵀ (∫ Σ n_iᵀ n_i′) Φ, Φᵀ (∫ Σ n_iᵀ n_i″) Φ: the unit strip's
    /// mass, Coriolis and centripetal matrices, over the modes of the model they were
    /// built for. A lower cut-off's model whose modes are the first [`Self::modes`] of
    /// those shares them ([`ReducedModel::restricted`]): an entry is a sum of products of
    /// its two modes' shapes alone, so its leading blocks are the sums it would build.
    matrices: Arc<[Vec<DMatrix<f64>>; 3]>,
    /// This model's modes: the leading modes × modes block of each of [`Self::matrices`].
    modes: usize,
}

impl RunningSums {
    /// Matrix `k` (0 mass, 1 Coriolis, 2 centripetal) summed over the first `i` whole
    /// elements, on this model's modes.
    fn matrix(&self, k: usize, i: usize) -> MatRef<'_, f64> {
        view(&self.matrices[k][i]).submatrix(0, 0, self.modes, self.modes)
    }

    /// The three matrices' running sums over the modes of the track elements' local
    /// shapes `locals` (12 × modes each), with their whole-element unit integrals `units`:
    /// the sum over the first k + 1 elements is the first k's plus Pᵀ U P, accumulated in
    /// place (the product's entries are those of a product formed apart, and so is their
    /// sum). The three are independent: built side by side.
    fn build(units: &[[beam::Mat12; 3]], locals: &[DMatrix<f64>]) -> [Vec<DMatrix<f64>>; 3] {
        let r = locals.first().map_or(0, |p| p.ncols());
        let chain = |k: usize| {
            let mut sums = Vec::with_capacity(locals.len() + 1);
            sums.push(DMatrix::zeros(r, r));
            for (unit, local) in units.iter().zip(locals) {
                let mut next = sums.last().cloned().unwrap_or_default();
                next.gemm(1.0, &local.transpose(), &(unit[k] * local), 1.0);
                sums.push(next);
            }
            sums
        };
        let (mass, (coriolis, centripetal)) =
            rayon::join(|| chain(0), || rayon::join(|| chain(1), || chain(2)));
        [mass, coriolis, centripetal]
    }
}

/// The reduced model of a prestressed bridge (module docs).
#[derive(Debug)]
pub struct ReducedModel {
    /// The cut-off, Hz.
    pub cutoff_hz: f64,
    /// ω² of the modes found below the cut-off (for a centred load on a mirror-symmetric
    /// bridge the symmetric ones alone), before those the track line cannot reach were
    /// left out, ascending, and their shapes: a lower cut-off's model is made of these
    /// ([`Self::restricted`]).
    found: (Vec<f64>, DMatrix<f64>),
    /// Which of those are kept (ascending).
    kept: Vec<usize>,
    /// ω² of every mode kept, ascending, (rad/s)².
    pub omega2: Vec<f64>,
    /// Their mass-normalised shapes, one column per mode (equations × modes).
    pub shapes: DMatrix<f64>,
    /// The track line's eccentricity the tables were built for, m.
    pub eccentricity: f64,
    /// The track-line directions (Ū1, Ū2, Ū3) the kept modes move in.
    pub directions: [bool; 3],
    track: Vec<TrackElement>,
    sums: RunningSums,
    /// The static correction's columns: the girder equations a track-line load reaches,
    /// those its weight reaches first.
    columns: Vec<usize>,
    /// How many columns the weight reaches.
    weight_columns: usize,
    /// K_T0⁻¹ on those columns (equations × columns), for the full displacement vector:
    /// the modes play no part, so a lower cut-off's model on the same columns shares it.
    flexibility: Arc<DMatrix<f64>>,
    /// Ω⁻² Φᵀ on the columns (modes × columns).
    modal_flexibility: DMatrix<f64>,
    /// The responses every run records: the scalar probes' displacement functionals,
    /// then every girder node's U3 (the growth check); the scalar accelerations.
    scalars: Responses,
    /// The fields only [`Recording::All`] records: the other displacement functionals of
    /// the probes (elements, hangers); every girder node's acceleration.
    fields: Responses,
    /// Rows of [`Self::scalars`] that are the probes' (the rest are the growth check's).
    scalar_rows: usize,
}

/// The response matrices of a block of recorded functionals (module docs).
#[derive(Debug)]
struct Responses {
    /// The displacement functionals over the modes, P Φ (rows × modes).
    rows: DMatrix<f64>,
    /// The same over the columns, P (K_T0⁻¹ − Φ Ω⁻² Φᵀ) E (rows × columns).
    residual_rows: DMatrix<f64>,
    /// The same without the modes' part, P K_T0⁻¹ E: the quasi-static responses.
    static_rows: DMatrix<f64>,
    /// [`Self::residual_rows`] and [`Self::static_rows`] applied to the running sums of a
    /// unit strip's weight on the columns (rows × track elements + 1): a strip's whole
    /// elements cost the difference of two columns.
    residual_sums: DMatrix<f64>,
    static_sums: DMatrix<f64>,
    /// The acceleration functionals over the modes (rows × modes).
    acceleration_rows: DMatrix<f64>,
    /// How each displacement functional's value is read from the rows above where a
    /// mirror makes some of them images of others ([`mirror_readings`]), as (row, sign):
    /// sign × that row's value, sign 0 for a zero. None: each is its own row.
    readings: Option<Vec<(usize, f64)>>,
}

impl Responses {
    /// The matrices of displacement functionals `rows_of` and acceleration functionals
    /// `accelerations_of` on the modes `shapes`, the flexibility K_T0⁻¹ E and Ω⁻² Φᵀ E
    /// on the columns, and the running sums of the unit strip's weight there `weights`
    /// (columns × track elements + 1); with `mirror`, which fixes the shapes and the
    /// flexibility, only the functionals that are not another's image have rows.
    fn new(
        rows_of: &[&Probe],
        accelerations_of: &[&Probe],
        [shapes, flexibility, modal_flexibility, weights]: [&DMatrix<f64>; 4],
        mirror: Option<&Mirror>,
    ) -> Self {
        let (readings, rows_of) = match mirror {
            Some(mirror) => {
                let (readings, own) = mirror_readings(rows_of, mirror);
                let gather = readings
                    .into_iter()
                    .map(|reading| match reading {
                        Reading::Own(k) => (k, 1.0),
                        Reading::Image { of, sign } => (of, sign),
                        Reading::Zero => (0, 0.0),
                    })
                    .collect();
                (Some(gather), own.iter().map(|&i| rows_of[i]).collect())
            }
            None => (None, rows_of.to_vec()),
        };
        let rows = probe_matrix(&rows_of, shapes);
        let static_rows = probe_matrix(&rows_of, flexibility);
        let mut residual_rows = static_rows.clone();
        mul(
            view_mut(&mut residual_rows),
            Accum::Add,
            view(&(-&rows)),
            view(modal_flexibility),
        );
        let (residual_sums, static_sums) = (&residual_rows * weights, &static_rows * weights);
        Self {
            rows,
            residual_rows,
            static_rows,
            residual_sums,
            static_sums,
            acceleration_rows: probe_matrix(accelerations_of, shapes),
            readings,
        }
    }

    /// The values of every displacement functional at one step, appended to `out`, from
    /// those of the rows `own`.
    fn extend_read(&self, out: &mut Vec<f64>, own: &[f64]) {
        match &self.readings {
            Some(readings) => out.extend(readings.iter().map(|&(row, sign)| sign * own[row])),
            None => out.extend_from_slice(own),
        }
    }

    /// The displacement functionals' values over a block of k steps (rows × k): P Φ Q for
    /// the modal coordinates `coordinates` (modes × k) plus the static correction of the
    /// column forces `forces` and `dense` ([`apply_forces`]); and the accelerations' P_a Φ Q̈
    /// for `accelerations` (modes × k).
    fn block(
        &self,
        weight_columns: usize,
        coordinates: &[f64],
        forces: &[ColumnForce],
        dense: &[f64],
        accelerations: &[f64],
        out: &mut Recovered,
    ) {
        let k = forces.len();
        product(&self.rows, coordinates, k, &mut out.values);
        apply_forces(
            &self.residual_sums,
            &self.residual_rows,
            weight_columns,
            (forces, many_local(forces, weight_columns)),
            (dense, &mut out.forces),
            &mut out.values,
        );
        product(
            &self.acceleration_rows,
            accelerations,
            k,
            &mut out.accelerations,
        );
    }

    /// The quasi-static displacement functionals' values of the column forces `forces`
    /// into `values` (rows × forces, resized), `many` whether their local entries are many
    /// ([`many_local`], of the passage they are a block of).
    fn quasi_static(
        &self,
        weight_columns: usize,
        (forces, many): (&[ColumnForce], bool),
        values: &mut Vec<f64>,
    ) {
        values.clear();
        values.resize(self.static_rows.nrows() * forces.len(), 0.0);
        apply_forces(
            &self.static_sums,
            &self.static_rows,
            weight_columns,
            (forces, many),
            (&[], &mut Vec::new()),
            values,
        );
    }
}

fn mul(out: MatMut<'_, f64>, accum: Accum, a: MatRef<'_, f64>, b: MatRef<'_, f64>) {
    matmul(out, accum, a, b, 1.0, Par::Seq);
}

/// Column `j` of a column-major view.
fn column(m: MatRef<'_, f64>, j: usize) -> &[f64] {
    m.col(j)
        .try_as_col_major()
        .unwrap_or_else(|| unreachable!("a column-major view"))
        .as_slice()
}

/// A column as a faer view.
fn view_mut_column(v: &mut DVector<f64>) -> MatMut<'_, f64> {
    let r = v.len();
    MatMut::from_column_major_slice_mut(v.as_mut_slice(), r, 1)
}

fn view(m: &DMatrix<f64>) -> MatRef<'_, f64> {
    MatRef::from_column_major_slice(m.as_slice(), m.nrows(), m.ncols())
}

fn view_mut(m: &mut DMatrix<f64>) -> MatMut<'_, f64> {
    let (r, c) = (m.nrows(), m.ncols());
    MatMut::from_column_major_slice_mut(m.as_mut_slice(), r, c)
}

/// `matrix` X into `out` (resized), for X the column-major `x` of `k` columns.
fn product(matrix: &DMatrix<f64>, x: &[f64], k: usize, out: &mut Vec<f64>) {
    let (rows, r) = matrix.shape();
    out.resize(rows * k, 0.0);
    mul(
        MatMut::from_column_major_slice_mut(out, rows, k),
        Accum::Replace,
        view(matrix),
        MatRef::from_column_major_slice(x, r, k),
    );
}

/// The values [`Responses::block`] recovers, kept from block to block so that a
/// recording allocates nothing after its first block.
#[derive(Debug, Default)]
struct Recovered {
    /// The displacement functionals' rows (rows × steps).
    values: Vec<f64>,
    /// The accelerations (rows × steps).
    accelerations: Vec<f64>,
    /// The column forces of [`apply_forces`]'s product (columns × steps).
    forces: Vec<f64>,
}

/// The rows of probes as a dense matrix over the columns of `x` (equations × k): P X.
fn probe_matrix(probes: &[&Probe], x: &DMatrix<f64>) -> DMatrix<f64> {
    DMatrix::from_fn(probes.len(), x.ncols(), |i, j| {
        probes[i].terms().iter().map(|&(e, c)| c * x[(e, j)]).sum()
    })
}

/// ∫ over [ξa, ξb] of an element of length ℓ, by 4-point Gauss (exact for the products of
/// two cubics the strip's terms are): the sum of `f(shape, dX1)` at the points.
fn integrate(xa: f64, xb: f64, length: f64, mut f: impl FnMut(f64, f64)) {
    let width = xb - xa;
    if width <= 0.0 {
        return;
    }
    for &(g, w) in gauss_01(4) {
        f(xa + g * width, w * width * length);
    }
}

/// The powers of ξ of a cubic on an element of `length` at ξ = `xi` and their first and
/// second X1-derivatives: a cubic's value and derivatives are its coefficients' dot
/// products with them ([`TrackElement::cubics`]).
fn cubic_powers(xi: f64, length: f64) -> [[f64; 4]; 3] {
    let l = length;
    [
        [1.0, xi, xi * xi, xi * xi * xi],
        [0.0, 1.0 / l, 2.0 * xi / l, 3.0 * xi * xi / l],
        [0.0, 0.0, 2.0 / (l * l), 6.0 * xi / (l * l)],
    ]
}

/// Adds the cubic's rows (modes × 4, [`TrackElement::cubics`]) combined by `coefficients`
/// to `out`: one pass over its four columns.
fn add_cubic(out: &mut [f64], cubic: &DMatrix<f64>, coefficients: [f64; 4]) {
    if coefficients.iter().all(|c| *c == 0.0) {
        return;
    }
    let [c0, c1, c2, c3] = coefficients;
    let (columns, r) = (cubic.as_slice(), cubic.nrows());
    let (p0, rest) = columns.split_at(r);
    let (p1, rest) = rest.split_at(r);
    let (p2, p3) = rest.split_at(r);
    for ((((o, x0), x1), x2), x3) in out.iter_mut().zip(p0).zip(p1).zip(p2).zip(p3) {
        *o += c0 * x0 + c1 * x1 + c2 * x2 + c3 * x3;
    }
}

/// The projections Φ̄ᵀ x of the states `x` on a cubic's four columns (modes × 4,
/// [`TrackElement::cubics`]), y[d][n] = Φ̄_nᵀ x_d: twelve dot products in one pass over
/// the modes, each summed in their order from −0 as [`dot`] sums, so bit for bit its
/// values, without waiting on one sum at a time.
fn project(cubic: &DMatrix<f64>, x: [&[f64]; 3]) -> [[f64; 4]; 3] {
    let (columns, r) = (cubic.as_slice(), cubic.nrows());
    let (p0, rest) = columns.split_at(r);
    let (p1, rest) = rest.split_at(r);
    let (p2, p3) = rest.split_at(r);
    let [x0, x1, x2] = x.map(|x| &x[..r]);
    let mut y = [[-0.0; 4]; 3];
    for (((((c0, c1), c2), c3), a), (b, c)) in p0
        .iter()
        .zip(p1)
        .zip(p2)
        .zip(p3)
        .zip(x0)
        .zip(x1.iter().zip(x2))
    {
        for (y, x) in y.iter_mut().zip([a, b, c]) {
            for (y, c) in y.iter_mut().zip([c0, c1, c2, c3]) {
                *y += c * x;
            }
        }
    }
    y
}

/// The girder elements in X1 order: the track line's.
fn track_girder(model: &Model) -> Vec<usize> {
    let mut girder: Vec<usize> = model.girder_elements.clone();
    let x0 = |el: usize| model.nodes[model.beams[el].nodes[0]].position.x;
    girder.sort_by(|&a, &b| x0(a).total_cmp(&x0(b)));
    girder
}

/// The local dofs of a girder element that a track-line force at eccentricity `e`
/// reaches in the `active` directions (the test functions' support).
fn track_reach(e: f64, active: [bool; 3]) -> [bool; 12] {
    let s = BeamShape::at(0.37, 1.0);
    let (n, _, _) = track_rows(&s, e);
    let mut reach = [false; 12];
    for i in (0..3).filter(|&i| active[i]) {
        for (d, v) in n[i].iter().enumerate() {
            reach[d] |= *v != 0.0;
        }
    }
    reach
}

/// The equations the local dofs `reach` of girder element `el` scatter to, each with the
/// row that takes a local force vector to that equation's global force.
fn scatter_rows(model: &Model, el: usize, reach: [bool; 12]) -> Vec<(usize, Row12)> {
    let s = &model.beam_scatter[el];
    let t = beam::transformation(&model.beams[el].rotation);
    let tm = t.transpose() * &s.map;
    s.equations
        .iter()
        .enumerate()
        .map(|(j, &eq)| {
            let row = Row12::from_fn(|i, _| if reach[i] { tm[(i, j)] } else { 0.0 });
            (eq, row)
        })
        .filter(|(_, row)| row.iter().any(|v| *v != 0.0))
        .collect()
}

/// Every equation the local dofs `reach` of the `girder` elements scatter to, ascending.
fn track_equations(model: &Model, girder: &[usize], reach: [bool; 12]) -> Vec<usize> {
    let mut eqs: Vec<usize> = girder
        .iter()
        .flat_map(|&el| scatter_rows(model, el, reach).into_iter().map(|(eq, _)| eq))
        .collect();
    eqs.sort_unstable();
    eqs.dedup();
    eqs
}

impl ReducedModel {
    /// Every prestressed mode below `cutoff_hz` that the track line (at the scenario's
    /// eccentricity) reaches, and the tables of the module docs.
    pub fn new(bridge: &PrestressedBridge, cutoff_hz: f64) -> Result<Self, Error> {
        check_cutoff(cutoff_hz)?;
        Self::told(bridge, &|| Some(cutoff_hz))
    }

    /// [`Self::new`] at the cut-off that `cutoff_hz` gives (the same at every call) when
    /// its Lanczos run first needs it ([`Wanted::Below`]): a build that starts before its
    /// cut-off is known. None, or a cut-off [`check_cutoff`] refuses, stops it.
    pub fn told(
        bridge: &PrestressedBridge,
        cutoff_hz: &dyn Fn() -> Option<f64>,
    ) -> Result<Self, Error> {
        let n = bridge.model.n_equations;
        let told = || {
            cutoff_hz()
                .filter(|&c| check_cutoff(c).is_ok())
                .map(omega2_at)
        };
        // A centred load on a mirror-symmetric bridge reaches its symmetric modes alone
        // (module docs of `model::symmetry`): Lanczos looks for those only, about half.
        let mirror = (bridge.scenario.load.eccentricity == 0.0)
            .then(|| Mirror::of(&bridge.model))
            .flatten()
            .filter(|s| {
                s.commutes_with(|x| multiply(bridge.tangent(), x), SYMMETRY_TOLERANCE)
                    && s.commutes_with(|x| multiply(&bridge.mass, x), SYMMETRY_TOLERANCE)
            });
        let project = |x: &mut [f64]| {
            if let Some(s) = &mirror {
                s.symmetric_part(x);
            }
        };
        let subspace = match mirror {
            Some(_) => Subspace::Invariant(&project),
            None => Subspace::Whole,
        };
        // One Lanczos run until every mode below the cut-off has converged.
        let pairs = eigen::lanczos(
            bridge.tangent(),
            &bridge.mass,
            Wanted::Below(&told),
            eigen::SHIFT,
            subspace,
        )?;
        // Told: the run has asked for it.
        let cutoff_hz = cutoff_hz().ok_or(SolverError::Cancelled {
            time: 0.0,
            step: pairs.iterations,
        })?;
        check_cutoff(cutoff_hz)?;
        let limit = omega2_at(cutoff_hz);
        let below: Vec<usize> = (0..pairs.values.len())
            .filter(|&i| pairs.values[i] < limit)
            .collect();
        if below.is_empty() {
            let first = pairs
                .values
                .first()
                .map(|w2| w2.max(0.0).sqrt() / (2.0 * std::f64::consts::PI));
            return Err(no_mode_below(cutoff_hz, first).into());
        }
        let omega2: Vec<f64> = below.iter().map(|&i| pairs.values[i].max(0.0)).collect();
        let shapes = DMatrix::from_fn(n, below.len(), |i, j| pairs.vectors[below[j]][i]);
        Self::with_modes(
            bridge,
            cutoff_hz,
            (omega2, shapes),
            None,
            TRACK_PARTICIPATION,
        )
    }

    /// The reduced model of the same bridge at a lower cut-off without a Lanczos run of
    /// its own: made of the modes this one found below `cutoff_hz`, which are those a run
    /// at that cut-off finds, it is the model [`Self::new`] builds there. A higher cut-off
    /// is built anew.
    pub fn restricted(&self, bridge: &PrestressedBridge, cutoff_hz: f64) -> Result<Self, Error> {
        if cutoff_hz > self.cutoff_hz {
            return Self::new(bridge, cutoff_hz);
        }
        check_cutoff(cutoff_hz)?;
        let limit = omega2_at(cutoff_hz);
        let (found, shapes) = &self.found;
        let below = found.partition_point(|&w2| w2 < limit);
        if below == 0 {
            let first = found
                .first()
                .map(|w2| w2.sqrt() / (2.0 * std::f64::consts::PI));
            return Err(no_mode_below(cutoff_hz, first).into());
        }
        Self::with_modes(
            bridge,
            cutoff_hz,
            (
                found[..below].to_vec(),
                shapes.columns(0, below).into_owned(),
            ),
            Some(self),
            TRACK_PARTICIPATION,
        )
    }

    /// Whether the modes it keeps of the first `found` it found are `kept`, moving the
    /// track line in `directions`, and enough of them that its running sums' leading blocks
    /// are theirs ([`SMALL_PRODUCT`]).
    fn keeps(&self, found: usize, kept: &[usize], directions: [bool; 3]) -> bool {
        kept.len() > SMALL_PRODUCT
            && self.directions == directions
            && self.kept.iter().take_while(|&&j| j < found).eq(kept)
    }

    /// The reduced model on the modes `found` (ascending ω², M-orthonormal shapes). With
    /// `higher`, a model of the same bridge whose found modes begin with these: its
    /// K_T0⁻¹ E is this one's where their columns are the same, and is shared; so are its
    /// running sums, whose leading blocks are this one's, where it keeps the same of these
    /// modes and moves the track line in the same directions (it need not: a mode's
    /// participation is weighed against the largest vertical one among those found).
    fn with_modes(
        bridge: &PrestressedBridge,
        cutoff_hz: f64,
        (omega2, shapes): (Vec<f64>, DMatrix<f64>),
        higher: Option<&Self>,
        participation: f64,
    ) -> Result<Self, Error> {
        let model = &bridge.model;
        let e = bridge.scenario.load.eccentricity;
        let girder = track_girder(model);
        let x0 = |el: usize| model.nodes[model.beams[el].nodes[0]].position.x;
        let locals: Vec<DMatrix<f64>> = girder
            .iter()
            .map(|&el| girder_local_shapes(model, el, &shapes))
            .collect();
        let (kept, directions) =
            track_modes(model, &girder, &locals, e, omega2.len(), participation);
        if kept.is_empty() {
            return Err(InputError::invalid(
                "run.modal_cutoff_hz",
                cutoff_hz,
                "a cut-off above a mode that moves the track line vertically",
            )
            .into());
        }
        let omega2_kept: Vec<f64> = kept.iter().map(|&j| omega2[j]).collect();
        let found = (omega2, shapes);
        let (omega2, shapes) = (omega2_kept, found.1.select_columns(kept.iter()));
        let locals: Vec<DMatrix<f64>> = locals
            .into_iter()
            .map(|p| p.select_columns(kept.iter()))
            .collect();
        let r = kept.len();
        let (columns, weighed) = track_columns(model, &girder, e, directions);
        let same_columns = higher.filter(|h| h.columns == columns);
        let same_modes = same_columns.filter(|h| h.keeps(found.0.len(), &kept, directions));
        let column_of = |eq: usize| {
            columns
                .iter()
                .position(|&c| c == eq)
                .unwrap_or_else(|| unreachable!())
        };
        let reach = track_reach(e, directions);
        let d = columns.len();
        // Whole-element unit integrals, the tables and the running sums.
        let (units, weight_rows): (Vec<_>, Vec<_>) = girder
            .iter()
            .map(|&el| unit_integrals(model.beams[el].length, e, directions))
            .unzip();
        let mut sums = RunningSums {
            weight: vec![DVector::zeros(r)],
            weight_columns: vec![DVector::zeros(d)],
            matrices: match same_modes {
                Some(h) => Arc::clone(&h.sums.matrices),
                None => Arc::new(RunningSums::build(&units, &locals)),
            },
            modes: r,
        };
        let mut track = Vec::with_capacity(girder.len());
        for (((&el, local), unit), weight) in girder.iter().zip(locals).zip(units).zip(weight_rows)
        {
            let length = model.beams[el].length;
            let columns_here: Vec<(usize, Row12)> = scatter_rows(model, el, reach)
                .into_iter()
                .map(|(eq, row)| (column_of(eq), row))
                .collect();
            let mut weight_columns = sums.weight_columns.last().cloned().unwrap_or_default();
            for (c, row) in &columns_here {
                weight_columns[*c] += row.dot(&weight);
            }
            sums.weight_columns.push(weight_columns);
            let weight_modal = sums.weight.last().cloned().unwrap_or_default()
                + local.transpose() * DVector::from_column_slice(weight.as_slice());
            sums.weight.push(weight_modal);
            track.push(TrackElement {
                x0: x0(el),
                length,
                cubics: track_cubics(&local, length, e, directions),
                column_matrices: column_matrices(&local, &unit, &columns_here),
                columns: columns_here,
            });
        }
        // K_T0⁻¹ E and the response matrices.
        let flexibility = match same_columns {
            Some(h) => Arc::clone(&h.flexibility),
            None => Arc::new(static_flexibility(bridge, &columns)),
        };
        let modal_flexibility = DMatrix::from_fn(r, d, |j, c| shapes[(columns[c], j)] / omega2[j]);
        let weights = DMatrix::from_fn(d, sums.weight_columns.len(), |c, k| {
            sums.weight_columns[k][c]
        });
        let s = bridge.probes.scalar_rows();
        // Where the mirror fixes every state (symmetric modes, a centred load's columns),
        // one rib's and one plane of hangers' fields give the other's.
        let mirror = Mirror::of(model).filter(|mirror| {
            shapes
                .column_iter()
                .chain(flexibility.column_iter())
                .all(|c| mirror.fixes(c.as_slice(), SYMMETRY_TOLERANCE))
        });
        let [scalars, fields] = probe_responses(
            bridge,
            [&shapes, &*flexibility, &modal_flexibility, &weights],
            mirror.as_ref(),
        );
        Ok(Self {
            cutoff_hz,
            found,
            kept,
            omega2,
            shapes,
            eccentricity: e,
            directions,
            track,
            sums,
            columns,
            weight_columns: weighed,
            flexibility,
            modal_flexibility,
            scalars,
            fields,
            scalar_rows: s,
        })
    }

    /// The moving mass's stability limit with the whole span loaded: the lowest speed c
    /// at which the frozen tangent plus the centripetal stiffness of a strip of `lambda`
    /// kg/m over the whole span, Ω² + λc² Φᵀ K_c Φ (K_c = ∫ Σ n_iᵀ n_i″ dX1, spec "Moving
    /// system"), is no longer positive definite, m/s; None where no speed makes it so. On
    /// the kept modes (a Rayleigh-Ritz estimate, from above): c = 1/√(λ ν) with ν the
    /// largest eigenvalue of −Ω⁻¹ sym(Φᵀ K_c Φ) Ω⁻¹. For a simply supported beam the limit
    /// is the speed c_E = √(P_E/λ) at which λc² reaches Euler's load P_E = π²EI/L².
    pub fn stability_limit(&self, lambda: f64) -> Option<f64> {
        let elements = self.sums.matrices[2].len().checked_sub(1)?;
        let (first, last) = (self.sums.matrix(2, 0), self.sums.matrix(2, elements));
        let k = |i: usize, j: usize| last[(i, j)] - first[(i, j)];
        let r = self.len();
        let scale: Vec<f64> = self.omega2.iter().map(|w2| 1.0 / w2.sqrt()).collect();
        let a = Mat::from_fn(r, r, |i, j| {
            -0.5 * (k(i, j) + k(j, i)) * scale[i] * scale[j]
        });
        let nu = a.self_adjoint_eigenvalues(faer::Side::Lower).ok()?;
        let largest = nu.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        (largest > 0.0 && lambda > 0.0).then(|| 1.0 / (lambda * largest).sqrt())
    }

    /// Number of modes found below the cut-off, before those the track line cannot reach
    /// were left out.
    pub fn modes_below_cutoff(&self) -> usize {
        self.found.0.len()
    }

    /// Number of modes kept.
    pub fn len(&self) -> usize {
        self.omega2.len()
    }

    /// Whether no mode is kept (never, once built).
    pub fn is_empty(&self) -> bool {
        self.omega2.is_empty()
    }

    /// The static correction's columns (girder equations a track-line load reaches).
    pub fn columns(&self) -> usize {
        self.columns.len()
    }

    /// The girder element (index into the track, X1 order) at X1 and ξ there.
    fn track_at(&self, x1: f64) -> (usize, f64) {
        let k = self
            .track
            .partition_point(|t| t.x0 + t.length < x1)
            .min(self.track.len() - 1);
        let t = &self.track[k];
        (k, ((x1 - t.x0) / t.length).clamp(0.0, 1.0))
    }

    /// What `load` does at time t, in the reduced model's terms; its modal force only
    /// where `modal` (the balance of a step needs it, the column forces of the static
    /// correction do not), its weight's column forces only where not.
    fn loading(&self, load: &MovingLoad, t: f64, modal: bool) -> Loading {
        let r = self.len();
        let mut out = Loading {
            modal,
            force: DVector::zeros(r),
            weight: ColumnForce::default(),
            whole: 0..0,
            factors: [0.0; 3],
            stations: Stations::default(),
        };
        match load {
            MovingLoad::Strip(s) => self.strip_loading(&mut out, s, t, modal),
            MovingLoad::Axles(train) => self.axle_loading(&mut out, train, t),
        }
        out
    }

    /// What the strip does at time t: the whole elements it covers from the running sums,
    /// the partly covered ones integrated, and the ∂λ/∂t point terms at its front and tail.
    fn strip_loading(&self, out: &mut Loading, s: &MovingStrip, t: f64, modal: bool) {
        let front = s.front(t);
        let tail = front - s.length;
        let (lambda, c, tm) = (s.mass, s.speed, s.terms);
        let span = self.track.last().map_or(0.0, |t| t.x0 + t.length);
        let (a, b) = (tail.max(0.0), front.min(span));
        if b > a || (0.0..span).contains(&front) {
            let (ka, xa) = self.track_at(a);
            let (kb, xb) = self.track_at(b);
            // Whole elements strictly inside, from running sums.
            let first = if xa <= 0.0 { ka } else { ka + 1 };
            let last = if xb >= 1.0 { kb + 1 } else { kb };
            if last > first {
                out.whole = first..last;
                if tm.gravity {
                    if modal {
                        out.force -=
                            s.weight * (&self.sums.weight[last] - &self.sums.weight[first]);
                    } else {
                        out.weight.whole = first..last;
                        out.weight.per_metre = -s.weight;
                    }
                }
                out.factors = [
                    if tm.inertia { lambda } else { 0.0 },
                    if tm.coriolis { 2.0 * c * lambda } else { 0.0 },
                    if tm.centripetal { c * c * lambda } else { 0.0 },
                ];
            }
            // The partly covered elements, integrated.
            let mut partial = |k: usize, from: f64, to: f64| {
                let length = self.track[k].length;
                integrate(from, to, length, |xi, dx| {
                    self.station(
                        out,
                        k,
                        xi,
                        Weights {
                            weight: if tm.gravity { s.weight * dx } else { 0.0 },
                            mass: if tm.inertia { lambda * dx } else { 0.0 },
                            coriolis: if tm.coriolis {
                                2.0 * c * lambda * dx
                            } else {
                                0.0
                            },
                            centripetal: if tm.centripetal {
                                c * c * lambda * dx
                            } else {
                                0.0
                            },
                            ..Weights::default()
                        },
                    )
                });
            };
            if b > a {
                if ka == kb {
                    partial(ka, xa, xb);
                } else {
                    if ka < first {
                        partial(ka, xa, 1.0);
                    }
                    if kb >= last {
                        partial(kb, 0.0, xb);
                    }
                }
            }
        }
        // The ∂λ/∂t point terms at the front and the tail.
        for (x, sign) in [(front, 1.0), (tail, -1.0)] {
            if (0.0..span).contains(&x) && (tm.mass_flux || tm.convective_flux) {
                let (k, xi) = self.track_at(x);
                self.station(
                    out,
                    k,
                    xi,
                    Weights {
                        flux: if tm.mass_flux { sign * lambda * c } else { 0.0 },
                        convective: if tm.convective_flux {
                            sign * lambda * c * c
                        } else {
                            0.0
                        },
                        ..Weights::default()
                    },
                );
            }
        }
    }

    /// What the axles on the bridge do at time t: one station each.
    fn axle_loading(&self, out: &mut Loading, train: &AxleTrain, t: f64) {
        let front = train.speed * t;
        let span = self.track.last().map_or(0.0, |t| t.x0 + t.length);
        let (c, tm) = (train.speed, train.terms);
        if !out.modal && tm.gravity {
            // The axles load at most every weight column.
            out.weight.local.reserve(self.weight_columns);
        }
        for axle in &train.axles {
            let x = front - axle.position;
            if !(0.0..=span).contains(&x) {
                continue;
            }
            let (k, xi) = self.track_at(x);
            let m = axle.mass.unwrap_or(axle.load / train.gravity);
            self.station(
                out,
                k,
                xi,
                Weights {
                    weight: if tm.gravity { axle.load } else { 0.0 },
                    mass: if tm.inertia { m } else { 0.0 },
                    coriolis: if tm.coriolis { 2.0 * c * m } else { 0.0 },
                    centripetal: if tm.centripetal { c * c * m } else { 0.0 },
                    ..Weights::default()
                },
            );
        }
    }

    /// Adds one point of the track line, at ξ = `xi` on track element `k`, carrying `w`:
    /// its weight to the modal force where [`Loading::modal`], else to the columns, and its
    /// moving-mass terms as rank-one stations (one per direction the modes move in). The
    /// track rows are formed only where the columns need them (the modal terms are the
    /// cubics'), its vertical row alone where they need no other.
    fn station(&self, out: &mut Loading, k: usize, xi: f64, w: Weights) {
        let t = &self.track[k];
        let e = self.eccentricity;
        let moves = [w.mass, w.coriolis, w.centripetal, w.flux, w.convective]
            .iter()
            .any(|x| *x != 0.0);
        let rows = (moves && !out.modal).then(|| track_rows(&BeamShape::at(xi, t.length), e).0);
        let powers = cubic_powers(xi, t.length);
        // Σ_d factor_d Φ̄^(d) in the cubic's coefficients: the powers' coefficients combined.
        let combine = |terms: &[(usize, f64)]| {
            let mut coefficients = [0.0; 4];
            for &(d, factor) in terms {
                for (c, p) in coefficients.iter_mut().zip(&powers[d]) {
                    *c += factor * p;
                }
            }
            coefficients
        };
        if w.weight != 0.0 {
            if out.modal {
                add_cubic(
                    out.force.as_mut_slice(),
                    &t.cubics[2],
                    combine(&[(0, -w.weight)]),
                );
            } else {
                let vertical = rows.map_or_else(
                    || {
                        let (w, phi) = BeamShape::deflection_at(xi, t.length);
                        vertical_track_row(&w, &phi, e)
                    },
                    |n| n[2],
                );
                // Nonzero on the weight's columns only (the first ones).
                for (c, row) in &t.columns {
                    let f = row.dot(&vertical);
                    if f != 0.0 {
                        out.weight.add_local(*c, -w.weight * f);
                    }
                }
            }
        }
        if !moves {
            return;
        }
        let coefficients = [
            combine(&[(0, 1.0)]),
            combine(&[(0, w.mass)]),
            combine(&[(1, w.coriolis), (0, w.flux)]),
            combine(&[(2, w.centripetal), (1, w.convective)]),
        ];
        for i in (0..3).filter(|&i| self.directions[i]) {
            if let Some(n) = &rows {
                out.stations.points.push((k, n[i]));
            }
            out.stations.cubics.push(((k, i), coefficients));
        }
    }

    /// The moving mass's terms over a whole track element `k` with the factors λ, 2cλ,
    /// c²λ `factors`, in the effective combination `c` (the running sums' part of
    /// [`Effective::prepare`] for that element): S with Φ̄ᵀ S Φ̄ their matrix for each
    /// direction, Φ̄ the element's cubic ([`TrackElement::cubics`]), S = ∫ p (Σ c_d f_d
    /// p^(d))ᵀ dX1 over the powers p of ξ (exact at the Gauss points: degree 6).
    fn element_block(&self, k: usize, factors: [f64; 3], c: [f64; 3]) -> Block {
        let length = self.track[k].length;
        let mut block = [[0.0; 4]; 4];
        integrate(0.0, 1.0, length, |xi, dx| {
            let powers = cubic_powers(xi, length);
            let b: [f64; 4] =
                std::array::from_fn(|n| (0..3).map(|d| c[d] * factors[d] * powers[d][n]).sum());
            for (row, a) in block.iter_mut().zip(&powers[0]) {
                for (s, b) in row.iter_mut().zip(&b) {
                    *s += dx * a * b;
                }
            }
        });
        block
    }

    /// Adds the whole elements' part of the moving mass's interaction forces −(M_ns ä +
    /// C_ns u̇ + K_ns u) over a block of steps to their column forces `columns` (columns ×
    /// steps): `wholes` each step's whole elements and their factors ([`Loading::whole`],
    /// [`Loading::factors`]), `x` = [Q̈, Q̇, Q] their modal states (modes × steps). Element
    /// by element, as one product of its [`TrackElement::column_matrices`] with the states
    /// of each run of steps that covers it whole, so that a table is read once a block.
    fn add_whole_columns(
        &self,
        wholes: &[(Range<usize>, [f64; 3])],
        x: [&[f64]; 3],
        columns: &mut [f64],
    ) {
        let (r, d) = (self.len(), self.columns());
        let mut y = Vec::new();
        for (e, t) in self.track.iter().enumerate() {
            let mut j = 0;
            while j < wholes.len() {
                let factors = wholes[j].1;
                let run = wholes[j..]
                    .iter()
                    .take_while(|(whole, f)| whole.contains(&e) && *f == factors)
                    .count();
                if run == 0 {
                    j += 1;
                    continue;
                }
                let (end, m) = (j + run, t.columns.len());
                y.clear();
                y.resize(m * run, 0.0);
                let mut forces = MatMut::from_column_major_slice_mut(&mut y, m, run);
                for k in (0..3).filter(|&k| factors[k] != 0.0) {
                    matmul(
                        forces.rb_mut(),
                        Accum::Add,
                        view(&t.column_matrices[k]).transpose(),
                        MatRef::from_column_major_slice(&x[k][j * r..end * r], r, run),
                        factors[k],
                        Par::Seq,
                    );
                }
                for (column, y) in columns[j * d..end * d]
                    .chunks_exact_mut(d)
                    .zip(y.chunks_exact(m))
                {
                    for ((c, _), f) in t.columns.iter().zip(y) {
                        column[*c] -= f;
                    }
                }
                j = end;
            }
        }
    }

    /// The full displacement vector (equations) of modal coordinates `q` and the load's
    /// force F on the static-correction columns: Φ (q − Ω⁻² Φᵀ F) + K_T0⁻¹ F.
    pub fn displacement(&self, q: &DVector<f64>, columns: &[f64]) -> Vec<f64> {
        let f = DVector::from_column_slice(columns);
        let corrected = q - &self.modal_flexibility * &f;
        let u = &self.shapes * corrected + &*self.flexibility * f;
        u.as_slice().to_vec()
    }

    /// The growth check of `load` ([`Growth::over_positions`]) from the static response
    /// matrices.
    fn growth(&self, load: &MovingLoad, end_time: f64) -> Growth {
        let weight = load.weight_only();
        let statics = &self.scalars.static_rows;
        let nodes = statics.rows(self.scalar_rows, statics.nrows() - self.scalar_rows);
        Growth::over_positions(load, end_time, |t| {
            let mut f = vec![0.0; self.columns()];
            self.loading(&weight, t, false).weight.add_to(self, &mut f);
            let f = DVector::from_vec(f);
            (f.norm(), (nodes * &f).amax())
        })
    }

    /// The quasi-static responses of `load`'s weight with its front at c t for each of
    /// `times`, linear about the prestressed state: P K_T0⁻¹ F_weight, those of `record`;
    /// recovered [`RECOVERY_BLOCK`] positions at a time, as a passage's steps are, so that
    /// their values are read back while still in cache.
    pub fn quasi_static(
        &self,
        bridge: &PrestressedBridge,
        load: &MovingLoad,
        times: &[f64],
        record: Recording,
    ) -> Vec<Sample> {
        let weight = load.weight_only();
        let forces: Vec<ColumnForce> = times
            .iter()
            .map(|&t| self.loading(&weight, t, false).weight)
            .collect();
        let all = record == Recording::All;
        let zero = vec![0.0; bridge.probes.acceleration.len()];
        let (zero, zero_fields) = zero.split_at(2);
        let (mut scalars, mut fields) = (Vec::new(), Vec::new());
        let w = self.weight_columns;
        let many = many_local(&forces, w);
        let mut samples = Vec::with_capacity(times.len());
        for (times, forces) in times
            .chunks(RECOVERY_BLOCK)
            .zip(forces.chunks(RECOVERY_BLOCK))
        {
            self.scalars.quasi_static(w, (forces, many), &mut scalars);
            if all {
                self.fields.quasi_static(w, (forces, many), &mut fields);
            }
            let fields = all.then_some(fields.as_slice());
            let mut times = times.iter();
            let Ok(()) = self.each_step(&scalars, zero, fields, zero_fields, |d, a, _| {
                let t = *times.next().expect("a time per position");
                samples.push(self.sample(bridge, d, a, t, load.front(t)));
                Ok::<(), std::convert::Infallible>(())
            });
        }
        samples
    }

    /// Calls `f` with the recorded values of every step of a block, in order: the
    /// displacement functionals (the probes' alone without the `fields`), the
    /// accelerations, and the girder nodes' U3 (the growth check), from the values of
    /// [`Self::scalars`] and [`Self::fields`] (displacements and accelerations, rows ×
    /// steps, the fields' displacements read through [`Responses::extend_read`];
    /// `accelerations` and `field_accelerations` may be one zero column for all).
    fn each_step<E>(
        &self,
        scalars: &[f64],
        accelerations: &[f64],
        fields: Option<&[f64]>,
        field_accelerations: &[f64],
        mut f: impl FnMut(&[f64], &[f64], &[f64]) -> Result<(), E>,
    ) -> Result<(), E> {
        let (rows, s) = (self.scalars.rows.nrows(), self.scalar_rows);
        let a_rows = self.scalars.acceleration_rows.nrows();
        let (f_rows, fa_rows) = (
            self.fields.rows.nrows(),
            self.fields.acceleration_rows.nrows(),
        );
        let column = |values: &[f64], n: usize, j: usize| -> std::ops::Range<usize> {
            if values.len() == n {
                0..n
            } else {
                j * n..(j + 1) * n
            }
        };
        let (mut d, mut a) = (Vec::new(), Vec::new());
        for (j, v) in scalars.chunks_exact(rows).enumerate() {
            let acc = &accelerations[column(accelerations, a_rows, j)];
            match fields {
                Some(fields) => {
                    d.clear();
                    d.extend_from_slice(&v[..s]);
                    self.fields
                        .extend_read(&mut d, &fields[j * f_rows..(j + 1) * f_rows]);
                    a.clear();
                    a.extend_from_slice(acc);
                    a.extend_from_slice(
                        &field_accelerations[column(field_accelerations, fa_rows, j)],
                    );
                    f(&d, &a, &v[s..])?;
                }
                None => f(&v[..s], acc, &v[s..])?,
            }
        }
        Ok(())
    }

    /// The sample of the values `d` and `a` of [`Self::each_step`]: every response where
    /// they hold the fields, the scalars alone where not.
    fn sample(
        &self,
        bridge: &PrestressedBridge,
        d: &[f64],
        a: &[f64],
        t: f64,
        front: f64,
    ) -> Sample {
        let probes = &bridge.probes;
        if d.len() == self.scalar_rows {
            probes.scalars(d, a, t, front)
        } else {
            probes.sample(&bridge.model, &bridge.dead, d, a, t, front)
        }
    }
}

/// The equations the track line loads, the weight's first (a load without a moving mass
/// needs no others), and how many are the weight's.
fn track_columns(
    model: &Model,
    girder: &[usize],
    e: f64,
    directions: [bool; 3],
) -> (Vec<usize>, usize) {
    let all = track_equations(model, girder, track_reach(e, directions));
    let weighed = track_equations(model, girder, track_reach(e, [false, false, true]));
    let columns = weighed
        .iter()
        .copied()
        .chain(
            all.into_iter()
                .filter(|eq| weighed.binary_search(eq).is_err()),
        )
        .collect();
    (columns, weighed.len())
}

/// K_T0⁻¹ E: the static displacements under a unit force at each of `columns`.
fn static_flexibility(bridge: &PrestressedBridge, columns: &[usize]) -> DMatrix<f64> {
    let mut flexibility = DMatrix::zeros(bridge.model.n_equations, columns.len());
    for (j, &eq) in columns.iter().enumerate() {
        flexibility[(eq, j)] = 1.0;
    }
    bridge
        .dead
        .solution
        .factorization
        .solve_mat_in_place(view_mut(&mut flexibility));
    flexibility
}

/// The response matrices of the bridge's scalar probes (with the node U3 accelerations)
/// and of its fields, from the shapes, K_T0⁻¹ E, its modal part and the weights' columns.
fn probe_responses(
    bridge: &PrestressedBridge,
    matrices: [&DMatrix<f64>; 4],
    mirror: Option<&Mirror>,
) -> [Responses; 2] {
    let responses = |rows_of: Vec<&Probe>, accelerations_of: Vec<&Probe>, mirror| {
        Responses::new(&rows_of, &accelerations_of, matrices, mirror)
    };
    let probes = &bridge.probes;
    let s = probes.scalar_rows();
    let (scalar_accelerations, node_u3) = probes.acceleration.split_at(2);
    [
        responses(
            probes.displacement[..s].iter().chain(node_u3).collect(),
            scalar_accelerations.iter().collect(),
            None,
        ),
        responses(
            probes.displacement[s..].iter().collect(),
            node_u3.iter().collect(),
            mirror,
        ),
    ]
}

/// The local displacements (12 per element) of girder element `el` in every mode of
/// `shapes`, one column per mode.
fn girder_local_shapes(model: &Model, el: usize, shapes: &DMatrix<f64>) -> DMatrix<f64> {
    let t = beam::transformation(&model.beams[el].rotation);
    let mut local = DMatrix::zeros(12, shapes.ncols());
    for (j, column) in shapes.column_iter().enumerate() {
        let d = t * model.beam_global_displacements(el, column.as_slice());
        local.column_mut(j).copy_from_slice(d.as_slice());
    }
    local
}

/// The modes the track line reaches, and the directions they move it in: from the
/// track-line participation of every mode in every direction, ∫ Φ̄_i² dX1, those above
/// `participation` ([`TRACK_PARTICIPATION`]) of the largest vertical one, in Ū3 (where
/// gravity acts) and in every direction the modes so kept move (the moving mass couples
/// modes direction by direction), until no direction is added.
fn track_modes(
    model: &Model,
    girder: &[usize],
    locals: &[DMatrix<f64>],
    e: f64,
    r: usize,
    participation: f64,
) -> (Vec<usize>, [bool; 3]) {
    let mut reached = vec![[0.0; 3]; r];
    for (&el, p) in girder.iter().zip(locals) {
        let length = model.beams[el].length;
        integrate(0.0, 1.0, length, |xi, dx| {
            let (n, _, _) = track_rows(&BeamShape::at(xi, length), e);
            for i in 0..3 {
                let values = n[i].transpose() * p;
                for (j, v) in values.iter().enumerate() {
                    reached[j][i] += dx * v * v;
                }
            }
        });
    }
    let vertical = reached.iter().map(|p| p[2]).fold(0.0, f64::max);
    let moves = |j: usize, i: usize| reached[j][i] > participation * vertical;
    let mut directions = [false, false, true];
    loop {
        let kept: Vec<usize> = (0..r)
            .filter(|&j| (0..3).any(|i| directions[i] && moves(j, i)))
            .collect();
        let reached = [0, 1, 2].map(|i| kept.iter().any(|&j| moves(j, i)));
        if reached == directions {
            return (kept, directions);
        }
        directions = reached;
    }
}

/// A track element's whole-element unit integrals ∫ n_iᵀ n_i, ∫ n_iᵀ n_i′, ∫ n_iᵀ n_i″ dX1
/// over the directions the modes move in, and its weight row ∫ n_3 dX1.
fn unit_integrals(length: f64, e: f64, directions: [bool; 3]) -> ([beam::Mat12; 3], Row12) {
    let mut unit = [beam::Mat12::zeros(); 3];
    let mut weight = Row12::zeros();
    integrate(0.0, 1.0, length, |xi, dx| {
        let (n, nx, nxx) = track_rows(&BeamShape::at(xi, length), e);
        weight += dx * n[2];
        for i in (0..3).filter(|&i| directions[i]) {
            unit[0] += dx * n[i] * n[i].transpose();
            unit[1] += dx * n[i] * nx[i].transpose();
            unit[2] += dx * n[i] * nxx[i].transpose();
        }
    });
    (unit, weight)
}

/// A track element's column matrices ([`TrackElement::column_matrices`]) from its local
/// shapes `local` (12 × modes), its whole-element unit integrals `unit` and its share of
/// the columns `columns`.
fn column_matrices(
    local: &DMatrix<f64>,
    unit: &[beam::Mat12; 3],
    columns: &[(usize, Row12)],
) -> [DMatrix<f64>; 3] {
    unit.map(|u| {
        let up = u * local;
        DMatrix::from_fn(local.ncols(), columns.len(), |j, a| {
            columns[a].1.dot(&up.column(j))
        })
    })
}

/// A track element's modal track-line shapes Φ̄_i(ξ) per direction as cubics in ξ: their
/// four coefficients per mode (empty where the modes do not move the track that way).
fn track_cubics(
    local: &DMatrix<f64>,
    length: f64,
    e: f64,
    directions: [bool; 3],
) -> [DMatrix<f64>; 3] {
    let r = local.ncols();
    [0, 1, 2].map(|i| {
        if !directions[i] {
            return DMatrix::zeros(0, 0);
        }
        // n_i at ξ = 0, 1/3, 2/3, 1, then the cubic through them.
        let at = [0.0, 1.0 / 3.0, 2.0 / 3.0, 1.0]
            .map(|xi| track_rows(&BeamShape::at(xi, length), e).0[i]);
        let coefficients: [Row12; 4] = [
            at[0],
            (-11.0 * at[0] + 18.0 * at[1] - 9.0 * at[2] + 2.0 * at[3]) / 2.0,
            (18.0 * at[0] - 45.0 * at[1] + 36.0 * at[2] - 9.0 * at[3]) / 2.0,
            (-9.0 * at[0] + 27.0 * at[1] - 27.0 * at[2] + 9.0 * at[3]) / 2.0,
        ];
        let mut cubic = DMatrix::zeros(r, 4);
        for (m, c) in coefficients.iter().enumerate() {
            cubic.set_column(m, &(local.transpose() * c));
        }
        cubic
    })
}

/// The largest |x| of `values`, NaN where one is not finite.
fn largest_magnitude(values: &[f64]) -> f64 {
    values
        .iter()
        .try_fold(0.0_f64, |m, x| x.is_finite().then(|| m.max(x.abs())))
        .unwrap_or(f64::NAN)
}

fn no_mode_below(cutoff_hz: f64, first: Option<f64>) -> InputError {
    InputError::invalid(
        "run.modal_cutoff_hz",
        cutoff_hz,
        format!(
            "a frequency above the first mode's {:.4} Hz",
            first.unwrap_or(0.0)
        ),
    )
}

/// What a point of the track line carries (module docs of [`crate::loads::moving_strip`]).
#[derive(Debug, Clone, Copy, Default)]
struct Weights {
    /// Its weight, N.
    weight: f64,
    /// Its mass, on n_iᵀ n_i (M_ns).
    mass: f64,
    /// 2 c × its mass, on n_iᵀ n_i′ (C_ns, Coriolis).
    coriolis: f64,
    /// c² × its mass, on n_iᵀ n_i″ (K_ns, centripetal).
    centripetal: f64,
    /// ±λ c at an end of the strip, on n_iᵀ n_i (C_ns, mass flux).
    flux: f64,
    /// ±λ c² at an end of the strip, on n_iᵀ n_i′ (K_ns, convective flux).
    convective: f64,
}

/// The rank-one terms of the moving mass's matrices over the modes, aᵀ b_M, aᵀ b_C,
/// aᵀ b_K with a = n_i P_e, the track row of one direction at one point: one per point and
/// direction, each a = Φ̄ p_a, b = Φ̄ p_b over its track element's cubic Φ̄
/// ([`TrackElement::cubics`]), formed as modes-long rows only for a factorisation.
#[derive(Debug, Clone, Default)]
struct Stations {
    /// The track element and the track row n_i (its test function) of each, for its
    /// column forces: none where [`Loading::modal`], whose terms are the cubics'.
    points: Vec<(usize, Row12)>,
    /// Each one's track element and direction, and the coefficients of its a, b_M, b_C,
    /// b_K rows in that element's cubic: p_a, p_b.
    cubics: Vec<(BlockKey, [[f64; 4]; 4])>,
}

/// A 4 × 4 matrix S over a track element's cubic Φ̄ (rows × columns): the modal matrix
/// Φ̄ S Φ̄ᵀ.
type Block = [[f64; 4]; 4];

impl Stations {
    /// Each station's b_M q̈ + b_C q̇ + b_K q at the state `x` = [q̈, q̇, q], as p_bᵀ Φ̄ᵀ x
    /// with Φ̄ᵀ x formed once for each cubic.
    fn values(&self, model: &ReducedModel, x: [&DVector<f64>; 3]) -> Vec<f64> {
        let mut projected: Vec<(BlockKey, [[f64; 4]; 3])> = Vec::new();
        self.cubics
            .iter()
            .map(|((e, i), [_, b @ ..])| {
                let y = match projected.iter().rev().find(|(key, _)| *key == (*e, *i)) {
                    Some((_, y)) => *y,
                    None => {
                        let y = project(&model.track[*e].cubics[*i], x.map(|x| x.as_slice()));
                        projected.push(((*e, *i), y));
                        y
                    }
                };
                b.iter().zip(&y).map(|(b, y)| dot(b, y)).sum()
            })
            .collect()
    }
}

/// A force on the static-correction columns: a multiple of the running sums of a unit
/// strip's weight over whole elements, and a few columns of its own.
#[derive(Debug, Clone, Default)]
struct ColumnForce {
    /// The whole track elements.
    whole: Range<usize>,
    /// The multiple, N/m.
    per_metre: f64,
    /// (column, force).
    local: Vec<(usize, f64)>,
}

impl ColumnForce {
    /// Adds `force` on column `c` to its own columns (one entry per column: a strip's
    /// Gauss points load the same few columns).
    fn add_local(&mut self, c: usize, force: f64) {
        // From the last: consecutive points load the same few columns.
        match self.local.iter_mut().rev().find(|(k, _)| *k == c) {
            Some((_, f)) => *f += force,
            None => self.local.push((c, force)),
        }
    }

    /// Adds it to the column forces `columns`.
    fn add_to(&self, model: &ReducedModel, columns: &mut [f64]) {
        if !self.whole.is_empty() {
            let w = &model.sums.weight_columns;
            let (hi, lo) = (&w[self.whole.end], &w[self.whole.start]);
            for (x, (h, l)) in columns.iter_mut().zip(hi.iter().zip(lo.iter())) {
                *x += self.per_metre * (h - l);
            }
        }
        for &(c, f) in &self.local {
            columns[c] += f;
        }
    }

    /// Adds `matrix` F to `out`, with `sums` the matrix applied to the running sums; the
    /// columns of its own only where `local`.
    fn apply(&self, sums: &DMatrix<f64>, matrix: &DMatrix<f64>, local: bool, out: &mut [f64]) {
        let (sums, matrix) = (view(sums), view(matrix));
        let mut axpy = |factor: f64, column: &[f64]| {
            out.iter_mut()
                .zip(column)
                .for_each(|(o, x)| *o += factor * x);
        };
        if !self.whole.is_empty() {
            axpy(self.per_metre, column(sums, self.whole.end));
            axpy(-self.per_metre, column(sums, self.whole.start));
        }
        if local {
            for &(c, f) in &self.local {
                axpy(f, column(matrix, c));
            }
        }
    }
}

/// Whether the column forces `forces` have many entries of their own: more than an eighth
/// of the `weight_columns` × forces a matrix product over them would read.
fn many_local(forces: &[ColumnForce], weight_columns: usize) -> bool {
    let local: usize = forces.iter().map(|f| f.local.len()).sum();
    8 * local > weight_columns * forces.len()
}

/// `matrix` (rows × columns) applied to the column forces of a block of steps, added to
/// `values` (rows × steps): the forces' running-sum parts column by column; their own
/// columns, with the dense forces `dense` (columns × steps, empty for none), as one matrix
/// product (its columns gathered in `scratch`) where there are dense forces or `many`
/// ([`many_local`]), else column by column.
fn apply_forces(
    sums: &DMatrix<f64>,
    matrix: &DMatrix<f64>,
    weight_columns: usize,
    (forces, many): (&[ColumnForce], bool),
    (dense, scratch): (&[f64], &mut Vec<f64>),
    values: &mut [f64],
) {
    let (rows, k) = (matrix.nrows(), forces.len());
    // Without dense forces only the weight's columns (the first ones) are loaded.
    let d = if dense.is_empty() {
        weight_columns
    } else {
        matrix.ncols()
    };
    let product = !dense.is_empty() || many;
    if product {
        scratch.clear();
        scratch.extend_from_slice(dense);
        scratch.resize(d * k, 0.0);
        for (f, column) in forces.iter().zip(scratch.chunks_exact_mut(d)) {
            for &(c, x) in &f.local {
                column[c] += x;
            }
        }
        mul(
            MatMut::from_column_major_slice_mut(values, rows, k),
            Accum::Add,
            MatRef::from_column_major_slice(&matrix.as_slice()[..rows * d], rows, d),
            MatRef::from_column_major_slice(scratch, d, k),
        );
    }
    for (v, f) in values.chunks_exact_mut(rows).zip(forces) {
        f.apply(sums, matrix, !product, v);
    }
}

/// The load at one instant on the reduced model.
#[derive(Debug, Clone)]
struct Loading {
    /// Whether [`Self::force`] is formed (zero where not), or [`Self::weight`] (none
    /// where not).
    modal: bool,
    /// Φᵀ F of its weight.
    force: DVector<f64>,
    /// Its weight on the static-correction columns.
    weight: ColumnForce,
    /// Whole track elements under the strip, whose matrices come from the running sums.
    whole: Range<usize>,
    /// Their factors: λ, 2cλ, c²λ (zero where the term is off).
    factors: [f64; 3],
    /// Every other moving-mass term.
    stations: Stations,
}

impl Loading {
    /// Whether it carries a moving mass.
    fn moves_mass(&self) -> bool {
        !self.stations.cubics.is_empty()
            || (!self.whole.is_empty() && self.factors.iter().any(|f| *f != 0.0))
    }

    /// Adds the stations' part of the moving mass's terms ([`Effective::prepare`]):
    /// their c_m Φᵀ M_ns Φ + c_c Φᵀ C_ns Φ + c_k Φᵀ K_ns Φ to `effective` where given, as
    /// the product of their a rows with their b rows combined, and their (Φᵀ M_ns Φ) q̈ +
    /// (Φᵀ C_ns Φ) q̇ + (Φᵀ K_ns Φ) q at `x` = [q̈, q̇, q] to `out`, Σ a (b · x) gathered
    /// in each element's cubic: Φ̄ Σ p_a (b · x).
    fn add_stations(
        &self,
        model: &ReducedModel,
        effective: Option<&mut DMatrix<f64>>,
        c: [f64; 3],
        x: [&DVector<f64>; 3],
        out: &mut DVector<f64>,
    ) {
        let stations = &self.stations;
        let mut gathered: Vec<(BlockKey, [f64; 4])> = Vec::new();
        for ((key, [a, ..]), value) in stations.cubics.iter().zip(stations.values(model, x)) {
            let at = match gathered.iter().rposition(|(k, _)| k == key) {
                Some(at) => at,
                None => {
                    gathered.push((*key, [0.0; 4]));
                    gathered.len() - 1
                }
            };
            for (g, a) in gathered[at].1.iter_mut().zip(a) {
                *g += value * a;
            }
        }
        for ((e, i), g) in gathered {
            add_cubic(out.as_mut_slice(), &model.track[e].cubics[i], g);
        }
        let (r, s) = (model.len(), stations.cubics.len());
        let Some(effective) = effective.filter(|_| s > 0) else {
            return;
        };
        let (mut a, mut b) = (vec![0.0; r * s], vec![0.0; r * s]);
        for (((e, i), [pa, pm, pc, pk]), (a, b)) in stations
            .cubics
            .iter()
            .zip(a.chunks_exact_mut(r).zip(b.chunks_exact_mut(r)))
        {
            let cubic = &model.track[*e].cubics[*i];
            add_cubic(a, cubic, *pa);
            let pb = std::array::from_fn(|n| c[0] * pm[n] + c[1] * pc[n] + c[2] * pk[n]);
            add_cubic(b, cubic, pb);
        }
        mul(
            view_mut(effective),
            Accum::Add,
            MatRef::from_column_major_slice(&a, r, s),
            MatRef::from_column_major_slice(&b, r, s).transpose(),
        );
    }

    /// Adds the stations' terms of the effective matrix in the combination `c`, p_a (Σ c_d
    /// p_b,d)ᵀ over their elements' cubics ([`Stations::cubics`]), to `blocks`.
    fn station_blocks(&self, c: [f64; 3], blocks: &mut Vec<(BlockKey, Block)>) {
        for (key, [a, bm, bc, bk]) in &self.stations.cubics {
            let b: [f64; 4] = std::array::from_fn(|n| c[0] * bm[n] + c[1] * bc[n] + c[2] * bk[n]);
            let block = a.map(|a| b.map(|b| a * b));
            add_block(blocks, *key, &block, 1.0);
        }
    }

    /// Adds the stations' part of the moving mass's interaction forces
    /// −(M_ns ä + C_ns u̇ + K_ns u) at the modal state `x` = [q̈, q̇, q] to the column
    /// forces (the whole elements' part: [`ReducedModel::add_whole_columns`]).
    fn add_station_columns(
        &self,
        model: &ReducedModel,
        x: [&DVector<f64>; 3],
        columns: &mut [f64],
    ) {
        for (&(k, n), value) in self
            .stations
            .points
            .iter()
            .zip(self.stations.values(model, x))
        {
            for (c, row) in &model.track[k].columns {
                columns[*c] -= value * row.dot(&n);
            }
        }
    }
}

/// The columns of the low-rank update [`Effective`] applies to its kept factors, at most,
/// on an r × r matrix: past it the update's capacitance (an L U of ⅔ p³ flops a step)
/// and its products (4 p r) cost more than factorising afresh every few steps (⅔ r³ for
/// L U, ⅓ r³ for Cholesky).
/// Measured on paper-300, NSA at ϑ = 0.38 (162 modes), callgrind over the steps of six
/// passages: r/4 1 287, r/2 1 258, 3r/4 1 388, r 1 434 M instructions.
fn update_limit(r: usize) -> usize {
    (r / 2).max(8)
}

/// How [`Effective::lu`] holds its factors.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Factors {
    /// None yet.
    None,
    /// L U with partial pivoting ([`Effective::forward`], [`Effective::backward`]).
    Lu,
    /// Cholesky's L Lᵀ (lower triangle), of a symmetric positive definite matrix: half the
    /// work of L U.
    Cholesky,
}

/// A track element and a direction the modes move in: the cubic Φ̄ of a [`Block`].
type BlockKey = (usize, usize);

/// Adds `sign` × `block` to the entry of `key` in `blocks` (one per key). Keys are looked
/// up from the last one added, as in [`Stations::values`] and [`Loading::add_stations`]: a
/// station's key is most often one of the last (its point's other directions, the other
/// axle of a bogie), and a train's dozens of stations would otherwise cost their square.
fn add_block(blocks: &mut Vec<(BlockKey, Block)>, key: BlockKey, block: &Block, sign: f64) {
    let at = match blocks.iter().rposition(|(k, _)| *k == key) {
        Some(at) => at,
        None => {
            blocks.push((key, [[0.0; 4]; 4]));
            blocks.len() - 1
        }
    };
    for (row, add) in blocks[at].1.iter_mut().zip(block) {
        for (s, a) in row.iter_mut().zip(add) {
            *s += sign * a;
        }
    }
}

/// The step whose effective matrix [`Effective`] factorised, as its update needs it.
#[derive(Debug, Default)]
struct Reference {
    /// Its whole elements and their factors ([`Loading::whole`], [`Loading::factors`]).
    whole: Range<usize>,
    factors: [f64; 3],
    /// The effective combination c_m, c_c, c_k of its matrices.
    c: [f64; 3],
    /// Its stations' terms ([`Loading::station_blocks`]).
    blocks: Vec<(BlockKey, Block)>,
}

/// The effective matrix of a moving-mass step, solved by a factorisation of an earlier
/// step's, A_ref, and the low-rank update that makes it this step's, A = A_ref + U S Uᵀ
/// (Sherman-Morrison-Woodbury): from one step to the next the strip covers another element
/// or so, and its partly covered elements and ∂λ/∂t point terms move, all of it terms
/// Φ̄ S Φ̄ᵀ over the cubics Φ̄ (modes × 4) of the few track elements whose cover changed,
/// exact to round-off; factorised afresh where those would be more than
/// [`update_limit`] columns. Cholesky's factors where the moving mass's matrices are
/// symmetric ([`Terms::symmetric`](crate::loads::moving_strip::Terms::symmetric): the
/// standard moving mass, whose effective matrix is then positive definite), else L U with
/// partial pivoting. All on one thread: the matrix is small, and a sweep runs its
/// passages in parallel.
struct Effective {
    /// The matrix of the step last factorised (modes × modes).
    matrix: DMatrix<f64>,
    /// Whether it is symmetric.
    symmetric: bool,
    /// Its factors, in place.
    lu: Mat<f64>,
    /// What [`Self::lu`] holds.
    factors: Factors,
    /// The row permutation and its inverse.
    forward: Vec<usize>,
    backward: Vec<usize>,
    /// What the update is made from.
    reference: Reference,
    /// The whole elements' part of the factorised step's mass, Coriolis and centripetal
    /// matrices over the modes, S_hi − S_lo of the running sums (an entry where the
    /// reference covers whole elements and that term's factor is not zero; empty before).
    whole: [DMatrix<f64>; 3],
    /// The whole elements covered at this step and not at the factorised one (sign 1) or
    /// the reverse (−1), with their factors: [`Self::whole`]'s update to this step.
    changed: Vec<(usize, f64, [f64; 3])>,
    /// The update's blocks in the order of U's columns, and this step's S of each.
    keys: Vec<BlockKey>,
    blocks: Vec<Block>,
    /// U, the blocks' cubics side by side, Z = A_ref⁻¹ U (modes × [`update_limit`]) and
    /// Uᵀ Z (columns² of the limit), kept while the factors are.
    u: Mat<f64>,
    z: Mat<f64>,
    utz: Mat<f64>,
    /// The update's capacitance I + S Uᵀ Z, factorised by L U, and its permutations.
    capacitance: Mat<f64>,
    capacitance_forward: Vec<usize>,
    capacitance_backward: Vec<usize>,
    /// The factorisations' and the solves' scratch.
    scratch: MemBuffer,
}

impl std::fmt::Debug for Effective {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Effective")
            .field("modes", &self.matrix.nrows())
            .field("factors", &self.factors)
            .field("update", &self.keys.len())
            .finish_non_exhaustive()
    }
}

impl Effective {
    fn new(r: usize, symmetric: bool) -> Self {
        let p = update_limit(r);
        let scratch = StackReq::any_of(&[
            partial_pivoting::factor::lu_in_place_scratch::<usize, f64>(
                r.max(p),
                r.max(p),
                Par::Seq,
                Default::default(),
            ),
            partial_pivoting::solve::solve_in_place_scratch::<usize, f64>(r.max(p), 4, Par::Seq),
            llt::factor::cholesky_in_place_scratch::<f64>(r, Par::Seq, Default::default()),
            llt::solve::solve_in_place_scratch::<f64>(r, 4, Par::Seq),
        ]);
        Self {
            matrix: DMatrix::zeros(r, r),
            symmetric,
            lu: Mat::zeros(r, r),
            factors: Factors::None,
            forward: vec![0; r],
            backward: vec![0; r],
            reference: Reference::default(),
            whole: Default::default(),
            changed: Vec::new(),
            keys: Vec::new(),
            blocks: Vec::new(),
            u: Mat::zeros(r, p),
            z: Mat::zeros(r, p),
            utz: Mat::zeros(p, p),
            capacitance: Mat::zeros(p, p),
            capacitance_forward: vec![0; p],
            capacitance_backward: vec![0; p],
            scratch: MemBuffer::new(scratch),
        }
    }

    /// Makes this step's effective matrix, diag(`diagonal`) plus c_m Φᵀ M_ns Φ + c_c Φᵀ
    /// C_ns Φ + c_k Φᵀ K_ns Φ of `loading`'s moving mass (`c` = [c_m, c_c, c_k]), the one
    /// [`Self::solve`] solves, and returns the moving mass's forces at `x` = [q̈, q̇, q],
    /// (Φᵀ M_ns Φ) q̈ + (Φᵀ C_ns Φ) q̇ + (Φᵀ K_ns Φ) q (the balance's moving-mass terms,
    /// paper Appendix eq. A.6): as the update of the kept factors where it is small
    /// enough, else by factorising the matrix. The whole elements' part of the forces is
    /// the factorised step's [`Self::whole`] and the elements covered since
    /// ([`Self::add_whole_forces`]): the running sums are read at a factorisation only.
    fn prepare(
        &mut self,
        model: &ReducedModel,
        loading: &Loading,
        diagonal: &DVector<f64>,
        c: [f64; 3],
        x: [&DVector<f64>; 3],
    ) -> DVector<f64> {
        let mut forces = DVector::zeros(model.len());
        if self.update(model, loading, c) {
            self.add_whole_forces(model, loading, x, &mut forces);
            loading.add_stations(model, None, c, x, &mut forces);
            return forces;
        }
        self.changed.clear();
        self.reference = Reference {
            whole: loading.whole.clone(),
            factors: loading.factors,
            c,
            blocks: Vec::new(),
        };
        self.matrix.as_mut_slice().fill(0.0);
        self.matrix.set_diagonal(diagonal);
        let (lo, hi) = (loading.whole.start, loading.whole.end);
        for k in self.whole_terms() {
            let (sums_hi, sums_lo) = (model.sums.matrix(k, hi), model.sums.matrix(k, lo));
            let whole = &mut self.whole[k];
            let r = model.len();
            if whole.shape() != (r, r) {
                *whole = DMatrix::zeros(r, r);
            }
            for (j, mut w) in whole.column_iter_mut().enumerate() {
                w.iter_mut()
                    .zip(column(sums_hi, j).iter().zip(column(sums_lo, j)))
                    .for_each(|(w, (h, l))| *w = h - l);
            }
            let fc = c[k] * loading.factors[k];
            self.matrix
                .as_mut_slice()
                .iter_mut()
                .zip(whole.as_slice())
                .for_each(|(e, w)| *e += fc * w);
        }
        self.add_whole_forces(model, loading, x, &mut forces);
        loading.add_stations(model, Some(&mut self.matrix), c, x, &mut forces);
        self.factorise();
        loading.station_blocks(c, &mut self.reference.blocks);
        forces
    }

    /// The terms of [`Self::whole`] the factorised step has: those with a factor over
    /// whole elements.
    fn whole_terms(&self) -> impl Iterator<Item = usize> + use<> {
        let Reference { whole, factors, .. } = &self.reference;
        let covers = !whole.is_empty();
        let factors = *factors;
        (0..3).filter(move |&k| covers && factors[k] != 0.0)
    }

    /// Adds the whole elements' part of `loading`'s moving-mass forces at `x` to `out`:
    /// f_k [`Self::whole`]_k x_k of the factorised step, and ± f_k Φ̄ S_k Φ̄ᵀ x_k
    /// ([`ReducedModel::element_block`]) of each element [`Self::changed`] since.
    fn add_whole_forces(
        &self,
        model: &ReducedModel,
        loading: &Loading,
        x: [&DVector<f64>; 3],
        out: &mut DVector<f64>,
    ) {
        if loading.whole.is_empty() {
            return;
        }
        let r = model.len();
        for k in self.whole_terms() {
            matmul(
                view_mut_column(out),
                Accum::Add,
                view(&self.whole[k]),
                MatRef::from_column_major_slice(x[k].as_slice(), r, 1),
                self.reference.factors[k],
                Par::Seq,
            );
        }
        for &(e, sign, factors) in &self.changed {
            let blocks = [0, 1, 2].map(|k| {
                let unit = std::array::from_fn(|d| f64::from(u8::from(d == k)));
                (factors[k] != 0.0).then(|| model.element_block(e, factors, unit))
            });
            for i in (0..3).filter(|&i| model.directions[i]) {
                let cubic = &model.track[e].cubics[i];
                let projected = project(cubic, x.map(|x| x.as_slice()));
                let mut g = [0.0; 4];
                for (block, y) in blocks
                    .iter()
                    .zip(&projected)
                    .filter_map(|(b, y)| Some((b.as_ref()?, y)))
                {
                    for (g, row) in g.iter_mut().zip(block) {
                        *g += sign * dot(row, y);
                    }
                }
                add_cubic(out.as_mut_slice(), cubic, g);
            }
        }
    }

    /// The update from the factorised step to `loading`'s ([`Self`]): the whole elements
    /// covered at one and not the other, ± [`ReducedModel::element_block`], and the
    /// stations' terms, this step's less the factorised step's; false where there are no
    /// factors or the update would pass [`update_limit`].
    fn update(&mut self, model: &ReducedModel, loading: &Loading, c: [f64; 3]) -> bool {
        let reference = &self.reference;
        let (old, new) = (&reference.whole, &loading.whole);
        let both = !old.is_empty() && !new.is_empty();
        if self.factors == Factors::None
            || reference.c != c
            || (both && reference.factors != loading.factors)
        {
            return false;
        }
        let changed: Vec<usize> = (old.start.min(new.start)..old.end.max(new.end))
            .filter(|k| old.contains(k) != new.contains(k))
            .collect();
        let directions: Vec<usize> = (0..3).filter(|&i| model.directions[i]).collect();
        let limit = update_limit(model.len()) / 4;
        // The factorised step's stations' blocks are all in the update, one key each (a
        // train's many axles: too many to update, known before any term is formed).
        if changed.len() * directions.len() > limit || reference.blocks.len() > limit {
            return false;
        }
        let mut terms = Vec::new();
        for (key, block) in &reference.blocks {
            add_block(&mut terms, *key, block, -1.0);
        }
        let changed: Vec<(usize, f64, [f64; 3])> = changed
            .into_iter()
            .map(|k| {
                if new.contains(&k) {
                    (k, 1.0, loading.factors)
                } else {
                    (k, -1.0, reference.factors)
                }
            })
            .collect();
        for &(k, sign, factors) in &changed {
            let block = model.element_block(k, factors, c);
            for &i in &directions {
                add_block(&mut terms, (k, i), &block, sign);
            }
        }
        loading.station_blocks(c, &mut terms);
        let fresh = terms
            .iter()
            .filter(|(key, _)| !self.keys.contains(key))
            .count();
        if self.keys.len() + fresh > limit {
            return false;
        }
        for (key, _) in &terms {
            if !self.keys.contains(key) {
                self.extend(*key, &model.track[key.0].cubics[key.1]);
            }
        }
        self.blocks.fill([[0.0; 4]; 4]);
        for (key, block) in terms {
            if let Some(j) = self.keys.iter().position(|k| *k == key) {
                self.blocks[j] = block;
            }
        }
        self.changed = changed;
        true
    }

    /// Adds the block `key` of cubic `cubic` (modes × 4) to the update: its U columns,
    /// Z = A_ref⁻¹ U and their rows and columns of Uᵀ Z.
    fn extend(&mut self, key: BlockKey, cubic: &DMatrix<f64>) {
        let (r, p) = (cubic.nrows(), 4 * self.keys.len());
        self.u
            .as_mut()
            .submatrix_mut(0, p, r, 4)
            .copy_from(view(cubic));
        let mut z = std::mem::replace(&mut self.z, Mat::new());
        z.as_mut().submatrix_mut(0, p, r, 4).copy_from(view(cubic));
        self.factored_solve(z.as_mut().submatrix_mut(0, p, r, 4));
        self.z = z;
        let (u, z) = (self.u.as_ref(), self.z.as_ref());
        matmul(
            self.utz.as_mut().submatrix_mut(0, p, p + 4, 4),
            Accum::Replace,
            u.submatrix(0, 0, r, p + 4).transpose(),
            z.submatrix(0, p, r, 4),
            1.0,
            Par::Seq,
        );
        matmul(
            self.utz.as_mut().submatrix_mut(p, 0, 4, p),
            Accum::Replace,
            u.submatrix(0, p, r, 4).transpose(),
            z.submatrix(0, 0, r, p),
            1.0,
            Par::Seq,
        );
        self.keys.push(key);
        self.blocks.push([[0.0; 4]; 4]);
    }

    /// Factorises [`Self::matrix`]: by Cholesky where it is symmetric and positive
    /// definite, else by L U with partial pivoting; the update starts empty.
    fn factorise(&mut self) {
        self.keys.clear();
        self.blocks.clear();
        self.lu.copy_from(view(&self.matrix));
        if self.symmetric
            && llt::factor::cholesky_in_place(
                self.lu.as_mut(),
                Default::default(),
                Par::Seq,
                MemStack::new(&mut self.scratch),
                Default::default(),
            )
            .is_ok()
        {
            self.factors = Factors::Cholesky;
            return;
        }
        self.lu.copy_from(view(&self.matrix));
        partial_pivoting::factor::lu_in_place(
            self.lu.as_mut(),
            &mut self.forward,
            &mut self.backward,
            Par::Seq,
            MemStack::new(&mut self.scratch),
            Default::default(),
        );
        self.factors = Factors::Lu;
    }

    /// Solves the prepared matrix A_ref + U S Uᵀ ([`Self::prepare`]) x = `rhs` in place:
    /// y = A_ref⁻¹ rhs, then x = y − Z (I + S Uᵀ Z)⁻¹ S Uᵀ y.
    fn solve(&mut self, rhs: &mut [f64]) {
        let r = rhs.len();
        self.factored_solve(MatMut::from_column_major_slice_mut(rhs, r, 1));
        let p = 4 * self.keys.len();
        if p == 0 {
            return;
        }
        let mut g = vec![0.0; p];
        matmul(
            MatMut::from_column_major_slice_mut(&mut g, p, 1),
            Accum::Replace,
            self.u.as_ref().submatrix(0, 0, r, p).transpose(),
            MatRef::from_column_major_slice(rhs, r, 1),
            1.0,
            Par::Seq,
        );
        let mut h = vec![0.0; p];
        let (utz, mut k) = (
            self.utz.as_ref(),
            self.capacitance.as_mut().submatrix_mut(0, 0, p, p),
        );
        for (j, s) in self.blocks.iter().enumerate() {
            for (a, row) in s.iter().enumerate() {
                let i = 4 * j + a;
                h[i] = (0..4).map(|b| row[b] * g[4 * j + b]).sum();
                for col in 0..p {
                    k[(i, col)] = f64::from(u8::from(i == col))
                        + (0..4).map(|b| row[b] * utz[(4 * j + b, col)]).sum::<f64>();
                }
            }
        }
        let (forward, backward) = (
            &mut self.capacitance_forward[..p],
            &mut self.capacitance_backward[..p],
        );
        partial_pivoting::factor::lu_in_place(
            k.rb_mut(),
            forward,
            backward,
            Par::Seq,
            MemStack::new(&mut self.scratch),
            Default::default(),
        );
        partial_pivoting::solve::solve_in_place_with_conj(
            k.rb(),
            k.rb(),
            PermRef::new_checked(forward, backward, p),
            Conj::No,
            MatMut::from_column_major_slice_mut(&mut h, p, 1),
            Par::Seq,
            MemStack::new(&mut self.scratch),
        );
        matmul(
            MatMut::from_column_major_slice_mut(rhs, r, 1),
            Accum::Add,
            self.z.as_ref().submatrix(0, 0, r, p),
            MatRef::from_column_major_slice(&h, p, 1),
            -1.0,
            Par::Seq,
        );
    }

    /// The factors' inverse applied to `rhs` (modes × columns, at most 4) in place.
    fn factored_solve(&mut self, rhs: MatMut<'_, f64>) {
        let r = rhs.nrows();
        match self.factors {
            Factors::Cholesky => llt::solve::solve_in_place_with_conj(
                self.lu.as_ref(),
                Conj::No,
                rhs,
                Par::Seq,
                MemStack::new(&mut self.scratch),
            ),
            Factors::Lu => partial_pivoting::solve::solve_in_place_with_conj(
                self.lu.as_ref(),
                self.lu.as_ref(),
                PermRef::new_checked(&self.forward, &self.backward, r),
                Conj::No,
                rhs,
                Par::Seq,
                MemStack::new(&mut self.scratch),
            ),
            Factors::None => unreachable!("solved before a factorisation"),
        }
    }
}

/// Steps integrated and not yet recorded (column-major blocks, one column per step).
#[derive(Debug, Default)]
struct Pending {
    /// q (modes × steps).
    coordinates: Vec<f64>,
    /// The load's weight on the static-correction columns, one per step.
    weights: Vec<ColumnForce>,
    /// The moving mass's interaction forces on the columns (columns × steps; empty
    /// without a moving mass): the stations' part as each step is integrated, the whole
    /// elements' added in [`ReducedTransient::flush`].
    interactions: Vec<f64>,
    /// Each step's whole elements and their factors (empty without a moving mass).
    wholes: Vec<(Range<usize>, [f64; 3])>,
    /// q̈ (modes × steps).
    accelerations: Vec<f64>,
    /// q̇ (modes × steps).
    velocities: Vec<f64>,
    /// Time and step number of every column.
    steps: Vec<(f64, usize)>,
}

/// A resumable run on the reduced model, the counterpart of
/// [`super::transient::Transient`] for the linearised models.
#[derive(Debug)]
pub struct ReducedTransient {
    bridge: Arc<PrestressedBridge>,
    record: Record,
    reduced: Arc<ReducedModel>,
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
    /// The recovered values of [`Self::pending`]'s block: the scalars', the fields'.
    recovered: [Recovered; 2],
    growth: Growth,
    /// The moving mass's effective matrix (unused without one).
    effective: Effective,
}

impl ReducedTransient {
    /// Prepares a run at rest in the dead-load state on `reduced`.
    pub fn new(
        bridge: Arc<PrestressedBridge>,
        settings: TransientSettings,
        rule: StepRule,
        reduced: Arc<ReducedModel>,
    ) -> Result<Self, Error> {
        if !settings.linearised {
            return Err(InputError::invalid(
                "run.method",
                "modal",
                "direct for the full tangent (integration nonlinear); the reduced model is of the linearised models",
            )
            .into());
        }
        let eccentricity = match &settings.load {
            MovingLoad::Strip(s) => s.eccentricity,
            MovingLoad::Axles(a) => a.eccentricity,
        };
        if eccentricity != reduced.eccentricity {
            return Err(InputError::invalid(
                "load.eccentricity",
                eccentricity,
                format!(
                    "the reduced model's track line, {} m (a reduced model is built for one track line)",
                    reduced.eccentricity
                ),
            )
            .into());
        }
        let integrator = integrator(settings.rho_inf)?;
        let schedule = Schedule::new(&bridge, &settings, rule)?;
        let growth = reduced.growth(&settings.load, schedule.end_time);
        let d = &bridge.scenario.damping;
        let damping = reduced
            .omega2
            .iter()
            .map(|w2| d.rayleigh_a + d.rayleigh_b * w2)
            .collect();
        let r = reduced.len();
        let probes = &bridge.probes;
        let first = probes.sample(
            &bridge.model,
            &bridge.dead,
            &vec![0.0; probes.displacement.len()],
            &vec![0.0; probes.acceleration.len()],
            0.0,
            0.0,
        );
        let symmetric = settings.load.terms().symmetric();
        Ok(Self {
            bridge,
            record: Record::new(settings, schedule, first),
            reduced,
            integrator,
            damping,
            q: DVector::zeros(r),
            v: DVector::zeros(r),
            a: DVector::zeros(r),
            time: 0.0,
            steps: 0,
            pending: Pending::default(),
            recovered: Default::default(),
            growth,
            effective: Effective::new(r, symmetric),
        })
    }

    /// The reduced model.
    pub fn reduced(&self) -> &Arc<ReducedModel> {
        &self.reduced
    }

    /// Modal coordinates q.
    pub fn coordinates(&self) -> &DVector<f64> {
        &self.q
    }

    /// Whether the observation period is over (and every step recorded).
    pub fn is_finished(&self) -> bool {
        self.record.is_finished()
    }

    /// The live displacement vector at the integration's clock (equations).
    pub fn displacement(&self) -> Vec<f64> {
        self.reduced.displacement(&self.q, &self.column_forces())
    }

    /// The load's column forces at the state (q, v, a) and the integration's clock: its
    /// weight and its interaction forces; none before the first step (the run starts at
    /// rest and unloaded).
    fn column_forces(&self) -> Vec<f64> {
        let m = &self.reduced;
        let mut columns = vec![0.0; m.columns()];
        if self.steps == 0 {
            return columns;
        }
        let at = m.loading(&self.record.settings.load, self.time, false);
        if self.growth.moving_mass {
            let x = [&self.a, &self.v, &self.q];
            at.add_station_columns(m, x, &mut columns);
            let x = x.map(|x| x.as_slice());
            m.add_whole_columns(&[(at.whole.clone(), at.factors)], x, &mut columns);
        }
        at.weight.add_to(m, &mut columns);
        columns
    }

    /// Records the pending steps: the responses of the block as P Φ Q + P (K⁻¹ − Φ Ω⁻²
    /// Φᵀ) E F and the accelerations P_a Φ Q̈ (the fields only where the settings record
    /// them), then checks the growth and records them in order. Where a step's growth
    /// fails, the steps before it stay recorded and the state goes back to that step's,
    /// as where it had been recorded on its own.
    fn flush(&mut self) -> Result<(), SolverError> {
        let Pending {
            coordinates,
            weights,
            interactions,
            wholes,
            accelerations,
            velocities,
            steps,
        } = &mut self.pending;
        if steps.is_empty() {
            return Ok(());
        }
        let m = &self.reduced;
        if !wholes.is_empty() {
            let x = [&accelerations[..], velocities, coordinates];
            m.add_whole_columns(wholes, x, interactions);
        }
        let w = m.weight_columns;
        let [scalars, fields] = &mut self.recovered;
        let all = self.record.settings.record == Recording::All;
        if all {
            m.fields
                .block(w, coordinates, weights, interactions, accelerations, fields);
        }
        m.scalars.block(
            w,
            coordinates,
            weights,
            interactions,
            accelerations,
            scalars,
        );
        let bridge = &self.bridge;
        let (record, growth) = (&mut self.record, &self.growth);
        let mut recorded = 0;
        let checked = m.each_step(
            &scalars.values,
            &scalars.accelerations,
            all.then_some(fields.values.as_slice()),
            &fields.accelerations,
            |d, a, nodes| {
                let (time, step) = steps[recorded];
                growth.check_largest(largest_magnitude(nodes), time, step)?;
                record.advance_with(|time, front| m.sample(bridge, d, a, time, front));
                recorded += 1;
                Ok(())
            },
        );
        if checked.is_err() {
            let r = m.len();
            let modal = |x: &[f64]| DVector::from_column_slice(&x[recorded * r..][..r]);
            self.q = modal(coordinates);
            self.v = modal(velocities);
            self.a = modal(accelerations);
            (self.time, self.steps) = steps[recorded];
        }
        for buffer in [coordinates, interactions, accelerations, velocities] {
            buffer.clear();
        }
        weights.clear();
        wholes.clear();
        steps.clear();
        checked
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
        let m = Arc::clone(&self.reduced);
        let load = &self.record.settings.load;
        let t_alpha = self.time + (1.0 - ga.alpha_f) * dt;
        let loading = m.loading(load, t_alpha, true);
        let r = m.len();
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
        let mut residual = loading.force.clone();
        let mut diagonal = DVector::zeros(r);
        for i in 0..r {
            let (w2, c) = (m.omega2[i], self.damping[i]);
            residual[i] -= am[i] + c * vm[i] + w2 * qm[i];
            diagonal[i] = c_m + c_c * c + c_k * w2;
        }
        let correction = if loading.moves_mass() {
            let effective = &mut self.effective;
            residual -=
                effective.prepare(&m, &loading, &diagonal, [c_m, c_c, c_k], [&am, &vm, &qm]);
            let mut x = residual;
            effective.solve(x.as_mut_slice());
            if x.iter().any(|v| !v.is_finite()) {
                return Err(SolverError::Diverged {
                    time: t_next,
                    step: step_next,
                    cause: "the modal effective matrix is singular; likely the centripetal term λc² buckling the loaded girder".into(),
                });
            }
            x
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
        // The load at the new state: its weight and the stations' interaction forces on
        // the columns (the whole elements' are added over the block, in `flush`).
        let at_end = m.loading(load, t_next, false);
        let pending = &mut self.pending;
        if self.growth.moving_mass {
            let at = pending.interactions.len();
            pending.interactions.resize(at + m.columns(), 0.0);
            at_end.add_station_columns(&m, [&a1, &v1, &q1], &mut pending.interactions[at..]);
            pending.wholes.push((at_end.whole.clone(), at_end.factors));
        }
        pending.steps.push((t_next, step_next));
        pending.coordinates.extend(q1.iter());
        pending.velocities.extend(v1.iter());
        pending.accelerations.extend(a1.iter());
        pending.weights.push(at_end.weight);
        self.q = q1;
        self.v = v1;
        self.a = a1;
        self.time = t_next;
        self.steps = step_next;
        if self.pending.steps.len() >= RECOVERY_BLOCK || self.record.is_finished_at(self.time) {
            self.flush()?;
        }
        Ok(StepOutcome::Advanced { iterations: 1 })
    }
}

impl Stepper for ReducedTransient {
    fn step(&mut self) -> Result<StepOutcome, SolverError> {
        ReducedTransient::step(self)
    }
    fn progress(&self) -> Progress<'_> {
        Progress {
            record: &self.record,
            modes: Some(self.reduced.len()),
        }
    }
    /// The displacement with its static correction; velocity and acceleration of the
    /// modes alone (Φ v, Φ a), the ones the moving mass's interaction forces see.
    fn state(&self) -> State {
        let shapes = &self.reduced.shapes;
        State {
            displacement: self.displacement(),
            velocity: (shapes * &self.v).as_slice().to_vec(),
            acceleration: (shapes * &self.a).as_slice().to_vec(),
        }
    }
    fn flush_record(&mut self) -> Result<(), SolverError> {
        self.flush()
    }
    /// On the reduced model's static response matrices (the run is linearised).
    fn quasi_static(
        &self,
        bridge: &PrestressedBridge,
        times: &[f64],
        _linearised: bool,
    ) -> Result<Vec<Sample>, SolverError> {
        let settings = &self.record.settings;
        Ok(self
            .reduced
            .quasi_static(bridge, &settings.load, times, settings.record))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::loads::moving_strip::MassModel;
    use crate::scenario::Scenario;
    use crate::solvers::transient::Method;
    use faer::prelude::Solve;

    /// Every value of a table, as bits.
    fn bits<'a>(values: impl IntoIterator<Item = &'a f64>) -> Vec<u64> {
        values.into_iter().map(|x| x.to_bits()).collect()
    }

    /// The modal coordinates and the displacement after every step of an NSA passage at
    /// α = 0.5 on `model` of `bridge`, with the time step of its modes' periods, as bits.
    fn passage(bridge: &Arc<PrestressedBridge>, model: ReducedModel) -> Vec<Vec<u64>> {
        let period = |w2: f64| 2.0 * std::f64::consts::PI / w2.sqrt();
        let rule = StepRule {
            sixth_period: period(model.found.0[5.min(model.found.0.len() - 1)]),
            fundamental_period: period(model.omega2[0]),
        };
        let speed = 0.5 * 2.0 * bridge.model.span / rule.fundamental_period;
        let mut settings =
            TransientSettings::strip(bridge, MassModel::Nsa.terms(), speed, 0.5, true);
        settings.method = Method::Modal;
        let mut run = ReducedTransient::new(Arc::clone(bridge), settings, rule, Arc::new(model))
            .unwrap_or_else(|e| panic!("{e}"));
        let mut states = Vec::new();
        while !run.is_finished() {
            run.step().unwrap_or_else(|e| panic!("{e}"));
            states.push(bits(run.coordinates().iter().chain(&run.displacement())));
        }
        states
    }

    #[test]
    fn a_restricted_model_shares_its_higher_ones_tables_and_is_the_model_built_on_its_modes() {
        // Restricted from a higher cut-off on the same columns that keeps the same of the
        // modes below this one, a model reads the K_T0⁻¹ E and the running sums of the
        // higher one: they must be bit for bit what a build from scratch on the same modes
        // holds, and step the same. A model on a few modes builds its own sums
        // (SMALL_PRODUCT).
        let scenario = Scenario::load("beam", &[]).unwrap_or_else(|e| panic!("{e}"));
        let bridge = &Arc::new(PrestressedBridge::new(&scenario).unwrap_or_else(|e| panic!("{e}")));
        let higher = ReducedModel::new(bridge, 800.0).unwrap_or_else(|e| panic!("{e}"));
        for cutoff in [40.0, 400.0] {
            let restricted = higher
                .restricted(bridge, cutoff)
                .unwrap_or_else(|e| panic!("{e}"));
            let below = restricted.modes_below_cutoff();
            assert!(0 < below && below < higher.modes_below_cutoff());
            let modes = (
                higher.found.0[..below].to_vec(),
                higher.found.1.columns(0, below).into_owned(),
            );
            let fresh = ReducedModel::with_modes(bridge, cutoff, modes, None, TRACK_PARTICIPATION)
                .unwrap_or_else(|e| panic!("{e}"));
            let shares = restricted.len() > SMALL_PRODUCT;
            assert_eq!(shares, cutoff > 100.0, "{} modes", restricted.len());
            assert_eq!(
                Arc::ptr_eq(&restricted.sums.matrices, &higher.sums.matrices),
                shares
            );
            assert!(Arc::ptr_eq(&restricted.flexibility, &higher.flexibility));
            assert_same(bridge, restricted, fresh);
        }
    }

    #[test]
    fn the_modes_the_track_line_barely_reaches_change_no_recorded_response() {
        // paper-300's NSA strip at ϑ = 0.38 on the 9.52 Hz level, on the modes above
        // TRACK_PARTICIPATION and on every mode found that the track line reaches at all
        // (above 1e-12 of the largest vertical participation): every recorded response
        // (displacements, accelerations, girder and rib M2 and N, the hangers' live forces)
        // within 1e-7 of its family's peak at every step (1.3e-8 measured, the hangers'
        // forces), with at least a third of the modes left out.
        let scenario = Scenario::load("paper-300", &[]).unwrap_or_else(|e| panic!("{e}"));
        let bridge = Arc::new(PrestressedBridge::new(&scenario).unwrap_or_else(|e| panic!("{e}")));
        let kept = ReducedModel::new(&bridge, 9.52).unwrap_or_else(|e| panic!("{e}"));
        let every = ReducedModel::with_modes(&bridge, 9.52, kept.found.clone(), None, 1e-12)
            .unwrap_or_else(|e| panic!("{e}"));
        assert!(
            3 * kept.len() <= 2 * every.len(),
            "{} of {} modes kept",
            kept.len(),
            every.len()
        );
        let period = |w2: f64| 2.0 * std::f64::consts::PI / w2.sqrt();
        let rule = StepRule {
            sixth_period: period(kept.found.0[5]),
            fundamental_period: period(kept.omega2[0]),
        };
        let speed = 0.38 * bridge.properties.as_ref().map_or(1.0, |p| p.speed_scale);
        let mut settings =
            TransientSettings::strip(&bridge, MassModel::Nsa.terms(), speed, 1.0, true);
        settings.method = Method::Modal;
        let history = |model: ReducedModel| {
            let mut run =
                ReducedTransient::new(Arc::clone(&bridge), settings.clone(), rule, Arc::new(model))
                    .unwrap_or_else(|e| panic!("{e}"));
            while !run.is_finished() {
                run.step().unwrap_or_else(|e| panic!("{e}"));
            }
            run.progress().record.history.clone()
        };
        let (a, b) = (history(kept), history(every));
        assert_eq!(a.len(), b.len());
        let dead: Vec<f64> = a[0].hanger_n.clone();
        let families = |s: &Sample| -> [Vec<f64>; 8] {
            [
                vec![s.girder_u3_050, s.girder_u3_075, s.arch_u3_crown],
                vec![s.girder_a3_050, s.girder_a3_075],
                s.girder_m2.clone(),
                s.girder_n.clone(),
                s.arch_m2.clone(),
                s.arch_n.clone(),
                s.hanger_n.iter().zip(&dead).map(|(n, d)| n - d).collect(),
                s.girder_a3.clone(),
            ]
        };
        let [a, b] = [&a, &b].map(|h| h.iter().map(families).collect::<Vec<_>>());
        let largest = |x: &[f64]| x.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
        for f in 0..8 {
            let peak = a.iter().map(|s| largest(&s[f])).fold(0.0, f64::max);
            assert!(peak > 0.0, "family {f}");
            for (x, y) in a.iter().zip(&b) {
                let (x, y) = (&x[f], &y[f]);
                let worst = x
                    .iter()
                    .zip(y)
                    .map(|(x, y)| (x - y).abs())
                    .fold(0.0, f64::max);
                assert!(
                    worst <= 1e-7 * peak,
                    "family {f} at {}: {worst} of {peak}",
                    x.len()
                );
            }
        }
    }

    /// Asserts that two models hold the same tables, bit for bit, and step the same.
    fn assert_same(bridge: &Arc<PrestressedBridge>, restricted: ReducedModel, fresh: ReducedModel) {
        assert_eq!(restricted.len(), fresh.len());
        for k in 0..3 {
            for i in 0..fresh.sums.matrices[k].len() {
                let [a, b] = [&restricted, &fresh].map(|m| {
                    let s = m.sums.matrix(k, i);
                    (0..s.ncols())
                        .flat_map(|j| bits(column(s, j)))
                        .collect::<Vec<u64>>()
                });
                assert!(a == b, "matrix {k} after {i} elements");
            }
        }
        assert_eq!(bits(&*restricted.flexibility), bits(&*fresh.flexibility));
        let tables = |m: &ReducedModel| {
            format!(
                "{:?} {:?} {:?} {:?} {:?} {:?} {:?}",
                m.omega2,
                m.shapes,
                m.track,
                m.sums.weight,
                m.sums.weight_columns,
                m.scalars,
                m.fields
            )
        };
        assert!(tables(&restricted) == tables(&fresh));
        assert!(passage(bridge, restricted) == passage(bridge, fresh));
    }

    /// A diagonally dominant non-symmetric matrix, its off-diagonal part scaled by `s`.
    fn matrix(r: usize, s: f64) -> DMatrix<f64> {
        DMatrix::from_fn(r, r, |i, j| {
            if i == j {
                40.0 + i as f64
            } else {
                s * ((3 * i + 7 * j) % 11) as f64 / (1.0 + (i as f64 - j as f64).powi(2))
            }
        })
    }

    /// [`matrix`]'s symmetric part: positive definite.
    fn symmetric_matrix(r: usize, s: f64) -> DMatrix<f64> {
        let a = matrix(r, s);
        (&a + a.transpose()) / 2.0
    }

    #[test]
    fn the_effective_solve_updates_a_kept_factorisation_to_the_direct_solution() {
        let r = 72;
        let b: Vec<f64> = (0..r).map(|i| (i as f64 * 0.7).sin()).collect();
        let direct = |a: &DMatrix<f64>| {
            let x = view(a).partial_piv_lu().solve(faer::ColRef::from_slice(&b));
            x.iter().copied().collect::<Vec<f64>>()
        };
        // Two blocks' cubics and their S, of the size of the moving mass's terms.
        let cubic = |k: usize| {
            DMatrix::from_fn(r, 4, |i, j| {
                ((i * (j + 2) + 5 * k) % 13) as f64 / 13.0 - 0.4
            })
        };
        let block = |k: usize| -> Block {
            std::array::from_fn(|i| std::array::from_fn(|j| (1 + i + 2 * j + k) as f64 / 7.0))
        };
        // The standard moving mass's matrix is symmetric positive definite and factorised
        // by Cholesky, the others by L U.
        type Make = fn(usize, f64) -> DMatrix<f64>;
        let cases: [(bool, Make, Factors); 2] = [
            (false, matrix, Factors::Lu),
            (true, symmetric_matrix, Factors::Cholesky),
        ];
        for (is_symmetric, make, factors) in cases {
            let mut effective = Effective::new(r, is_symmetric);
            effective.matrix = make(r, 1.0);
            effective.factorise();
            assert_eq!(effective.factors, factors);
            let mut a = effective.matrix.clone();
            for k in 0..2 {
                effective.extend((k, 2), &cubic(k));
                effective.blocks[k] = block(k);
                let s = DMatrix::from_fn(4, 4, |i, j| block(k)[i][j]);
                a += cubic(k) * s * cubic(k).transpose();
            }
            let mut x = b.clone();
            effective.solve(&mut x);
            let exact = direct(&a);
            let size = exact.iter().fold(0.0_f64, |m, x| m.max(x.abs()));
            for (x, e) in x.iter().zip(&exact) {
                assert!((x - e).abs() <= 1e-13 * size, "{x} against {e}");
            }
        }
    }
}
