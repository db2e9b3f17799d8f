//! REPORT.md: our value beside every number the paper prints, with the difference and,
//! where it is large, the reason.

use super::Results;
use super::figures::{
    FIG13_EPS_A, FIG13_EPS_F, MODELS, PARAM_MODELS, Plan, Value, arch_m2, arch_n, crown, daf050,
    daf075, fig13_stiffness, girder_m2, girder_n, hanger_increment, hanger_total,
};
use super::plot::Figure;
use super::{Failure, Job, Outcome};
use crate::error::{CompressedHanger, Instability};
use crate::loads::moving_strip::MassModel;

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

/// The paper's vertical frequencies of Fig. 4 that our first three vertical modes match, Hz.
pub const PAPER_MATCHED_HZ: [f64; 3] = [0.325, 0.701, 1.207];
/// The paper's Fig. 4 frequency with no counterpart in this bridge, Hz.
pub const PAPER_UNMATCHED_HZ: f64 = 1.012;
/// The paper's resonance speeds on its ϑ axis: NSA, MFM.
pub const PAPER_RESONANCE: [f64; 2] = [1.102, 1.235];
/// The paper's Fig. 5 DAF ranges (MFM, SA, NSA) at midspan and at X1/L = 0.75.
const PAPER_FIG5_RANGES: [[(f64, f64); 3]; 2] = [
    [(1.12, 1.83), (1.27, 1.93), (1.53, 2.89)],
    [(1.20, 2.18), (1.24, 2.39), (1.69, 2.86)],
];
/// The paper's largest hanger DAF on the total force (Fig. 9).
const PAPER_HANGER_DAF: f64 = 1.49;
/// By how much the paper's girder M2 DAF exceeds the arch's, % (MFM, SA, NSA).
const PAPER_GIRDER_OVER_ARCH_PCT: [f64; 3] = [44.0, 45.0, 47.0];

/// A block of the report; [`render`] writes them as Markdown, one blank line apart.
enum Block {
    /// A heading of a level (`#` count) and its text.
    Heading(usize, String),
    /// A paragraph.
    Text(String),
    /// An image: its alt text and file.
    Image(String, String),
    /// A table: its head and rows of cells.
    Table(Vec<String>, Vec<Vec<String>>),
    /// A bulleted list (nothing where empty).
    List(Vec<String>),
}

impl Block {
    fn heading(level: usize, text: impl Into<String>) -> Self {
        Self::Heading(level, text.into())
    }

    fn text(text: impl Into<String>) -> Self {
        Self::Text(text.into())
    }

    fn image(alt: impl Into<String>, file: impl Into<String>) -> Self {
        Self::Image(alt.into(), file.into())
    }

    fn table(head: &[&str], rows: Vec<Vec<String>>) -> Self {
        Self::Table(head.iter().map(|h| (*h).to_string()).collect(), rows)
    }

    /// The block's Markdown, each line ended; `None` for an empty list.
    fn markdown(&self) -> Option<String> {
        let row = |cells: &[String]| format!("| {} |\n", cells.join(" | "));
        Some(match self {
            Self::Heading(level, text) => format!("{} {text}\n", "#".repeat(*level)),
            Self::Text(text) => format!("{text}\n"),
            Self::Image(alt, file) => format!("![{alt}]({file})\n"),
            Self::Table(head, rows) => {
                // An empty head cell is one space wide.
                let mut out = String::from("|");
                for h in head {
                    out.push_str(&if h.is_empty() {
                        " |".into()
                    } else {
                        format!(" {h} |")
                    });
                }
                out.push('\n');
                out.push_str(&"|---".repeat(head.len()));
                out.push_str("|\n");
                rows.iter().for_each(|r| out.push_str(&row(r)));
                out
            }
            Self::List(items) if items.is_empty() => return None,
            Self::List(items) => items.iter().map(|i| format!("- {i}\n")).collect(),
        })
    }
}

/// The one writer: every block's Markdown, one blank line between blocks.
fn render(blocks: &[Block]) -> String {
    blocks
        .iter()
        .filter_map(Block::markdown)
        .collect::<Vec<_>>()
        .join("\n")
}

fn f2(x: Option<f64>) -> String {
    x.map_or("-".into(), |v| format!("{v:.2}"))
}

/// A DAF cell: the value, `div.`, `unst.` or `fail`.
fn cell(o: Option<&Outcome>, value: Value) -> String {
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

/// The largest force over all hangers over the largest quasi-static one.
fn hanger_largest(o: &Outcome) -> Option<f64> {
    o.daf.hanger_n_max
}

/// The member forces of Figs. 7-9: the name in the report and the value.
const FORCES: [(&str, Value); 6] = [
    ("girder M2", girder_m2),
    ("arch M2", arch_m2),
    ("girder N", girder_n),
    ("arch N", arch_n),
    (
        "hanger force (total), largest per-hanger DAF (the paper's measure)",
        hanger_total,
    ),
    (
        "hanger force (total), largest force over largest static",
        hanger_largest,
    ),
];

/// The smallest and largest value over ϑ and where the largest is.
fn range(
    r: &Results,
    thetas: &[f64],
    job: impl Fn(f64) -> Job,
    value: Value,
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

/// What every section reads: the plan, the results and the run's speed scale.
struct Context<'a> {
    plan: &'a Plan,
    r: &'a Results,
    /// α per unit ϑ of paper-300 (α = c/(2 f1 L)).
    alpha_per_theta: f64,
    /// c per unit ϑ, m/s (eq. 13 read literally).
    speed_per_theta: f64,
}

impl<'a> Context<'a> {
    fn new(plan: &'a Plan, r: &'a Results) -> Self {
        let first = r.get(&plan.fig5(MassModel::Mfm, plan.thetas[0]));
        Self {
            plan,
            r,
            alpha_per_theta: first.map_or(f64::NAN, |o| o.alpha / o.theta),
            speed_per_theta: first.map_or(f64::NAN, |o| o.speed_mps / o.theta),
        }
    }

    /// The Fig. 5 passage of a model at ϑ.
    fn fig5(&self, m: MassModel, t: f64) -> Option<&'a Outcome> {
        self.r.get(&self.plan.fig5(m, t))
    }

    /// The range of a model's Fig. 5 value over ϑ (smallest, largest, ϑ of the largest).
    fn fig5_range(&self, m: MassModel, value: Value) -> Option<(f64, f64, f64)> {
        range(self.r, &self.plan.thetas, |t| self.plan.fig5(m, t), value)
    }

    /// The moving mass's stability limit of a model's Fig. 5 passages, as ϑ.
    fn stability_limit(&self, m: MassModel) -> Option<f64> {
        self.plan
            .thetas
            .iter()
            .find_map(|&t| self.fig5(m, t).and_then(|o| o.stability_limit_theta))
    }

    /// The step of the ϑ grid.
    fn theta_step(&self) -> f64 {
        let t = &self.plan.thetas;
        t.get(1).map_or(0.0, |b| b - t[0])
    }

    /// What a model shows where it has no value over the Figs. 7-9 speeds: `unst.` where
    /// every one is past the moving mass's stability limit, else `div.`.
    fn none_label(&self, m: MassModel) -> &'static str {
        let unstable = |&t: &f64| self.fig5(m, t).is_some_and(|o| o.unstable);
        if self.plan.high_thetas.iter().all(unstable) {
            "unst."
        } else {
            "div."
        }
    }

    /// The largest value of a model over the Figs. 7-9 speeds, and its ϑ.
    fn best(&self, m: MassModel, v: Value) -> Option<(f64, f64)> {
        self.plan
            .high_thetas
            .iter()
            .filter_map(|&t| ok(self.fig5(m, t)).and_then(v).map(|x| (x, t)))
            .fold(None, |a: Option<(f64, f64)>, b| {
                if a.is_none_or(|a| b.0 > a.0) {
                    Some(b)
                } else {
                    a
                }
            })
    }

    /// The paper's MFM resonance over the ϑ of our MFM peak at X1/L = 0.75 (how far the
    /// paper's ϑ axis looks stretched against ours).
    fn stretch(&self) -> Option<f64> {
        self.fig5_range(MassModel::Mfm, daf075)
            .map(|v| PAPER_RESONANCE[1] / v.2)
    }

    /// The parameter values of a study whose variant could not be built.
    fn failed<T: Copy>(&self, values: &[T], job: impl Fn(MassModel, f64, T) -> Job) -> Vec<T> {
        values
            .iter()
            .copied()
            .filter(|&v| {
                self.plan.param_thetas.iter().any(|&t| {
                    self.r
                        .get(&job(MassModel::Mfm, t, v))
                        .is_some_and(|o| o.failed.is_some() || o.diverged)
                })
            })
            .collect()
    }

    /// The most compressed hanger of the first half of the span (the bridges are
    /// symmetric) of every value whose variant was refused for compressed hangers, from its
    /// typed failure, with the value.
    fn most_compressed<T: Copy>(
        &self,
        values: &[T],
        job: impl Fn(MassModel, f64, T) -> Job,
    ) -> Vec<(T, CompressedHanger)> {
        values
            .iter()
            .filter_map(|&v| {
                let hangers = self.plan.param_thetas.iter().find_map(|&t| {
                    match &self.r.get(&job(MassModel::Mfm, t, v))?.failed {
                        Some(Failure::Unstable(Instability::CompressedHangers {
                            hangers, ..
                        })) => Some(hangers),
                        _ => None,
                    }
                })?;
                hangers[..hangers.len().div_ceil(2)]
                    .iter()
                    .min_by(|a, b| a.force_n.total_cmp(&b.force_n))
                    .map(|h| (v, h.clone()))
            })
            .collect()
    }

    /// The εF values without a stable dead-load state, as written in the report.
    fn failed_eps_f(&self) -> Vec<String> {
        let plan = self.plan;
        self.failed(&plan.eps_f, |m, t, e| plan.fig11(m, t, e))
            .iter()
            .map(|e| format!("{e:.2}"))
            .collect()
    }

    /// The numbers of hangers without a stable dead-load state.
    fn failed_hangers(&self) -> Vec<String> {
        let plan = self.plan;
        self.failed(&plan.hangers, |m, t, h| plan.fig13(m, t, h))
            .iter()
            .map(|h| h.to_string())
            .collect()
    }

    /// [`Self::most_compressed`] of the εF values, each written as in the report.
    fn compressed_eps_f(&self) -> Vec<(String, CompressedHanger)> {
        let plan = self.plan;
        self.most_compressed(&plan.eps_f, |m, t, e| plan.fig11(m, t, e))
            .into_iter()
            .map(|(e, h)| (format!("{e:.2}"), h))
            .collect()
    }

    /// [`Self::most_compressed`] of the numbers of hangers.
    fn compressed_hangers(&self) -> Vec<(String, CompressedHanger)> {
        let plan = self.plan;
        self.most_compressed(&plan.hangers, |m, t, h| plan.fig13(m, t, h))
            .into_iter()
            .map(|(m, h)| (m.to_string(), h))
            .collect()
    }
}

/// The hanger number the compressed hangers `found` (each with its parameter value) share,
/// if they share one.
fn shared_number(found: &[(String, CompressedHanger)]) -> Option<usize> {
    let first = found.first()?.1.number;
    found
        .iter()
        .all(|(_, h)| h.number == first)
        .then_some(first)
}

/// The compressed hangers `found` in words: `−253 kN with m = 19, −911 kN with m = 23` where
/// they share a number (`with` the parameter's words before its value), else each named.
fn compressed_in_words(found: &[(String, CompressedHanger)], with: &str) -> String {
    let shared = shared_number(found);
    let parts: Vec<String> = found
        .iter()
        .map(|(v, h)| {
            let named = if shared.is_some() {
                String::new()
            } else {
                format!("hanger {}: ", h.number)
            };
            format!("{named}{} kN {with}{v}", kilonewtons(h.force_n))
        })
        .collect();
    parts.join(if shared.is_some() { ", " } else { "; " })
}

/// The n-th in words (the anchors' order along the span).
fn ordinal(n: usize) -> String {
    match n {
        1 => "first".into(),
        2 => "second".into(),
        3 => "third".into(),
        n => format!("{n}th"),
    }
}

/// A force in kN as the report's prose writes it: whole kN, a minus sign, thousands
/// apart (−27 310).
fn kilonewtons(force_n: f64) -> String {
    let whole = format!("{:.0}", (force_n / 1e3).abs());
    let digits = whole.len();
    let mut grouped = String::new();
    for (i, c) in whole.chars().enumerate() {
        if i > 0 && (digits - i) % 3 == 0 {
            grouped.push(' ');
        }
        grouped.push(c);
    }
    if force_n < 0.0 && whole != "0" {
        format!("−{grouped}")
    } else {
        grouped
    }
}

/// `a, b and c`.
fn and_list(items: &[String]) -> String {
    match items {
        [] => String::new(),
        [one] => one.clone(),
        [rest @ .., last] => format!("{} and {last}", rest.join(", ")),
    }
}

/// The title, how the report was made, the integration and the colours, the list of figures.
fn preamble(c: &Context, figs: &[Figure], compute_s: f64, total_s: f64) -> Vec<Block> {
    use crate::solvers::reduced::{
        CROSSING_MULTIPLE, DEFAULT_CUTOFF_OVER_SIXTH, MASS_CROSSING_MULTIPLE,
        POINT_TERMS_CROSSING_MULTIPLE,
    };
    let (plan, r) = (c.plan, c.r);
    let missing = if r.missing > 0 {
        format!(
            " **{} passages were not run (drawn from the cache only); they are missing from the figures and tables.**",
            r.missing
        )
    } else {
        String::new()
    };
    let quick = if plan.quick {
        format!(
            " **QUICK run: coarse mesh ({} girder and {} rib elements per panel, {} per hanger) and a {}-speed grid; numbers are indicative only.**",
            plan.mesh_value("mesh.girder_per_panel"),
            plan.mesh_value("mesh.arch_per_panel"),
            plan.mesh_value("mesh.hanger_elements"),
            plan.thetas.len()
        )
    } else {
        String::new()
    };
    vec![
        Block::heading(
            1,
            "tiedarch reproduces the paper: every figure and table beside the printed numbers",
        ),
        Block::text(format!(
            "Generated by `tiedarch paper --out DIR{}` (release, `--no-default-features`). Bridge: paper-300 \
             (spec `shared/spec/paper-bridge.md`, which wins over the paper where they differ). \
             {} passages, {} computed in this run, the rest from `DIR/cache/` (keyed by the resolved \
             scenario, model, ϑ, L_p/L, solver, crate version and cache schema). Passages {compute_s:.0} s, \
             whole run {total_s:.0} s wall.{missing}{quick}",
            if plan.quick { " --quick" } else { "" },
            r.total,
            r.computed,
        )),
        Block::text(format!(
            "Integration: Figs. 5-9 `{}`, Figs. 10-14 `{}` (`reduced`: the prestressed modes the \
             track line reaches below the default cut-off ({DEFAULT_CUTOFF_OVER_SIXTH} f6 × 2^k, at least \
             {CROSSING_MULTIPLE} c/L, {MASS_CROSSING_MULTIPLE} c/L for a moving mass, \
             {POINT_TERMS_CROSSING_MULTIPLE} c/L for NSA's point terms) with the static correction, tangent frozen at the prestressed \
             state; `linearised`: the whole model by sparse LU with the same tangent; `nonlinear`: \
             Newton on the full tangent in every step; the reduced model's agreement with \
             `linearised` at the Fig. 5 speeds is the test \
             `the_reduced_model_agrees_with_the_direct_solver_at_the_fig5_speeds`: every DAF within \
             0.5 % for MFM, and for SA, NSA and NSA-C below the moving mass's stability \
             limit, SA above 770 m/s excepted). The speed is the paper's ϑ of eq. 13 read literally, c = {:.1} ϑ m/s; every \
             plot also marks α = c/(2 f1 L) = {:.3} ϑ along its top edge. Nothing is rescaled.",
            plan.solver_fig5.name(),
            plan.solver.name(),
            c.speed_per_theta,
            c.alpha_per_theta
        )),
        Block::text(
            "Colours: MFM blue, SA green, NSA (the paper's) vermilion, NSA-C (the spec's consistent moving mass) purple, in every figure; in the parameter figures the shade and the marker are the parameter (lightest = first value). A cross on a panel's floor is a passage that diverged or, past the moving mass's stability limit, was not run (never drawn as a value).",
        ),
        Block::heading(2, "Figures"),
        Block::List(
            figs.iter()
                .map(|f| {
                    format!(
                        "[{}]({}.png) ([SVG]({}.svg), [data]({}.csv))",
                        f.title, f.stem, f.stem, f.stem
                    )
                })
                .collect(),
        ),
    ]
}

/// Fig. 4: the frequencies beside the paper's.
fn fig4(c: &Context) -> Vec<Block> {
    let modes = &c.r.base.facts.modes;
    let vertical: Vec<&crate::analyses::modal::Mode> =
        modes.iter().filter(|m| m.class.is_vertical()).collect();
    let paper_for = |i: usize| -> [String; 2] {
        let paper = vertical
            .iter()
            .position(|v| v.index == i)
            .and_then(|pos| PAPER_MATCHED_HZ.get(pos));
        match paper {
            Some(p) => [
                format!("{p}"),
                format!("{:+.1} %", (modes[i - 1].frequency_hz / p - 1.0) * 100.0),
            ],
            None => [String::new(), String::new()],
        }
    };
    let rows = modes
        .iter()
        .take(9)
        .map(|m| {
            let [p, d] = paper_for(m.index);
            vec![
                m.index.to_string(),
                format!("{:.4}", m.frequency_hz),
                m.class.name().to_string(),
                p,
                d,
            ]
        })
        .collect();
    let hz = |m: Option<&&crate::analyses::modal::Mode>| m.map_or(f64::NAN, |m| m.frequency_hz);
    let [p1, p2, p3] = PAPER_MATCHED_HZ;
    vec![
        Block::heading(2, "Fig. 4: modes"),
        Block::image("Fig. 4", "fig04_mode_shapes.png"),
        Block::table(
            &["mode", "tiedarch [Hz]", "class", "paper [Hz]", "difference"],
            rows,
        ),
        Block::text(format!(
            "The paper's {p1} Hz is matched by calibration (the spec's I2^G = 2.230 m⁴), its {p2} \
             and {p3} Hz by our second and third vertical modes. **The paper's {PAPER_UNMATCHED_HZ} Hz has no \
             counterpart**: no vertical (or torsional) mode of this bridge lies between {:.3} and {:.3} Hz, \
             in our model as in the spec's independent one; the spec says not to tune for it (it may be \
             a mode of a different bracing or deck, which the paper does not describe). Our lowest mode \
             is the lateral sway of the arch ({:.3} Hz), which the paper does not show; its Fig. 4 shows \
             vertical shapes only.",
            hz(vertical.get(1)),
            hz(vertical.get(2)),
            modes.first().map_or(f64::NAN, |m| m.frequency_hz)
        )),
    ]
}

/// The Fig. 5 stations: their name in the report, the value and the paper's ranges.
const FIG5_STATIONS: [(&str, Value); 2] = [("midspan", daf050), ("X1/L = 0.75", daf075)];

/// Fig. 5: the DAFs over ϑ, their ranges beside the paper's.
fn fig5(c: &Context) -> Vec<Block> {
    let rows = c
        .plan
        .thetas
        .iter()
        .map(|&t| {
            let mut row = vec![t.to_string(), format!("{:.2}", t * c.alpha_per_theta)];
            for (_, value) in FIG5_STATIONS {
                row.extend(MODELS.iter().map(|&m| cell(c.fig5(m, t), value)));
            }
            row
        })
        .collect();
    vec![
        Block::heading(2, "Fig. 5: DAF of the girder displacement versus ϑ"),
        Block::image("Fig. 5", "fig05_daf_displacement.png"),
        Block::table(
            &[
                "ϑ",
                "α",
                "MFM 0.50",
                "SA 0.50",
                "NSA 0.50",
                "NSA-C 0.50",
                "MFM 0.75",
                "SA 0.75",
                "NSA 0.75",
                "NSA-C 0.75",
            ],
            rows,
        ),
        Block::text(
            "`div.`: the passage diverged (the run stops when the girder displacement exceeds ten times its largest static value, on NaN or when Newton fails). `unst.`: past the moving mass's stability limit with the whole span loaded (the strip covers the whole span): not run, since no DAF there is a design value.",
        ),
        Block::table(&["", "paper", "tiedarch (literal ϑ)"], fig5_ranges(c)),
    ]
}

/// The rows of the Fig. 5 ranges: per station and model, the paper's and ours, and the
/// resonance speed.
fn fig5_ranges(c: &Context) -> Vec<Vec<String>> {
    let plan = c.plan;
    let mut rows = Vec::new();
    for ((place, value), papers) in FIG5_STATIONS.into_iter().zip(PAPER_FIG5_RANGES) {
        for (i, m) in MODELS.into_iter().enumerate() {
            let paper = papers
                .get(i)
                .map_or("(not in the paper)".into(), |(lo, hi)| {
                    format!("{lo:.2}-{hi:.2}")
                });
            let ours = match c.fig5_range(m, value) {
                Some((lo, hi, at)) => format!(
                    "{lo:.2}-{hi:.2}, largest at ϑ = {at} (α = {:.2})",
                    at * c.alpha_per_theta
                ),
                None => "none stable".into(),
            };
            let div = diverged_from(c.r, &plan.thetas, |t| plan.fig5(m, t))
                .map_or(String::new(), |t| format!("; diverged from ϑ = {t}"))
                + &unstable_from(c.r, &plan.thetas, |t| plan.fig5(m, t)).map_or(
                    String::new(),
                    |(t, limit)| {
                        format!("; past the stability limit (ϑ = {limit:.3}) from ϑ = {t}")
                    },
                );
            rows.push(vec![
                format!("{place}, {}", m.name().to_uppercase()),
                paper,
                format!("{ours}{div}"),
            ]);
        }
    }
    let peak = |v: Value| {
        c.fig5_range(MassModel::Mfm, v)
            .map_or("-".into(), |v| format!("{}", v.2))
    };
    let [nsa, mfm] = PAPER_RESONANCE;
    rows.push(vec![
        "resonance speed".into(),
        format!("ϑ ≈ {nsa} (NSA), {mfm} (MFM)"),
        format!(
            "MFM peak at ϑ = {} (0.75 L), {} (0.5 L), on a grid of step {:.2}",
            peak(daf075),
            peak(daf050),
            c.theta_step()
        ),
    ]);
    rows
}

/// Fig. 5's findings: the speed scale and NSA on the literal scale.
fn fig5_findings(c: &Context) -> Vec<Block> {
    let (plan, r) = (c.plan, c.r);
    let lowest = PAPER_THETAS[0];
    let mfm_lowest: Vec<f64> = FIG5_STATIONS
        .iter()
        .filter_map(|(_, v)| ok(c.fig5(MassModel::Mfm, plan.thetas[0])).and_then(v))
        .collect();
    let lo = mfm_lowest.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = mfm_lowest.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let mfm_peak = c.fig5_range(MassModel::Mfm, daf075).map(|v| v.2);
    let stretch = c.stretch();
    // The factor as printed, and the speed worked from the printed factor.
    let stretch1 = stretch.map_or("-".into(), |s| format!("{s:.1}"));
    let paper_speed = c.speed_per_theta / stretch1.parse::<f64>().unwrap_or(f64::NAN);
    let nsa_stable = plan
        .thetas
        .iter()
        .copied()
        .filter(|&t| ok(c.fig5(MassModel::Nsa, t)).is_some())
        .fold(f64::NAN, f64::max);
    let limit = c.stability_limit(MassModel::Nsa);
    let past = unstable_from(r, &plan.thetas, |t| plan.fig5(MassModel::Nsa, t))
        .map_or("-".into(), |(t, _)| t.to_string());
    let (paper_nsa_lo, paper_nsa_hi) = PAPER_FIG5_RANGES[0][2];
    vec![
        Block::text(format!(
            "**Speed scale (ambiguity of the paper).** Eq. 13 read literally makes the paper's lowest \
             ϑ = {lowest} already α = {:.2}, where a moving force amplifies by {lo:.1}-{hi:.1} (Frýba), while the paper \
             reports near-static values there. Our MFM/SA maxima are of the paper's size but sit at \
             ϑ ≈ {} (at X1/L = 0.75): the paper's MFM resonance {} is {} times that, on our grid of \
             step {:.2}; **the paper's curves look as if its ϑ axis were about {stretch1} times ours** \
             (equivalently, as if its c per unit ϑ were about \
             {:.1}/{stretch1} ≈ {paper_speed:.0} m/s). We keep eq. 13 as written, print α beside ϑ and never rescale; the \
             comparison of shapes below is made with that factor in mind.",
            lowest * c.alpha_per_theta,
            mfm_peak.map_or("-".into(), |v| format!("{v}")),
            PAPER_RESONANCE[1],
            stretch.map_or("-".into(), |v| format!("{v:.2}")),
            c.theta_step(),
            c.speed_per_theta,
        )),
        Block::text(format!(
            "**NSA on the literal scale (finding).** The centripetal term acts like a compressive force \
             λc² over the loaded length; with the whole span loaded the frozen bridge loses stability at \
             ϑ = {} (c = {:.1} m/s; the reduced model's Rayleigh-Ritz estimate of the speed at which \
             K_T0 plus the centripetal stiffness stops being positive definite, README's \"The moving \
             mass's stability limit\"). Past it the strip of Fig. 5, as long as the span, leaves the \
             loaded bridge no stable equilibrium, so NSA and NSA-C are reported as such from ϑ = {past} and \
             not run: no DAF there is a design value (run anyway, the linearised passages grow without \
             bound or reach DAFs far above the paper's). The paper's NSA range {paper_nsa_lo:.2}-{paper_nsa_hi:.2} cannot be \
             reproduced on the literal scale; where NSA is stable (here up to ϑ = {nsa_stable}) it lies \
             above SA, the paper's qualitative finding.",
            limit.map_or("-".into(), |l| format!("{l:.3}")),
            limit.map_or(f64::NAN, |l| l * c.speed_per_theta),
        )),
    ]
}

/// The largest spectral peaks of a stable passage, with their modes.
fn peaks(o: Option<&Outcome>) -> String {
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
}

/// Fig. 6: the DAFs and spectral peaks at the Fig. 6 speeds.
fn fig6(c: &Context) -> Vec<Block> {
    let rows = c
        .plan
        .fig6_thetas
        .iter()
        .map(|&t| {
            let mfm = c.fig5(MassModel::Mfm, t);
            let nsac = c.fig5(MassModel::NsaC, t);
            let nsa = match c.fig5(MassModel::Nsa, t) {
                Some(o) if o.diverged => format!(
                    "diverged at t = {:.2} s",
                    o.diverged_at_s.unwrap_or(f64::NAN)
                ),
                Some(o) if o.unstable => "past the stability limit, not run".into(),
                o => format!("DAF {}", cell(o, daf075)),
            };
            vec![
                t.to_string(),
                format!("{:.2}", t * c.alpha_per_theta),
                cell(mfm, daf075),
                peaks(mfm),
                nsa,
                cell(nsac, daf075),
                peaks(nsac),
            ]
        })
        .collect();
    // What the table shows of the moving-mass models, in words.
    let nsac_ran = c.plan.fig6_thetas.iter().any(|&t| {
        c.fig5(MassModel::NsaC, t)
            .is_some_and(|o| !o.unstable && !o.diverged)
    });
    let moving_mass_at_fig6 = if nsac_ran {
        "The paper's NSA cannot be shown beyond its divergence; NSA-C's spectra, where it ran, \
         are in the table."
            .to_string()
    } else {
        format!(
            "Neither the paper's NSA nor NSA-C can be shown at these speeds: with the whole span \
             loaded each is past the moving mass's stability limit (ϑ ≈ {}), where the loaded \
             bridge has no stable equilibrium, so no passage of theirs is run (`unst.`).",
            c.stability_limit(MassModel::NsaC)
                .map_or("-".into(), |l| format!("{l:.2}"))
        )
    };
    let vertical = c.r.base.facts.vertical_frequencies_hz();
    let ours = |i: usize, digits: usize| {
        vertical
            .get(i)
            .map_or("-".into(), |f| format!("{f:.digits$}"))
    };
    let mut paper = PAPER_MATCHED_HZ.to_vec();
    paper.push(PAPER_UNMATCHED_HZ);
    paper.sort_by(f64::total_cmp);
    let paper: Vec<String> = paper.iter().map(|f| f.to_string()).collect();
    vec![
        Block::heading(2, "Fig. 6: time histories and spectra at X1/L = 0.75"),
        Block::image("Fig. 6", "fig06_time_histories.png"),
        Block::table(
            &[
                "ϑ",
                "α",
                "MFM DAF 0.75",
                "MFM spectral peaks [Hz]",
                "NSA",
                "NSA-C DAF 0.75",
                "NSA-C spectral peaks [Hz]",
            ],
            rows,
        ),
        Block::text(format!(
            "The paper: at low and medium speeds the response is dominated by the fundamental {} Hz; \
             at ϑ = 2.28 and 2.66 NSA shows peaks near {} Hz. Ours: the MFM \
             spectra peak at the first vertical mode ({} Hz) at the lower speeds; at the highest \
             speeds the passage is shorter than one fundamental period and the spectra (resolution \
             1/T, a few tenths of a Hz) are broad. {}",
            PAPER_MATCHED_HZ[0],
            and_list(&paper),
            ours(0, 3),
            moving_mass_at_fig6
        )),
    ]
}

/// A model's largest value over the Figs. 7-9 speeds as written in the report.
fn largest(c: &Context, v: Value) -> String {
    MODELS
        .iter()
        .map(|&m| {
            c.best(m, v).map_or(
                format!("{} {}", m.name().to_uppercase(), c.none_label(m)),
                |(x, t)| format!("{} {x:.2} (ϑ = {t})", m.name().to_uppercase()),
            )
        })
        .collect::<Vec<_>>()
        .join(", ")
}

/// `s` ending in a full stop (one only, where it ends in an abbreviation such as `unst.`).
fn full_stop(s: String) -> String {
    if s.ends_with('.') { s } else { s + "." }
}

/// Figs. 7-9: the largest DAFs over the members and the paper's printed differences.
fn figs7_9(c: &Context) -> Vec<Block> {
    let largest_rows = FORCES
        .iter()
        .map(|(name, v)| {
            let mut row = vec![(*name).to_string()];
            row.extend(MODELS.iter().map(|&m| {
                c.best(m, *v)
                    .map_or(c.none_label(m).into(), |(x, t)| format!("{x:.2} ({t})"))
            }));
            row
        })
        .collect();
    let printed = [
        ("girder M2", "28.69 %", "27.5 % (or 24.21 %, see below)"),
        ("arch M2", "24.21 % (or 27.5 %)", "22.88 %"),
        ("girder N", "11.22 %", "8.42 %"),
        ("arch N", "21.33 %", "16.66 %"),
        ("hanger force", "6.75 %", "8.10 %"),
    ];
    let difference_rows = printed
        .iter()
        .zip(FORCES)
        .map(|((name, pm, ps), (_, v))| {
            let g = |m| c.best(m, v).map(|x| x.0);
            let p = |a, b| pct(g(a), g(b)).map_or("-".into(), |x| format!("{x:.1} %"));
            vec![
                (*name).to_string(),
                (*pm).to_string(),
                (*ps).to_string(),
                p(MassModel::Nsa, MassModel::Mfm),
                p(MassModel::Nsa, MassModel::Sa),
                p(MassModel::NsaC, MassModel::Mfm),
                p(MassModel::NsaC, MassModel::Sa),
            ]
        })
        .collect();
    vec![
        Block::heading(2, "Figs. 7, 8, 9: DAF distributions at high speeds"),
        Block::image("Fig. 7", "fig07_girder_distributions.png"),
        Block::image("Fig. 8", "fig08_arch_distributions.png"),
        Block::image("Fig. 9", "fig09_hanger_distributions.png"),
        Block::text(format!(
            "Largest DAF over the member and over ϑ ∈ {{{}}} (ϑ of the largest in brackets):",
            c.plan
                .high_thetas
                .iter()
                .map(|t| t.to_string())
                .collect::<Vec<_>>()
                .join(", ")
        )),
        Block::table(&["quantity", "MFM", "SA", "NSA", "NSA-C"], largest_rows),
        Block::text(
            "The paper's printed differences of NSA against MFM and SA (|Φ_NSA − Φ_X|/Φ_NSA), beside ours. NSA is stable only at the lowest of these speeds, so ours are given against NSA where it exists and against NSA-C:",
        ),
        Block::table(
            &[
                "quantity",
                "paper: vs MFM",
                "paper: vs SA",
                "ours: NSA vs MFM",
                "NSA vs SA",
                "NSA-C vs MFM",
                "NSA-C vs SA",
            ],
            difference_rows,
        ),
        Block::text(
            "The paper's \"[28.69/27.5] or [24.21/22.88] for the MFM and SA\" is ambiguous (girder/arch per model, or MFM/SA per member); both readings are listed.",
        ),
        Block::text(format!(
            "**Largest hanger DAF on the total force, as the paper measures it (the largest of the \
             per-hanger DAFs of Fig. 9): paper {PAPER_HANGER_DAF:.2}; ours {}** The ratio of the largest force over all \
             hangers to the largest quasi-static one is far smaller: {}, since the hangers that carry \
             the largest forces carry mostly post-tensioning. `unst.`: every passage of the model \
             at these speeds is past the moving mass's stability limit (ϑ ≈ {} with the whole span \
             loaded), where no DAF is a design value and none is computed.",
            full_stop(largest(c, hanger_total)),
            largest(c, hanger_largest),
            c.stability_limit(MassModel::NsaC)
                .map_or("-".into(), |l| format!("{l:.2}"))
        )),
    ]
}

/// How the per-hanger DAF on the total force (paper Fig. 9) depends on the hanger's dead
/// force N_0: hanger by hanger (plane X2 = −B/2) of MFM at the ϑ of its largest, N_0, Φ^N,
/// Φ^ΔN and Φ^N were N_0 doubled, (Φ^N N_st + N_0) / (N_st + N_0) with N_st its largest
/// quasi-static force (the live part unchanged, as in the linearised model).
fn hanger_sensitivity(c: &Context) -> Vec<Block> {
    let r = c.r;
    let Some((_, t)) = c.best(MassModel::Mfm, hanger_total) else {
        return Vec::new();
    };
    let Some(d) = ok(c.fig5(MassModel::Mfm, t)).and_then(|o| o.distributions.as_ref()) else {
        return Vec::new();
    };
    let dead = &r.base.bridge.dead.hanger_forces;
    let per_plane = d.hanger_n.len() / 2;
    let doubled = |i: usize| {
        let (n0, st) = (dead[i], d.hanger_n_static[i]);
        d.hanger_n[i].map(|phi| (phi * st + n0) / (st + n0))
    };
    let rows = r.base.bridge.model.hangers[..per_plane]
        .iter()
        .enumerate()
        .map(|(i, h)| {
            vec![
                (i + 1).to_string(),
                format!("{:.2}", h.x1),
                format!("{:.0}", dead[i] / 1e3),
                f2(d.hanger_n[i]),
                f2(d.hanger_dn[i]),
                f2(doubled(i)),
            ]
        })
        .collect();
    let mut blocks = vec![
        Block::text(format!(
            "How much the per-hanger measure owes to the small dead forces next to the knuckles \
             (MFM, ϑ = {t}, plane X2 = −B/2): Φ^N_i = max_t N_i / max_pos N_i,st tends to the \
             increment's Φ^ΔN_i as the dead force N_0,i falls, so the largest per-hanger DAF is that \
             of the hanger with the least dead force. The last column is Φ^N_i were N_0,i doubled, \
             (Φ^N_i N_i,st + N_0,i) / (N_i,st + N_0,i), the live part kept:"
        )),
        Block::table(
            &[
                "hanger",
                "X1 [m]",
                "N_0 [kN]",
                "Φ^N",
                "Φ^ΔN",
                "Φ^N, N_0 doubled",
            ],
            rows,
        ),
    ];
    let plane = &d.hanger_n[..per_plane];
    let order = |a: &usize, b: &usize| {
        let v = |i: &usize| plane[*i].unwrap_or(f64::NEG_INFINITY);
        v(a).total_cmp(&v(b))
    };
    let Some(k) = (0..per_plane).max_by(order) else {
        return blocks;
    };
    let other = (0..per_plane).filter(|&i| i != k).max_by(order);
    blocks.push(Block::text(format!(
        "The largest, {} at hanger {} ({:.0} kN dead), would be {} with its dead force doubled; \
         the largest of the other hangers' is {}{}.",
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
    )));
    blocks
}

/// The girder's largest M2 DAF against the arch's, beside the paper's difference.
fn girder_versus_arch(c: &Context) -> Vec<Block> {
    let pcts = |v: &[f64]| v.iter().map(|p| format!("{p:.0} %")).collect::<Vec<_>>();
    let paper = pcts(&PAPER_GIRDER_OVER_ARCH_PCT);
    let rows = MODELS
        .iter()
        .enumerate()
        .map(|(i, &m)| {
            let g = c.best(m, girder_m2).map(|x| x.0);
            let a = c.best(m, arch_m2).map(|x| x.0);
            let d = pct(g, a).map_or("-".into(), |x| {
                format!("{:+.0} %", if g >= a { x } else { -x })
            });
            vec![
                format!(
                    "{} (paper {})",
                    m.name().to_uppercase(),
                    paper.get(i).map_or("-", String::as_str)
                ),
                f2(g),
                f2(a),
                d,
            ]
        })
        .collect();
    let lo = PAPER_GIRDER_OVER_ARCH_PCT
        .iter()
        .copied()
        .fold(f64::INFINITY, f64::min);
    let hi = PAPER_GIRDER_OVER_ARCH_PCT
        .iter()
        .copied()
        .fold(f64::NEG_INFINITY, f64::max);
    let named: Vec<String> = MODELS
        .iter()
        .take(paper.len())
        .map(|m| m.name().to_uppercase())
        .collect();
    vec![
        Block::text(format!(
            "**Girder versus arch bending (paper: the girder's M2 DAF exceeds the arch's by {} for {}).** Ours, (Φ_M2G − Φ_M2A)/Φ_M2G at the speed of the girder's largest:",
            paper.join(", "),
            named.join(", ")
        )),
        Block::table(
            &["model", "girder M2 DAF", "arch M2 DAF", "difference"],
            rows,
        ),
        Block::text(format!(
            "(Finding: in our model the girder's and the arch's largest M2 DAFs agree within a few per cent; the hangers impose nearly the same deflected shape on both. The paper's {lo:.0}-{hi:.0} % is not reproduced; its definition of the difference is not stated.)"
        )),
    ]
}

/// One of Tables 1 and 2 against one reference: each cell the paper's difference / ours.
fn strip_table(c: &Context, table: &[[f64; 8]; 13], value: Value, reference: MassModel) -> Block {
    let plan = c.plan;
    let mut head = vec!["ϑ".to_string()];
    for lp in &plan.lps {
        head.extend([format!("L_p/L={lp} MFM"), "SA".into()]);
    }
    let rows = plan
        .thetas
        .iter()
        .map(|&t| {
            let row_paper = PAPER_THETAS
                .iter()
                .position(|p| (p - t).abs() < 1e-6)
                .map(|i| table[i]);
            let mut row = vec![t.to_string()];
            for lp in &plan.lps {
                let col = [0.25, 0.5, 0.75, 1.0]
                    .iter()
                    .position(|x| (x - lp).abs() < 1e-9);
                let refo = c.r.get(&plan.fig10(reference, t, *lp));
                for (k, m) in [MassModel::Mfm, MassModel::Sa].iter().enumerate() {
                    let paper = match (row_paper, col) {
                        (Some(rp), Some(col)) => format!("{:.2}", rp[2 * col + k]),
                        _ => "-".into(),
                    };
                    let ours = match refo {
                        Some(o) if o.diverged => "div.".into(),
                        Some(o) if o.failed.is_some() => "fail".into(),
                        _ => pct(
                            ok(refo).and_then(value),
                            ok(c.r.get(&plan.fig10(*m, t, *lp))).and_then(value),
                        )
                        .map_or("-".into(), |x| format!("{x:.1}")),
                    };
                    row.push(format!("{paper} / {ours}"));
                }
            }
            row
        })
        .collect();
    Block::Table(head, rows)
}

/// Fig. 10 and Tables 1 and 2: the strip length, against NSA and against NSA-C.
fn fig10(c: &Context) -> Vec<Block> {
    let mut blocks = vec![
        Block::heading(2, "Fig. 10, Tables 1 and 2: the strip length L_p/L"),
        Block::image("Fig. 10", "fig10_strip_length.png"),
    ];
    for (name, table, value) in [
        ("Table 1 (X1/L = 0.75)", &TABLE1, daf075 as Value),
        ("Table 2 (midspan)", &TABLE2, daf050),
    ] {
        for (reference, rname) in [
            (MassModel::Nsa, "NSA (the paper's reference)"),
            (MassModel::NsaC, "NSA-C (the consistent model)"),
        ] {
            blocks.push(Block::text(format!(
                "**{name}: |Φ_ref − Φ_X|/Φ_ref in %, ref = {rname}; each cell paper / ours** (`div.`: the reference diverged):"
            )));
            blocks.push(strip_table(c, table, value, reference));
        }
    }
    let t = &c.plan.thetas;
    blocks.push(Block::text(format!(
        "The paper's tables compare against an NSA that is stable at every speed; ours is past the \
         moving mass's stability limit at the higher speeds for the longer strips on the literal \
         scale (cells `-`), so the comparison against NSA exists at the lower speeds only; the NSA-C \
         tables show the size of the moving-mass effect where the loaded bridge is stable. At ϑ = {}-{} the paper's differences are a few per cent; \
         ours are larger because on the literal scale these speeds are already past α ≈ {:.1}.",
        t[0],
        t.get(1).unwrap_or(&t[0]),
        t[0] * c.alpha_per_theta
    )));
    blocks
}

/// A parameter study's table: per value, the variant's f1 and per quantity and model the
/// largest DAF over ϑ; then why the variants that failed did.
fn parameter_table(
    c: &Context,
    label: &str,
    values: &[String],
    job: &dyn Fn(usize, MassModel, f64) -> Job,
    quantities: &[(&str, Value)],
) -> Vec<Block> {
    let (plan, r) = (c.plan, c.r);
    let mut head = vec![label.to_string(), "f1 [Hz]".into()];
    for (qn, _) in quantities {
        head.extend(
            PARAM_MODELS
                .iter()
                .map(|m| format!("{qn} {}", m.name().to_uppercase())),
        );
    }
    let mut failures = Vec::new();
    let mut rows = Vec::new();
    for (i, v) in values.iter().enumerate() {
        let mfm = |t: f64| r.get(&job(i, MassModel::Mfm, t));
        let f1 = plan
            .thetas
            .iter()
            .find_map(|&t| mfm(t).filter(|o| o.failed.is_none()).map(|o| o.f1_hz));
        let failed = plan.thetas.iter().find_map(|&t| {
            mfm(t)
                .filter(|o| o.failed.is_some())
                .map(|o| o.message.clone().unwrap_or_default())
        });
        let mut row = vec![v.clone(), f1.map_or("fail".into(), |f| format!("{f:.3}"))];
        for (_, q) in quantities {
            for m in PARAM_MODELS {
                row.push(if failed.is_some() {
                    "fail".to_string()
                } else {
                    let b = range(r, &plan.param_thetas, |t| job(i, m, t), *q);
                    let d = diverged_from(r, &plan.param_thetas, |t| job(i, m, t));
                    format!(
                        "{}{}",
                        b.map_or("-".into(), |(_, hi, at)| format!("{hi:.2} ({at})")),
                        d.map_or(String::new(), |t| format!(", div. ≥ {t}"))
                    )
                });
            }
        }
        rows.push(row);
        if let Some(f) = failed {
            failures.push(format!("{label} = {v}: {f}"));
        }
    }
    vec![
        Block::text(
            "Largest DAF over ϑ (ϑ of the largest; `fail`: the variant could not be built; the f1 is the variant's first vertical frequency):",
        ),
        Block::Table(head, rows),
        Block::List(failures),
    ]
}

/// Figs. 11 and 12: the bending stiffness ratio εF.
fn figs11_12(c: &Context) -> Vec<Block> {
    let plan = c.plan;
    let ef: Vec<String> = plan.eps_f.iter().map(|e| format!("{e:.2}")).collect();
    let mut blocks = vec![
        Block::heading(2, "Figs. 11, 12: the bending stiffness ratio εF"),
        Block::image("Fig. 11", "fig11_eps_f_displacement.png"),
        Block::image("Fig. 12", "fig12_eps_f_forces.png"),
    ];
    blocks.extend(parameter_table(
        c,
        "εF",
        &ef,
        &|i, m, t| plan.fig11(m, t, plan.eps_f[i]),
        &[
            ("U3 0.75", daf075),
            ("crown", crown),
            ("girder M2", girder_m2),
            ("arch M2", arch_m2),
        ],
    ));
    let failed = c.failed_eps_f();
    let compressed = c.compressed_eps_f();
    let finding = if failed.is_empty() {
        String::new()
    } else {
        // The hangers of the typed failures: "hanger 1: −27 310 kN" for one value.
        let hangers = match compressed.as_slice() {
            [] => String::new(),
            [(_, h)] => format!(" (hanger {}: {} kN)", h.number, kilonewtons(h.force_n)),
            more => format!(" ({})", compressed_in_words(more, "at εF = ")),
        };
        let which = if shared_number(&compressed) == Some(1) {
            "the end hangers"
        } else {
            "hangers"
        };
        format!(
            " **εF = {} has no stable dead-load state with the spec's sections (finding)**: the whole-load Newton of the \
             zero configuration fails there (the post-tensioning Jacobian is nearly singular at the trial \
             stresses); load stepping reaches the zero configuration, but holding every anchor at zero \
             (eq. 1-2) then needs {which} in compression{hangers}. The post-tensioning the method needs \
             grows without bound as εF falls toward {}. A cable cannot carry compression, and a \
             compressed hanger makes K_T0 indefinite, so such a variant is refused as unstable, with the \
             hangers named (the `fail` row).",
            and_list(&failed),
            failed.last().map_or("", String::as_str)
        )
    };
    blocks.push(Block::text(format!(
        "The paper: low εF (girder-dominated) strongly reduces the amplification; high εF (arch-dominated) \
         gives notable amplification at 0.6 ≤ ϑ ≤ 1.1 and at high speeds. Compare the MFM and NSA-C \
         columns across εF above (NSA diverges on the literal scale as in Fig. 5).{finding}"
    )));
    blocks
}

/// Figs. 13 and 14: the number of hangers.
fn figs13_14(c: &Context) -> Vec<Block> {
    let plan = c.plan;
    let ms: Vec<String> = plan.hangers.iter().map(|m| m.to_string()).collect();
    let mut blocks = vec![
        Block::heading(
            2,
            format!(
                "Figs. 13, 14: the number of hangers m ({})",
                fig13_stiffness()
            ),
        ),
        Block::image("Fig. 13", "fig13_hangers_force.png"),
        Block::image("Fig. 14", "fig14_hangers_moment.png"),
    ];
    blocks.extend(parameter_table(
        c,
        "m",
        &ms,
        &|i, m, t| plan.fig13(m, t, plan.hangers[i]),
        &[
            ("hanger", hanger_total),
            ("hanger Δ", hanger_increment),
            ("girder M2", girder_m2),
        ],
    ));
    blocks.push(Block::text(
        "The paper: more hangers reduce the DAFs of hanger force and girder moment, mostly at high \
         speeds; at low speeds m hardly matters. The paper's Figs. 13 and 14 are read here as the \
         largest DAF versus ϑ per m, for the hangers the largest per-hanger DAF as in Fig. 9 (their text also speaks of a distribution along the girder; the \
         distributions of every passage are in the cache and in Figs. 7-9 for paper-300).",
    ));
    let bad_m = c.failed_hangers();
    if !bad_m.is_empty() {
        // The hangers of the typed failures: "hanger 2 in compression (−253 kN with m = 19, …)".
        let compressed = c.compressed_hangers();
        let (hangers, anchor) = match shared_number(&compressed) {
            Some(n) => (
                format!("hanger {n}"),
                format!("the {} anchor's", ordinal(n)),
            ),
            None => ("hangers".to_string(), "an anchor's".to_string()),
        };
        let forces = if compressed.is_empty() {
            String::new()
        } else {
            format!(" ({})", compressed_in_words(&compressed, "with m = "))
        };
        blocks.push(Block::text(format!(
            "**m = {} with {} have no stable dead-load state (finding)**: holding every \
             anchor at zero (eq. 1-2) puts {hangers} in compression{forces}: the rigid knuckle passes the \
             ribs' end moment into the girder, whose first panels get shorter as m grows, until {anchor} \
             share turns negative. The compressed hanger's chain of cable elements gives K_T0 negative \
             eigenvalues (its highest string mode), which is why every passage, even the moving force, \
             grew without bound before these variants were refused when built (the `fail` rows, with \
             the hangers named).",
            bad_m.join(", "),
            fig13_stiffness()
        )));
    }
    blocks
}

/// What is not reproduced, and why.
fn not_reproduced(c: &Context) -> Vec<Block> {
    let plan = c.plan;
    let nsa_lost = plan
        .thetas
        .iter()
        .find_map(|&t| c.fig5(MassModel::Nsa, t).filter(|o| ok(Some(o)).is_none()));
    let nsa = nsa_lost.map_or(String::new(), |o| {
        let ours = if o.unstable {
            "is past the moving mass's stability limit"
        } else {
            "diverges"
        };
        format!(
            "The paper's NSA at ϑ ≥ {} (ours {ours} there on the literal scale; NSA-C is shown beside it).",
            o.theta
        )
    });
    let mut unstable = Vec::new();
    let eps_f = c.failed_eps_f();
    if !eps_f.is_empty() {
        unstable.push(format!("εF = {}", and_list(&eps_f)));
    }
    let hangers = c.failed_hangers();
    if !hangers.is_empty() {
        unstable.push(format!(
            "with εF = {FIG13_EPS_F} and εA = {FIG13_EPS_A}, m = {}",
            and_list(&hangers)
        ));
    }
    let mut items = vec![format!(
        "The speed scale: the paper's ϑ axis cannot be matched literally (spec \"Calibration\"); its curves look ~{}× stretched against ours.",
        c.stretch().map_or("-".into(), |s| format!("{s:.1}"))
    )];
    items.extend((!nsa.is_empty()).then_some(nsa));
    items.push(format!(
        "The {PAPER_UNMATCHED_HZ} Hz mode (no such mode in this bridge)."
    ));
    if !unstable.is_empty() {
        items.push(format!(
            "{}: with the spec's sections their zero configurations need compressed hangers, so they have no stable dead-load state (see above).",
            unstable.join(" and, ")
        ));
    }
    vec![
        Block::heading(2, "What is not reproduced, and why"),
        Block::List(items),
    ]
}

/// The report's text: every section's blocks, rendered by one writer.
pub fn write(plan: &Plan, r: &Results, figs: &[Figure], compute_s: f64, total_s: f64) -> String {
    let c = Context::new(plan, r);
    let sections = [
        preamble(&c, figs, compute_s, total_s),
        fig4(&c),
        fig5(&c),
        fig5_findings(&c),
        fig6(&c),
        figs7_9(&c),
        hanger_sensitivity(&c),
        girder_versus_arch(&c),
        fig10(&c),
        figs11_12(&c),
        figs13_14(&c),
        not_reproduced(&c),
    ];
    render(&sections.into_iter().flatten().collect::<Vec<_>>())
}
