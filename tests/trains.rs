//! The train library, the bridge code's factors, resonance and cancellation of trains of
//! equal loads on the simply supported beam, and the envelope command.

use std::sync::Arc;
use tiedarch::analyses::bridge_code::{self, Member};
use tiedarch::analyses::envelope::{self, EnvelopeSpec};
use tiedarch::analyses::passage;
use tiedarch::analyses::sweep::{CaseStatus, Variant};
use tiedarch::loads::MovingLoad;
use tiedarch::loads::axle_train::{Axle, AxleTrain};
use tiedarch::loads::moving_strip::MassModel;
use tiedarch::loads::trains::{HSLM_A, HslmA, Train, VehicleKind};
use tiedarch::scenario::Method;
use tiedarch::solvers::transient::{Recording, TransientSettings};

const G: f64 = 9.81;

#[test]
fn hslm_a_trains_have_the_stated_lengths_and_weights() {
    // EN 1991-2 Table E.1 and Figure E.2: 2 (N + 7) axles of P; first to last axle
    // (N + 2) D + 37.525 m, the stated 375.5 … 398.5 m to their precision; 7140 … 9600 kN.
    let mut lengths = Vec::new();
    let mut weights = Vec::new();
    for (i, &(n, d, _, p)) in HSLM_A.iter().enumerate() {
        let t = Train::hslm_a(i + 1, G).unwrap();
        assert_eq!(t.axles.len(), 2 * (n + 7), "A{}", i + 1);
        let weight = t.weight() / 1e3;
        assert!(
            (weight - 2.0 * (n as f64 + 7.0) * p).abs() < 1e-9,
            "A{}",
            i + 1
        );
        let length = t.length();
        assert!(
            (length - ((n as f64 + 2.0) * d + 37.525)).abs() < 1e-9,
            "A{}: {length}",
            i + 1
        );
        // Positions ascend and the layout is symmetric front to back.
        let x: Vec<f64> = t.axles.iter().map(|a| a.position).collect();
        assert!(x.windows(2).all(|w| w[1] > w[0]), "A{}", i + 1);
        for (a, b) in x.iter().zip(x.iter().rev()) {
            assert!((a + b - length).abs() < 1e-9);
        }
        // Power car 3 m + 11 m + 3 m, 3.525 m to the end coach; Jacobs bogies D apart.
        assert_eq!(&x[..4], &[0.0, 3.0, 14.0, 17.0]);
        assert!((x[4] - 20.525).abs() < 1e-12);
        assert!((x[8] - x[6] - d).abs() < 1e-9);
        assert!(t.axles.iter().all(|a| a.mass == Some(a.load / G)));
        lengths.push(length);
        weights.push(weight);
    }
    let (lo, hi) = (
        lengths.iter().copied().fold(f64::INFINITY, f64::min),
        lengths.iter().copied().fold(0.0, f64::max),
    );
    println!("lengths {lengths:?}\nweights {weights:?}");
    assert!(
        (lo - 375.5).abs() < 0.05 && (hi - 398.5).abs() < 0.05,
        "{lo} … {hi}"
    );
    assert!((lengths[8] - lo).abs() < 1e-9 && (lengths[1] - hi).abs() < 1e-9);
    assert!((weights[1] - 9600.0).abs() < 1e-9 && (weights[4] - 7140.0).abs() < 1e-9);
    let (wlo, whi) = (
        weights.iter().copied().fold(f64::INFINITY, f64::min),
        weights.iter().copied().fold(0.0, f64::max),
    );
    assert!((wlo - 7140.0).abs() < 1e-9 && (whi - 9600.0).abs() < 1e-9);
    assert!(HslmA::number(0).is_err() && HslmA::number(11).is_err());
}

/// The vehicles whose body spans `x` (ends shared by two bodies count for both).
fn carriers(t: &Train, x: f64) -> Vec<VehicleKind> {
    t.vehicles
        .iter()
        .filter(|v| v.front - 1e-9 <= x && x <= v.rear + 1e-9)
        .map(|v| v.kind)
        .collect()
}

#[test]
fn hslm_a_vehicles_are_two_power_cars_and_n_plus_two_coaches_of_length_d_over_the_axles() {
    for (i, &(n, d, bogie, _)) in HSLM_A.iter().enumerate() {
        let t = Train::hslm_a(i + 1, G).unwrap();
        let kinds: Vec<VehicleKind> = t.vehicles.iter().map(|v| v.kind).collect();
        assert_eq!(kinds.len(), n + 4, "A{}", i + 1);
        assert_eq!(kinds[0], VehicleKind::PowerCar);
        assert_eq!(kinds[n + 3], VehicleKind::PowerCar);
        assert!(kinds[1..n + 3].iter().all(|k| *k == VehicleKind::Coach));
        // Bodies follow each other without gaps; every coach is D long (Jacobs bogies
        // under the joints, half a bogie spacing either side of them).
        for w in t.vehicles.windows(2) {
            assert!((w[1].front - w[0].rear).abs() < 1e-9, "A{}", i + 1);
        }
        for v in &t.vehicles[1..n + 3] {
            assert!((v.rear - v.front - d).abs() < 1e-9, "A{}", i + 1);
        }
        // Four axles under each power car; every axle under a body; the Jacobs bogies'
        // axles d/2 either side of a joint between two coaches.
        let x: Vec<f64> = t.axles.iter().map(|a| a.position).collect();
        assert!(
            x[..4]
                .iter()
                .all(|&x| carriers(&t, x) == [VehicleKind::PowerCar])
        );
        assert!(x.iter().all(|&x| !carriers(&t, x).is_empty()));
        let joint = t.vehicles[1].rear;
        assert!((x[6] - (joint - 0.5 * bogie)).abs() < 1e-9, "A{}", i + 1);
        assert!((x[7] - (joint + 0.5 * bogie)).abs() < 1e-9, "A{}", i + 1);
    }
}

#[test]
fn lm71_has_its_axles_and_distributed_part() {
    let t = Train::lm71(30.0, 0.8, G).unwrap();
    let axles: Vec<&Axle> = t.axles.iter().filter(|a| a.load == 250e3).collect();
    assert_eq!(axles.len(), 4);
    for w in axles.windows(2) {
        assert!((w[1].position - w[0].position - 1.6).abs() < 1e-12);
    }
    // 80 kN/m over 30 m on each side.
    let q: f64 = t
        .axles
        .iter()
        .filter(|a| a.load != 250e3)
        .map(|a| a.load)
        .sum();
    assert!((q - 2.0 * 30.0 * 80e3).abs() < 1e-6, "{q}");
    assert!((t.weight() - 1000e3 - q).abs() < 1e-6);
    assert!(Train::lm71(30.0, 0.0, G).is_err());
    // Drawn as the distributed part, the locomotive group over the four axles (0.8 m
    // beyond the outer ones) and the distributed part again, each 30 m long.
    let kinds: Vec<VehicleKind> = t.vehicles.iter().map(|v| v.kind).collect();
    assert_eq!(
        kinds,
        [
            VehicleKind::Distributed,
            VehicleKind::Locomotive,
            VehicleKind::Distributed
        ]
    );
    let group = t.vehicles[1];
    assert!((group.front - (axles[0].position - 0.8)).abs() < 1e-9);
    assert!((group.rear - (axles[3].position + 0.8)).abs() < 1e-9);
    assert!((t.vehicles[0].rear - t.vehicles[0].front - 30.0).abs() < 1e-9);
    assert!(t.axles.iter().all(|a| !carriers(&t, a.position).is_empty()));
}

#[test]
fn dynamic_factors_match_hand_values_and_clamps() {
    // (LΦ, Φ2, Φ3) of EN 1991-2 §6.4.5.2 (eq. 6.4 and 6.5), worked by hand to six decimals
    // (√LΦ a whole number, so each is a plain fraction), with the clamps 1.00 ≤ Φ2 ≤ 1.67 and
    // 1.00 ≤ Φ3 ≤ 2.00.
    for (l, p2, p3) in [
        (4.0, 1.620000, 1.930000),
        (9.0, 1.334286, 1.501429),
        (16.0, 1.198947, 1.298421),
        (25.0, 1.120000, 1.180000),
        (1.0, 1.67, 2.00),   // 2.62 and 3.43 clamped
        (100.0, 1.00, 1.00), // 0.967 and 0.950 clamped
        (0.01, 1.67, 2.00),  // √LΦ < 0.2
    ] {
        assert!((bridge_code::phi2(l) - p2).abs() < 5e-7, "Φ2({l})");
        assert!((bridge_code::phi3(l) - p3).abs() < 5e-7, "Φ3({l})");
    }
    // A design report's Φ3 at LΦ = 35 m.
    assert!((bridge_code::phi3(35.0) - 1.1079).abs() < 5e-5);
    // EN 1991-2 Annex C (eq. C.2 to C.4) at v = 50 m/s, LΦ = 20 m, n0 = 5 Hz, worked by hand:
    // K = v/(2 LΦ n0) = 0.25, φ' = K/(1 − K + K⁴) = 0.331606, φ'' = (56 e⁻⁴ + 50 × 0.25 e⁻¹)/100
    // = 0.056242; 1 + φ' + φ''/2 = 1.359727 (careful maintenance), 1 + φ' + φ'' = 1.387848.
    let r = bridge_code::real_train(50.0, 20.0, 5.0);
    assert!((r.k - 0.25).abs() < 1e-12);
    assert!((r.phi_prime - 0.331606).abs() < 5e-7 && (r.phi_double_prime - 0.056242).abs() < 5e-7);
    assert!((r.careful - 1.359727).abs() < 5e-7);
    assert!((r.standard - 1.387848).abs() < 5e-7);
    // K ≥ 0.76: φ' = 1.325; below 22 m/s φ'' scales with v/22; φ'' ≥ 0.
    assert_eq!(bridge_code::real_train(100.0, 20.0, 2.0).phi_prime, 1.325);
    let slow = bridge_code::real_train(11.0, 20.0, 5.0);
    assert!((slow.phi_double_prime - 0.028121).abs() < 5e-7);
    assert_eq!(
        bridge_code::real_train(50.0, 30.0, 1.0).phi_double_prime,
        0.0
    );
    // Determinant lengths: girder L, arch L/2, hangers 4 Δ.
    assert_eq!(Member::Girder.determinant_length(300.0, 18.75), 300.0);
    assert_eq!(Member::Arch.determinant_length(300.0, 18.75), 150.0);
    assert_eq!(Member::Hanger.determinant_length(300.0, 18.75), 75.0);
    // Acceleration band max(30 Hz, 1.5 f1, f3).
    assert_eq!(bridge_code::acceleration_band_hz(&[0.3, 0.7, 1.2]), 30.0);
    assert_eq!(bridge_code::acceleration_band_hz(&[25.0, 30.0, 40.0]), 40.0);
    assert_eq!(bridge_code::acceleration_band_hz(&[24.0, 30.0, 33.0]), 36.0);
}

#[test]
fn low_pass_keeps_the_band_and_removes_what_is_above() {
    let dt = 1e-3;
    let t: Vec<f64> = (0..4000).map(|i| i as f64 * dt).collect();
    let x: Vec<f64> = t
        .iter()
        .map(|t| {
            (2.0 * std::f64::consts::PI * 5.0 * t).sin()
                + 0.8 * (2.0 * std::f64::consts::PI * 80.0 * t).sin()
        })
        .collect();
    let y = bridge_code::low_pass(&x, dt, 30.0);
    // Away from the record's ends the 5 Hz tone is kept and the 80 Hz one gone.
    let inner = &y[500..3500];
    let peak = inner.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
    assert!((peak - 1.0).abs() < 0.02, "{peak}");
    for (i, v) in inner.iter().enumerate() {
        let exact = (2.0 * std::f64::consts::PI * 5.0 * t[500 + i]).sin();
        assert!((v - exact).abs() < 0.03, "{i}: {v} against {exact}");
    }
    // A cut-off above Nyquist leaves the record alone.
    assert_eq!(bridge_code::low_pass(&x, dt, 600.0), x);
}

#[test]
fn resonance_and_cancellation_speeds() {
    let r = bridge_code::resonance_speeds(&[2.0], 20.0, 10.0, 50.0);
    let v: Vec<f64> = r.iter().map(|s| s.speed_mps).collect();
    assert_eq!(v, vec![40.0 / 3.0, 20.0, 40.0]);
    let c = bridge_code::cancellation_speeds(&[2.0], 30.0, 10.0, 200.0);
    let v: Vec<f64> = c.iter().map(|s| s.speed_mps).collect();
    assert_eq!(v, vec![24.0, 40.0, 120.0]);
}

/// The beam with a coarser time step (fast in debug builds).
fn beam() -> Variant {
    Variant::new("beam", &["run.dt=0.004".to_string()]).unwrap()
}

/// Midspan U3 of `count` equal loads P at spacing d at speed v: the largest value while
/// loads are on the span, and the largest after the last one has left (the residual free
/// vibration), both over P L³/48EI.
fn equal_loads(v: &Variant, count: usize, spacing: f64, speed: f64) -> (f64, f64) {
    let s = &v.bridge.scenario;
    let (l, ei) = (s.beam.span, s.beam.ei);
    let p = 100e3;
    let load = MovingLoad::Axles(AxleTrain {
        axles: (0..count)
            .map(|k| Axle {
                position: k as f64 * spacing,
                load: p,
                mass: None,
            })
            .collect(),
        speed,
        eccentricity: 0.0,
        gravity: G,
        terms: MassModel::Mfm.terms(),
    });
    let settings = TransientSettings {
        load,
        dt: s.run.dt,
        free_vibration_s: Some(2.0 / v.facts.first_vertical_hz),
        rho_inf: 1.0,
        linearised: true,
        method: Method::Direct,
        modal_cutoff_hz: None,
        record: Recording::All,
    };
    let r = passage::run(Arc::clone(&v.bridge), &v.facts, settings, &|| false).unwrap();
    assert!(r.diverged.is_none(), "{:?}", r.diverged);
    let gone = l + (count - 1) as f64 * spacing;
    let st = p * l.powi(3) / (48.0 * ei);
    let max = |f: &dyn Fn(f64) -> bool| {
        r.history
            .iter()
            .filter(|h| f(h.front))
            .map(|h| h.girder_u3_050.abs())
            .fold(0.0, f64::max)
            / st
    };
    (max(&|x| x <= gone), max(&|x| x > gone + 1e-9))
}

#[test]
fn resonance_grows_with_the_number_of_coaches_and_cancels_at_l_over_d_one_and_a_half() {
    // Loads repeating every d at the resonance speed v = f1 d on the undamped simply
    // supported beam: each load leaves a free vibration of amplitude ∝ |cos(π f1 L / v)|
    // = |cos(π L/d)|, added in phase. At L/d = 1 every load adds the most and the response
    // grows with the number of loads; at L/d = 1.5 it is cancelled (Yang et al. 1997).
    // (At L/d = 1 the solver's growth check, ten times the static deflection, stops runs
    // of more than about eight loads; six loads already leave a residual far above that
    // of twenty at L/d = 1.5, and twenty would only leave more.)
    let v = beam();
    let f1 = v.facts.first_vertical_hz;
    let l = v.bridge.scenario.beam.span;
    let mut previous = 0.0;
    let mut residual_one = 0.0;
    for count in [2, 4, 6] {
        let (on, after) = equal_loads(&v, count, l, f1 * l);
        println!("L/d = 1, {count} loads: on {on:.3}, residual {after:.3}");
        assert!(
            on > 1.2 * previous,
            "{count} loads: {on} against {previous}"
        );
        assert!(after > 0.8 * on, "{count} loads: residual {after}, on {on}");
        previous = on;
        residual_one = after;
    }
    let (on, after) = equal_loads(&v, 20, l / 1.5, f1 * l / 1.5);
    println!("L/d = 1.5, 20 loads: on {on:.3}, residual {after:.3}");
    assert!(
        after < 0.05 * residual_one,
        "residual {after} at L/d = 1.5 against {residual_one} at L/d = 1"
    );
    assert!(on < 0.5 * previous, "{on} against {previous}");
}

#[test]
fn envelope_on_the_beam() {
    let v = beam();
    let spec = EnvelopeSpec {
        trains: vec![Train::hslm_a(1, G).unwrap(), Train::hslm_a(9, G).unwrap()],
        speeds_mps: vec![200.0 / 3.6, 300.0 / 3.6],
        line_speed_mps: 250.0 / 3.6,
        model: MassModel::Mfm,
        method: Method::Direct,
    };
    let e = envelope::run(&v, &spec, &|| {}, &|| false).unwrap();
    assert_eq!(e.points.len(), 4);
    assert_eq!(e.envelope.len(), 2);
    assert_eq!(e.members.len(), 1);
    let m = &e.members[0];
    assert_eq!(m.determinant_length_m, 30.0);
    assert!((m.phi2 - bridge_code::phi2(30.0)).abs() < 1e-12);
    assert!(m.lm71_static > 0.0);
    for p in &e.points {
        assert_eq!(p.status, CaseStatus::Ok);
        assert!(p.acceleration_mps2.is_finite() && p.acceleration_mps2 > 0.0);
        assert!(p.daf.girder_u3_050.unwrap() > 0.9);
    }
    for (k, env) in e.envelope.iter().enumerate() {
        let a = e.points[k]
            .acceleration_mps2
            .max(e.points[2 + k].acceleration_mps2);
        assert_eq!(env.acceleration_mps2, a);
    }
    assert_eq!(e.checks.len(), 3);
    // Modal superposition (the command's default) against the direct solver.
    let modal = envelope::run(
        &v,
        &EnvelopeSpec {
            method: Method::Modal,
            ..spec.clone()
        },
        &|| {},
        &|| false,
    )
    .unwrap();
    for (d, m) in e.points.iter().zip(&modal.points) {
        let (a, b) = (d.daf.girder_u3_050.unwrap(), m.daf.girder_u3_050.unwrap());
        let (ma, mb) = (d.daf.girder_m2_max.unwrap(), m.daf.girder_m2_max.unwrap());
        println!(
            "{} {:.0} km/h: DAF u3 {a:.4} / {b:.4}, M2 {ma:.4} / {mb:.4}, a {:.3} / {:.3} m/s² (direct / modal, {:?} modes)",
            d.train, d.kmh, d.acceleration_mps2, m.acceleration_mps2, m.modes
        );
        assert!((a / b - 1.0).abs() < 0.01, "{a} against {b}");
        assert!((ma / mb - 1.0).abs() < 0.02, "{ma} against {mb}");
        assert!(
            (d.acceleration_mps2 / m.acceleration_mps2 - 1.0).abs() < 0.05,
            "{} against {}",
            d.acceleration_mps2,
            m.acceleration_mps2
        );
    }
    assert!(e.checks.windows(2).all(|w| w[0].ratio >= w[1].ratio));
    // Bad input names the field.
    let bad = EnvelopeSpec {
        speeds_mps: vec![-1.0],
        ..spec
    };
    let err = envelope::run(&v, &bad, &|| {}, &|| false).unwrap_err();
    assert!(err.to_string().contains("`speeds_mps`"), "{err}");
}

#[test]
fn envelope_command_rejects_bad_input_with_exit_code_2() {
    let exe = env!("CARGO_BIN_EXE_tiedarch");
    for (args, key) in [
        (vec!["--trains", "hslm-a11", "--kmh", "200"], "--trains"),
        (vec!["--trains", "hslm-a", "--kmh", "300:200:5"], "--kmh"),
        (vec!["--trains", "hslm-a"], "--kmh/--line-speed"),
        (
            vec!["--trains", "hslm-a", "--line-speed=-3"],
            "--line-speed",
        ),
        // Found by the random-click helper's review: a line speed of 1e300 km/h was
        // accepted and printed with its 300 digits.
        (
            vec!["--trains", "hslm-a", "--kmh", "200", "--line-speed=1e300"],
            "--line-speed",
        ),
        (
            vec!["--trains", "no-such-file.toml", "--kmh", "200"],
            "--trains",
        ),
    ] {
        let out = std::process::Command::new(exe)
            .args(["envelope", "--scenario", "beam"])
            .args(&args)
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
        assert!(err.contains(key), "{args:?}: {err}");
        assert_eq!(err.trim().lines().count(), 1, "{err}");
        assert!(err.len() < 300, "a short line: {err}");
    }
}

/// Found by the train property (tests/parsers.rs): an axle 1e300 m behind the front was accepted, and a
/// passage of that train ended as a numerical failure (exit 3) with a 300-digit L_p/L.
#[test]
fn issue14_an_axle_1e300_m_behind_the_front_was_accepted() {
    let text = "[[axle]]\nposition = 0.0\nload = 1e5\n[[axle]]\nposition = 1e300\nload = 1e5\n";
    let e = AxleTrain::parse_layout("far.toml", text).unwrap_err();
    assert_eq!(
        e.to_string(),
        "invalid value for `axle[1].position`: 1e300 (allowed: a number from 0 to 10000 m)"
    );
}

/// Found by the train property (tests/parsers.rs): an axle load of 1e300 N was accepted, and its passage
/// ended in a NaN residual (exit 3).
#[test]
fn issue14_an_axle_load_of_1e300_n_was_accepted() {
    let e = AxleTrain::parse_layout("heavy.toml", "[[axle]]\nposition = 0.0\nload = 1e300\n")
        .unwrap_err();
    assert!(e.to_string().contains("`axle[0].load`: 1e300"), "{e}");
}
