//! Closed-form modal-series references for a simply supported Euler–Bernoulli beam under a
//! moving constant force and a moving uniform strip.
//!
//! Source: L. Frýba, "Vibration of Solids and Structures under Moving Loads", 3rd ed.,
//! Thomas Telford, 1999, ch. 1 (cited as "Frýba §1"). With the modes sin(jπx/L), the
//! natural circular frequencies ω_j = (jπ/L)² √(EI/μ) and the modal mass μL/2, each modal
//! coordinate obeys (Frýba §1.1)
//!
//! ```text
//! q̈_j + 2ζω_j q̇_j + ω_j² q_j = (2/(μL)) ∫₀ᴸ p(x, t) sin(jπx/L) dx,   w(x, t) = Σ_j q_j(t) sin(jπx/L).
//! ```
//!
//! Every load used here makes the right-hand side, phase by phase, of the form
//! p₀ + p_c cos Ωτ + p_s sin Ωτ in the phase's local time τ, and each modal equation is then
//! solved EXACTLY in closed form by [`sdof_response`] (Duhamel's integral evaluated
//! analytically, written so that it stays exact and well-conditioned at the undamped
//! resonance Ω = ω_j). Nothing is time-stepped.
//!
//! The dynamic amplification factors are independent of P (or q), EI, μ and L once expressed
//! in Frýba's speed parameter α = c/(2 f₁ L) = Ω₁/ω₁ (Frýba §1.1), so the
//! computation uses L = EI = μ = 1 and a unit load, hence ω_j = (jπ)², f₁ = π/2 and
//! c = 2 f₁ L α = πα.
//!
//! Maximum search: each phase [t₀, t₁] is sampled at max(4000, ⌈64 (t₁ − t₀)/T₁⌉) + 1
//! equally spaced instants (so the fundamental period T₁ is resolved by at least 64
//! samples), and the largest |w(L/2, t)| of the grid is refined by golden-section search
//! (60 iterations) on the two grid intervals around it.

use nalgebra::Complex;
use std::f64::consts::PI;

/// A modal load p₀ + p_c cos(Ωτ) + p_s sin(Ωτ) in a phase's local time τ.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HarmonicLoad {
    /// Constant part p₀.
    pub p0: f64,
    /// Cosine amplitude p_c.
    pub pc: f64,
    /// Sine amplitude p_s.
    pub ps: f64,
    /// Circular forcing frequency Ω (rad per unit time).
    pub big_omega: f64,
}

/// (e^z − 1)/z for complex z, with e^z − 1 = (expm1(x) cos y − 2 sin²(y/2)) + i eˣ sin y
/// (z = x + iy) so that no cancellation occurs for small |z|; φ₁(0) = 1.
fn phi1(z: Complex<f64>) -> Complex<f64> {
    if z.norm() == 0.0 {
        return Complex::new(1.0, 0.0);
    }
    let (x, y) = (z.re, z.im);
    let half = (0.5 * y).sin();
    let em1 = Complex::new(x.exp_m1() * y.cos() - 2.0 * half * half, x.exp() * y.sin());
    em1 / z
}

/// ∫₀^τ e^{λ(τ−s)} e^{μs} ds = (e^{μτ} − e^{λτ})/(μ − λ) = τ e^{λτ} φ₁((μ − λ)τ): the
/// second form is used when |(μ − λ)τ| < 1 (no cancellation near resonance), the first
/// otherwise (no overflow of e^{(μ−λ)τ} for heavily damped high modes).
fn exp_integral(lambda: Complex<f64>, mu: Complex<f64>, tau: f64) -> Complex<f64> {
    let z = (mu - lambda) * tau;
    if z.norm() < 1.0 {
        (lambda * tau).exp() * phi1(z) * tau
    } else {
        ((mu * tau).exp() - (lambda * tau).exp()) / (mu - lambda)
    }
}

/// Exact displacement and velocity at local time τ of q̈ + 2ζωq̇ + ω²q = p₀ + p_c cos Ωτ +
/// p_s sin Ωτ with q(0) = q0, q̇(0) = v0, for 0 ≤ ζ < 1.
///
/// With the roots λ± = −ζω ± iω√(1−ζ²) and the impulse response
/// h(s) = (e^{λ₊s} − e^{λ₋s})/(λ₊ − λ₋) (A. K. Chopra, "Dynamics of Structures", §4.2,
/// Duhamel's integral), the forced part is q = Re(P I(τ)) with P = p_c − i p_s for the
/// harmonic part (P = p₀ with Ω = 0 for the constant part) and
/// I(τ) = ∫₀^τ h(τ−s) e^{iΩs} ds = (E(λ₊) − E(λ₋))/(λ₊ − λ₋), E from [`exp_integral`];
/// the free part is q = Re(((v₀ − λ₋q₀)e^{λ₊τ} − (v₀ − λ₊q₀)e^{λ₋τ})/(λ₊ − λ₋)).
/// At ζ = 0, Ω = ω this reduces to Frýba's resonant solution (p_s/(2ω²))(sin ωτ − ωτ cos ωτ)
/// for a sine load from rest (Frýba §1.1, case α = 1).
pub fn sdof_response(
    omega: f64,
    zeta: f64,
    load: HarmonicLoad,
    q0: f64,
    v0: f64,
    tau: f64,
) -> (f64, f64) {
    assert!(
        omega > 0.0 && omega.is_finite(),
        "omega = {omega} must be positive"
    );
    assert!(
        (0.0..1.0).contains(&zeta),
        "zeta = {zeta} must be in [0, 1)"
    );
    let wd = omega * (1.0 - zeta * zeta).sqrt();
    let lp = Complex::new(-zeta * omega, wd);
    let lm = lp.conj();
    let diff = lp - lm;
    let forced = |amplitude: Complex<f64>, mu: Complex<f64>| {
        let ep = exp_integral(lp, mu, tau);
        let em = exp_integral(lm, mu, tau);
        let q = amplitude * (ep - em) / diff;
        let v = amplitude * (lp * ep - lm * em) / diff;
        (q.re, v.re)
    };
    let (qc, vc) = forced(Complex::new(load.p0, 0.0), Complex::new(0.0, 0.0));
    let (qh, vh) = forced(
        Complex::new(load.pc, -load.ps),
        Complex::new(0.0, load.big_omega),
    );
    let ap = (Complex::new(v0, 0.0) - lm * q0) * (lp * tau).exp();
    let am = (Complex::new(v0, 0.0) - lp * q0) * (lm * tau).exp();
    let q_free = (ap - am) / diff;
    let v_free = (lp * ap - lm * am) / diff;
    (qc + qh + q_free.re, vc + vh + v_free.re)
}

/// One loading phase: start time, end time and each mode's load and initial state.
struct Phase {
    t0: f64,
    t1: f64,
    loads: Vec<HarmonicLoad>,
    start: Vec<(f64, f64)>,
}

/// The modal series of the unit beam (L = EI = μ = 1): ω_j = (jπ)², midspan mode values
/// sin(jπ/2), and the phases of one load passage (Frýba §1.1).
struct ModalSeries {
    omegas: Vec<f64>,
    zeta: f64,
    phases: Vec<Phase>,
}

impl ModalSeries {
    /// Chains the phases: the initial modal state of each phase is the exact state at the
    /// end of the previous one (zero for the first).
    fn new(
        zeta: f64,
        n_modes: usize,
        spans: &[(f64, f64)],
        loads: &dyn Fn(usize, f64) -> HarmonicLoad,
    ) -> Self {
        let omegas: Vec<f64> = (1..=n_modes).map(|j| (j as f64 * PI).powi(2)).collect();
        let mut phases: Vec<Phase> = Vec::with_capacity(spans.len());
        let mut state = vec![(0.0, 0.0); n_modes];
        for &(t0, t1) in spans {
            let phase_loads: Vec<HarmonicLoad> = (1..=n_modes).map(|j| loads(j, t0)).collect();
            let end: Vec<(f64, f64)> = omegas
                .iter()
                .zip(&phase_loads)
                .zip(&state)
                .map(|((&w, &l), &(q, v))| sdof_response(w, zeta, l, q, v, t1 - t0))
                .collect();
            phases.push(Phase {
                t0,
                t1,
                loads: phase_loads,
                start: std::mem::replace(&mut state, end),
            });
        }
        Self {
            omegas,
            zeta,
            phases,
        }
    }

    /// w(L/2, t) = Σ_j q_j(t) sin(jπ/2) inside phase `p`.
    fn midspan(&self, p: &Phase, t: f64) -> f64 {
        (0..self.omegas.len())
            .filter(|j| j % 2 == 0)
            .map(|j| {
                let sign = if j % 4 == 0 { 1.0 } else { -1.0 };
                let (q, _) = sdof_response(
                    self.omegas[j],
                    self.zeta,
                    p.loads[j],
                    p.start[j].0,
                    p.start[j].1,
                    t - p.t0,
                );
                sign * q
            })
            .sum()
    }

    /// Largest |w(L/2, t)| over all phases (grid + golden section, module documentation).
    fn max_abs_midspan(&self) -> f64 {
        let period1 = 2.0 * PI / self.omegas[0];
        self.phases
            .iter()
            .map(|p| {
                let f = |t: f64| self.midspan(p, t).abs();
                max_on_interval(&f, p.t0, p.t1, period1)
            })
            .fold(0.0, f64::max)
    }
}

/// Grid maximum of `f` on [a, b] with max(4000, ⌈64 (b − a)/period⌉) intervals, refined by
/// golden-section search on the two intervals around the grid maximum.
fn max_on_interval(f: &dyn Fn(f64) -> f64, a: f64, b: f64, period: f64) -> f64 {
    if b <= a {
        return f(a);
    }
    let n = ((64.0 * (b - a) / period).ceil() as usize).max(4000);
    let h = (b - a) / n as f64;
    let (mut best_i, mut best) = (0, f(a));
    for i in 1..=n {
        let y = f(a + i as f64 * h);
        if y > best {
            (best_i, best) = (i, y);
        }
    }
    let (mut lo, mut hi) = (
        a + (best_i.max(1) - 1) as f64 * h,
        a + (best_i + 1).min(n) as f64 * h,
    );
    let g = 0.5 * (5f64.sqrt() - 1.0);
    let (mut x1, mut x2) = (hi - g * (hi - lo), lo + g * (hi - lo));
    let (mut f1, mut f2) = (f(x1), f(x2));
    for _ in 0..60 {
        if f1 > f2 {
            hi = x2;
            (x2, f2) = (x1, f1);
            x1 = hi - g * (hi - lo);
            f1 = f(x1);
        } else {
            lo = x1;
            (x1, f1) = (x2, f2);
            x2 = lo + g * (hi - lo);
            f2 = f(x2);
        }
    }
    best.max(f1).max(f2)
}

/// Checks the common arguments of the DAF functions.
fn check_arguments(alpha: f64, zeta: f64, n_modes: usize, free_periods: f64) {
    assert!(
        alpha > 0.0 && alpha.is_finite(),
        "alpha = {alpha} must be positive and finite"
    );
    assert!(
        (0.0..1.0).contains(&zeta),
        "zeta = {zeta} must be in [0, 1)"
    );
    assert!(n_modes >= 1, "n_modes must be at least 1");
    assert!(
        free_periods >= 0.0 && free_periods.is_finite(),
        "free_periods = {free_periods} must be >= 0"
    );
}

/// Dynamic amplification of the midspan deflection of a simply supported beam crossed by a
/// constant force P at speed c (Frýba §1.1): max over the forced phase
/// 0 ≤ t ≤ L/c and `free_periods` fundamental periods of free vibration afterwards of
/// |w(L/2, t)|, divided by the static midspan deflection P L³/(48 EI).
///
/// Modal equation during the crossing (Frýba §1.1, with modal damping ζ):
/// q̈_j + 2ζω_j q̇_j + ω_j² q_j = (2P/(μL)) sin(jπct/L), solved exactly from rest by
/// [`sdof_response`] (undamped resonance jπc/L = ω_j included), then free vibration from
/// the exact state at t = L/c. α = c/(2 f₁ L), `n_modes` modes j = 1 … n_modes (even modes
/// do not move the midspan).
pub fn moving_force_midspan_daf(alpha: f64, zeta: f64, n_modes: usize, free_periods: f64) -> f64 {
    check_arguments(alpha, zeta, n_modes, free_periods);
    let c = PI * alpha;
    let crossing = 1.0 / c;
    let period1 = 2.0 / PI;
    let spans = [
        (0.0, crossing),
        (crossing, crossing + free_periods * period1),
    ];
    let load = |j: usize, t0: f64| {
        let big_omega = j as f64 * PI * c;
        if t0 < crossing {
            HarmonicLoad {
                p0: 0.0,
                pc: 0.0,
                ps: 2.0,
                big_omega,
            }
        } else {
            HarmonicLoad {
                p0: 0.0,
                pc: 0.0,
                ps: 0.0,
                big_omega,
            }
        }
    };
    ModalSeries::new(zeta, n_modes, &spans, &load).max_abs_midspan() * 48.0
}

/// An end of the loaded part of the beam: fixed at x, or moving as x = c t − offset.
#[derive(Clone, Copy)]
enum End {
    Fixed(f64),
    Moving(f64),
}

/// Modal load of mode j for the loaded part [a, b] in local time τ from t0:
/// (2q/(μL)) ∫_a^b sin(kx) dx = (2q/(μL k)) (cos ka − cos kb), k = jπ/L, where a moving end
/// contributes cos(k(c(t0 + τ) − offset)) = cos θ cos(kcτ) − sin θ sin(kcτ).
fn strip_load(j: usize, c: f64, t0: f64, a: End, b: End) -> HarmonicLoad {
    let k = j as f64 * PI;
    let g = 2.0 / k;
    let mut load = HarmonicLoad {
        p0: 0.0,
        pc: 0.0,
        ps: 0.0,
        big_omega: k * c,
    };
    for (end, sign) in [(a, 1.0), (b, -1.0)] {
        match end {
            End::Fixed(x) => load.p0 += sign * g * (k * x).cos(),
            End::Moving(offset) => {
                let theta = k * (c * t0 - offset);
                load.pc += sign * g * theta.cos();
                load.ps -= sign * g * theta.sin();
            }
        }
    }
    load
}

/// Largest static midspan deflection of the unit beam under a uniform unit load of length
/// ℓ_p (any position): the midspan influence line x(3L² − 4x²)/(48EI) (x ≤ L/2, symmetric)
/// is positive, symmetric and unimodal, so the worst loaded part is the centred interval of
/// length ℓ = min(ℓ_p, L), giving (2q/(48EI)) [3L²x²/2 − x⁴] from x = (L − ℓ)/2 to L/2
/// (= 5qL⁴/(384EI) for ℓ = L). The influence line is the classical midspan deflection
/// P a(3L² − 4a²)/(48EI) of a point load at a ≤ L/2 (W. C. Young, R. G. Budynas, "Roark's
/// Formulas for Stress and Strain", simply supported beam, intermediate concentrated load).
fn strip_static_max(lp_ratio: f64) -> f64 {
    let ell = lp_ratio.min(1.0);
    let antiderivative = |x: f64| 1.5 * x * x - x.powi(4);
    2.0 / 48.0 * (antiderivative(0.5) - antiderivative(0.5 * (1.0 - ell)))
}

/// Dynamic amplification of the midspan deflection under a uniform strip of length
/// L_p = `lp_ratio`·L and q per metre entering at x = 0 at t = 0 with speed c (front at ct,
/// loaded part [max(0, ct − L_p), min(ct, L)]).
///
/// Phases (each solved exactly by [`sdof_response`], modal load from [`strip_load`], Frýba
/// §1 modal equations): entry [0, min(L_p, L)/c]; then either fully inside (L_p < L, both
/// ends moving) or beam fully covered (L_p > L, constant load) up to max(L_p, L)/c; exit up
/// to (L + L_p)/c; then `free_periods` fundamental periods of free vibration. The result is
/// max |w(L/2, t)| over all phases divided by the largest static midspan deflection over all
/// strip positions ([`strip_static_max`], closed form).
pub fn moving_strip_midspan_daf(
    alpha: f64,
    zeta: f64,
    lp_ratio: f64,
    n_modes: usize,
    free_periods: f64,
) -> f64 {
    check_arguments(alpha, zeta, n_modes, free_periods);
    assert!(
        lp_ratio > 0.0 && lp_ratio.is_finite(),
        "lp_ratio = {lp_ratio} must be positive"
    );
    let c = PI * alpha;
    let (t_a, t_b, t_c) = (
        lp_ratio.min(1.0) / c,
        lp_ratio.max(1.0) / c,
        (1.0 + lp_ratio) / c,
    );
    let t_end = t_c + free_periods * 2.0 / PI;
    let spans = [(0.0, t_a), (t_a, t_b), (t_b, t_c), (t_c, t_end)];
    let load = |j: usize, t0: f64| {
        let (a, b) = if t0 < t_a {
            (End::Fixed(0.0), End::Moving(0.0))
        } else if t0 < t_b {
            if lp_ratio < 1.0 {
                (End::Moving(lp_ratio), End::Moving(0.0))
            } else {
                (End::Fixed(0.0), End::Fixed(1.0))
            }
        } else if t0 < t_c {
            (End::Moving(lp_ratio), End::Fixed(1.0))
        } else {
            (End::Fixed(1.0), End::Fixed(1.0))
        };
        strip_load(j, c, t0, a, b)
    };
    ModalSeries::new(zeta, n_modes, &spans, &load).max_abs_midspan() / strip_static_max(lp_ratio)
}
