//! Slow studies of paper-300 passages, run in release by CI's own step
//! (`cargo test --release --test paper_300_dynamics -- --ignored`).

use std::sync::Arc;
use tiedarch::analyses::dynamic_amplification::Dafs;
use tiedarch::analyses::passage;
use tiedarch::analyses::sweep::{Case, CaseStatus, Speed, Variant, run_case};
use tiedarch::loads::MovingLoad;
use tiedarch::loads::moving_strip::MassModel;
use tiedarch::scenario::Method;
use tiedarch::solvers::transient::{Integration, TransientSettings};

fn dafs(v: &Variant, model: MassModel, theta: f64, linearised: bool) -> (Dafs, f64) {
    let case = Case {
        model,
        speed: Speed::Theta(theta),
        lp_ratio: None,
        integration: if linearised {
            Integration::Reduced
        } else {
            Integration::Nonlinear
        },
    };
    let (row, _) = run_case(v, &case, &|| false).unwrap();
    assert_eq!(row.status, CaseStatus::Ok, "{:?}", row.message);
    (row.daf, row.dt_s)
}

fn main_dafs(d: &Dafs) -> [f64; 4] {
    [
        d.girder_u3_050,
        d.girder_u3_075,
        d.arch_u3_crown,
        d.hanger_n_max,
    ]
    .map(|x| x.unwrap())
}

#[test]
#[ignore = "slow study: run in release with --ignored"]
fn linearised_option_against_the_full_tangent() {
    // How far freezing the tangent at the prestressed state moves the DAFs (printed), and
    // that the difference is the members' geometric nonlinearity under the live load: it
    // scales with the moving load (the bridge kept), so a quarter of the strip's weight
    // and mass leaves at most half the difference.
    let v = Variant::new("paper-300", &[]).unwrap();
    let names = ["u3 0.50", "u3 0.75", "crown", "hanger N"];
    let speed = 0.38 * v.bridge.properties.as_ref().unwrap().speed_scale;
    let difference = |model: MassModel, scale: f64| {
        let run = |linearised: bool| {
            let mut settings =
                TransientSettings::strip(&v.bridge, model.terms(), speed, 1.0, linearised);
            if let MovingLoad::Strip(s) = &mut settings.load {
                s.weight *= scale;
                s.mass *= scale;
            }
            let r = passage::run(Arc::clone(&v.bridge), &v.facts, settings, &|| false).unwrap();
            assert!(r.diverged.is_none(), "{:?}", r.diverged);
            main_dafs(&r.dafs.unwrap())
        };
        let (full, lin) = (run(false), run(true));
        for (name, (a, b)) in names.iter().zip(full.iter().zip(&lin)) {
            println!(
                "{} x{scale} {name}: full {a:.4}, linearised {b:.4}, {:+.2} %",
                model.name(),
                100.0 * (b / a - 1.0)
            );
        }
        full.iter()
            .zip(&lin)
            .map(|(a, b)| b / a - 1.0)
            .collect::<Vec<f64>>()
    };
    difference(MassModel::Nsa, 1.0);
    let full_load = difference(MassModel::Mfm, 1.0);
    let quarter = difference(MassModel::Mfm, 0.25);
    for (name, (d, q)) in names.iter().zip(full_load.iter().zip(&quarter)) {
        assert!(
            q.abs() < 0.5 * d.abs() + 1e-3,
            "{name}: {:+.3} % at a quarter load against {:+.3} %",
            100.0 * q,
            100.0 * d
        );
    }
}

#[test]
#[ignore = "slow study: run in release with --ignored"]
fn dafs_converge_in_time_step_and_mesh() {
    // Halving dt, or doubling every element count, changes the DAFs by less than 1 %.
    let base = Variant::new("paper-300", &[]).unwrap();
    for model in [MassModel::Mfm, MassModel::Nsa] {
        let (reference, dt) = dafs(&base, model, 0.38, true);
        let halved = Variant::new("paper-300", &[format!("run.dt={}", dt / 2.0)]).unwrap();
        let m = &base.bridge.scenario.mesh;
        let doubled = [
            format!("mesh.girder_per_panel={}", 2 * m.girder_per_panel),
            format!("mesh.arch_per_panel={}", 2 * m.arch_per_panel),
            format!("mesh.hanger_elements={}", 2 * m.hanger_elements),
            format!("mesh.strut_elements={}", 2 * m.strut_elements),
        ];
        let doubled = Variant::new("paper-300", &doubled).unwrap();
        for (what, v) in [("dt/2", &halved), ("mesh x2", &doubled)] {
            let (d, _) = dafs(v, model, 0.38, true);
            for (name, (a, b)) in ["u3 0.50", "u3 0.75", "crown", "hanger N"]
                .iter()
                .zip(main_dafs(&reference).iter().zip(main_dafs(&d)))
            {
                println!(
                    "{} {what} {name}: {a:.4} → {b:.4} ({:+.3} %)",
                    model.name(),
                    100.0 * (b / a - 1.0)
                );
                assert!(
                    (b / a - 1.0).abs() < 0.01,
                    "{} {what} {name}: {a} against {b}",
                    model.name()
                );
            }
        }
    }
}

/// A linearised passage of the whole strip at ϑ with the given method and cut-off.
fn linear_passage(
    v: &Variant,
    model: MassModel,
    theta: f64,
    method: Method,
    cutoff_hz: Option<f64>,
) -> passage::PassageResult {
    let speed = theta * v.bridge.properties.as_ref().unwrap().speed_scale;
    let mut settings = TransientSettings::strip(&v.bridge, model.terms(), speed, 1.0, true);
    settings.method = method;
    settings.modal_cutoff_hz = cutoff_hz;
    let r = passage::run(Arc::clone(&v.bridge), &v.facts, settings, &|| false).unwrap();
    assert!(r.diverged.is_none(), "{:?}", r.diverged);
    r
}

/// The DAFs compared: girder U3 at 0.5 L and 0.75 L, crown U3, the largest hanger force
/// (total), then, printed only, the largest girder M2 and hanger force increment.
fn compared(d: &Dafs) -> [f64; 6] {
    [
        d.girder_u3_050,
        d.girder_u3_075,
        d.arch_u3_crown,
        d.hanger_n_max,
        d.girder_m2_max,
        d.hanger_dn_max,
    ]
    .map(|x| x.unwrap())
}

/// Relative differences of modal against direct.
fn differences(direct: &Dafs, modal: &Dafs) -> [f64; 6] {
    let (a, b) = (compared(direct), compared(modal));
    std::array::from_fn(|i| b[i] / a[i] - 1.0)
}

/// Every DAF of a row, named.
fn every_daf(d: &Dafs) -> Vec<(&'static str, Option<f64>)> {
    vec![
        ("u3 0.50", d.girder_u3_050),
        ("u3 0.75", d.girder_u3_075),
        ("crown", d.arch_u3_crown),
        ("girder M2", d.girder_m2_max),
        ("girder N", d.girder_n_max),
        ("arch M2", d.arch_m2_max),
        ("arch N", d.arch_n_max),
        ("hanger N", d.hanger_n_max),
        ("hanger dN", d.hanger_dn_max),
        ("hanger N per hanger", d.hanger_n_per_hanger_max),
        ("hanger dN per hanger", d.hanger_dn_per_hanger_max),
    ]
}

#[test]
#[ignore = "slow study: run in release with --ignored"]
fn every_dafs_converges_in_mesh_where_the_strip_is_short_and_fast() {
    // Issue 17's cases (MFM, linearised, ρ∞ = 0.8, 5.43 s of free vibration): L_p/L = 0.25
    // at ϑ = 1.14 and 2.28, L_p/L = 1 at ϑ = 0.38. Doubling every element count (the time
    // step follows the girder element) changes every DAF, the force DAFs and both hanger
    // measures included, by less than 0.5 %. The closest is the largest per-hanger DAF on
    // the total force at ϑ = 1.14, at hanger 14: its dead force is small (~250 kN against
    // ~1100 kN inside) and converges as the square of the rib element (the chords' sagitta
    // under the rib's thrust; 8 rib elements per panel moved it by -0.75 %, hence 16).
    use rayon::prelude::*;
    let common = ["run.rho_inf=0.8", "run.free_vibration_s=5.43"].map(String::from);
    let base = Variant::new("paper-300", &common).unwrap();
    let m = &base.bridge.scenario.mesh;
    let mut doubled = vec![
        format!("mesh.girder_per_panel={}", 2 * m.girder_per_panel),
        format!("mesh.arch_per_panel={}", 2 * m.arch_per_panel),
        format!("mesh.hanger_elements={}", 2 * m.hanger_elements),
        format!("mesh.strut_elements={}", 2 * m.strut_elements),
    ];
    doubled.extend(common);
    let doubled = Variant::new("paper-300", &doubled).unwrap();
    let cases = [(0.25, 1.14), (0.25, 2.28), (1.0, 0.38)];
    let meshes = [&base, &doubled];
    let jobs: Vec<(f64, f64, &Variant)> = cases
        .iter()
        .flat_map(|&(lp, theta)| meshes.map(|v| (lp, theta, v)))
        .collect();
    let rows: Vec<Dafs> = jobs
        .par_iter()
        .map(|&(lp, theta, v)| {
            let case = Case {
                model: MassModel::Mfm,
                speed: Speed::Theta(theta),
                lp_ratio: Some(lp),
                integration: Integration::Linearised,
            };
            let (row, _) = run_case(v, &case, &|| false).unwrap();
            assert_eq!(row.status, CaseStatus::Ok, "{:?}", row.message);
            row.daf
        })
        .collect();
    let mut failures = Vec::new();
    for (pair, &(lp, theta)) in rows.chunks_exact(2).zip(&cases) {
        for ((name, a), (_, b)) in every_daf(&pair[0]).into_iter().zip(every_daf(&pair[1])) {
            let (a, b) = (a.unwrap(), b.unwrap());
            let change = b / a - 1.0;
            println!(
                "L_p/L {lp} ϑ {theta} {name}: {a:.4} → {b:.4} ({:+.3} %)",
                100.0 * change
            );
            if change.abs() >= 5e-3 {
                failures.push(format!("L_p/L {lp} ϑ {theta} {name}: {a} → {b}"));
            }
        }
    }
    assert!(failures.is_empty(), "{failures:#?}");
}

#[test]
#[ignore = "slow study: run in release with --ignored"]
fn the_reduced_model_agrees_with_the_direct_solver_at_the_fig5_speeds() {
    // Fig. 5's whole-span strip, ϑ = 0.38 … 2.66 every 0.19, the reduced model at its
    // default cut-off against the direct linearised solver: every recorded DAF (displacements,
    // girder and rib M2 and N, hanger forces) within 0.5 % for MFM at every speed and for
    // SA, NSA and NSA-C wherever the loaded bridge is stable, except SA at ϑ = 2.66 (833
    // m/s, printed: rib M2 +1.8 %, the cut-off's levels stop short of what it excites
    // there; see reduced::MASS_CROSSING_MULTIPLE). Past the
    // moving mass's stability limit (ϑ = 0.546 here) NSA and NSA-C report the limit and no
    // DAF, with either solver.
    let thetas = tiedarch::analyses::sweep::grid(0.38, 2.66, 0.19);
    let cases: Vec<(MassModel, f64, f64)> = MassModel::ALL
        .into_iter()
        .flat_map(|m| thetas.iter().map(move |&t| (m, t, 1.0)))
        .collect();
    let failures =
        reduced_against_direct(&cases, |model, theta| model == MassModel::Sa && theta > 2.6);
    assert!(failures.is_empty(), "{failures:#?}");
}

#[test]
#[ignore = "slow study: run in release with --ignored"]
fn the_moving_mass_below_the_fig5_speeds_agrees_at_the_base_cutoff() {
    // Where 15 c/L stays below the base level (4.76 Hz), NSA's point terms run on it
    // (reduced::POINT_TERMS_CROSSING_MULTIPLE): the whole-span strip at ϑ = 0.30 and a
    // quarter-span strip at ϑ = 0.20, with NSA-C (no point terms) beside it, every DAF
    // within 0.5 %.
    let cases = [
        (MassModel::Nsa, 0.30, 1.0),
        (MassModel::Nsa, 0.20, 0.25),
        (MassModel::NsaC, 0.20, 0.25),
    ];
    let failures = reduced_against_direct(&cases, |_, _| false);
    assert!(failures.is_empty(), "{failures:#?}");
}

/// The `cases` (model, ϑ, L_p/L) on paper-300 with the reduced model at its default
/// cut-off and the direct linearised solver: the cases whose largest DAF difference is
/// 0.5 % or more (printed for all; none checked where `excepted`). Past the moving mass's
/// stability limit both must report the limit and no DAF.
fn reduced_against_direct(
    cases: &[(MassModel, f64, f64)],
    excepted: impl Fn(MassModel, f64) -> bool,
) -> Vec<String> {
    use rayon::prelude::*;
    let v = Variant::new("paper-300", &[]).unwrap();
    let rows: Vec<_> = cases
        .par_iter()
        .map(|&(model, theta, lp_ratio)| {
            let row = |integration| {
                let case = Case {
                    model,
                    speed: Speed::Theta(theta),
                    lp_ratio: Some(lp_ratio),
                    integration,
                };
                run_case(&v, &case, &|| false).unwrap().0
            };
            (
                model,
                theta,
                lp_ratio,
                row(Integration::Linearised),
                row(Integration::Reduced),
            )
        })
        .collect();
    let mut failures = Vec::new();
    for (model, theta, lp_ratio, direct, reduced) in &rows {
        let label = format!(
            "{} ϑ {theta:.2} Lp/L {lp_ratio} ({:?} modes)",
            model.name(),
            reduced.modes
        );
        if direct.status == CaseStatus::Unstable || reduced.status == CaseStatus::Unstable {
            assert_eq!(direct.status, reduced.status, "{label}");
            assert!(reduced.daf.girder_u3_050.is_none(), "{label}");
            let limit = reduced.stability_limit_theta.unwrap();
            assert!(*theta > limit, "{label}: past {limit}");
            println!("{label}: unstable (limit ϑ = {limit:.3})");
            continue;
        }
        assert_eq!(
            direct.status,
            CaseStatus::Ok,
            "{label}: {:?}",
            direct.message
        );
        assert_eq!(
            reduced.status,
            CaseStatus::Ok,
            "{label}: {:?}",
            reduced.message
        );
        let worst = every_daf(&direct.daf)
            .into_iter()
            .zip(every_daf(&reduced.daf))
            .map(|((name, a), (_, b))| (name, b.unwrap() / a.unwrap() - 1.0))
            .fold(
                ("", 0.0_f64),
                |w, (n, x)| if x.abs() > w.1.abs() { (n, x) } else { w },
            );
        println!("{label}: largest {} {:+.3} %", worst.0, 100.0 * worst.1);
        if worst.1.abs() >= 5e-3 && !excepted(*model, *theta) {
            failures.push(format!("{label}: {} {:+.3} %", worst.0, 100.0 * worst.1));
        }
    }
    failures
}

#[test]
#[ignore = "slow study: run in release with --ignored"]
fn modal_superposition_converges_with_the_number_of_modes() {
    // MFM at ϑ = 0.38: the largest difference of the six compared DAFs from the direct
    // solver shrinks as the cut-off rises (1, 2, 5 Hz, static correction on); without the
    // static correction (printed) the truncated modes' quasi-static part is missing.
    let v = Variant::new("paper-300", &[]).unwrap();
    let direct = linear_passage(&v, MassModel::Mfm, 0.38, Method::Direct, None);
    let direct = direct.dafs.unwrap();
    let largest = |d: [f64; 6]| d.iter().fold(0.0_f64, |m, x| m.max(x.abs()));
    let mut errors = Vec::new();
    for cutoff in [5.0, 2.0, 1.0] {
        let modal = linear_passage(&v, MassModel::Mfm, 0.38, Method::Modal, Some(cutoff));
        let d = differences(&direct, modal.dafs.as_ref().unwrap());
        println!(
            "cut-off {cutoff} Hz, {} modes: largest {:.3} % ({:?})",
            modal.modes.unwrap(),
            100.0 * largest(d),
            d.map(|x| (1e5 * x).round() / 1e3)
        );
        errors.push(largest(d));
    }
    assert!(errors[0] < errors[2], "no convergence: {errors:?}");
    assert!(errors[0] < 2.5e-3, "5 Hz: {:.3} %", 100.0 * errors[0]);
}

#[test]
#[ignore = "slow study: run in release with --ignored"]
fn both_hanger_measures_are_what_they_are_named() {
    // The largest per-hanger DAF (the paper's measure) is the largest of the distribution's
    // per-hanger values; the global one is the largest force over all hangers and times
    // over the largest quasi-static one; the first is never below the second.
    let v = Variant::new("paper-300", &[]).unwrap();
    let r = linear_passage(&v, MassModel::Mfm, 0.57, Method::Modal, None);
    let (d, dist) = (r.dafs.unwrap(), r.distributions.unwrap());
    let largest = |x: &[Option<f64>]| x.iter().flatten().copied().fold(f64::MIN, f64::max);
    assert_eq!(d.hanger_n_per_hanger_max, Some(largest(&dist.hanger_n)));
    assert_eq!(d.hanger_dn_per_hanger_max, Some(largest(&dist.hanger_dn)));
    let dead = &v.bridge.dead.hanger_forces;
    let peak = |samples: &[tiedarch::bridge::responses::Sample], offset: bool| {
        samples
            .iter()
            .flat_map(|s| s.hanger_n.iter().zip(dead))
            .map(|(n, n0)| (n - if offset { *n0 } else { 0.0 }).abs())
            .fold(0.0, f64::max)
    };
    for (global, offset) in [(d.hanger_n_max, false), (d.hanger_dn_max, true)] {
        let ratio = peak(&r.history, offset) / peak(&r.reference, offset);
        assert!(
            (global.unwrap() / ratio - 1.0).abs() < 1e-12,
            "{global:?} {ratio}"
        );
    }
    assert!(d.hanger_n_per_hanger_max >= d.hanger_n_max);
    assert!(d.hanger_dn_per_hanger_max >= d.hanger_dn_max);
}
