//! Checks of the closed-form moving-load references in `support/moving_load_series.rs`.

#[path = "support/moving_load_series.rs"]
mod moving_load_series;

use moving_load_series::{
    HarmonicLoad, moving_force_midspan_daf, moving_strip_midspan_daf, sdof_response,
};

/// Classical RK4 for q̈ + 2ζωq̇ + ω²q = p₀ + p_c cos Ωτ + p_s sin Ωτ (independent of the
/// closed form under test).
fn rk4(
    omega: f64,
    zeta: f64,
    l: HarmonicLoad,
    q0: f64,
    v0: f64,
    tau: f64,
    steps: usize,
) -> (f64, f64) {
    let h = tau / steps as f64;
    let rhs = |t: f64, q: f64, v: f64| {
        let f = l.p0 + l.pc * (l.big_omega * t).cos() + l.ps * (l.big_omega * t).sin();
        (v, f - 2.0 * zeta * omega * v - omega * omega * q)
    };
    let (mut q, mut v) = (q0, v0);
    for i in 0..steps {
        let t = i as f64 * h;
        let k1 = rhs(t, q, v);
        let k2 = rhs(t + 0.5 * h, q + 0.5 * h * k1.0, v + 0.5 * h * k1.1);
        let k3 = rhs(t + 0.5 * h, q + 0.5 * h * k2.0, v + 0.5 * h * k2.1);
        let k4 = rhs(t + h, q + h * k3.0, v + h * k3.1);
        q += h / 6.0 * (k1.0 + 2.0 * k2.0 + 2.0 * k3.0 + k4.0);
        v += h / 6.0 * (k1.1 + 2.0 * k2.1 + 2.0 * k3.1 + k4.1);
    }
    (q, v)
}

#[test]
fn sdof_closed_form_matches_rk4_and_the_resonant_solution() {
    let load = HarmonicLoad {
        p0: 0.4,
        pc: 0.7,
        ps: -0.2,
        big_omega: 2.1,
    };
    for zeta in [0.0, 0.05, 0.3] {
        let exact = sdof_response(3.0, zeta, load, 0.1, -0.3, 5.0);
        let numeric = rk4(3.0, zeta, load, 0.1, -0.3, 5.0, 20_000);
        assert!(
            (exact.0 - numeric.0).abs() < 1e-10,
            "zeta {zeta}: {exact:?} vs {numeric:?}"
        );
        assert!(
            (exact.1 - numeric.1).abs() < 1e-10,
            "zeta {zeta}: {exact:?} vs {numeric:?}"
        );
    }
    // Undamped resonance from rest, sine load F: q = F/(2ω²)(sin ωτ − ωτ cos ωτ),
    // q̇ = (F/2) τ sin ωτ (Frýba, 1999, §1.1, the resonant case α = 1).
    let (w, f, tau): (f64, f64, f64) = (4.0, 1.5, 7.3);
    let closed = (
        f / (2.0 * w * w) * ((w * tau).sin() - w * tau * (w * tau).cos()),
        0.5 * f * tau * (w * tau).sin(),
    );
    for detuning in [0.0, 1e-9] {
        let l = HarmonicLoad {
            p0: 0.0,
            pc: 0.0,
            ps: f,
            big_omega: w * (1.0 + detuning),
        };
        let got = sdof_response(w, 0.0, l, 0.0, 0.0, tau);
        assert!(
            (got.0 - closed.0).abs() < 1e-7 * closed.0.abs(),
            "{got:?} vs {closed:?}"
        );
        assert!(
            (got.1 - closed.1).abs() < 1e-7 * closed.1.abs(),
            "{got:?} vs {closed:?}"
        );
    }
    // A heavily damped high mode over a long phase stays finite (no overflow).
    let high = sdof_response(40.0f64.powi(2) * 9.87, 0.05, load, 0.0, 0.0, 5.0);
    assert!(high.0.is_finite() && high.1.is_finite());
}

#[test]
fn static_limit_gives_unit_amplification() {
    // α → 0: quasi-static crossing, the maximum is the static midspan deflection (Frýba §1.1).
    for zeta in [0.0, 0.02] {
        let force = moving_force_midspan_daf(1e-3, zeta, 20, 1.0);
        println!("alpha 1e-3, zeta {zeta}: force DAF {force}");
        assert!((force - 1.0).abs() < 5e-3, "force, zeta {zeta}: {force}");
        for lp in [0.3, 1.0, 2.0] {
            let strip = moving_strip_midspan_daf(1e-3, zeta, lp, 20, 1.0);
            println!("alpha 1e-3, zeta {zeta}: strip {lp} DAF {strip}");
            assert!(
                (strip - 1.0).abs() < 5e-3,
                "strip {lp}, zeta {zeta}: {strip}"
            );
        }
    }
}

#[test]
fn undamped_moving_force_maximum_amplification() {
    // Frýba (1999) §1.1 quotes the undamped maximum dynamic coefficient δ ≈ 1.743 at
    // α ≈ 0.62, computed from the first term of the series and referred to the exact static
    // deflection PL³/(48EI). The one-mode series must reproduce it; the converged series
    // (higher modes included) stays ≈ 1.74 near the same speed.
    let scan = |n_modes: usize| {
        let (mut best_alpha, mut best) = (0.0, 0.0);
        for i in 0..=150 {
            let alpha = 0.45 + 0.002 * i as f64;
            let daf = moving_force_midspan_daf(alpha, 0.0, n_modes, 2.0);
            if daf > best {
                (best_alpha, best) = (alpha, daf);
            }
        }
        (best_alpha, best)
    };
    let (alpha1, daf1) = scan(1);
    let (alpha20, daf20) = scan(20);
    println!(
        "one mode: max DAF {daf1:.5} at alpha {alpha1:.3}; 20 modes: {daf20:.5} at {alpha20:.3}"
    );
    assert!((0.6..0.64).contains(&alpha1), "one mode: alpha {alpha1}");
    assert!((daf1 - 1.743).abs() < 1e-3, "one mode: max DAF {daf1}");
    assert!((0.5..0.7).contains(&alpha20), "20 modes: alpha {alpha20}");
    assert!((daf20 - 1.74).abs() < 0.01, "20 modes: max DAF {daf20}");
}

#[test]
fn series_converges_with_the_number_of_modes() {
    for alpha in [0.1, 0.3, 0.6, 1.0] {
        for zeta in [0.0, 0.02] {
            let (f20, f40) = (
                moving_force_midspan_daf(alpha, zeta, 20, 2.0),
                moving_force_midspan_daf(alpha, zeta, 40, 2.0),
            );
            assert!(
                (f20 / f40 - 1.0).abs() < 1e-3,
                "force alpha {alpha} zeta {zeta}: {f20} vs {f40}"
            );
            let (s20, s40) = (
                moving_strip_midspan_daf(alpha, zeta, 0.5, 20, 2.0),
                moving_strip_midspan_daf(alpha, zeta, 0.5, 40, 2.0),
            );
            println!("alpha {alpha} zeta {zeta}: force {f20} / {f40}, strip {s20} / {s40}");
            assert!(
                (s20 / s40 - 1.0).abs() < 1e-3,
                "strip alpha {alpha} zeta {zeta}: {s20} vs {s40}"
            );
        }
    }
}

#[test]
fn short_strip_tends_to_the_moving_force() {
    // A strip of length ℓ → 0 and weight qℓ = P is the moving force; the modal loads differ by
    // the factor sinc(jπℓ/(2L)) = 1 − O(ℓ²), so at ℓ = 1e-3 L the DAFs agree to ~1e-5.
    for (alpha, zeta) in [(0.2, 0.0), (0.6, 0.0), (0.6, 0.03), (1.2, 0.01)] {
        let force = moving_force_midspan_daf(alpha, zeta, 20, 2.0);
        let strip = moving_strip_midspan_daf(alpha, zeta, 1e-3, 20, 2.0);
        assert!(
            (strip / force - 1.0).abs() < 1e-4,
            "alpha {alpha} zeta {zeta}: {strip} vs {force}"
        );
    }
}
