//! The paper's parameter variants (Figs. 11-14) at the edges of the range: εF = 0.05, whose
//! zero configuration needs load stepping.

use tiedarch::analyses::modal;
use tiedarch::analyses::prestressed::PrestressedBridge;
use tiedarch::scenario::Scenario;
use tiedarch::solvers::linear::LinearSolver;
use tiedarch::solvers::static_newton::norm;
use tiedarch::solvers::zero_configuration;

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
fn eps_f_005_zero_configuration_is_reached_by_load_stepping() {
    // εF = 0.05: the whole dead load at once fails (the prestress Jacobian is nearly singular
    // at the trial post-tensioning, the first step asks for 1.5 TPa); load stepping reaches
    // the zero configuration, which must satisfy the zero-displacement method (eq. 1-2) and
    // static equilibrium.
    let scenario = Scenario::load("paper-300", &sets(&["bridge.eps_f=0.05"])).unwrap();
    let bridge = PrestressedBridge::new(&scenario).unwrap();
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
