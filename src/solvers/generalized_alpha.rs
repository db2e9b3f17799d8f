//! The Chung–Hulbert generalized-α time integrator.
//!
//! Source: J. Chung, G. M. Hulbert, "A time integration algorithm for structural dynamics
//! with improved numerical dissipation: the generalized-α method", J. Appl. Mech. 60 (1993)
//! 371–375 (cited below as "CH93").
//!
//! # Convention
//!
//! The semi-discrete balance `M a + C v + K u = F` is enforced at shifted instants (CH93
//! eq. 4 with the interpolations of eq. 5):
//!
//! ```text
//! M a_{n+1-αm} + C v_{n+1-αf} + K u_{n+1-αf} = F_{n+1-αf},
//! x_{n+1-α} = (1 - α) x_{n+1} + α x_n          (weight α on the OLD state x_n),
//! ```
//!
//! together with Newmark's relations (CH93 eqs. 2–3)
//!
//! ```text
//! u_{n+1} = u_n + Δt v_n + Δt² ((½ - β) a_n + β a_{n+1}),
//! v_{n+1} = v_n + Δt ((1 - γ) a_n + γ a_{n+1}).
//! ```
//!
//! The parameters follow from the user-chosen spectral radius at infinite frequency
//! ρ∞ ∈ [0, 1] (CH93 eqs. 25 and 17–18):
//! αm = (2ρ∞ − 1)/(ρ∞ + 1), αf = ρ∞/(ρ∞ + 1), γ = ½ − αm + αf, β = ¼ (1 − αm + αf)².
//! ρ∞ = 1 gives αm = αf = ½, γ = ½, β = ¼ (the energy-conserving trapezoidal rule for
//! linear problems); ρ∞ = 0 annihilates the highest frequencies in one step.
//!
//! For a non-linear internal force the MDOF solver may either evaluate `f_int(u_{n+1-αf})`
//! or interpolate `(1-αf) f_int(u_{n+1}) + αf f_int(u_n)`; both have the Newton tangent of
//! [`GeneralizedAlpha::effective_coefficients`].

use thiserror::Error;

/// The spectral radius at infinity that corresponds to a reference paper stating only that
/// "alpha was fixed to 0.25".
///
/// Value: ρ∞ = 1/3, from reading "alpha" as αf of the Chung–Hulbert convention used in this
/// module (weight αf on the old state in the force/stiffness/damping terms). Inverting
/// αf = ρ∞/(ρ∞ + 1) (CH93 eq. 25) gives ρ∞ = αf/(1 − αf) = 0.25/0.75 = 1/3, and then
/// αm = (2ρ∞ − 1)/(ρ∞ + 1) = −0.25, γ = 1, β = 0.5625.
///
/// Other readings, written down so that the choice can be revisited:
/// * HHT-α (H. M. Hilber, T. J. R. Hughes, R. L. Taylor, Earthquake Eng. Struct. Dyn. 5
///   (1977) 283–292) is the special case αm = 0 of the balance above, with αf = −α_HHT and
///   α_HHT ∈ [−1/3, 0], i.e. αf ∈ [0, 1/3]. αf = 0.25 *is* inside that range; HHT with
///   αf = 0.25 has γ = ½ + αf = 0.75, β = (1 + αf)²/4 and ρ∞ = (1 − αf)/(1 + αf) = 0.6
///   (CH93 discuss HHT as a member of the family). That is a different integrator (αm = 0)
///   from the Chung–Hulbert optimum, so it is not what [`GeneralizedAlpha::new`] builds.
/// * "alpha" as αm of the Chung–Hulbert family: (2ρ∞ − 1)/(ρ∞ + 1) = 0.25 gives ρ∞ = 5/7.
/// * "alpha" as Newmark's β in Bathe's notation (K.-J. Bathe, Finite Element Procedures,
///   §9.2.4, parameters α = 0.25, δ = 0.5): the trapezoidal rule, ρ∞ = 1.
pub const PAPER_RHO_INF: f64 = 1.0 / 3.0;

/// Errors of the generalized-α integrator.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum GeneralizedAlphaError {
    /// ρ∞ outside [0, 1] (CH93 require 0 ≤ ρ∞ ≤ 1 for unconditional stability).
    #[error("spectral radius at infinity rho_inf = {value} is outside the allowed range [0, 1]")]
    RhoInfOutOfRange {
        /// The rejected value.
        value: f64,
    },
    /// Two slices that must have the same length differ.
    #[error("slice `{name}` has length {found}, expected {expected}")]
    LengthMismatch {
        /// Name of the offending argument.
        name: &'static str,
        /// The length of the reference argument.
        expected: usize,
        /// The length found.
        found: usize,
    },
    /// The time step is not a positive finite number.
    #[error("time step dt = {value} must be positive and finite")]
    InvalidTimeStep {
        /// The rejected value.
        value: f64,
    },
    /// The effective SDOF stiffness c_m m + c_c c + c_k k is zero or not finite.
    #[error("effective stiffness {value} of the linear SDOF step is zero or not finite")]
    SingularTangent {
        /// The effective stiffness found.
        value: f64,
    },
}

/// Parameters of the Chung–Hulbert generalized-α method (CH93 eqs. 17, 18 and 25), in the
/// convention of the module documentation (weights αm, αf on the old state).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GeneralizedAlpha {
    /// Spectral radius of the amplification matrix as ωΔt → ∞.
    pub rho_inf: f64,
    /// Inertia weight on the old state: αm = (2ρ∞ − 1)/(ρ∞ + 1) (CH93 eq. 25).
    pub alpha_m: f64,
    /// Weight on the old state for damping, stiffness and load: αf = ρ∞/(ρ∞ + 1) (CH93 eq. 25).
    pub alpha_f: f64,
    /// Newmark β = ¼ (1 − αm + αf)² (CH93 eq. 18).
    pub beta: f64,
    /// Newmark γ = ½ − αm + αf (CH93 eq. 17, second-order accuracy).
    pub gamma: f64,
}

/// Checks that `found` has the length `expected`.
fn check_len(
    name: &'static str,
    expected: usize,
    found: usize,
) -> Result<(), GeneralizedAlphaError> {
    if expected == found {
        Ok(())
    } else {
        Err(GeneralizedAlphaError::LengthMismatch {
            name,
            expected,
            found,
        })
    }
}

/// Checks that `dt` is positive and finite.
fn check_dt(dt: f64) -> Result<(), GeneralizedAlphaError> {
    if dt.is_finite() && dt > 0.0 {
        Ok(())
    } else {
        Err(GeneralizedAlphaError::InvalidTimeStep { value: dt })
    }
}

impl GeneralizedAlpha {
    /// Builds the integrator from ρ∞ ∈ [0, 1] with the optimal-dissipation parameters of
    /// CH93 eq. 25 (αm, αf) and eqs. 17–18 (γ, β).
    ///
    /// # Errors
    /// [`GeneralizedAlphaError::RhoInfOutOfRange`] when ρ∞ is not in [0, 1] (NaN included).
    pub fn new(rho_inf: f64) -> Result<Self, GeneralizedAlphaError> {
        if !(0.0..=1.0).contains(&rho_inf) {
            return Err(GeneralizedAlphaError::RhoInfOutOfRange { value: rho_inf });
        }
        let alpha_m = (2.0 * rho_inf - 1.0) / (rho_inf + 1.0);
        let alpha_f = rho_inf / (rho_inf + 1.0);
        let gamma = 0.5 - alpha_m + alpha_f;
        let shifted = 1.0 - alpha_m + alpha_f;
        let beta = 0.25 * shifted * shifted;
        Ok(Self {
            rho_inf,
            alpha_m,
            alpha_f,
            beta,
            gamma,
        })
    }

    /// Given the trial displacement `u_next` = u_{n+1}, sets a_{n+1} and v_{n+1} from
    /// Newmark's relations (CH93 eqs. 2–3) solved for the new acceleration:
    /// a_{n+1} = (u_{n+1} − u_n − Δt v_n − Δt²(½ − β) a_n)/(β Δt²),
    /// v_{n+1} = v_n + Δt ((1 − γ) a_n + γ a_{n+1}).
    ///
    /// # Errors
    /// [`GeneralizedAlphaError::InvalidTimeStep`] for a non-positive or non-finite `dt`,
    /// [`GeneralizedAlphaError::LengthMismatch`] when the slices differ in length from `u_n`.
    #[allow(clippy::too_many_arguments)]
    pub fn newmark_update(
        &self,
        dt: f64,
        u_n: &[f64],
        v_n: &[f64],
        a_n: &[f64],
        u_next: &[f64],
        v_next: &mut [f64],
        a_next: &mut [f64],
    ) -> Result<(), GeneralizedAlphaError> {
        check_dt(dt)?;
        let n = u_n.len();
        check_len("v_n", n, v_n.len())?;
        check_len("a_n", n, a_n.len())?;
        check_len("u_next", n, u_next.len())?;
        check_len("v_next", n, v_next.len())?;
        check_len("a_next", n, a_next.len())?;
        let inv_bdt2 = 1.0 / (self.beta * dt * dt);
        for i in 0..n {
            let a = (u_next[i] - u_n[i] - dt * v_n[i] - dt * dt * (0.5 - self.beta) * a_n[i])
                * inv_bdt2;
            a_next[i] = a;
            v_next[i] = v_n[i] + dt * ((1.0 - self.gamma) * a_n[i] + self.gamma * a);
        }
        Ok(())
    }

    /// Constant-acceleration predictor of u_{n+1}: it assumes a_{n+1} = a_n in Newmark's
    /// displacement relation (CH93 eq. 2), so u_{n+1} = u_n + Δt v_n + ½ Δt² a_n.
    ///
    /// # Errors
    /// [`GeneralizedAlphaError::InvalidTimeStep`] for a non-positive or non-finite `dt`,
    /// [`GeneralizedAlphaError::LengthMismatch`] when the slices differ in length from `u_n`.
    pub fn predictor(
        &self,
        dt: f64,
        u_n: &[f64],
        v_n: &[f64],
        a_n: &[f64],
        u_next: &mut [f64],
    ) -> Result<(), GeneralizedAlphaError> {
        check_dt(dt)?;
        let n = u_n.len();
        check_len("v_n", n, v_n.len())?;
        check_len("a_n", n, a_n.len())?;
        check_len("u_next", n, u_next.len())?;
        for i in 0..n {
            u_next[i] = u_n[i] + dt * v_n[i] + 0.5 * dt * dt * a_n[i];
        }
        Ok(())
    }

    /// Interpolation at the shifted instant (CH93 eq. 5):
    /// `out = x_{n+1-w} = (1 − w) x_{n+1} + w x_n`, with `weight` w = αm for accelerations
    /// and w = αf for displacements, velocities and loads.
    ///
    /// # Errors
    /// [`GeneralizedAlphaError::LengthMismatch`] when the slices differ in length from `x_n`.
    pub fn mid(
        &self,
        weight: f64,
        x_n: &[f64],
        x_next: &[f64],
        out: &mut [f64],
    ) -> Result<(), GeneralizedAlphaError> {
        let n = x_n.len();
        check_len("x_next", n, x_next.len())?;
        check_len("out", n, out.len())?;
        for i in 0..n {
            out[i] = (1.0 - weight) * x_next[i] + weight * x_n[i];
        }
        Ok(())
    }

    /// Factors (c_m, c_c, c_k) of the Newton tangent `c_m M + c_c C + c_k K` of the balance
    /// (CH93 eq. 4) with respect to u_{n+1}: from Newmark's relations ∂a_{n+1}/∂u_{n+1} =
    /// 1/(βΔt²) and ∂v_{n+1}/∂u_{n+1} = γ/(βΔt), so c_m = (1 − αm)/(βΔt²),
    /// c_c = (1 − αf)γ/(βΔt), c_k = 1 − αf.
    ///
    /// The caller must pass a positive finite `dt` (the factors are infinite for `dt` = 0).
    pub fn effective_coefficients(&self, dt: f64) -> (f64, f64, f64) {
        let c_m = (1.0 - self.alpha_m) / (self.beta * dt * dt);
        let c_c = (1.0 - self.alpha_f) * self.gamma / (self.beta * dt);
        let c_k = 1.0 - self.alpha_f;
        (c_m, c_c, c_k)
    }

    /// One step of the linear SDOF equation m a + c v + k u = f, built only from
    /// [`Self::predictor`], [`Self::newmark_update`], [`Self::mid`] and
    /// [`Self::effective_coefficients`]: predict, evaluate the residual
    /// r = f_{n+1-αf} − m a_{n+1-αm} − c v_{n+1-αf} − k u_{n+1-αf} (CH93 eq. 4), correct
    /// u_{n+1} by one Newton step r/(c_m m + c_c c + c_k k) — exact because the problem is
    /// linear — and update v_{n+1}, a_{n+1}. `state` and the result are (u, v, a).
    ///
    /// # Errors
    /// [`GeneralizedAlphaError::InvalidTimeStep`] for a bad `dt`,
    /// [`GeneralizedAlphaError::SingularTangent`] when the effective stiffness vanishes.
    #[allow(clippy::too_many_arguments)]
    pub fn step_linear_sdof(
        &self,
        m: f64,
        c: f64,
        k: f64,
        f_n: f64,
        f_next: f64,
        dt: f64,
        state: (f64, f64, f64),
    ) -> Result<(f64, f64, f64), GeneralizedAlphaError> {
        let (u_n, v_n, a_n) = ([state.0], [state.1], [state.2]);
        let (mut u1, mut v1, mut a1) = ([0.0], [0.0], [0.0]);
        self.predictor(dt, &u_n, &v_n, &a_n, &mut u1)?;
        self.newmark_update(dt, &u_n, &v_n, &a_n, &u1, &mut v1, &mut a1)?;
        let (mut am, mut vm, mut um, mut fm) = ([0.0], [0.0], [0.0], [0.0]);
        self.mid(self.alpha_m, &a_n, &a1, &mut am)?;
        self.mid(self.alpha_f, &v_n, &v1, &mut vm)?;
        self.mid(self.alpha_f, &u_n, &u1, &mut um)?;
        self.mid(self.alpha_f, &[f_n], &[f_next], &mut fm)?;
        let residual = fm[0] - (m * am[0] + c * vm[0] + k * um[0]);
        let (c_m, c_c, c_k) = self.effective_coefficients(dt);
        let tangent = c_m * m + c_c * c + c_k * k;
        if !tangent.is_finite() || tangent == 0.0 {
            return Err(GeneralizedAlphaError::SingularTangent { value: tangent });
        }
        u1[0] += residual / tangent;
        self.newmark_update(dt, &u_n, &v_n, &a_n, &u1, &mut v1, &mut a1)?;
        Ok((u1[0], v1[0], a1[0]))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Matrix3;
    use std::f64::consts::PI;

    /// Integrates the undamped unit-mass oscillator (k = ω²) from a consistent initial
    /// state for `steps` steps of size `dt`.
    fn integrate_free(
        ga: &GeneralizedAlpha,
        omega: f64,
        u0: f64,
        dt: f64,
        steps: usize,
    ) -> (f64, f64) {
        let k = omega * omega;
        let mut s = (u0, 0.0, -k * u0);
        for _ in 0..steps {
            s = ga
                .step_linear_sdof(1.0, 0.0, k, 0.0, 0.0, dt, s)
                .expect("valid step");
        }
        (s.0, s.1)
    }

    /// Amplification matrix of the undamped oscillator at Ω = ωΔt (Δt = 1, ω = Ω), in the
    /// scaled state (u, v/ω, a/ω²) so that the matrix is balanced; each column is one step
    /// from a unit initial state (the three components are independent in the algorithm).
    fn amplification(ga: &GeneralizedAlpha, big_omega: f64) -> Matrix3<f64> {
        let w = big_omega;
        let scale = [1.0, w, w * w];
        let mut a = Matrix3::zeros();
        for col in 0..3 {
            let mut x = [0.0; 3];
            x[col] = 1.0;
            let s = (x[0] * scale[0], x[1] * scale[1], x[2] * scale[2]);
            let n = ga
                .step_linear_sdof(1.0, 0.0, w * w, 0.0, 0.0, 1.0, s)
                .expect("valid step");
            a[(0, col)] = n.0 / scale[0];
            a[(1, col)] = n.1 / scale[1];
            a[(2, col)] = n.2 / scale[2];
        }
        a
    }

    /// Relative period error (T̄ − T)/T = Ω/arg(λ) − 1 from the principal eigenvalue of the
    /// amplification matrix (CH93 §3, ω̄Δt = arg λ). The principal roots are the complex
    /// pair; the spurious root is real (it may be negative, with argument π), so the root with
    /// the largest imaginary part is taken.
    fn period_error_from_matrix(ga: &GeneralizedAlpha, big_omega: f64) -> f64 {
        let eig = amplification(ga, big_omega).complex_eigenvalues();
        let principal = eig
            .iter()
            .copied()
            .fold(eig[0], |p, z| if z.im > p.im { z } else { p });
        big_omega / principal.im.atan2(principal.re) - 1.0
    }

    /// Leading term of the period error, derived here (not quoted): substituting
    /// λ = exp(iΩ + c₃Ω³ + …) into det(λI − A(Ω)) = 0 for the algorithm of this module and
    /// matching powers of Ω (done with sympy) gives ω̄Δt = Ω(1 − e Ω²) with
    /// e = (2 + 6αf − 6αm + 3αm² + 6αfαm − 9αf²)/24 = 1/12 + (αf − αm)(2 − αm − 3αf)/8,
    /// which for the CH93 parameters is 1/12 + (3/8)((1 − ρ∞)/(1 + ρ∞))². For αm = αf it is
    /// 1/12, the classical trapezoidal-rule value (Ω̄ = 2 arctan(Ω/2) = Ω(1 − Ω²/12 + …)).
    fn period_error_coefficient(ga: &GeneralizedAlpha) -> f64 {
        1.0 / 12.0 + (ga.alpha_f - ga.alpha_m) * (2.0 - ga.alpha_m - 3.0 * ga.alpha_f) / 8.0
    }

    #[test]
    fn rejects_rho_inf_outside_unit_interval() {
        for bad in [-0.1, 1.5, f64::NAN] {
            let e = GeneralizedAlpha::new(bad).expect_err("must reject");
            assert!(matches!(e, GeneralizedAlphaError::RhoInfOutOfRange { .. }));
            assert!(e.to_string().contains("[0, 1]"));
        }
        let ga = GeneralizedAlpha::new(0.5).expect("valid");
        let mut out = [0.0; 2];
        assert!(matches!(
            ga.mid(0.5, &[1.0], &[1.0, 2.0], &mut out),
            Err(GeneralizedAlphaError::LengthMismatch { .. })
        ));
        assert!(matches!(
            ga.step_linear_sdof(1.0, 0.0, 1.0, 0.0, 0.0, 0.0, (1.0, 0.0, -1.0)),
            Err(GeneralizedAlphaError::InvalidTimeStep { .. })
        ));
    }

    #[test]
    fn parameters_match_chung_hulbert_limits() {
        // CH93 eq. 25: ρ∞ = 1 gives αm = αf = ½ (trapezoidal: γ = ½, β = ¼).
        let ga = GeneralizedAlpha::new(1.0).expect("valid");
        assert!((ga.alpha_m - 0.5).abs() < 1e-15 && (ga.alpha_f - 0.5).abs() < 1e-15);
        assert!((ga.gamma - 0.5).abs() < 1e-15 && (ga.beta - 0.25).abs() < 1e-15);
        // The paper reading: αf = 0.25 ⇒ ρ∞ = 1/3.
        let p = GeneralizedAlpha::new(PAPER_RHO_INF).expect("valid");
        assert!((p.alpha_f - 0.25).abs() < 1e-15);
        assert!((p.alpha_m + 0.25).abs() < 1e-15);
    }

    #[test]
    fn second_order_convergence() {
        // Exact solution u = cos(2πt), v = −2π sin(2πt); error in the energy norm
        // sqrt(Δu² + (Δv/ω)²) at t = 1 (a pure phase error δ gives |δ|, so the order is that
        // of the phase and amplitude errors; the displacement alone at a crest would see δ²).
        let omega = 2.0 * PI;
        for rho in [0.0, 0.5, 1.0] {
            let ga = GeneralizedAlpha::new(rho).expect("valid");
            let errs: Vec<f64> = [100usize, 200, 400]
                .iter()
                .map(|&n| {
                    let (u, v) = integrate_free(&ga, omega, 1.0, 1.0 / n as f64, n);
                    ((u - omega.cos()).powi(2) + ((v + omega * omega.sin()) / omega).powi(2)).sqrt()
                })
                .collect();
            for w in errs.windows(2) {
                let order = (w[0] / w[1]).log2();
                println!("rho_inf {rho}: observed order {order}");
                assert!(
                    (1.9..2.1).contains(&order),
                    "rho_inf {rho}: observed order {order}"
                );
            }
        }
    }

    #[test]
    fn spectral_radius_at_high_frequency_equals_rho_inf() {
        // CH93 eq. 25 is constructed so that all three roots coincide at −ρ∞ as Ω → ∞. A
        // triple root is approached like (Ω⁻²)^(1/3) = Ω^(−2/3) (the characteristic polynomial
        // differs from (λ + ρ∞)³ by O(Ω⁻²)), so at Ω = 1e4 the radius still exceeds ρ∞ by
        // ≈ 1.5e-3–2.2e-3 (checked independently with 30-digit sympy roots of the
        // characteristic polynomial). The limit is therefore checked at Ω = 1e6, and the
        // Ω^(−2/3) approach between 1e4 and 1e6.
        for rho in [0.0, PAPER_RHO_INF, 0.5, 0.8, 1.0] {
            let ga = GeneralizedAlpha::new(rho).expect("valid");
            let radius = |big_omega: f64| {
                let eig = amplification(&ga, big_omega).complex_eigenvalues();
                eig.iter().map(|z| z.norm()).fold(0.0, f64::max)
            };
            let (far, near) = (radius(1e6), radius(1e4));
            println!("rho_inf {rho}: radius {far} at 1e6, {near} at 1e4");
            assert!(
                (far - rho).abs() < 1e-3,
                "rho_inf {rho}: spectral radius {far}"
            );
            if rho < 1.0 {
                let rate = ((near - rho) / (far - rho)).log10() / 2.0;
                assert!(
                    (0.6..0.73).contains(&rate),
                    "rho_inf {rho}: approach rate {rate}"
                );
            }
        }
    }

    #[test]
    fn period_error_matches_leading_term() {
        // (a) Eigenvalue argument of the amplification matrix against the derived leading term
        // e Ω² (see `period_error_coefficient`); the next term is O(Ω⁴), so at Ω = 0.01 the
        // ratio agrees with e to O(Ω²) ≈ 1e-4 relative.
        let mut previous = f64::INFINITY;
        for rho in [0.0, 0.5, 0.8, 1.0] {
            let ga = GeneralizedAlpha::new(rho).expect("valid");
            let e = period_error_coefficient(&ga);
            let big_omega = 0.01;
            let measured = period_error_from_matrix(&ga, big_omega) / (big_omega * big_omega);
            println!("rho_inf {rho}: period error / Omega^2 = {measured}, leading term {e}");
            assert!(
                (measured / e - 1.0).abs() < 1e-3,
                "rho_inf {rho}: {measured} vs {e}"
            );
            // Qualitative CH93 Fig. 3: the period error grows as ρ∞ decreases, and is smallest
            // (the trapezoidal 1/12 Ω²) at ρ∞ = 1.
            let at_tenth = period_error_from_matrix(&ga, 2.0 * PI * 0.1);
            assert!(
                at_tenth > 0.0 && at_tenth < previous,
                "rho_inf {rho}: {at_tenth}"
            );
            previous = at_tenth;
        }
        // (b) Independent of the matrix: the period of a long free vibration measured from the
        // up-crossings of the time-stepped displacement, Ω = 2π/100.
        for rho in [0.0, 0.5, 1.0] {
            let ga = GeneralizedAlpha::new(rho).expect("valid");
            let steps_per_period = 100.0;
            let big_omega = 2.0 * PI / steps_per_period;
            let k = big_omega * big_omega;
            let mut s = (0.0, 1.0, 0.0);
            let mut crossings = Vec::new();
            for n in 0..20_000usize {
                let next = ga
                    .step_linear_sdof(1.0, 0.0, k, 0.0, 0.0, 1.0, s)
                    .expect("valid step");
                if s.0 < 0.0 && next.0 >= 0.0 {
                    crossings.push(n as f64 + s.0 / (s.0 - next.0));
                }
                s = next;
            }
            let (first, last) = (crossings[0], crossings[crossings.len() - 1]);
            let period = (last - first) / (crossings.len() - 1) as f64;
            let measured = period / steps_per_period - 1.0;
            let predicted = period_error_coefficient(&ga) * big_omega * big_omega;
            println!("rho_inf {rho}: crossing period error {measured}, leading term {predicted}");
            assert!(
                (measured / predicted - 1.0).abs() < 0.01,
                "rho_inf {rho}: measured {measured}, leading term {predicted}"
            );
        }
    }

    #[test]
    fn energy_is_conserved_for_rho_inf_one() {
        // ρ∞ = 1 is the trapezoidal rule, which conserves ½(v² + ω²u²) exactly for the
        // linear undamped oscillator (Hughes, The Finite Element Method, §9.3.2).
        let ga = GeneralizedAlpha::new(1.0).expect("valid");
        let omega = 2.0 * PI;
        let k = omega * omega;
        let energy = |s: (f64, f64, f64)| 0.5 * (s.1 * s.1 + k * s.0 * s.0);
        let mut s = (1.0, 0.3, -k);
        let e0 = energy(s);
        for _ in 0..1000 {
            s = ga
                .step_linear_sdof(1.0, 0.0, k, 0.0, 0.0, 0.013, s)
                .expect("valid step");
            assert!((energy(s) / e0 - 1.0).abs() < 1e-10);
        }
    }
}
