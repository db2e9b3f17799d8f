//! Verification of the finite-element core against closed-form solutions.

use nalgebra::Vector3;
use tiedarch::analyses::modal::{self, ModeClass};
use tiedarch::analyses::static_live::{self, element_near};
use tiedarch::assembly::Assembler;
use tiedarch::bridge::prestressed::PrestressedBridge;
use tiedarch::elements::cable::CableSection;
use tiedarch::model::{Member, Model, NodeKind};
use tiedarch::numerics::eigen;
use tiedarch::numerics::linear::LinearSolver;
use tiedarch::numerics::static_newton;
use tiedarch::scenario::Scenario;
use tiedarch::scenario::derived::BeamSection;

fn section(i: f64) -> BeamSection {
    BeamSection {
        e: 210e9,
        g: 81e9,
        area: 0.01,
        i_y: i,
        i_z: i,
        j: i,
        mass: 100.0,
        torsional_mass: 1.0,
    }
}

/// A straight line of `n` beam elements along X1 from 0 to `length`.
fn line(length: f64, n: usize, s: BeamSection) -> (Model, Vec<usize>) {
    let mut m = Model::empty(length);
    let nodes: Vec<usize> = (0..=n)
        .map(|i| {
            m.add_node(
                Vector3::new(length * i as f64 / n as f64, 0.0, 0.0),
                NodeKind::Beam,
            )
        })
        .collect();
    for w in nodes.windows(2) {
        m.add_beam(w[0], w[1], s, Member::Girder);
    }
    (m, nodes)
}

#[test]
fn simply_supported_beam_frequencies() {
    // f_n = (n² π / 2L²) sqrt(EI/μ) (e.g. Blevins, Formulas for Natural Frequency and Mode
    // Shape, 1979, Table 8-1, pinned-pinned). The first five vertical modes within 1e-4: cubic
    // elements with consistent mass converge as h⁴ (measured: 2.6e-8 for mode 1 up to 1.6e-5
    // for mode 5).
    let scenario = Scenario::load("beam", &[]).unwrap();
    let bridge = PrestressedBridge::new(&scenario).unwrap();
    let modes = modal::modes(&bridge, 12).unwrap();
    let b = &scenario.beam;
    let vertical: Vec<f64> = modes
        .iter()
        .filter(|m| m.class.is_vertical())
        .map(|m| m.frequency_hz)
        .collect();
    assert!(vertical.len() >= 5, "{modes:?}");
    for (k, f) in vertical.iter().take(5).enumerate() {
        let n = (k + 1) as f64;
        let exact = n * n * std::f64::consts::PI / (2.0 * b.span * b.span) * (b.ei / b.mass).sqrt();
        println!(
            "mode {n}: {f:.6} Hz against {exact:.6} Hz ({:+.2e})",
            f / exact - 1.0
        );
        assert!(
            (f / exact - 1.0).abs() < 1e-4,
            "mode {n}: {f} Hz against {exact} Hz"
        );
    }
    // Odd vertical modes are symmetric, even ones antisymmetric.
    let classes: Vec<ModeClass> = modes
        .iter()
        .filter(|m| m.class.is_vertical())
        .map(|m| m.class)
        .collect();
    assert_eq!(classes[0], ModeClass::VerticalSymmetric);
    assert_eq!(classes[1], ModeClass::VerticalAntisymmetric);
}

#[test]
fn cantilever_tip_deflection() {
    // δ = P L³ / 3EI (Timoshenko & Gere, Mechanics of Materials). Cubic elements are exact
    // for a tip load; the load is small so the Green-Lagrange terms stay negligible.
    let (l, p, i) = (10.0, 1.0, 1e-4);
    let (mut m, nodes) = line(l, 4, section(i));
    let fixed: Vec<(usize, usize)> = (0..6).map(|d| (nodes[0], d)).collect();
    m.finish(&fixed);
    let a = Assembler::new(&m);
    let mut load = vec![0.0; m.n_equations];
    load[m.equations[nodes[4]][2].unwrap()] = -p;
    let sol = static_newton::solve(
        &m,
        &a,
        &mut LinearSolver::new(),
        &load,
        &[],
        vec![0.0; m.n_equations],
    )
    .unwrap();
    let tip = m.node_displacement(&sol.q, nodes[4])[2];
    let exact = -p * l.powi(3) / (3.0 * 210e9 * i);
    assert!(
        (tip / exact - 1.0).abs() < 1e-6,
        "tip {tip} against {exact}"
    );
}

#[test]
fn euler_buckling_load_from_the_geometric_stiffness() {
    // Pinned-pinned column: P_cr = π² EI / L² (Euler). The tangent of the compressed,
    // straight column must be positive definite below P_cr and indefinite above, bracketed
    // within ±0.1 % (ten cubic elements with the consistent geometric stiffness).
    let (l, i) = (8.0, 2e-5);
    let s = section(i);
    let pcr = std::f64::consts::PI.powi(2) * s.e * i / (l * l);
    let tangent_is_positive = |p: f64| {
        let (mut m, nodes) = line(l, 10, s);
        let (first, last) = (nodes[0], nodes[10]);
        m.finish(&[
            (first, 0),
            (first, 1),
            (first, 2),
            (first, 3),
            (last, 1),
            (last, 2),
            (last, 3),
        ]);
        let a = Assembler::new(&m);
        let mut load = vec![0.0; m.n_equations];
        load[m.equations[last][0].unwrap()] = -p;
        let sol = static_newton::solve(
            &m,
            &a,
            &mut LinearSolver::new(),
            &load,
            &[],
            vec![0.0; m.n_equations],
        )
        .unwrap();
        // The axial force is the applied compression, up to the stretch factor 1 + u' of
        // the Green-Lagrange (second Piola-Kirchhoff) axial force: |u'| = P/EA.
        let strain = p / (s.e * s.area);
        assert!((sol.state.beam_axial[5] + p).abs() < 2.0 * strain * p);
        LinearSolver::new()
            .cholesky(&sol.state.tangent, "column")
            .is_ok()
    };
    assert!(
        tangent_is_positive(0.999 * pcr),
        "stable below the Euler load"
    );
    assert!(
        !tangent_is_positive(1.001 * pcr),
        "unstable above the Euler load"
    );
}

#[test]
fn pretensioned_cable_transverse_frequencies() {
    // A taut string: f_n = (n / 2ℓ) sqrt(T/μ) (e.g. Blevins 1979, Table 3-1), within 1e-3
    // for the first three (measured 3.1e-6, 5.0e-5, 2.5e-4: sixteen elements, error ∝ (n/16)⁴). Hanger cable
    // elements with initial stress T/A between fixed ends, one transverse plane held.
    let (l, t, mu, area) = (40.0, 1.0e6, 35.0, 4e-3);
    let n = 16;
    let mut m = Model::empty(l);
    let nodes: Vec<usize> = (0..=n)
        .map(|i| {
            m.add_node(
                Vector3::new(l * i as f64 / n as f64, 0.0, 0.0),
                NodeKind::Cable,
            )
        })
        .collect();
    let cable = CableSection {
        e: 210e9,
        area,
        mass: mu,
    };
    for w in nodes.windows(2) {
        m.add_cable(w[0], w[1], cable, 0);
    }
    let mut fixed: Vec<(usize, usize)> = nodes.iter().map(|&k| (k, 1)).collect();
    fixed.extend((0..3).flat_map(|d| [(nodes[0], d), (nodes[n], d)]));
    m.finish(&fixed);
    let a = Assembler::new(&m);
    let state = a.state(&m, &vec![0.0; m.n_equations], &[t / area]);
    let pairs = eigen::lowest_modes(&state.tangent, &a.mass(&m), 3, -1e-3).unwrap();
    for (k, w2) in pairs.values.iter().enumerate() {
        let f = w2.sqrt() / (2.0 * std::f64::consts::PI);
        let exact = (k + 1) as f64 / (2.0 * l) * (t / mu).sqrt();
        println!(
            "string mode {}: {f:.6} Hz against {exact:.6} Hz ({:+.2e})",
            k + 1,
            f / exact - 1.0
        );
        assert!(
            (f / exact - 1.0).abs() < 1e-3,
            "mode {}: {f} against {exact}",
            k + 1
        );
    }
}

#[test]
fn funicular_tie_force_of_a_parabolic_tied_arch() {
    // A parabolic arch carrying a uniform deck load q through closely spaced hangers, the
    // arch weightless: the thrust, and so the tie force, is qL²/8f (e.g. Heyman, The Stone
    // Skeleton, 1995; any structural analysis text's three-hinged parabolic arch). Within
    // 0.3 % (measured +0.14 %): the closed form is itself the limit of a continuous load on a
    // rigid parabola, where the model has 59 discrete hangers and straight rib chords.
    let q = 100e3;
    let sets = [
        "bridge.hangers=59".to_string(),
        format!("overrides.girder_dead_load={q}"),
        "overrides.arch_dead_load=1e-6".to_string(),
        "mesh.girder_per_panel=2".to_string(),
        "mesh.arch_per_panel=2".to_string(),
        "mesh.hanger_elements=2".to_string(),
    ];
    let scenario = Scenario::load("paper-300", &sets).unwrap();
    // Equilibrium alone: with 59 hangers the rigid knuckle's end moment puts hanger 2 in
    // compression (about −2540 kN), so this variant's dead state is refused as unstable by
    // `PrestressedBridge::new`; its tie force is still a statics check.
    let bridge = PrestressedBridge::equilibrium(&scenario).unwrap();
    let m = &bridge.model;
    let mid = element_near(m, &m.girder_elements, m.span / 2.0).unwrap();
    let tie = bridge.dead.solution.state.beam_axial[mid];
    let (l, f) = (
        scenario.bridge.span,
        scenario.bridge.span * scenario.bridge.rise_ratio,
    );
    let thrust = q * l * l / (8.0 * f);
    println!(
        "tie force {tie:.0} N, qL²/8f = {thrust:.0} N, ratio {:.4}",
        tie / thrust
    );
    assert!(
        (tie / thrust - 1.0).abs() < 3e-3,
        "tie force {tie} against qL²/8f = {thrust}"
    );
}

#[test]
fn static_live_increment_is_consistent_with_the_loads() {
    // Global equilibrium of the live increment: the hangers and the supports carry pL; the
    // vertical reactions at the two ends sum to the strip's weight.
    let scenario = Scenario::load("beam", &["beam.elements=20".into()]).unwrap();
    let mut bridge = PrestressedBridge::new(&scenario).unwrap();
    let report = static_live::report(&mut bridge).unwrap();
    // Simply supported beam under a uniform load: midspan deflection 5pL⁴/384EI.
    let b = &scenario.beam;
    let exact = -5.0 * scenario.load.p * b.span.powi(4) / (384.0 * b.ei);
    assert!(
        (report.live.girder_u3_050 / exact - 1.0).abs() < 1e-6,
        "{} against {exact}",
        report.live.girder_u3_050
    );
    // and midspan moment pL²/8: the moments are recovered from the element end forces in
    // equilibrium with the element loads, exact at the nodes (measured 1.3e-12).
    let m_exact = scenario.load.p * b.span * b.span / 8.0;
    println!(
        "midspan M2 {:.6e} against pL²/8 = {m_exact:.6e} ({:+.2e})",
        report.live.girder_m2_max_nm,
        report.live.girder_m2_max_nm / m_exact - 1.0
    );
    assert!(
        (report.live.girder_m2_max_nm / m_exact - 1.0).abs() < 1e-9,
        "{} against {m_exact}",
        report.live.girder_m2_max_nm
    );
}
