//! paper-300: the spec's derived values, the dead-load zero configuration, the calibrated
//! modes against the spec's independent model, and mesh convergence.

use tiedarch::analyses::modal::{self, ModeClass};
use tiedarch::analyses::static_live;
use tiedarch::bridge::prestressed::PrestressedBridge;
use tiedarch::scenario::Scenario;
use tiedarch::scenario::derived::TiedArchProperties;

fn close(value: f64, reference: f64, relative: f64) -> bool {
    (value / reference - 1.0).abs() < relative
}

#[test]
fn derived_values_follow_the_spec_rules() {
    // The spec's table "Derived dimensional values for paper-300" (rounded as printed).
    let p = TiedArchProperties::from_scenario(&Scenario::load("paper-300", &[]).unwrap());
    assert!(
        close(p.rise, 60.0, 1e-12)
            && close(p.width, 20.0, 1e-9)
            && close(p.hanger_step, 18.75, 1e-12)
    );
    assert!(close(p.girder_dead_load, 119.403e3, 1e-5));
    assert!(close(p.tie_load, 43.403e3, 1e-4));
    assert!(close(p.weight_ratio, 0.40394, 1e-4));
    assert!(close(p.arch_dead_load, 67.739e3, 1e-4));
    assert!(close(p.girder.area, 0.55290, 1e-4));
    assert!(close(p.rib.area, 0.55290, 1e-4));
    assert!(close(p.girder.i_z, 27.645, 1e-4));
    assert!(close(p.girder.mass, 12_171.56, 1e-5));
    assert!(close(p.girder.torsional_mass, 405_719.0, 1e-5));
    assert!(close(p.rib.mass, 3_452.60, 1e-5));
    assert!(close(p.hanger_design_stress, 251.497e6, 1e-5));
    assert!(close(p.hanger_area, 4.45096e-3, 1e-5));
    assert!(close(p.hanger_mass, 35.62, 1e-3));
    // Eq. 13: c = 313.21 m/s per unit ϑ.
    assert!(close(p.speed_scale, 313.21, 1e-4));
}

#[test]
fn dead_load_zero_configuration_and_member_forces() {
    let scenario = Scenario::load("paper-300", &[]).unwrap();
    let mut bridge = PrestressedBridge::new(&scenario).unwrap();
    let r = static_live::report(&mut bridge).unwrap();
    assert!(
        r.max_anchor_residual_m < 1e-5,
        "anchor residual {}",
        r.max_anchor_residual_m
    );
    // The two planes carry the same forces, and each plane is symmetric about midspan.
    let m = r.hanger_forces_n.len() / 2;
    for i in 0..m {
        assert!(close(r.hanger_forces_n[i], r.hanger_forces_n[m + i], 1e-8));
        assert!(close(
            r.hanger_forces_n[i],
            r.hanger_forces_n[m - 1 - i],
            1e-6
        ));
    }
    // The spec's independent model (kN, stations 1-8; tie 35 905; crown −17 954). The end
    // hangers, where the rigid knuckle acts, are where codes differ most; the others agree
    // within 1 %.
    let reference = [
        4361.6, 252.0, 1351.5, 1057.3, 1136.0, 1114.9, 1120.7, 1118.8,
    ];
    for (i, &f) in reference.iter().enumerate() {
        let tolerance = if i < 2 { 0.05 } else { 0.01 };
        assert!(
            close(r.hanger_forces_n[i] / 1e3, f, tolerance),
            "hanger {}: {} kN against {f} kN",
            i + 1,
            r.hanger_forces_n[i] / 1e3
        );
    }
    assert!(close(r.girder_axial_midspan_n / 1e3, 35_905.0, 0.005));
    assert!(close(r.arch_axial_crown_n / 1e3, -17_954.0, 0.005));
}

#[test]
fn calibrated_modes_match_the_independent_model() {
    let scenario = Scenario::load("paper-300", &[]).unwrap();
    let bridge = PrestressedBridge::new(&scenario).unwrap();
    let modes = modal::modes(&bridge, 12).unwrap();
    // The first vertical mode is the paper's fundamental 0.325 Hz at I2^G = 2.230 m⁴.
    let first_vertical = modes.iter().find(|m| m.class.is_vertical()).unwrap();
    assert!(close(first_vertical.frequency_hz, 0.325, 0.02));
    assert_eq!(first_vertical.class, ModeClass::VerticalAntisymmetric);
    // The spec's independent model (Hz) in order, within 2 %, with its classes.
    use ModeClass::*;
    let reference = [
        (0.184, Lateral),
        (0.325, VerticalAntisymmetric),
        (0.450, Lateral),
        (0.468, Lateral),
        (0.722, VerticalSymmetric),
        (0.794, Lateral),
        (1.203, VerticalSymmetric),
        (1.209, Lateral),
        (1.333, VerticalAntisymmetric),
    ];
    for (m, (f, class)) in modes.iter().zip(reference) {
        assert!(
            close(m.frequency_hz, f, 0.02),
            "mode {}: {} Hz against {f} Hz",
            m.index,
            m.frequency_hz
        );
        assert_eq!(m.class, class, "mode {} at {} Hz", m.index, m.frequency_hz);
    }
    // Then the local hanger modes near 1.47 Hz.
    assert!(
        modes[9..]
            .iter()
            .all(|m| m.class == HangerLocal && close(m.frequency_hz, 1.47, 0.02))
    );
}

#[test]
fn default_mesh_is_converged() {
    // Doubling every element count changes the reported quantities by less than 0.5 %:
    // the first twelve frequencies, the tie and crown forces, the live increments, and
    // the hanger forces (measured against the largest hanger force).
    let run = |sets: &[String]| {
        let scenario = Scenario::load("paper-300", sets).unwrap();
        let mut bridge = PrestressedBridge::new(&scenario).unwrap();
        let modes = modal::modes(&bridge, 12).unwrap();
        (modes, static_live::report(&mut bridge).unwrap())
    };
    let (coarse_modes, coarse) = run(&[]);
    let m = Scenario::load("paper-300", &[]).unwrap().mesh;
    let doubled = [
        format!("mesh.girder_per_panel={}", 2 * m.girder_per_panel),
        format!("mesh.arch_per_panel={}", 2 * m.arch_per_panel),
        format!("mesh.hanger_elements={}", 2 * m.hanger_elements),
        format!("mesh.strut_elements={}", 2 * m.strut_elements),
    ];
    let (fine_modes, fine) = run(&doubled);
    for (a, b) in coarse_modes.iter().zip(&fine_modes) {
        assert!(
            close(a.frequency_hz, b.frequency_hz, 0.005),
            "mode {}: {} against {}",
            a.index,
            a.frequency_hz,
            b.frequency_hz
        );
    }
    let scalars = [
        (coarse.girder_axial_midspan_n, fine.girder_axial_midspan_n),
        (coarse.arch_axial_crown_n, fine.arch_axial_crown_n),
        (coarse.live.girder_u3_050, fine.live.girder_u3_050),
        (coarse.live.girder_u3_075, fine.live.girder_u3_075),
        (coarse.live.arch_u3_crown_m, fine.live.arch_u3_crown_m),
        (coarse.live.hanger_dn_max_n, fine.live.hanger_dn_max_n),
        (coarse.live.girder_m2_max_nm, fine.live.girder_m2_max_nm),
    ];
    for (i, (a, b)) in scalars.iter().enumerate() {
        assert!(close(*a, *b, 0.005), "quantity {i}: {a} against {b}");
    }
    let largest = fine
        .hanger_forces_n
        .iter()
        .fold(0.0_f64, |m, x| m.max(x.abs()));
    for (a, b) in coarse.hanger_forces_n.iter().zip(&fine.hanger_forces_n) {
        assert!(
            (a - b).abs() < 0.005 * largest,
            "hanger force {a} against {b}"
        );
    }
}

#[test]
fn the_finest_rib_mesh_reaches_its_zero_configuration() {
    // 64 rib elements per panel (the key's limit, 13 289 equations): the static Newton's
    // out-of-balance force stalls on the rounding of the internal forces at about 6e-9 of
    // the load, above its 1e-9 tolerance, and the zero configuration used to fail. It now
    // ends within the rounding (static_newton::ROUNDING) with the anchors closed, and the
    // hanger forces are those of the default mesh within the mesh's own convergence.
    let default = PrestressedBridge::new(&Scenario::load("paper-300", &[]).unwrap()).unwrap();
    let finest = Scenario::load("paper-300", &["mesh.arch_per_panel=64".into()]).unwrap();
    let finest = PrestressedBridge::new(&finest).unwrap();
    assert_eq!(finest.model.n_equations, 13_289);
    assert!(finest.dead.max_anchor_residual < 1e-5);
    let largest = default
        .dead
        .hanger_forces
        .iter()
        .fold(0.0_f64, |m, x| m.max(*x));
    for (a, b) in default
        .dead
        .hanger_forces
        .iter()
        .zip(&finest.dead.hanger_forces)
    {
        assert!((a - b).abs() < 0.005 * largest, "{a} against {b}");
    }
}
