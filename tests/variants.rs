//! The paper's parameter variants (Figs. 11-14) at the edges of the range: εF = 0.05, whose
//! zero configuration needs load stepping, and the dead-load states that are not stable
//! equilibria (a hanger in compression), which must be refused, not integrated.

use tiedarch::analyses::modal;
use tiedarch::bridge::prestressed::PrestressedBridge;
use tiedarch::bridge::zero_configuration;
use tiedarch::error::{Error, SolverError};
use tiedarch::numerics::eigen;
use tiedarch::numerics::linear::LinearSolver;
use tiedarch::numerics::static_newton::norm;
use tiedarch::scenario::Scenario;

fn sets(items: &[&str]) -> Vec<String> {
    items.iter().map(|s| s.to_string()).collect()
}

/// The largest |U3| over the hanger anchors and the relative static out-of-balance
/// ‖F − f_int(q, s)‖ / ‖F‖, both recomputed from the state's displacements and
/// post-tensioning (not the solver's own records).
fn zero_displacement_and_balance(bridge: &PrestressedBridge) -> (f64, f64) {
    let (model, dead) = (&bridge.model, &bridge.dead);
    let anchors = model
        .hangers
        .iter()
        .map(|h| model.node_displacement(&dead.solution.q, h.anchor)[2].abs())
        .fold(0.0, f64::max);
    let state = bridge
        .assembler
        .forces(model, &dead.solution.q, &dead.prestress);
    let out: Vec<f64> = bridge
        .dead_load
        .iter()
        .zip(&state.force)
        .map(|(f, g)| f - g)
        .collect();
    (anchors, norm(&out) / norm(&bridge.dead_load))
}

#[test]
fn eps_f_005_zero_configuration_is_reached_by_load_stepping_and_refused_as_unstable() {
    // εF = 0.05: the whole dead load at once fails (the prestress Jacobian is nearly singular
    // at the trial post-tensioning, the first step asks for 1.5 TPa); load stepping reaches
    // the zero configuration, which must satisfy the zero-displacement method (eq. 1-2) and
    // static equilibrium.
    let scenario = Scenario::load("paper-300", &sets(&["bridge.eps_f=0.05"])).unwrap();
    let bridge = PrestressedBridge::equilibrium(&scenario).unwrap();
    assert!(
        bridge.dead.load_steps > 1,
        "{} load steps",
        bridge.dead.load_steps
    );
    let (anchors, balance) = zero_displacement_and_balance(&bridge);
    println!(
        "εF = 0.05: {} load steps, anchors {anchors:.2e} m, balance {balance:.2e}, hanger 1 {:.1} kN",
        bridge.dead.load_steps,
        bridge.dead.hanger_forces[0] / 1e3
    );
    assert!(
        anchors < zero_configuration::ANCHOR_TOLERANCE,
        "anchors {anchors}"
    );
    assert!(balance < 1e-8, "out of balance {balance}");
    // Its end hangers are in compression: the state is not a stable equilibrium, and
    // building the bridge for any analysis says so, naming the variant and the hanger.
    assert!(bridge.dead.hanger_forces[0] < 0.0);
    match PrestressedBridge::new(&scenario) {
        Err(Error::Solver(e @ SolverError::Unstable { .. })) => {
            let message = e.to_string();
            assert!(message.contains("εF = 0.05"), "{message}");
            assert!(message.contains("hanger 1 at X1 = 18.75 m"), "{message}");
        }
        other => panic!("expected an unstable dead state, got {other:?}"),
    }
}

#[test]
fn load_stepping_reaches_the_state_of_the_whole_load() {
    // The problem is elastic: the zero configuration reached in increments of a quarter of
    // the dead load is the one reached at once (paper-300, two iterations), to the solver's
    // tolerances, and so are the prestressed modes.
    let scenario = Scenario::load("paper-300", &[]).unwrap();
    let whole = PrestressedBridge::new(&scenario).unwrap();
    assert_eq!(whole.dead.load_steps, 1);
    let mut stepped = PrestressedBridge::new(&scenario).unwrap();
    // The spec's trial post-tensioning, g^G Δ / 2 per hanger, as a stress.
    let p = whole.properties.as_ref().unwrap();
    let trial = p.girder_dead_load * p.hanger_step / 2.0 / p.hanger_area;
    stepped.dead = zero_configuration::solve_in_steps(
        &stepped.model,
        &stepped.assembler,
        &mut LinearSolver::new(),
        &stepped.dead_load,
        trial,
        0.25,
    )
    .unwrap();
    assert!(stepped.dead.load_steps >= 3, "{}", stepped.dead.load_steps);
    let (anchors, balance) = zero_displacement_and_balance(&stepped);
    assert!(anchors < zero_configuration::ANCHOR_TOLERANCE && balance < 1e-8);
    let force_difference = whole
        .dead
        .hanger_forces
        .iter()
        .zip(&stepped.dead.hanger_forces)
        .map(|(a, b)| (a - b).abs() / a.abs())
        .fold(0.0, f64::max);
    let (a, b) = (
        modal::modes(&whole, 12).unwrap(),
        modal::modes(&stepped, 12).unwrap(),
    );
    let frequency_difference = a
        .iter()
        .zip(&b)
        .map(|(x, y)| (x.frequency_hz / y.frequency_hz - 1.0).abs())
        .fold(0.0, f64::max);
    println!(
        "{} load steps: hanger forces within {force_difference:.2e}, frequencies within {frequency_difference:.2e}",
        stepped.dead.load_steps
    );
    assert!(force_difference < 1e-6, "hanger forces {force_difference}");
    assert!(
        frequency_difference < 1e-9,
        "frequencies {frequency_difference}"
    );
}

/// The eigenvalue ω² of the highest transverse mode of a hanger's chain of n cable elements
/// (element length h, mass per metre μ, its ends held) under the axial force N: the
/// discrete string with the cable's mass (μh/12)[5, 1; 1, 5] and initial-stress stiffness
/// (N/h)[1, −1; −1, 1] has ω²_k = (N/h)(2 − 2cos θ_k) / ((μh/12)(10 + 2cos θ_k)),
/// θ_k = kπ/n; for N < 0 the highest, k = n − 1, is the most negative.
fn compressed_string_eigenvalue(n: usize, h: f64, mu: f64, force: f64) -> f64 {
    let c = ((n - 1) as f64 * std::f64::consts::PI / n as f64).cos();
    (force / h) * (2.0 - 2.0 * c) / (mu * h / 12.0 * (10.0 + 2.0 * c))
}

/// paper-300 with `m` hangers per plane and the paper's εF = 0.15, εA = 1.5 (Figs. 13-14).
fn hanger_variant(m: usize) -> Scenario {
    Scenario::load(
        "paper-300",
        &sets(&[
            &format!("bridge.hangers={m}"),
            "bridge.eps_f=0.15",
            "bridge.eps_a=1.5",
        ]),
    )
    .unwrap()
}

#[test]
fn hanger_variants_with_a_compressed_hanger_are_refused_and_the_others_are_stable() {
    // Figs. 13-14 (εF = 0.15, εA = 1.5): with m = 19 and 23 the rigid knuckle's end moment
    // over the shorter first panels puts hanger 2 in compression in the zero configuration.
    // That state has negative eigenvalues of K_T0, the compressed hanger's string modes
    // (checked against the discrete string's closed form), so every moving load diverged
    // within a few steps; it must be refused instead. m = 11 and 15 stay stable.
    for (m, station) in [(19, 30.0), (23, 25.0)] {
        let scenario = hanger_variant(m);
        let bridge = PrestressedBridge::equilibrium(&scenario).unwrap();
        let hanger = &bridge.model.hangers[1];
        assert!((hanger.x1 - station).abs() < 1e-9);
        let force = bridge.dead.hanger_forces[1];
        let element = &bridge.model.cables[hanger.elements[0]];
        let expected = compressed_string_eigenvalue(
            hanger.elements.len(),
            element.chord.norm(),
            element.section.mass,
            force,
        );
        let lowest = eigen::lowest_modes(bridge.tangent(), &bridge.mass, 1, 2.0 * expected)
            .unwrap()
            .values[0];
        println!(
            "m = {m}: hanger 2 {:.1} kN, lowest ω² of K_T0 {lowest:.1}, compressed string {expected:.1}",
            force / 1e3
        );
        assert!(force < 0.0);
        assert!(
            (lowest / expected - 1.0).abs() < 0.02,
            "lowest {lowest} against {expected}"
        );
        match PrestressedBridge::new(&scenario) {
            Err(Error::Solver(e @ SolverError::Unstable { .. })) => {
                let message = e.to_string();
                assert!(message.contains(&format!("m = {m}")), "{message}");
                assert!(
                    message.contains(&format!("hanger 2 at X1 = {station:.2} m")),
                    "{message}"
                );
            }
            other => panic!("m = {m}: expected an unstable dead state, got {other:?}"),
        }
    }
    for m in [11, 15] {
        let scenario = hanger_variant(m);
        let bridge = PrestressedBridge::new(&scenario).unwrap();
        assert!(bridge.dead.hanger_forces.iter().all(|&n| n > 0.0));
        // K_T0 positive definite: no eigenvalue below a shift far under zero.
        let lowest = eigen::lowest_modes(bridge.tangent(), &bridge.mass, 1, -1e4)
            .unwrap()
            .values[0];
        assert!(lowest > 0.0, "m = {m}: lowest ω² {lowest}");
    }
}
