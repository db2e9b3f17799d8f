//! The moving loads under generalized-α on the simply supported beam, against closed forms
//! and limits (paper Appendix; spec "Moving system").

// Shared with tests/moving_load_reference.rs, which checks these references themselves;
// this file uses only some of them.
#[allow(dead_code)]
#[path = "support/moving_load_series.rs"]
mod moving_load_series;

use moving_load_series::{moving_force_midspan_daf, moving_strip_midspan_daf};
use std::sync::Arc;
use tiedarch::analyses::passage::{self, PassageResult};
use tiedarch::analyses::sweep::{Case, CaseStatus, Speed, Variant, run_case};
use tiedarch::loads::MovingLoad;
use tiedarch::loads::axle_train::{Axle, AxleTrain};
use tiedarch::loads::moving_strip::{MassModel, MovingStrip};
use tiedarch::numerics::linear::multiply;
use tiedarch::scenario::Method;
use tiedarch::solvers::transient::{
    Integration, Recording, StepOutcome, Transient, TransientSettings,
};

fn beam(sets: &[&str]) -> Variant {
    let sets: Vec<String> = sets.iter().map(|s| s.to_string()).collect();
    Variant::new("beam", &sets).unwrap()
}

fn midspan_daf(v: &Variant, model: MassModel, alpha: f64, lp_ratio: f64) -> f64 {
    let case = Case {
        model,
        speed: Speed::Alpha(alpha),
        lp_ratio: Some(lp_ratio),
        integration: Integration::Reduced,
    };
    run_case(v, &case, &|| false)
        .unwrap()
        .0
        .daf
        .girder_u3_050
        .unwrap()
}

fn run(v: &Variant, load: MovingLoad) -> PassageResult {
    let s = &v.bridge.scenario;
    let settings = TransientSettings {
        load,
        dt: s.run.dt,
        free_vibration_s: s.run.free_vibration_s,
        rho_inf: s.run.rho_inf,
        linearised: true,
        method: s.run.method,
        modal_cutoff_hz: s.run.modal_cutoff_hz,
        record: Recording::All,
    };
    passage::run(Arc::clone(&v.bridge), &v.facts, settings, &|| false).unwrap()
}

#[test]
fn moving_force_matches_frybas_series() {
    // A point force (a strip of L_p = 1e-4 L) crossing the undamped beam: the midspan DAF
    // against Frýba's modal series (Vibration of Solids and Structures under Moving Loads,
    // 1999, ch. 1; 20 terms, converged to 1e-5: see moving_load_reference.rs), within 8e-4
    // for α from 0.1 to 1 (measured ≤ 3.9e-4) and 3e-3 at α = 2 (measured 1.7e-3, the
    // fastest, whose peak comes in the free vibration after the force has left); the maximum
    // is 1.732 near α = 0.62.
    let v = beam(&[]);
    for alpha in [0.1, 0.25, 0.5, 0.62, 1.0, 2.0] {
        let ours = midspan_daf(&v, MassModel::Mfm, alpha, 1e-4);
        let series = moving_force_midspan_daf(alpha, 0.0, 20, 1.0);
        println!(
            "alpha {alpha}: tiedarch {ours:.6}, series {series:.6} ({:+.2e})",
            ours / series - 1.0
        );
        let tolerance = if alpha > 1.0 { 3e-3 } else { 8e-4 };
        assert!(
            (ours / series - 1.0).abs() < tolerance,
            "α = {alpha}: {ours} against {series}"
        );
    }
}

#[test]
fn moving_strip_matches_the_modal_series() {
    // A uniform strip of length L_p: the midspan DAF against the modal series solution
    // (support/moving_load_series.rs: Frýba's series integrated over the strip), within
    // 3e-4 (measured ≤ 1.1e-4).
    let v = beam(&[]);
    for (alpha, lp) in [(0.2, 1.0), (0.5, 1.0), (1.0, 1.0), (0.5, 0.5)] {
        let ours = midspan_daf(&v, MassModel::Mfm, alpha, lp);
        let series = moving_strip_midspan_daf(alpha, 0.0, lp, 20, 1.0);
        println!(
            "alpha {alpha}, Lp/L {lp}: tiedarch {ours:.6}, series {series:.6} ({:+.2e})",
            ours / series - 1.0
        );
        assert!(
            (ours / series - 1.0).abs() < 3e-4,
            "α = {alpha}, Lp/L = {lp}: {ours} against {series}"
        );
    }
}

#[test]
fn consistent_moving_mass_tends_to_the_point_mass_and_the_papers_nsa_does_not() {
    // A mass of 0.1 μL: the classic moving point mass (an axle with −m(g + D²w/Dt²))
    // against strips of shrinking length carrying the same mass: at L_p/L = 0.002 within
    // 1e-4 (measured 3.3e-5).
    let v = beam(&[]);
    let b = &v.bridge.scenario.beam;
    let g = v.bridge.scenario.steel.gravity;
    let mass = 0.1 * b.mass * b.span;
    let speed = 0.5 * 2.0 * v.facts.first_vertical_hz * b.span;
    let terms = MassModel::NsaC.terms();
    let axle = run(
        &v,
        MovingLoad::Axles(AxleTrain {
            axles: vec![Axle {
                position: 0.0,
                load: mass * g,
                mass: Some(mass),
            }],
            speed,
            eccentricity: 0.0,
            gravity: g,
            terms,
        }),
    );
    let point = axle.dafs.unwrap().girder_u3_050.unwrap();
    let strip = |model: MassModel, lp_ratio: f64| {
        let length = lp_ratio * b.span;
        let load = MovingStrip {
            weight: mass * g / length,
            mass: mass / length,
            length,
            speed,
            eccentricity: 0.0,
            terms: model.terms(),
        };
        run(&v, MovingLoad::Strip(load))
            .dafs
            .unwrap()
            .girder_u3_050
            .unwrap()
    };
    let (consistent, paper) = (strip(MassModel::NsaC, 0.002), strip(MassModel::Nsa, 0.002));
    let coarse = strip(MassModel::NsaC, 0.05);
    println!(
        "point mass {point:.6}; NSA-C strip {consistent:.6} ({:+.2e}; Lp/L = 0.05: {coarse:.6}); paper's NSA strip {paper:.6}",
        consistent / point - 1.0
    );
    assert!(
        (consistent / point - 1.0).abs() < 1e-4,
        "NSA-C {consistent} against the point mass {point}"
    );
    assert!(
        (consistent / point - 1.0).abs() <= (coarse / point - 1.0).abs() + 1e-6,
        "tends to it as Lp shrinks"
    );
    // The paper's NSA keeps the ∂λ/∂t point terms, which do not vanish as L_p → 0.
    let excess = paper / point - 1.0;
    println!(
        "the paper's NSA exceeds the point mass by {:.2} %",
        100.0 * excess
    );
    assert!(excess > 0.02, "NSA {paper} against the point mass {point}");
}

#[test]
fn slow_passages_are_quasi_static_for_every_model() {
    // c → 0: the DAF tends to 1 for every model (the dynamic part shrinks with α).
    let v = beam(&["run.dt=0.02", "damping.rayleigh_a=0.5"]);
    for model in MassModel::ALL {
        let slow = midspan_daf(&v, model, 0.01, 1.0);
        let faster = midspan_daf(&v, model, 0.04, 1.0);
        println!("{}: α 0.01 → {slow:.4}, α 0.04 → {faster:.4}", model.name());
        assert!((slow - 1.0).abs() < 0.01, "{}: {slow}", model.name());
        assert!(
            (slow - 1.0).abs() < (faster - 1.0).abs(),
            "{}: closer to 1 when slower",
            model.name()
        );
    }
}

#[test]
fn weightless_mass_gives_the_moving_force() {
    // λ → 0 with the weight kept: SA, NSA and NSA-C give the MFM result.
    let v = beam(&[]);
    let b = &v.bridge.scenario.beam;
    let speed = 0.7 * 2.0 * v.facts.first_vertical_hz * b.span;
    let daf = |model: MassModel, mass_factor: f64| {
        let p = v.bridge.scenario.load.p;
        let load = MovingStrip {
            weight: p,
            mass: mass_factor * p / 9.81,
            length: b.span,
            speed,
            eccentricity: 0.0,
            terms: model.terms(),
        };
        run(&v, MovingLoad::Strip(load))
            .dafs
            .unwrap()
            .girder_u3_050
            .unwrap()
    };
    let mfm = daf(MassModel::Mfm, 1.0);
    for model in [MassModel::Sa, MassModel::Nsa, MassModel::NsaC] {
        let light = daf(model, 1e-6);
        let heavy = daf(model, 1.0);
        assert!(
            (light / mfm - 1.0).abs() < 1e-5,
            "{}: {light} against MFM {mfm}",
            model.name()
        );
        assert!(
            (heavy / mfm - 1.0).abs() > 1e-3,
            "{}: the mass matters at full λ",
            model.name()
        );
    }
}

#[test]
fn energy_is_conserved_in_free_vibration_without_dissipation() {
    // ρ∞ = 1 (the trapezoidal rule) and no damping: after the load has left, the energy
    // ½vᵀMv + ½uᵀKu stays constant within 0.1 %.
    let v = beam(&["run.rho_inf=1", "run.free_vibration_s=3"]);
    let b = &v.bridge.scenario.beam;
    let speed = 0.6 * 2.0 * v.facts.first_vertical_hz * b.span;
    let settings = TransientSettings::strip(&v.bridge, MassModel::Nsa.terms(), speed, 0.5, true);
    let mut t = Transient::new(Arc::clone(&v.bridge), settings, v.facts.rule).unwrap();
    let leaves = 1.5 * b.span / speed;
    let mut energies = Vec::new();
    while let StepOutcome::Advanced { .. } = t.step().unwrap() {
        if t.time() > leaves + 2.0 * t.dt() {
            let (u, vel) = (t.displacement(), t.velocity());
            let mv = multiply(&v.bridge.mass, vel);
            let ku = multiply(v.bridge.tangent(), u);
            let e: f64 = 0.5 * vel.iter().zip(&mv).map(|(a, b)| a * b).sum::<f64>()
                + 0.5 * u.iter().zip(&ku).map(|(a, b)| a * b).sum::<f64>();
            energies.push(e);
        }
    }
    let (lo, hi) = energies
        .iter()
        .fold((f64::INFINITY, 0.0_f64), |(l, h), &e| (l.min(e), h.max(e)));
    println!(
        "{} samples, energy from {lo:.6e} to {hi:.6e} J",
        energies.len()
    );
    assert!(energies.len() > 100 && hi > 0.0);
    assert!((hi - lo) / hi < 1e-3, "energy drifts by {}", (hi - lo) / hi);
}

#[test]
fn long_strip_beyond_the_centripetal_buckling_speed_is_reported() {
    // With the whole span loaded, the centripetal term λc² ∂²w/∂X1² acts as a compressive
    // force λc²: the frozen girder buckles at c_E = sqrt(π²EI / (λL²)) (spec "Stability at
    // high speed"). The reduced model's stability limit is that speed (Rayleigh-Ritz on the
    // beam's sine modes: exact but for the mesh); a strip four spans long keeps the span
    // loaded: below c_E the passage stays bounded, above it no DAF is computed and the row
    // says why; run all the same, the growth is detected and reported, not drawn.
    let v = beam(&["load.lp_ratio=4"]);
    let b = &v.bridge.scenario.beam;
    let lambda = v.bridge.scenario.load.p / v.bridge.scenario.steel.gravity;
    let c_e = std::f64::consts::PI * (b.ei / (lambda * b.span * b.span)).sqrt();
    let limit = v.facts.stability_limit(&v.bridge, lambda).unwrap().unwrap();
    println!("c_E = {c_e:.3} m/s, the reduced model's limit {limit:.3} m/s");
    assert!((limit / c_e - 1.0).abs() < 5e-3, "{limit} against {c_e}");
    let case = |factor: f64, integration| Case {
        model: MassModel::NsaC,
        speed: Speed::MetresPerSecond(factor * c_e),
        lp_ratio: None,
        integration,
    };
    let passage = |factor: f64| {
        run_case(&v, &case(factor, Integration::Reduced), &|| false)
            .unwrap()
            .0
    };
    let below = passage(0.7);
    assert_eq!(below.status, CaseStatus::Ok, "{:?}", below.message);
    assert_eq!(below.stability_limit_mps, Some(limit));
    let above = passage(1.3);
    assert_eq!(above.status, CaseStatus::Unstable);
    let message = above.message.unwrap();
    assert!(message.contains("stability limit"), "{message}");
    assert!(above.daf.girder_u3_050.is_none() && above.steps == 0);
    for method in [Method::Direct, Method::Modal] {
        let settings = TransientSettings {
            method,
            ..TransientSettings::strip(&v.bridge, MassModel::NsaC.terms(), 1.3 * c_e, 4.0, true)
        };
        let run = passage::run(Arc::clone(&v.bridge), &v.facts, settings, &|| false).unwrap();
        let message = run.diverged.expect("NSA-C past c_E diverges").to_string();
        println!("{}: at 1.3 c_E: {message}", method.name());
        assert!(message.contains("centripetal"), "{message}");
    }
}

#[test]
fn inertial_force_parts_follow_the_deflected_shape() {
    // The whole span under a uniform load: the linear static deflection w(x) =
    // p x (L³ − 2L x² + x³) / 24EI, taken as displacement, velocity and acceleration at once.
    // Then the standard part is −λ w, the Coriolis part −2λc w' and the centripetal part
    // −λc² w'': their ratios to the standard part at midspan are free of EI.
    let v = beam(&[]);
    let span = v.bridge.model.span;
    let speed = 40.0;
    let strip = MovingStrip {
        weight: 1e4,
        mass: 1e3,
        length: 3.0 * span,
        speed,
        eccentricity: 0.0,
        terms: MassModel::NsaC.terms(),
    };
    let load = MovingLoad::Strip(strip);
    let t = 2.0 * span / speed;
    let mut q = tiedarch::solvers::transient::weight_vector(&v.bridge.model, &load, t);
    v.bridge.dead.solution.factorization.solve_in_place(&mut q);
    let forces = strip.inertial_forces(&v.bridge.model, [&q, &q, &q], t, 41);
    assert_eq!(forces.len(), 41);
    let mid = forces[20];
    assert!((mid.x1 - span / 2.0).abs() < 1e-9);
    let l = span;
    let w = |x: f64| x * (l.powi(3) - 2.0 * l * x * x + x.powi(3));
    let w_x = |x: f64| l.powi(3) - 6.0 * l * x * x + 4.0 * x.powi(3);
    let w_xx = |x: f64| -12.0 * x * (l - x);
    let c = speed;
    let mut worst = 0.0f64;
    for f in &forces {
        let x = f.x1;
        let expected = [
            w(x) / w(l / 2.0),
            2.0 * c * w_x(x) / w(l / 2.0),
            c * c * w_xx(x) / w(l / 2.0),
        ];
        let got = [f.standard, f.coriolis, f.centripetal].map(|g| g / mid.standard);
        for (g, e) in got.iter().zip(expected) {
            let scale = expected.iter().fold(1.0f64, |m, v| m.max(v.abs()));
            worst = worst.max((g - e).abs() / scale);
        }
    }
    assert!(worst < 2e-3, "largest relative error {worst:e}");
    // Switched off, a part is zero.
    let sa = MovingStrip {
        terms: MassModel::Sa.terms(),
        ..strip
    };
    let parts = sa.inertial_forces(&v.bridge.model, [&q, &q, &q], t, 5);
    assert!(
        parts
            .iter()
            .all(|f| f.coriolis == 0.0 && f.centripetal == 0.0 && f.standard != 0.0)
    );
}
