//! Modal superposition (`run.method = "modal"`) against the direct linearised solver and
//! Frýba's moving-force series on the simply supported beam.

#[allow(dead_code)]
#[path = "support/moving_load_series.rs"]
mod moving_load_series;

use moving_load_series::moving_force_midspan_daf;
use std::sync::Arc;
use tiedarch::analyses::dynamic_amplification::Dafs;
use tiedarch::analyses::passage;
use tiedarch::analyses::sweep::{Case, CaseStatus, Speed, Variant, run_case};
use tiedarch::bridge::responses::Sample;
use tiedarch::error::{Error, InputError, SolverError};
use tiedarch::loads::moving_strip::MassModel;
use tiedarch::model::symmetry::Mirror;
use tiedarch::numerics::eigen;
use tiedarch::scenario::Method;
use tiedarch::solvers::reduced::{RECOVERY_BLOCK, ReducedModel, ReducedTransient};
use tiedarch::solvers::transient::{Integration, Recording, StepOutcome, TransientSettings};

fn beam(sets: &[&str]) -> Variant {
    let sets: Vec<String> = sets.iter().map(|s| s.to_string()).collect();
    Variant::new("beam", &sets).unwrap()
}

fn dafs(v: &Variant, model: MassModel, alpha: f64, lp_ratio: f64, method: Method) -> Dafs {
    let case = Case {
        model,
        speed: Speed::Alpha(alpha),
        lp_ratio: Some(lp_ratio),
        integration: match method {
            Method::Modal => Integration::Reduced,
            Method::Direct => Integration::Linearised,
        },
    };
    let (row, _) = run_case(v, &case, &|| false).unwrap();
    assert_eq!(row.status, CaseStatus::Ok, "{:?}", row.message);
    assert_eq!(row.method, method.name());
    row.daf
}

fn main_dafs(d: &Dafs) -> [f64; 4] {
    [
        d.girder_u3_050,
        d.girder_u3_075,
        d.girder_m2_max,
        d.girder_n_max,
    ]
    .map(|x| x.unwrap())
}

/// The largest relative difference of the main DAFs (the axial force only where the
/// direct one is defined: the beam's girder carries none under vertical load).
fn largest_difference(a: &Dafs, b: &Dafs) -> f64 {
    main_dafs(a)
        .iter()
        .zip(main_dafs(b))
        .take(3)
        .map(|(x, y)| (y / x - 1.0).abs())
        .fold(0.0, f64::max)
}

#[test]
fn modal_moving_force_matches_frybas_series_and_the_direct_solver() {
    // A point force crossing the undamped beam: the modal midspan DAF against Frýba's
    // series within 8e-4 (measured ≤ 3.9e-4, as the direct solver's own test) and against
    // the direct solver within 3e-4 (measured ≤ 1.2e-4, the cut-off's error).
    let v = beam(&[]);
    for alpha in [0.1, 0.5, 0.62, 1.0] {
        let modal = dafs(&v, MassModel::Mfm, alpha, 1e-4, Method::Modal);
        let direct = dafs(&v, MassModel::Mfm, alpha, 1e-4, Method::Direct);
        let series = moving_force_midspan_daf(alpha, 0.0, 20, 1.0);
        let ours = modal.girder_u3_050.unwrap();
        let d = largest_difference(&direct, &modal);
        println!(
            "alpha {alpha}: modal {ours:.6}, direct {:.6}, series {series:.6} ({:+.2e}); modal-direct up to {d:.2e}",
            direct.girder_u3_050.unwrap(),
            ours / series - 1.0
        );
        assert!(
            (ours / series - 1.0).abs() < 8e-4,
            "α = {alpha}: {ours} against {series}"
        );
        assert!(
            d < 3e-4,
            "α = {alpha}: modal against direct {:.3} %",
            100.0 * d
        );
    }
}

#[test]
fn modal_agrees_with_the_direct_solver_for_every_linear_model() {
    // Strips of half and whole span, the moving-mass models included (the dense reduced
    // step with the projected M_ns, C_ns, K_ns), at the default cut-off: every main DAF
    // within 5e-6 (measured ≤ 1.3e-6).
    let v = beam(&["load.p=2e4"]);
    for model in [
        MassModel::Mfm,
        MassModel::Sa,
        MassModel::Nsa,
        MassModel::NsaC,
    ] {
        for (alpha, lp) in [(0.3, 0.5), (0.6, 1.0)] {
            let direct = dafs(&v, model, alpha, lp, Method::Direct);
            let modal = dafs(&v, model, alpha, lp, Method::Modal);
            let d = largest_difference(&direct, &modal);
            println!(
                "{} alpha {alpha} Lp/L {lp}: direct {:?}, modal {:?}, up to {d:.2e}",
                model.name(),
                main_dafs(&direct),
                main_dafs(&modal)
            );
            assert!(d < 5e-6, "{} α = {alpha}: {d:.2e}", model.name());
        }
    }
}

/// Every mode of the bridge by the generic Lanczos run (no symmetry used) that is
/// symmetric about the vertical plane (S φ = φ), as ω².
fn symmetric_modes(v: &Variant) -> Vec<f64> {
    let bridge = &v.bridge;
    let mirror = Mirror::of(&bridge.model).expect("the beam is mirror-symmetric");
    let n = bridge.model.n_equations;
    let all = eigen::lowest_modes(bridge.tangent(), &bridge.mass, n, eigen::SHIFT).unwrap();
    assert_eq!(all.values.len(), n);
    all.values
        .iter()
        .zip(&all.vectors)
        .filter(|(_, phi)| {
            let image = mirror.reflect(phi);
            let size = phi.iter().fold(0.0_f64, |a, x| a.max(x.abs()));
            phi.iter()
                .zip(&image)
                .all(|(a, b)| (a - b).abs() < 1e-6 * size)
        })
        .map(|(w2, _)| *w2)
        .collect()
}

#[test]
fn the_symmetric_lanczos_run_finds_the_symmetric_modes_of_the_whole_spectrum() {
    // A centred load on a mirror-symmetric bridge reaches its symmetric modes alone: the
    // reduced model looks for those only. They must be exactly those of the generic run
    // over every mode, and a lower cut-off restricted from a higher one must be the model
    // built there.
    let v = beam(&[]);
    let symmetric = symmetric_modes(&v);
    let all = v.bridge.model.n_equations;
    assert!(
        symmetric.len() < all,
        "{} of {all} modes symmetric",
        symmetric.len()
    );
    let cutoff = 40.0;
    let limit = (2.0 * std::f64::consts::PI * cutoff).powi(2);
    let below: Vec<f64> = symmetric.into_iter().filter(|&w2| w2 < limit).collect();
    let built = ReducedModel::new(&v.bridge, cutoff).unwrap();
    assert_eq!(built.modes_below_cutoff(), below.len());
    for w2 in &built.omega2 {
        let nearest = below
            .iter()
            .map(|b| (b / w2 - 1.0).abs())
            .fold(f64::INFINITY, f64::min);
        assert!(
            nearest < 1e-9,
            "ω² = {w2}: {nearest:.2e} off the generic run"
        );
    }
    let restricted = ReducedModel::new(&v.bridge, 4.0 * cutoff)
        .unwrap()
        .restricted(&v.bridge, cutoff)
        .unwrap();
    assert_eq!(restricted.modes_below_cutoff(), built.modes_below_cutoff());
    assert_eq!(restricted.len(), built.len());
    assert_eq!(restricted.columns(), built.columns());
    for (a, b) in restricted.omega2.iter().zip(&built.omega2) {
        assert!((a / b - 1.0).abs() < 1e-9, "{a} against {b}");
    }
}

#[test]
fn all_modes_reproduce_the_direct_solver_and_fewer_converge_to_it() {
    // With every mode the modal equations are the direct ones in other coordinates: the
    // DAFs agree to the direct solver's Newton tolerance. Fewer modes (static correction
    // on) approach that as the cut-off rises.
    let v = beam(&[]);
    let everything = ReducedModel::new(&v.bridge, 1e6).unwrap();
    assert_eq!(
        everything.modes_below_cutoff(),
        symmetric_modes(&v).len(),
        "every symmetric mode lies below 1 MHz"
    );
    let direct = dafs(&v, MassModel::Sa, 0.5, 0.5, Method::Direct);
    let mut errors = Vec::new();
    for cutoff in [5.0, 20.0, 100.0, 1e6] {
        let modal = dafs(
            &beam(&[&format!("run.modal_cutoff_hz={cutoff}")]),
            MassModel::Sa,
            0.5,
            0.5,
            Method::Modal,
        );
        let d = largest_difference(&direct, &modal);
        println!("cut-off {cutoff} Hz: up to {:.2e}", d);
        errors.push(d);
    }
    assert!(errors[3] < 1e-6, "all modes: {:.2e}", errors[3]);
    assert!(errors[0] > errors[2], "no convergence: {errors:?}");
}

#[test]
fn bad_cutoffs_and_the_full_tangent_are_refused() {
    for bad in ["0", "-1", "nan", "inf", "abc"] {
        let e = tiedarch::scenario::Scenario::load("beam", &[format!("run.modal_cutoff_hz={bad}")])
            .unwrap_err();
        let text = e.to_string();
        assert!(text.contains("run.modal_cutoff_hz"), "{text}");
        assert!(text.contains("greater than 0"), "{text}");
    }
    let v = beam(&[]);
    for bad in [0.0, -2.0, f64::NAN] {
        let e = ReducedModel::new(&v.bridge, bad).unwrap_err();
        assert!(
            matches!(&e, Error::Input(InputError::InvalidValue { key, .. }) if key == "run.modal_cutoff_hz"),
            "{e}"
        );
    }
    // Below the first mode nothing is left to superpose.
    let e = ReducedModel::new(&v.bridge, 0.1 * v.facts.first_vertical_hz).unwrap_err();
    assert!(e.to_string().contains("above the first mode"), "{e}");
    // Modal superposition of the full tangent is refused, naming the method.
    let mut settings =
        TransientSettings::strip(&v.bridge, MassModel::Mfm.terms(), 10.0, 1.0, false);
    settings.method = Method::Modal;
    let reduced = Arc::new(ReducedModel::new(&v.bridge, 50.0).unwrap());
    let e =
        ReducedTransient::new(Arc::clone(&v.bridge), settings, v.facts.rule, reduced).unwrap_err();
    assert!(e.to_string().contains("run.method"), "{e}");
}

#[test]
fn a_diverging_modal_run_stops_at_the_failing_step_with_every_step_before_it_recorded() {
    // NSA at α = 12 drives the beam past its buckling speed (λc² beyond the loaded beam's
    // Euler load). The modal run recovers and records its steps in blocks of
    // RECOVERY_BLOCK; it must still stop at the step whose growth check fails (here inside
    // a block), with each step before it recorded once, in order, and none after it.
    let v = beam(&[]);
    let speed = 12.0 * 2.0 * v.facts.first_vertical_hz * v.bridge.model.span;
    let mut settings =
        TransientSettings::strip(&v.bridge, MassModel::Nsa.terms(), speed, 1.0, true);
    settings.method = Method::Modal;
    let mut stepper = v.facts.stepper(&v.bridge, settings).unwrap();
    let error = loop {
        match stepper.step() {
            Ok(StepOutcome::Advanced { .. }) => {}
            Ok(StepOutcome::Finished) => panic!("NSA at α = 12 did not diverge"),
            Err(e) => break e,
        }
    };
    let SolverError::Diverged { time, step, cause } = error else {
        panic!("{error}");
    };
    assert!(cause.contains("grows without bound"), "{cause}");
    assert_ne!(
        step % RECOVERY_BLOCK,
        0,
        "step {step} ends a block: pick another speed"
    );
    let record = stepper.progress().record;
    assert_eq!(record.steps, step - 1);
    assert_eq!(
        record.history.len(),
        step,
        "t = 0 and the steps before {step}"
    );
    for (i, s) in record.history.iter().enumerate() {
        assert!(
            (s.time - i as f64 * record.dt).abs() < 1e-9 * record.dt.max(s.time),
            "sample {i} at {}",
            s.time
        );
    }
    assert!(
        (record.time + record.dt - time).abs() < 1e-9,
        "{} + {} against {time}",
        record.time,
        record.dt
    );
}

#[test]
fn recording_the_probes_alone_gives_the_same_scalar_responses_and_dafs() {
    // A DAF-versus-speed curve records the scalar probes alone (Recording::Probes): their
    // histories, quasi-static references and DAFs are those of a run that records
    // everything, bit for bit, on the reduced and the direct solver alike, with and
    // without a moving mass; the fields are not recorded, so their DAFs are None.
    let v = beam(&["load.p=2e4"]);
    let (speed, _) = v.speed(Speed::Alpha(0.5)).unwrap();
    let scalars = |s: &Sample| {
        [
            s.time,
            s.front,
            s.girder_u3_050,
            s.girder_u3_075,
            s.girder_a3_050,
            s.girder_a3_075,
            s.arch_u3_crown,
        ]
    };
    for method in [Method::Modal, Method::Direct] {
        for model in [MassModel::Mfm, MassModel::Nsa] {
            let run = |record: Recording| {
                let settings = TransientSettings {
                    method,
                    record,
                    ..TransientSettings::strip(&v.bridge, model.terms(), speed, 0.5, true)
                };
                passage::run(Arc::clone(&v.bridge), &v.facts, settings, &|| false).unwrap()
            };
            let (all, probes) = (run(Recording::All), run(Recording::Probes));
            let name = format!("{} {}", model.name(), method.name());
            for (a, p) in [
                (&all.history, &probes.history),
                (&all.reference, &probes.reference),
            ] {
                assert_eq!(a.len(), p.len(), "{name}");
                for (a, p) in a.iter().zip(p) {
                    assert_eq!(scalars(a), scalars(p), "{name}");
                    assert!(!a.girder_m2.is_empty() && p.girder_m2.is_empty(), "{name}");
                    assert!(p.girder_a3.is_empty() && p.hanger_n.is_empty(), "{name}");
                }
            }
            let (a, p) = (all.dafs.unwrap(), probes.dafs.unwrap());
            assert_eq!(
                [a.girder_u3_050, a.girder_u3_075, a.arch_u3_crown],
                [p.girder_u3_050, p.girder_u3_075, p.arch_u3_crown],
                "{name}"
            );
            assert!(
                a.girder_m2_max.is_some() && p.girder_m2_max.is_none(),
                "{name}"
            );
        }
    }
}
