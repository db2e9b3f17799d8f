//! REPORT.md: our value beside every number the paper prints, with the difference and,
//! where it is large, the reason.

use super::Results;
use super::figures::{MODELS, PARAM_MODELS, Plan};
use super::plot::Figure;
use super::{Job, Outcome};
use crate::loads::moving_strip::MassModel;
use std::fmt::Write as _;

/// Table 1 (X1/L = 0.75) of the paper: per ϑ, (MFM, SA) for L_p/L = 0.25, 0.5, 0.75, 1.
pub const TABLE1: [[f64; 8]; 13] = [
    [0.08, 0.11, 1.50, 0.08, 1.12, 1.44, 1.82, 1.47],
    [4.82, 2.47, 5.21, 0.44, 1.79, 0.78, 6.43, 1.99],
    [1.27, 1.28, 2.32, 0.19, 7.50, 1.03, 1.89, 4.49],
    [7.31, 2.97, 16.23, 4.73, 8.54, 1.24, 17.54, 3.52],
    [7.26, 2.01, 18.12, 6.75, 35.21, 20.94, 5.21, 4.16],
    [7.37, 4.75, 16.50, 8.90, 35.57, 18.39, 40.37, 8.62],
    [7.60, 9.27, 14.49, 9.98, 35.98, 20.63, 29.01, 26.61],
    [5.22, 3.69, 12.45, 9.87, 29.35, 17.85, 41.33, 33.23],
    [2.19, 1.74, 7.15, 6.48, 25.34, 16.98, 46.05, 31.59],
    [6.42, 2.19, 3.19, 4.00, 20.09, 14.74, 46.44, 31.97],
    [8.66, 9.28, 5.09, 3.47, 10.72, 6.23, 40.53, 28.28],
    [0.33, 0.49, 9.48, 6.74, 1.29, 1.45, 31.88, 22.93],
    [7.32, 8.01, 14.04, 13.05, 2.68, 3.43, 23.50, 16.28],
];

/// Table 2 (midspan) of the paper, same layout (6.28 is the paper's value, not 2π).
#[allow(clippy::approx_constant)]
pub const TABLE2: [[f64; 8]; 13] = [
    [0.68, 0.67, 1.21, 1.44, 0.78, 0.56, 0.48, 0.91],
    [2.03, 1.18, 1.84, 3.23, 1.36, 1.78, 2.14, 3.53],
    [10.36, 8.30, 4.29, 6.50, 3.88, 5.26, 2.43, 3.67],
    [1.30, 5.13, 19.84, 22.04, 7.86, 7.60, 7.72, 4.26],
    [15.25, 6.28, 26.24, 26.53, 3.86, 3.17, 17.53, 13.46],
    [15.73, 7.83, 1.42, 6.07, 20.39, 11.83, 11.58, 10.32],
    [17.80, 10.57, 18.19, 7.63, 24.23, 15.31, 29.17, 20.05],
    [17.15, 12.97, 23.97, 14.07, 31.85, 23.08, 29.81, 20.82],
    [20.23, 17.80, 25.81, 17.50, 32.42, 25.55, 31.33, 18.16],
    [17.00, 15.54, 28.41, 21.31, 34.48, 27.89, 29.80, 23.10],
    [17.36, 16.20, 28.77, 23.69, 34.49, 28.48, 30.05, 28.94],
    [17.93, 15.84, 30.46, 25.10, 35.55, 29.95, 34.13, 31.09],
    [16.74, 16.71, 30.15, 26.43, 35.56, 30.45, 36.63, 33.16],
];

/// The paper's ϑ grid of Tables 1 and 2.
pub const PAPER_THETAS: [f64; 13] = [
    0.38, 0.57, 0.76, 0.95, 1.14, 1.33, 1.52, 1.71, 1.9, 2.09, 2.28, 2.47, 2.66,
];

fn f2(x: Option<f64>) -> String {
    x.map_or("-".into(), |v| format!("{v:.2}"))
}

/// A DAF cell: the value, `div.`, `unst.` or `fail`.
fn cell(o: Option<&Outcome>, value: fn(&Outcome) -> Option<f64>) -> String {
    match o {
        None => "-".into(),
        Some(o) if o.failed.is_some() => "fail".into(),
        Some(o) if o.diverged => "div.".into(),
        Some(o) if o.unstable => "unst.".into(),
        Some(o) => f2(value(o)),
    }
}

fn ok(o: Option<&Outcome>) -> Option<&Outcome> {
    o.filter(|o| o.failed.is_none() && !o.diverged && !o.unstable)
}

/// |Φ_ref − Φ_x| / Φ_ref · 100 (the paper's "percentage error" of a model against NSA).
fn pct(reference: Option<f64>, x: Option<f64>) -> Option<f64> {
    match (reference, x) {
        (Some(r), Some(x)) if r > 0.0 => Some((r - x).abs() / r * 100.0),
        _ => None,
    }
}

/// How the per-hanger DAF on the total force (paper Fig. 9) depends on the hanger's dead
/// force N_0: hanger by hanger (plane X2 = −B/2) of MFM at ϑ, N_0, Φ^N, Φ^ΔN and Φ^N were
/// N_0 doubled, (Φ^N N_st + N_0) / (N_st + N_0) with N_st its largest quasi-static force (the
/// live part unchanged, as in the linearised model).
fn hanger_sensitivity(w: &mut String, r: &Results, plan: &Plan, theta: Option<f64>) {
    let Some(t) = theta else { return };
    let Some(d) = ok(r.get(&plan.fig5(MassModel::Mfm, t))).and_then(|o| o.distributions.as_ref())
    else {
        return;
    };
    let dead = &r.base.bridge.dead.hanger_forces;
    let per_plane = d.hanger_n.len() / 2;
    let _ = writeln!(
        w,
        "How much the per-hanger measure owes to the small dead forces next to the knuckles \
         (MFM, ϑ = {t}, plane X2 = −B/2): Φ^N_i = max_t N_i / max_pos N_i,st tends to the \
         increment's Φ^ΔN_i as the dead force N_0,i falls, so the largest per-hanger DAF is that \
         of the hanger with the least dead force. The last column is Φ^N_i were N_0,i doubled, \
         (Φ^N_i N_i,st + N_0,i) / (N_i,st + N_0,i), the live part kept:\n"
    );
    let _ = writeln!(
        w,
        "| hanger | X1 [m] | N_0 [kN] | Φ^N | Φ^ΔN | Φ^N, N_0 doubled |"
    );
    let _ = writeln!(w, "|---|---|---|---|---|---|");
    let doubled = |i: usize| {
        let (n0, st) = (dead[i], d.hanger_n_static[i]);
        d.hanger_n[i].map(|phi| (phi * st + n0) / (st + n0))
    };
    for (i, h) in r.base.bridge.model.hangers[..per_plane].iter().enumerate() {
        let _ = writeln!(
            w,
            "| {} | {:.2} | {:.0} | {} | {} | {} |",
            i + 1,
            h.x1,
            dead[i] / 1e3,
            f2(d.hanger_n[i]),
            f2(d.hanger_dn[i]),
            f2(doubled(i))
        );
    }
    let plane = &d.hanger_n[..per_plane];
    let order = |a: &usize, b: &usize| {
        let v = |i: &usize| plane[*i].unwrap_or(f64::NEG_INFINITY);
        v(a).total_cmp(&v(b))
    };
    let Some(k) = (0..per_plane).max_by(order) else {
        return;
    };
    let other = (0..per_plane).filter(|&i| i != k).max_by(order);
    let _ = writeln!(
        w,
        "\nThe largest, {} at hanger {} ({:.0} kN dead), would be {} with its dead force doubled; \
         the largest of the other hangers' is {}{}.\n",
        f2(plane[k]),
        k + 1,
        dead[k] / 1e3,
        f2(doubled(k)),
        f2(other.and_then(|i| plane[i])),
        other.map_or(String::new(), |i| format!(
            " (hanger {}, {:.0} kN dead)",
            i + 1,
            dead[i] / 1e3
        ))
    );
}

/// The smallest and largest value over ϑ and where the largest is.
fn range(
    r: &Results,
    thetas: &[f64],
    job: impl Fn(f64) -> Job,
    value: fn(&Outcome) -> Option<f64>,
) -> Option<(f64, f64, f64)> {
    let vals: Vec<(f64, f64)> = thetas
        .iter()
        .filter_map(|&t| ok(r.get(&job(t))).and_then(value).map(|v| (t, v)))
        .collect();
    let lo = vals.iter().map(|v| v.1).fold(f64::INFINITY, f64::min);
    let (at, hi) =
        vals.iter().copied().fold(
            (f64::NAN, f64::NEG_INFINITY),
            |a, v| if v.1 > a.1 { v } else { a },
        );
    (!vals.is_empty()).then_some((lo, hi, at))
}

fn diverged_from(r: &Results, thetas: &[f64], job: impl Fn(f64) -> Job) -> Option<f64> {
    thetas
        .iter()
        .copied()
        .find(|&t| r.get(&job(t)).is_some_and(|o| o.diverged))
}

/// The lowest ϑ whose passage is past the stability limit, and that limit.
fn unstable_from(r: &Results, thetas: &[f64], job: impl Fn(f64) -> Job) -> Option<(f64, f64)> {
    thetas.iter().copied().find_map(|t| {
        r.get(&job(t))
            .filter(|o| o.unstable)
            .map(|o| (t, o.stability_limit_theta.unwrap_or(f64::NAN)))
    })
}

fn daf050(o: &Outcome) -> Option<f64> {
    o.daf.girder_u3_050
}
fn daf075(o: &Outcome) -> Option<f64> {
    o.daf.girder_u3_075
}

/// The speed per unit ϑ of the run, m/s (eq. 13 read literally).
fn speed_scale(plan: &Plan, r: &Results) -> f64 {
    r.get(&plan.fig5(MassModel::Mfm, plan.thetas[0]))
        .map_or(f64::NAN, |o| o.speed_mps / o.theta)
}

/// The report's text.
#[allow(clippy::too_many_lines)]
pub fn write(plan: &Plan, r: &Results, figs: &[Figure], compute_s: f64, total_s: f64) -> String {
    let mut s = String::new();
    let w = &mut s;
    let base_alpha = r
        .get(&plan.fig5(MassModel::Mfm, plan.thetas[0]))
        .map_or(f64::NAN, |o| o.alpha / o.theta);
    let _ = writeln!(
        w,
        "# tiedarch reproduces the paper: every figure and table beside the printed numbers\n"
    );
    let _ = writeln!(
        w,
        "Generated by `tiedarch paper --out DIR{}` (release, `--no-default-features`). Bridge: paper-300 \
         (spec `shared/spec/paper-bridge.md`, which wins over the paper where they differ). \
         {} passages, {} computed in this run, the rest from `DIR/cache/` (keyed by the resolved \
         scenario, model, ϑ, L_p/L, solver, crate version and cache schema). Passages {:.0} s, \
         whole run {:.0} s wall.{}{}\n",
        if plan.quick { " --quick" } else { "" },
        r.total,
        r.computed,
        compute_s,
        total_s,
        if r.missing > 0 {
            format!(
                " **{} passages were not run (drawn from the cache only); they are missing from the figures and tables.**",
                r.missing
            )
        } else {
            String::new()
        },
        if plan.quick {
            " **QUICK run: coarse mesh (2 girder and 2 rib elements per panel, 2 per hanger) and a 4-speed grid; numbers are indicative only.**"
        } else {
            ""
        }
    );
    let _ = writeln!(
        w,
        "Integration: Figs. 5-9 `{}`, Figs. 10-14 `{}` (`reduced`: the prestressed modes the \
         track line reaches below the default cut-off (6 f6 × 2^k, at least 6.5 c/L, 10 c/L for a \
         moving mass, 15 c/L for NSA's point terms) with the static correction, tangent frozen at the prestressed \
         state; `linearised`: the whole model by sparse LU with the same tangent; `nonlinear`: \
         Newton on the full tangent in every step; the reduced model's agreement with \
         `linearised` at the Fig. 5 speeds is the test \
         `the_reduced_model_agrees_with_the_direct_solver_at_the_fig5_speeds`: every DAF within \
         0.5 % for MFM, and for SA, NSA and NSA-C below the moving mass's stability \
         limit, SA above 770 m/s excepted). The speed is the paper's ϑ of eq. 13 read literally, c = {:.1} ϑ m/s; every \
         plot also marks α = c/(2 f1 L) = {:.3} ϑ along its top edge. Nothing is rescaled.\n",
        plan.solver_fig5.name(),
        plan.solver.name(),
        speed_scale(plan, r),
        base_alpha
    );
    let _ = writeln!(
        w,
        "Colours: MFM blue, SA green, NSA (the paper's) vermilion, NSA-C (the spec's consistent moving mass) purple, in every figure; in the parameter figures the shade and the marker are the parameter (lightest = first value). A cross on a panel's floor is a passage that diverged or, past the moving mass's stability limit, was not run (never drawn as a value).\n"
    );
    let _ = writeln!(w, "## Figures\n");
    for f in figs {
        let _ = writeln!(
            w,
            "- [{}]({}.png) ([SVG]({}.svg), [data]({}.csv))",
            f.title, f.stem, f.stem, f.stem
        );
    }

    // Fig. 4.
    let _ = writeln!(w, "\n## Fig. 4: modes\n");
    let _ = writeln!(w, "![Fig. 4](fig04_mode_shapes.png)\n");
    let _ = writeln!(
        w,
        "| mode | tiedarch [Hz] | class | paper [Hz] | difference |"
    );
    let _ = writeln!(w, "|---|---|---|---|---|");
    let modes = &r.base.facts.modes;
    let vertical: Vec<&crate::analyses::modal::Mode> =
        modes.iter().filter(|m| m.class.is_vertical()).collect();
    let paper_for = |i: usize| -> (String, String) {
        let Some(pos) = vertical.iter().position(|v| v.index == i) else {
            return (String::new(), String::new());
        };
        let paper = match pos {
            0 => Some(0.325),
            1 => Some(0.701),
            2 => Some(1.207),
            _ => None,
        };
        match paper {
            Some(p) => (
                format!("{p}"),
                format!("{:+.1} %", (modes[i - 1].frequency_hz / p - 1.0) * 100.0),
            ),
            None => (String::new(), String::new()),
        }
    };
    for m in modes.iter().take(9) {
        let (p, d) = paper_for(m.index);
        let _ = writeln!(
            w,
            "| {} | {:.4} | {} | {} | {} |",
            m.index,
            m.frequency_hz,
            m.class.name(),
            p,
            d
        );
    }
    let _ = writeln!(
        w,
        "\nThe paper's 0.325 Hz is matched by calibration (the spec's I2^G = 2.230 m⁴), its 0.701 \
         and 1.207 Hz by our second and third vertical modes. **The paper's 1.012 Hz has no \
         counterpart**: no vertical (or torsional) mode of this bridge lies between {:.3} and {:.3} Hz, \
         in our model as in the spec's independent one; the spec says not to tune for it (it may be \
         a mode of a different bracing or deck, which the paper does not describe). Our lowest mode \
         is the lateral sway of the arch ({:.3} Hz), which the paper does not show; its Fig. 4 shows \
         vertical shapes only.",
        vertical.get(1).map_or(f64::NAN, |m| m.frequency_hz),
        vertical.get(2).map_or(f64::NAN, |m| m.frequency_hz),
        modes.first().map_or(f64::NAN, |m| m.frequency_hz)
    );

    // Fig. 5.
    let _ = writeln!(w, "\n## Fig. 5: DAF of the girder displacement versus ϑ\n");
    let _ = writeln!(w, "![Fig. 5](fig05_daf_displacement.png)\n");
    let _ = writeln!(
        w,
        "| ϑ | α | MFM 0.50 | SA 0.50 | NSA 0.50 | NSA-C 0.50 | MFM 0.75 | SA 0.75 | NSA 0.75 | NSA-C 0.75 |"
    );
    let _ = writeln!(w, "|---|---|---|---|---|---|---|---|---|---|");
    for &t in &plan.thetas {
        let mut row = format!("| {t} | {:.2} |", t * base_alpha);
        for value in [daf050 as fn(&Outcome) -> Option<f64>, daf075] {
            for m in MODELS {
                let _ = write!(row, " {} |", cell(r.get(&plan.fig5(m, t)), value));
            }
        }
        let _ = writeln!(w, "{row}");
    }
    let _ = writeln!(
        w,
        "\n`div.`: the passage diverged (the run stops when the girder displacement exceeds ten times its largest static value, on NaN or when Newton fails). `unst.`: past the moving mass's stability limit with the whole span loaded (the strip covers the whole span): not run, since no DAF there is a design value.\n"
    );
    let _ = writeln!(w, "| | paper | tiedarch (literal ϑ) |");
    let _ = writeln!(w, "|---|---|---|");
    let mut printed = Vec::new();
    for (place, value, papers) in [
        (
            "midspan",
            daf050 as fn(&Outcome) -> Option<f64>,
            ["1.12-1.83", "1.27-1.93", "1.53-2.89"],
        ),
        (
            "X1/L = 0.75",
            daf075,
            ["1.20-2.18", "1.24-2.39", "1.69-2.86"],
        ),
    ] {
        for (i, m) in MODELS.into_iter().enumerate() {
            let name = format!("{place}, {}", m.name().to_uppercase());
            printed.push((
                name,
                m,
                value,
                papers.get(i).copied().unwrap_or("(not in the paper)"),
            ));
        }
    }
    for (name, m, value, paper) in printed {
        let ours = match range(r, &plan.thetas, |t| plan.fig5(m, t), value) {
            Some((lo, hi, at)) => format!(
                "{lo:.2}-{hi:.2}, largest at ϑ = {at} (α = {:.2})",
                at * base_alpha
            ),
            None => "none stable".into(),
        };
        let div = diverged_from(r, &plan.thetas, |t| plan.fig5(m, t))
            .map_or(String::new(), |t| format!("; diverged from ϑ = {t}"))
            + &unstable_from(r, &plan.thetas, |t| plan.fig5(m, t))
                .map_or(String::new(), |(t, limit)| {
                    format!("; past the stability limit (ϑ = {limit:.3}) from ϑ = {t}")
                });
        let _ = writeln!(w, "| {name} | {paper} | {ours}{div} |");
    }
    let mfm_peak = range(r, &plan.thetas, |t| plan.fig5(MassModel::Mfm, t), daf075).map(|v| v.2);
    let mfm_peak50 = range(r, &plan.thetas, |t| plan.fig5(MassModel::Mfm, t), daf050).map(|v| v.2);
    let _ = writeln!(
        w,
        "| resonance speed | ϑ ≈ 1.102 (NSA), 1.235 (MFM) | MFM peak at ϑ = {} (0.75 L), {} (0.5 L), on a grid of step {:.2} |",
        mfm_peak.map_or("-".into(), |v| format!("{v}")),
        mfm_peak50.map_or("-".into(), |v| format!("{v}")),
        plan.thetas.get(1).map_or(0.0, |b| b - plan.thetas[0])
    );
    let ratio = mfm_peak.map(|p| 1.235 / p);
    let nsa_stable = plan
        .thetas
        .iter()
        .copied()
        .filter(|&t| ok(r.get(&plan.fig5(MassModel::Nsa, t))).is_some())
        .fold(f64::NAN, f64::max);
    let limit = plan.thetas.iter().find_map(|&t| {
        r.get(&plan.fig5(MassModel::Nsa, t))
            .and_then(|o| o.stability_limit_theta)
    });
    let past = unstable_from(r, &plan.thetas, |t| plan.fig5(MassModel::Nsa, t))
        .map_or("-".into(), |(t, _)| t.to_string());
    let _ = writeln!(
        w,
        "\n**Speed scale (ambiguity of the paper).** Eq. 13 read literally makes the paper's lowest \
         ϑ = 0.38 already α = {:.2}, where a moving force amplifies by 1.7-1.9 (Frýba), while the paper \
         reports near-static values there. Our MFM/SA maxima are of the paper's size but sit at \
         ϑ ≈ {} (at X1/L = 0.75): the paper's MFM resonance 1.235 is {} times that, on our grid of \
         step 0.19; **the paper's curves look as if its ϑ axis were about 2.2 times ours** \
         (equivalently, as if its c per unit ϑ were about \
         313.2/2.2 ≈ 142 m/s). We keep eq. 13 as written, print α beside ϑ and never rescale; the \
         comparison of shapes below is made with that factor in mind.\n",
        plan.thetas[0] * base_alpha,
        mfm_peak.map_or("-".into(), |v| format!("{v}")),
        ratio.map_or("-".into(), |v| format!("{v:.2}"))
    );
    let _ = writeln!(
        w,
        "**NSA on the literal scale (finding).** The centripetal term acts like a compressive force \
         λc² over the loaded length; with the whole span loaded the frozen bridge loses stability at \
         ϑ = {} (c = {:.1} m/s; the reduced model's Rayleigh-Ritz estimate of the speed at which \
         K_T0 plus the centripetal stiffness stops being positive definite, README's \"The moving \
         mass's stability limit\"). Past it the strip of Fig. 5, as long as the span, leaves the \
         loaded bridge no stable equilibrium, so NSA and NSA-C are reported as such from ϑ = {past} and \
         not run: no DAF there is a design value (run anyway, the linearised passages grow without \
         bound or reach DAFs far above the paper's). The paper's NSA range 1.53-2.89 cannot be \
         reproduced on the literal scale; where NSA is stable (here up to ϑ = {nsa_stable}) it lies \
         above SA, the paper's qualitative finding.\n",
        limit.map_or("-".into(), |l| format!("{l:.3}")),
        limit.map_or(f64::NAN, |l| l * speed_scale(plan, r)),
    );

    // Fig. 6.
    let _ = writeln!(w, "## Fig. 6: time histories and spectra at X1/L = 0.75\n");
    let _ = writeln!(w, "![Fig. 6](fig06_time_histories.png)\n");
    let _ = writeln!(
        w,
        "| ϑ | α | MFM DAF 0.75 | MFM spectral peaks [Hz] | NSA | NSA-C DAF 0.75 | NSA-C spectral peaks [Hz] |"
    );
    let _ = writeln!(w, "|---|---|---|---|---|---|---|");
    let peaks = |o: Option<&Outcome>| {
        ok(o).map_or("-".into(), |o| {
            o.peaks
                .iter()
                .take(4)
                .map(|p| {
                    format!(
                        "{:.3}{}",
                        p.frequency_hz,
                        p.mode.map_or(String::new(), |m| format!(" (mode {m})"))
                    )
                })
                .collect::<Vec<_>>()
                .join(", ")
        })
    };
    for &t in &plan.fig6_thetas {
        let mfm = r.get(&plan.fig5(MassModel::Mfm, t));
        let nsa = r.get(&plan.fig5(MassModel::Nsa, t));
        let nsac = r.get(&plan.fig5(MassModel::NsaC, t));
        let nsa_text = match nsa {
            Some(o) if o.diverged => format!(
                "diverged at t = {:.2} s",
                o.diverged_at_s.unwrap_or(f64::NAN)
            ),
            Some(o) if o.unstable => "past the stability limit, not run".into(),
            o => format!("DAF {}", cell(o, daf075)),
        };
        let _ = writeln!(
            w,
            "| {t} | {:.2} | {} | {} | {} | {} | {} |",
            t * base_alpha,
            cell(mfm, daf075),
            peaks(mfm),
            nsa_text,
            cell(nsac, daf075),
            peaks(nsac)
        );
    }
    let _ = writeln!(
        w,
        "\nThe paper: at low and medium speeds the response is dominated by the fundamental 0.325 Hz; \
         at ϑ = 2.28 and 2.66 NSA shows peaks near 0.325, 0.701, 1.012 and 1.207 Hz. Ours: the MFM \
         spectra peak at the first vertical mode (0.325 Hz) at the lower speeds; at the highest \
         speeds the passage is shorter than one fundamental period and the spectra (resolution \
         1/T, a few tenths of a Hz) are broad. The paper's NSA cannot be shown beyond its divergence; \
         NSA-C, which stays bounded, carries its energy into the higher vertical modes (0.72, 1.20, \
         1.33 Hz), the paper's qualitative point, at much larger amplitudes.\n"
    );

    // Figs. 7-9.
    let _ = writeln!(w, "## Figs. 7, 8, 9: DAF distributions at high speeds\n");
    let _ = writeln!(
        w,
        "![Fig. 7](fig07_girder_distributions.png)\n\n![Fig. 8](fig08_arch_distributions.png)\n\n![Fig. 9](fig09_hanger_distributions.png)\n"
    );
    type V = fn(&Outcome) -> Option<f64>;
    let q: [(&str, V); 6] = [
        ("girder M2", |o| o.daf.girder_m2_max),
        ("arch M2", |o| o.daf.arch_m2_max),
        ("girder N", |o| o.daf.girder_n_max),
        ("arch N", |o| o.daf.arch_n_max),
        (
            "hanger force (total), largest per-hanger DAF (the paper's measure)",
            |o| o.daf.hanger_n_per_hanger_max,
        ),
        (
            "hanger force (total), largest force over largest static",
            |o| o.daf.hanger_n_max,
        ),
    ];
    let best = |m: MassModel, v: V| -> Option<(f64, f64)> {
        plan.high_thetas
            .iter()
            .filter_map(|&t| ok(r.get(&plan.fig5(m, t))).and_then(v).map(|x| (x, t)))
            .fold(None, |a: Option<(f64, f64)>, b| {
                if a.is_none_or(|a| b.0 > a.0) {
                    Some(b)
                } else {
                    a
                }
            })
    };
    let _ = writeln!(
        w,
        "Largest DAF over the member and over ϑ ∈ {{{}}} (ϑ of the largest in brackets):\n",
        plan.high_thetas
            .iter()
            .map(|t| t.to_string())
            .collect::<Vec<_>>()
            .join(", ")
    );
    let _ = writeln!(w, "| quantity | MFM | SA | NSA | NSA-C |");
    let _ = writeln!(w, "|---|---|---|---|---|");
    for (name, v) in q {
        let cells: Vec<String> = MODELS
            .iter()
            .map(|&m| best(m, v).map_or("div.".into(), |(x, t)| format!("{x:.2} ({t})")))
            .collect();
        let _ = writeln!(w, "| {name} | {} |", cells.join(" | "));
    }
    let _ = writeln!(
        w,
        "\nThe paper's printed differences of NSA against MFM and SA (|Φ_NSA − Φ_X|/Φ_NSA), beside ours. NSA is stable only at the lowest of these speeds, so ours are given against NSA where it exists and against NSA-C:\n"
    );
    let _ = writeln!(
        w,
        "| quantity | paper: vs MFM | paper: vs SA | ours: NSA vs MFM | NSA vs SA | NSA-C vs MFM | NSA-C vs SA |"
    );
    let _ = writeln!(w, "|---|---|---|---|---|---|---|");
    let printed = [
        (
            "girder M2",
            q[0].1,
            "28.69 %",
            "27.5 % (or 24.21 %, see below)",
        ),
        ("arch M2", q[1].1, "24.21 % (or 27.5 %)", "22.88 %"),
        ("girder N", q[2].1, "11.22 %", "8.42 %"),
        ("arch N", q[3].1, "21.33 %", "16.66 %"),
        ("hanger force", q[4].1, "6.75 %", "8.10 %"),
    ];
    for (name, v, pm, ps) in printed {
        let g = |m| best(m, v).map(|x| x.0);
        let p = |a, b| pct(g(a), g(b)).map_or("-".into(), |x| format!("{x:.1} %"));
        let _ = writeln!(
            w,
            "| {name} | {pm} | {ps} | {} | {} | {} | {} |",
            p(MassModel::Nsa, MassModel::Mfm),
            p(MassModel::Nsa, MassModel::Sa),
            p(MassModel::NsaC, MassModel::Mfm),
            p(MassModel::NsaC, MassModel::Sa)
        );
    }
    let _ = writeln!(
        w,
        "\nThe paper's \"[28.69/27.5] or [24.21/22.88] for the MFM and SA\" is ambiguous (girder/arch per model, or MFM/SA per member); both readings are listed.\n"
    );
    let largest = |v: V| -> String {
        MODELS
            .iter()
            .map(|&m| {
                best(m, v).map_or(format!("{} div.", m.name().to_uppercase()), |(x, t)| {
                    format!("{} {x:.2} (ϑ = {t})", m.name().to_uppercase())
                })
            })
            .collect::<Vec<_>>()
            .join(", ")
    };
    let _ = writeln!(
        w,
        "**Largest hanger DAF on the total force, as the paper measures it (the largest of the \
         per-hanger DAFs of Fig. 9): paper 1.49; ours {}.** The ratio of the largest force over all \
         hangers to the largest quasi-static one is far smaller: {}, since the hangers that carry \
         the largest forces carry mostly post-tensioning. NSA-C's values above ϑ ≈ 0.55 (here and \
         in every force above) belong to a bridge past the centripetal stability limit of its \
         frozen tangent during the transit: bounded, but not design values.\n",
        largest(q[4].1),
        largest(q[5].1)
    );
    hanger_sensitivity(w, r, plan, best(MassModel::Mfm, q[4].1).map(|(_, t)| t));
    let _ = writeln!(
        w,
        "**Girder versus arch bending (paper: the girder's M2 DAF exceeds the arch's by 44 %, 45 %, 47 % for MFM, SA, NSA).** Ours, (Φ_M2G − Φ_M2A)/Φ_M2G at the speed of the girder's largest:\n"
    );
    let _ = writeln!(w, "| model | girder M2 DAF | arch M2 DAF | difference |");
    let _ = writeln!(w, "|---|---|---|---|");
    let _ = writeln!(
        w,
        "(Finding: in our model the girder's and the arch's largest M2 DAFs agree within a few per cent; the hangers impose nearly the same deflected shape on both. The paper's 44-47 % is not reproduced; its definition of the difference is not stated.)\n"
    );
    for (m, paper) in MODELS.iter().zip(["44 %", "45 %", "47 %", "-"]) {
        let g = best(*m, q[0].1);
        let a = best(*m, q[1].1).map(|x| x.0);
        let d = pct(g.map(|x| x.0), a);
        let _ = writeln!(
            w,
            "| {} (paper {paper}) | {} | {} | {} |",
            m.name().to_uppercase(),
            f2(g.map(|x| x.0)),
            f2(a),
            d.map_or("-".into(), |x| format!(
                "{:+.0} %",
                if g.map(|x| x.0) >= a { x } else { -x }
            ))
        );
    }

    // Fig. 10, Tables 1-2.
    let _ = writeln!(w, "\n## Fig. 10, Tables 1 and 2: the strip length L_p/L\n");
    let _ = writeln!(w, "![Fig. 10](fig10_strip_length.png)\n");
    for (name, table, value) in [
        (
            "Table 1 (X1/L = 0.75)",
            &TABLE1,
            daf075 as fn(&Outcome) -> Option<f64>,
        ),
        ("Table 2 (midspan)", &TABLE2, daf050),
    ] {
        for (reference, rname) in [
            (MassModel::Nsa, "NSA (the paper's reference)"),
            (MassModel::NsaC, "NSA-C (the consistent model)"),
        ] {
            let _ = writeln!(
                w,
                "**{name}: |Φ_ref − Φ_X|/Φ_ref in %, ref = {rname}; each cell paper / ours** (`div.`: the reference diverged):\n"
            );
            let mut head = String::from("| ϑ |");
            let mut rule = String::from("|---|");
            for lp in &plan.lps {
                let _ = write!(head, " L_p/L={lp} MFM | SA |");
                rule.push_str("---|---|");
            }
            let _ = writeln!(w, "{head}\n{rule}");
            for &t in &plan.thetas {
                let row_paper = PAPER_THETAS
                    .iter()
                    .position(|p| (p - t).abs() < 1e-6)
                    .map(|i| table[i]);
                let mut row = format!("| {t} |");
                for lp in &plan.lps {
                    let col = [0.25, 0.5, 0.75, 1.0]
                        .iter()
                        .position(|x| (x - lp).abs() < 1e-9);
                    let refo = r.get(&plan.fig10(reference, t, *lp));
                    for (k, m) in [MassModel::Mfm, MassModel::Sa].iter().enumerate() {
                        let paper = match (row_paper, col) {
                            (Some(rp), Some(c)) => format!("{:.2}", rp[2 * c + k]),
                            _ => "-".into(),
                        };
                        let ours = match refo {
                            Some(o) if o.diverged => "div.".into(),
                            Some(o) if o.failed.is_some() => "fail".into(),
                            _ => pct(
                                ok(refo).and_then(value),
                                ok(r.get(&plan.fig10(*m, t, *lp))).and_then(value),
                            )
                            .map_or("-".into(), |x| format!("{x:.1}")),
                        };
                        let _ = write!(row, " {paper} / {ours} |");
                    }
                }
                let _ = writeln!(w, "{row}");
            }
            let _ = writeln!(w);
        }
    }
    let _ = writeln!(
        w,
        "The paper's tables compare against an NSA that is stable at every speed; ours diverges at the \
         higher speeds for the longer strips on the literal scale (`div.` cells), so the comparison \
         against NSA exists at the lower speeds only; the NSA-C tables show the size of the moving-mass effect where our \
         consistent model stays bounded. At ϑ = 0.38-0.57 the paper's differences are a few per cent; \
         ours are larger because on the literal scale these speeds are already past α ≈ 0.6.\n"
    );

    // Figs. 11-14.
    let _ = writeln!(w, "## Figs. 11, 12: the bending stiffness ratio εF\n");
    let _ = writeln!(
        w,
        "![Fig. 11](fig11_eps_f_displacement.png)\n\n![Fig. 12](fig12_eps_f_forces.png)\n"
    );
    let param_table = |w: &mut String,
                       label: &str,
                       values: &[String],
                       job: &dyn Fn(usize, MassModel, f64) -> Job,
                       qs: &[(&str, V)]| {
        let _ = writeln!(
            w,
            "Largest DAF over ϑ (ϑ of the largest; `fail`: the variant could not be built; the f1 is the variant's first vertical frequency):\n"
        );
        let mut head = format!("| {label} | f1 [Hz] |");
        let mut rule = String::from("|---|---|");
        for (qn, _) in qs {
            for m in PARAM_MODELS {
                let _ = write!(head, " {qn} {} |", m.name().to_uppercase());
                rule.push_str("---|");
            }
        }
        let _ = writeln!(w, "{head}\n{rule}");
        let mut failures = Vec::new();
        for (i, v) in values.iter().enumerate() {
            let f1 = plan.thetas.iter().find_map(|&t| {
                r.get(&job(i, MassModel::Mfm, t))
                    .filter(|o| o.failed.is_none())
                    .map(|o| o.f1_hz)
            });
            let failed = plan.thetas.iter().find_map(|&t| {
                r.get(&job(i, MassModel::Mfm, t))
                    .and_then(|o| o.failed.clone())
            });
            let mut row = format!(
                "| {v} | {} |",
                f1.map_or("fail".into(), |f| format!("{f:.3}"))
            );
            for (_, q) in qs {
                for m in PARAM_MODELS {
                    let c = if failed.is_some() {
                        "fail".to_string()
                    } else {
                        let b = range(r, &plan.param_thetas, |t| job(i, m, t), *q);
                        let d = diverged_from(r, &plan.param_thetas, |t| job(i, m, t));
                        format!(
                            "{}{}",
                            b.map_or("-".into(), |(_, hi, at)| format!("{hi:.2} ({at})")),
                            d.map_or(String::new(), |t| format!(", div. ≥ {t}"))
                        )
                    };
                    let _ = write!(row, " {c} |");
                }
            }
            let _ = writeln!(w, "{row}");
            if let Some(f) = failed {
                failures.push(format!("{label} = {v}: {f}"));
            }
        }
        let _ = writeln!(w);
        for f in failures {
            let _ = writeln!(w, "- {f}");
        }
        let _ = writeln!(w);
    };
    let ef: Vec<String> = plan.eps_f.iter().map(|e| format!("{e:.2}")).collect();
    param_table(
        w,
        "εF",
        &ef,
        &|i, m, t| plan.fig11(m, t, plan.eps_f[i]),
        &[
            ("U3 0.75", daf075),
            ("crown", |o| o.daf.arch_u3_crown),
            ("girder M2", q[0].1),
            ("arch M2", q[1].1),
        ],
    );
    let _ = writeln!(
        w,
        "The paper: low εF (girder-dominated) strongly reduces the amplification; high εF (arch-dominated) \
         gives notable amplification at 0.6 ≤ ϑ ≤ 1.1 and at high speeds. Compare the MFM and NSA-C \
         columns across εF above (NSA diverges on the literal scale as in Fig. 5). **εF = 0.05 has no \
         stable dead-load state with the spec's sections (finding)**: the whole-load Newton of the \
         zero configuration fails there (the post-tensioning Jacobian is nearly singular at the trial \
         stresses: smallest singular value 1.1e-14 m/Pa against 2.3e-10, so its first step asks for \
         1.5 TPa); load stepping reaches the zero configuration, but holding every anchor at zero \
         (eq. 1-2) then needs the end hangers in compression (hanger 1: −27 310 kN). The \
         post-tensioning the method needs grows without bound as εF falls toward 0.05 (hanger 1: \
         2.7 GPa at εF = 0.10, 9.0 GPa at 0.06, 18.4 GPa at 0.055, −34 GPa at 0.05, past the pole), \
         and hanger 2 is in compression already from εF = 0.07 (−226 kN; −1 092 kN at 0.06). A cable \
         cannot carry compression, and a compressed hanger makes K_T0 indefinite, so such a variant \
         is refused as unstable, with the hangers named (the `fail` row).\n"
    );
    let _ = writeln!(
        w,
        "## Figs. 13, 14: the number of hangers m (εF = 0.15, εA = 1.5)\n"
    );
    let _ = writeln!(
        w,
        "![Fig. 13](fig13_hangers_force.png)\n\n![Fig. 14](fig14_hangers_moment.png)\n"
    );
    let ms: Vec<String> = plan.hangers.iter().map(|m| m.to_string()).collect();
    param_table(
        w,
        "m",
        &ms,
        &|i, m, t| plan.fig13(m, t, plan.hangers[i]),
        &[
            ("hanger", q[4].1),
            ("hanger Δ", |o| o.daf.hanger_dn_per_hanger_max),
            ("girder M2", q[0].1),
        ],
    );
    let _ = writeln!(
        w,
        "The paper: more hangers reduce the DAFs of hanger force and girder moment, mostly at high \
         speeds; at low speeds m hardly matters. The paper's Figs. 13 and 14 are read here as the \
         largest DAF versus ϑ per m, for the hangers the largest per-hanger DAF as in Fig. 9 (their text also speaks of a distribution along the girder; the \
         distributions of every passage are in the cache and in Figs. 7-9 for paper-300).\n"
    );
    let bad_m: Vec<String> = plan
        .hangers
        .iter()
        .filter(|&&h| {
            plan.param_thetas.iter().any(|&t| {
                r.get(&plan.fig13(MassModel::Mfm, t, h))
                    .is_some_and(|o| o.failed.is_some() || o.diverged)
            })
        })
        .map(|h| h.to_string())
        .collect();
    if !bad_m.is_empty() {
        let _ = writeln!(
            w,
            "**m = {} with εF = 0.15, εA = 1.5 have no stable dead-load state (finding)**: holding every \
             anchor at zero (eq. 1-2) puts hanger 2 in compression (−253 kN with m = 19, −911 kN with \
             m = 23): the rigid knuckle passes the ribs' end moment into the girder, whose first panels \
             get shorter as m grows, until the second anchor's share turns negative. The compressed \
             hanger's chain of cable elements gives K_T0 negative eigenvalues (ω² = −6 930 (rad/s)² \
             with m = 19, −41 567 with m = 23, its highest string mode), which is why every passage, \
             even the moving force, grew without bound within 15-25 steps before these variants were \
             refused when built (the `fail` rows, with the hangers named).\n",
            bad_m.join(", ")
        );
    }
    let _ = writeln!(w, "## What is not reproduced, and why\n");
    let _ = writeln!(
        w,
        "- The speed scale: the paper's ϑ axis cannot be matched literally (spec \"Calibration\"); its curves look ~2.2× stretched against ours.\n- The paper's NSA at ϑ ≥ 0.76 (ours diverges there on the literal scale; NSA-C is shown beside it).\n- The 1.012 Hz mode (no such mode in this bridge).\n- εF = 0.05 and, with εF = 0.15 and εA = 1.5, m = 19 and 23: with the spec's sections their zero configurations need compressed hangers, so they have no stable dead-load state (see above)."
    );
    s
}
