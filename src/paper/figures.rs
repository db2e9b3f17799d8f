//! The studies (which passages each figure needs) and the figures drawn from their cached
//! outcomes. Colour is the model everywhere ([`plot::model_colour`]); a parameter (L_p/L,
//! εF, m) is the shade and the marker; a diverged passage is a cross on the panel's floor.

use super::plot::{Figure, Mark, Panel, Series, model_colour, model_label, shade};
use super::report::PAPER_RESONANCE;
use super::{Failure, Integration, Job, Options, Outcome, Results, Trace};
use crate::analyses::dynamic_amplification::Distributions;
use crate::analyses::spectrum;
use crate::error::{Error, InputError};
use crate::loads::moving_strip::MassModel;
use std::path::Path;

/// The four models, in the paper's order then NSA-C.
pub const MODELS: [MassModel; 4] = [
    MassModel::Mfm,
    MassModel::Sa,
    MassModel::Nsa,
    MassModel::NsaC,
];
/// The models of the parameter studies (Figs. 11-14; the paper shows NSA only): MFM as
/// the stable reference, the paper's NSA and the consistent NSA-C.
pub const PARAM_MODELS: [MassModel; 3] = [MassModel::Mfm, MassModel::Nsa, MassModel::NsaC];
/// The bridge of Figs. 13-14 (the number of hangers): the paper's εF and εA.
pub const FIG13_EPS_F: f64 = 0.15;
pub const FIG13_EPS_A: f64 = 1.5;

/// [`FIG13_EPS_F`] and [`FIG13_EPS_A`] as the figures and the report write them.
pub fn fig13_stiffness() -> String {
    format!("εF = {FIG13_EPS_F}, εA = {FIG13_EPS_A}")
}

/// Fig. 6 compares NSA with MFM; NSA-C beside them.
pub const FIG6_MODELS: [MassModel; 3] = [MassModel::Mfm, MassModel::Nsa, MassModel::NsaC];

/// The grids of every study.
#[derive(Debug, Clone)]
pub struct Plan {
    /// Coarse version.
    pub quick: bool,
    /// Integration of the parameter studies.
    pub solver: Integration,
    /// Integration of Figs. 5-9.
    pub solver_fig5: Integration,
    /// ϑ grid (the paper's 0.38:2.66:0.19).
    pub thetas: Vec<f64>,
    /// ϑ grid of the parameter studies (Figs. 11-14): every other speed of `thetas`.
    pub param_thetas: Vec<f64>,
    /// Fig. 6 speeds.
    pub fig6_thetas: Vec<f64>,
    /// Figs. 7-9 speeds.
    pub high_thetas: Vec<f64>,
    /// Fig. 10 strip lengths.
    pub lps: Vec<f64>,
    /// Figs. 11-12 εF.
    pub eps_f: Vec<f64>,
    /// Figs. 13-14 hangers per plane.
    pub hangers: Vec<u32>,
    /// Overrides of every passage (the quick mesh).
    pub mesh: Vec<String>,
}

fn with(base: &[String], extra: &[String]) -> Vec<String> {
    [base, extra].concat()
}

impl Plan {
    /// The grids for the options.
    pub fn new(o: &Options) -> Self {
        if o.quick {
            Self {
                quick: true,
                solver: o.solver,
                solver_fig5: o.solver_fig5,
                thetas: vec![0.38, 0.76, 1.52, 2.28],
                param_thetas: vec![0.38, 0.76, 1.52, 2.28],
                fig6_thetas: vec![0.76, 2.28],
                high_thetas: vec![2.28],
                lps: vec![0.5, 1.0],
                eps_f: vec![0.05, 0.10],
                hangers: vec![11, 15],
                mesh: vec![
                    "mesh.girder_per_panel=2".into(),
                    "mesh.arch_per_panel=2".into(),
                    "mesh.hanger_elements=2".into(),
                ],
            }
        } else {
            Self {
                quick: false,
                solver: o.solver,
                solver_fig5: o.solver_fig5,
                thetas: (0..13)
                    .map(|i| ((0.38 + 0.19 * f64::from(i)) * 100.0).round() / 100.0)
                    .collect(),
                param_thetas: (0..7)
                    .map(|i| ((0.38 + 0.38 * f64::from(i)) * 100.0).round() / 100.0)
                    .collect(),
                fig6_thetas: vec![0.76, PAPER_RESONANCE[0], PAPER_RESONANCE[1], 2.28, 2.66],
                high_thetas: vec![0.57, 1.71, 2.28, 2.66],
                lps: vec![0.25, 0.5, 0.75, 1.0],
                eps_f: vec![0.05, 0.10, 0.15, 0.20],
                hangers: vec![11, 15, 19, 23],
                mesh: Vec::new(),
            }
        }
    }

    /// A Fig. 5 passage (paper-300, L_p = L).
    pub fn fig5(&self, model: MassModel, theta: f64) -> Job {
        Job::new(&self.mesh, model, theta, 1.0, self.solver_fig5)
    }

    /// A Fig. 10 passage.
    pub fn fig10(&self, model: MassModel, theta: f64, lp: f64) -> Job {
        Job::new(&self.mesh, model, theta, lp, self.solver)
    }

    /// A Figs. 11-12 passage.
    pub fn fig11(&self, model: MassModel, theta: f64, eps_f: f64) -> Job {
        Job::new(
            &with(&self.mesh, &[format!("bridge.eps_f={eps_f}")]),
            model,
            theta,
            1.0,
            self.solver,
        )
    }

    /// The value of one of the mesh overrides (`key=value`, the quick run's), or `-`.
    pub fn mesh_value(&self, key: &str) -> &str {
        self.mesh
            .iter()
            .find_map(|s| s.strip_prefix(key)?.strip_prefix('='))
            .unwrap_or("-")
    }

    /// A Figs. 13-14 passage ([`FIG13_EPS_F`], [`FIG13_EPS_A`]).
    pub fn fig13(&self, model: MassModel, theta: f64, m: u32) -> Job {
        let sets = [
            format!("bridge.hangers={m}"),
            format!("bridge.eps_f={FIG13_EPS_F}"),
            format!("bridge.eps_a={FIG13_EPS_A}"),
        ];
        Job::new(&with(&self.mesh, &sets), model, theta, 1.0, self.solver)
    }

    /// Every job of every study.
    pub fn jobs(&self) -> Vec<Job> {
        let mut jobs = Vec::new();
        for &m in &MODELS {
            for &t in &self.thetas {
                jobs.push(self.fig5(m, t));
                for &lp in &self.lps {
                    jobs.push(self.fig10(m, t, lp));
                }
            }
            for &t in &self.high_thetas {
                jobs.push(self.fig5(m, t));
            }
        }
        for &m in &FIG6_MODELS {
            for &t in &self.fig6_thetas {
                let mut j = self.fig5(m, t);
                j.history = true;
                jobs.push(j);
            }
        }
        for &m in &PARAM_MODELS {
            for &t in &self.param_thetas {
                for &e in &self.eps_f {
                    jobs.push(self.fig11(m, t, e));
                }
                for &h in &self.hangers {
                    jobs.push(self.fig13(m, t, h));
                }
            }
        }
        jobs
    }

    /// The paper's bridge description under every figure.
    pub fn caption(&self) -> String {
        let mut c = format!(
            "L = 300 m, m = 15, εF = 0.1, εA = 1, p/g^G = 0.67 · solver {}",
            self.solver_fig5.name()
        );
        if self.quick {
            c.push_str(" · QUICK (coarse mesh and grid)");
        }
        c
    }
}

/// A parameter value's passage for a model and ϑ.
type JobOf<'a> = Box<dyn Fn(MassModel, f64) -> Job + 'a>;
/// A parameter value and its passages.
type ParameterValue<'a> = (String, JobOf<'a>);
/// A distribution of an outcome along a member.
type Points<'a> = &'a dyn Fn(&Outcome) -> Vec<(f64, f64)>;
/// A column of a distribution figure: its quantity, y label, marks and points.
type Column<'a> = (&'a str, &'a str, Mark, Points<'a>);

/// What a figure plots of an outcome.
pub(super) type Value = fn(&Outcome) -> Option<f64>;

/// A DAF curve over ϑ: the stable points and the ϑ of the diverged ones (and of those
/// past the moving mass's stability limit, not run).
fn curve(
    r: &Results,
    thetas: &[f64],
    job: impl Fn(f64) -> Job,
    value: Value,
) -> (Vec<(f64, f64)>, Vec<f64>) {
    let mut ok = Vec::new();
    let mut diverged = Vec::new();
    for &t in thetas {
        match r.get(&job(t)) {
            Some(o) if o.diverged || o.unstable => diverged.push(t),
            Some(o) => {
                if let Some(v) = value(o) {
                    ok.push((t, v));
                }
            }
            None => {}
        }
    }
    (ok, diverged)
}

/// Why the variant of `o` has no result, in a few words for a panel's note (None where it
/// has one): no stable dead-load state, else the clause of the error before its details.
fn failure_in_brief(o: &Outcome) -> Option<String> {
    let failure = o.failed.as_ref()?;
    if let Failure::Unstable(_) = failure {
        return Some("no stable dead-load state".into());
    }
    let why = o.message.as_deref().unwrap_or("the variant");
    let clause = why.split(':').next().unwrap_or(why);
    let mut brief: String = clause.chars().take(48).collect();
    if clause.chars().count() > 48 {
        brief.push('…');
    }
    Some(format!("{brief} failed"))
}

/// Adds a model's curve (where it has values) and its diverged crosses (y filled in by
/// [`finish`]).
fn add_curve(
    p: &mut Panel,
    label: String,
    colour: plotters::style::RGBColor,
    mark: Mark,
    (ok, div): (Vec<(f64, f64)>, Vec<f64>),
) {
    if !ok.is_empty() {
        p.series.push(Series::new(label.clone(), colour, mark, ok));
    }
    if !div.is_empty() {
        p.series.push(Series::new(
            format!("{label}: diverged or past the stability limit"),
            colour,
            Mark::DivergedCrosses,
            div.into_iter().map(|t| (t, f64::NAN)).collect(),
        ));
    }
}

/// Chooses a log axis where the values span more than a factor 6 and puts the diverged
/// crosses on the panel's floor.
fn finish(p: &mut Panel) {
    let ys: Vec<f64> = p
        .series
        .iter()
        .filter(|s| s.mark != Mark::DivergedCrosses)
        .flat_map(|s| s.points.iter().map(|q| q.1))
        .filter(|y| y.is_finite() && *y > 0.0)
        .collect();
    let lo = ys.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = ys.iter().copied().fold(0.0, f64::max);
    if lo.is_finite() && hi > 6.0 * lo {
        p.y_log = true;
    }
    let floor = if !lo.is_finite() {
        1.0
    } else if p.y_log {
        lo / 1.15
    } else {
        lo - 0.04 * (hi - lo).max(0.1)
    };
    for s in &mut p.series {
        if s.mark == Mark::DivergedCrosses {
            s.points.iter_mut().for_each(|q| q.1 = floor);
        }
    }
}

fn theta_panel(title: &str, y_label: &str, alpha_per_theta: f64) -> Panel {
    Panel {
        title: title.into(),
        x_label: "normalised speed ϑ (eq. 13 literal, c = 313.2 ϑ m/s); second row: α = c/(2 f1 L)"
            .into(),
        y_label: y_label.into(),
        secondary_x: Some(("α".into(), alpha_per_theta)),
        ..Default::default()
    }
}

/// α/ϑ of a variant (the same for every speed).
fn alpha_per_theta(r: &Results, job: &Job) -> f64 {
    r.get(job)
        .filter(|o| o.failed.is_none())
        .map_or(f64::NAN, |o| o.alpha / o.theta)
}

/// The DAF of the girder displacement at midspan.
pub(super) fn daf050(o: &Outcome) -> Option<f64> {
    o.daf.girder_u3_050
}
/// The DAF of the girder displacement at X1/L = 0.75.
pub(super) fn daf075(o: &Outcome) -> Option<f64> {
    o.daf.girder_u3_075
}
/// The DAF of the arch crown displacement.
pub(super) fn crown(o: &Outcome) -> Option<f64> {
    o.daf.arch_u3_crown
}
/// The largest DAF of the girder M2.
pub(super) fn girder_m2(o: &Outcome) -> Option<f64> {
    o.daf.girder_m2_max
}
/// The largest DAF of the girder N.
pub(super) fn girder_n(o: &Outcome) -> Option<f64> {
    o.daf.girder_n_max
}
/// The largest DAF of the arch M2.
pub(super) fn arch_m2(o: &Outcome) -> Option<f64> {
    o.daf.arch_m2_max
}
/// The largest DAF of the arch N.
pub(super) fn arch_n(o: &Outcome) -> Option<f64> {
    o.daf.arch_n_max
}
/// The largest per-hanger DAF on the total force (the paper's Φ^SH of Figs. 9 and 13).
pub(super) fn hanger_total(o: &Outcome) -> Option<f64> {
    o.daf.hanger_n_per_hanger_max
}
/// The largest per-hanger DAF on the force increment.
pub(super) fn hanger_increment(o: &Outcome) -> Option<f64> {
    o.daf.hanger_dn_per_hanger_max
}

fn fig4(r: &Results) -> Figure {
    let variant = &r.base;
    let model = &variant.bridge.model;
    let mut panels = Vec::new();
    let shapes = &variant.facts.modes;
    for mode in shapes.iter().take(9) {
        let phi = &mode.shape;
        // One scale for both views: the largest girder/rib displacement drawn as 24 m.
        let structural = model
            .girder_nodes
            .iter()
            .chain(model.rib_nodes.iter().flatten());
        let biggest = structural
            .map(|&n| {
                let d = model.node_displacement(phi, n);
                d[1].abs().max(d[2].abs())
            })
            .chain(model.cables.iter().flat_map(|c| c.nodes).map(|n| {
                let d = model.node_displacement(phi, n);
                d[1].abs().max(d[2].abs())
            }))
            .fold(0.0, f64::max)
            .max(1e-30);
        let k = 24.0 / biggest;
        let at = |n: usize, view: usize, deformed: bool| {
            let x = model.nodes[n].position;
            let d = model.node_displacement(phi, n);
            let s = if deformed { k } else { 0.0 };
            let along = x.x + s * d[0];
            if view == 0 {
                (along, x.z + s * d[2])
            } else {
                (along, x.y + s * d[1])
            }
        };
        for view in 0..2 {
            let mut p = Panel {
                title: format!(
                    "mode {}: {:.3} Hz, {}{}",
                    mode.index,
                    mode.frequency_hz,
                    mode.class.name(),
                    if view == 0 {
                        " — elevation"
                    } else {
                        " — plan"
                    }
                ),
                x_label: "X1 [m]".into(),
                y_label: if view == 0 {
                    "X3 [m]".into()
                } else {
                    "X2 [m]".into()
                },
                equal_aspect: view == 0,
                ..Default::default()
            };
            if view == 1 {
                p.y_range = Some((-40.0, 40.0));
            }
            for deformed in [false, true] {
                let colour = if deformed {
                    plotters::style::RGBColor(200, 30, 30)
                } else {
                    plotters::style::RGBColor(185, 185, 185)
                };
                let mut lines: Vec<Vec<(f64, f64)>> = Vec::new();
                lines.push(
                    model
                        .girder_nodes
                        .iter()
                        .map(|&n| at(n, view, deformed))
                        .collect(),
                );
                for rib in &model.rib_nodes {
                    lines.push(rib.iter().map(|&n| at(n, view, deformed)).collect());
                }
                for h in &model.hangers {
                    let mut pts = vec![at(h.anchor, view, deformed)];
                    for &e in &h.elements {
                        pts.push(at(model.cables[e].nodes[1], view, deformed));
                    }
                    lines.push(pts);
                }
                let mut points = Vec::new();
                for l in lines {
                    points.extend(l);
                    points.push((f64::NAN, f64::NAN));
                }
                let mut s = Series::new(
                    if deformed { "mode shape" } else { "undeformed" },
                    colour,
                    Mark::Line,
                    points,
                );
                s.width = if deformed { 2 } else { 1 };
                if mode.index > 1 || view == 1 {
                    s.label.clear();
                }
                p.series.push(s);
            }
            if view == 0 && mode.index == 1 {
                p.notes.push(
                    "girder, both ribs and the hangers; largest displacement drawn as 24 m".into(),
                );
            }
            panels.push(p);
        }
    }
    Figure {
        stem: "fig04_mode_shapes".into(),
        title: format!(
            "Fig. 4: the lowest nine prestressed modes of paper-300 ({} equations; the paper's Fig. 4 shows the vertical ones at 0.325, 0.701, 1.012, 1.207 Hz)",
            model.n_equations
        ),
        panels,
        cols: 2,
        panel_size: (820, 300),
    }
}

fn fig5(r: &Results, plan: &Plan) -> Figure {
    let k = alpha_per_theta(r, &plan.fig5(MassModel::Mfm, plan.thetas[0]));
    let mut panels = Vec::new();
    for (title, value) in [
        ("(a) X1/L = 0.50", daf050 as Value),
        ("(b) X1/L = 0.75", daf075 as Value),
    ] {
        let mut p = theta_panel(
            &format!("Fig. 5{title}: DAF of girder vertical displacement Φ^U3"),
            "DAF Φ^U3 [-]",
            k,
        );
        for m in MODELS {
            let c = curve(r, &plan.thetas, |t| plan.fig5(m, t), value);
            add_curve(
                &mut p,
                model_label(m.name()).into(),
                model_colour(m.name()),
                Mark::Circles,
                c,
            );
        }
        p.vlines = vec![
            (PAPER_RESONANCE[0], "paper NSA res.".into()),
            (PAPER_RESONANCE[1], "paper MFM res.".into()),
        ];
        p.notes.push(plan.caption());
        p.notes
            .push("L_p/L = 1; dashed: the paper's resonance speeds on its ϑ axis".into());
        finish(&mut p);
        panels.push(p);
    }
    Figure {
        stem: "fig05_daf_displacement".into(),
        title: "Fig. 5: DAF of girder vertical displacement versus ϑ (literal eq. 13), MFM / SA / NSA / NSA-C".into(),
        panels,
        cols: 2,
        panel_size: (900, 600),
    }
}

fn fig6(r: &Results, plan: &Plan) -> Figure {
    let mut panels = Vec::new();
    let vertical = r.base.facts.vertical_frequencies_hz();
    for &t in &plan.fig6_thetas {
        let mut disp = Panel {
            title: format!("ϑ = {t}: girder U3 at X1/L = 0.75"),
            x_label: "time t [s]".into(),
            y_label: "U3 [mm]".into(),
            legend_low: true,
            ..Default::default()
        };
        let mut acc = Panel {
            title: format!("ϑ = {t}: vertical acceleration at X1/L = 0.75"),
            x_label: "time t [s]".into(),
            y_label: "a3 [m/s²]".into(),
            ..Default::default()
        };
        let mut fft = Panel {
            title: format!("ϑ = {t}: FFT of the acceleration (Hann)"),
            x_label: "frequency [Hz]".into(),
            y_label: "amplitude [m/s²]".into(),
            x_range: Some((0.0, 2.0)),
            vlines: vertical.iter().map(|f| (*f, format!("{f:.3}"))).collect(),
            ..Default::default()
        };
        for m in FIG6_MODELS {
            let Some(o) = r.get(&plan.fig5(m, t)) else {
                continue;
            };
            let Some(tr) = &o.trace else { continue };
            add_history([&mut disp, &mut acc, &mut fft], m, o, tr);
        }
        if let Some(o) = r.get(&plan.fig5(MassModel::Mfm, t)) {
            disp.notes
                .insert(0, format!("c = {:.0} m/s, α = {:.2}", o.speed_mps, o.alpha));
        }
        panels.extend([disp, acc, fft]);
    }
    Figure {
        stem: "fig06_time_histories".into(),
        title: format!(
            "Fig. 6: time histories and spectra at X1/L = 0.75, NSA against MFM, NSA-C beside · {}",
            plan.caption()
        ),
        panels,
        cols: 3,
        panel_size: (700, 430),
    }
}

/// One model's curves of a Fig. 6 speed: its displacement, acceleration and spectrum, or,
/// where it diverged or was past the stability limit, notes and the point it stopped at.
fn add_history([disp, acc, fft]: [&mut Panel; 3], m: MassModel, o: &Outcome, tr: &Trace) {
    let name = m.name();
    let label = model_label(name).to_string();
    let colour = model_colour(name);
    let mut d: Vec<(f64, f64)> =
        tr.t.iter()
            .zip(&tr.u075)
            .map(|(t, u)| (*t, u * 1e3))
            .collect();
    let mut a: Vec<(f64, f64)> = tr.t.iter().zip(&tr.a075).map(|(t, a)| (*t, *a)).collect();
    if o.unstable {
        for panel in [disp, acc, fft] {
            panel
                .notes
                .push(format!("{label}: past the stability limit, not run"));
        }
        return;
    }
    if o.diverged {
        let at = o.diverged_at_s.unwrap_or(f64::NAN);
        let peak = d.iter().map(|q| q.1.abs()).fold(0.0, f64::max);
        disp.notes.push(format!(
            "{label} diverged at t = {at:.2} s (|U3| reached {peak:.0} mm)"
        ));
        acc.notes.push(format!("{label} diverged at t = {at:.2} s"));
        fft.notes
            .push(format!("{label}: no spectrum (diverged at t = {at:.2} s)"));
        // The last point where the run stopped, marked.
        if let Some(last) = d.last().copied() {
            disp.series.push(Series::new(
                format!("{label}: diverged here"),
                colour,
                Mark::DivergedCrosses,
                vec![last],
            ));
        }
        if let Some(last) = a.last().copied() {
            acc.series.push(Series::new(
                String::new(),
                colour,
                Mark::DivergedCrosses,
                vec![last],
            ));
        }
    } else {
        let dt = o.dt_s;
        if let Ok(s) = spectrum::amplitude_spectrum(&tr.a075, dt) {
            let pts = s
                .frequencies_hz
                .iter()
                .zip(&s.amplitudes)
                .filter(|(f, _)| **f <= 2.0)
                .map(|(f, a)| (*f, *a))
                .collect();
            fft.series
                .push(Series::new(label.clone(), colour, Mark::Line, pts));
        }
        if m == MassModel::Mfm && !tr.u075_static.is_empty() {
            let st =
                tr.t.iter()
                    .zip(&tr.u075_static)
                    .map(|(t, u)| (*t, u * 1e3))
                    .collect();
            disp.series.push(Series::new(
                "quasi-static (MFM)",
                model_colour("static"),
                Mark::Dashed,
                st,
            ));
        }
    }
    disp.series.push(Series::new(
        label.clone(),
        colour,
        Mark::Line,
        std::mem::take(&mut d),
    ));
    acc.series.push(Series::new(
        label,
        colour,
        Mark::Line,
        std::mem::take(&mut a),
    ));
}

/// The distributions of Figs. 7-9: per speed, per quantity, every model.
fn distribution_figure(
    r: &Results,
    plan: &Plan,
    stem: &str,
    title: &str,
    columns: &[Column<'_>],
) -> Figure {
    let mut panels = Vec::new();
    for &t in &plan.high_thetas {
        for (name, y, mark, f) in columns {
            let mut p = Panel {
                title: format!("ϑ = {t}: {name}"),
                x_label: "X1 [m]".into(),
                y_label: (*y).into(),
                ..Default::default()
            };
            for m in MODELS {
                let Some(o) = r.get(&plan.fig5(m, t)) else {
                    continue;
                };
                let label = model_label(m.name());
                if o.diverged {
                    p.notes.push(format!(
                        "{label}: diverged at t = {:.2} s, no distribution",
                        o.diverged_at_s.unwrap_or(f64::NAN)
                    ));
                    continue;
                }
                if o.unstable {
                    p.notes
                        .push(format!("{label}: past the stability limit, not run"));
                    continue;
                }
                p.series
                    .push(Series::new(label, model_colour(m.name()), *mark, f(o)));
            }
            if let Some(o) = r.get(&plan.fig5(MassModel::Mfm, t)) {
                p.notes
                    .insert(0, format!("c = {:.0} m/s, α = {:.2}", o.speed_mps, o.alpha));
            }
            finish(&mut p);
            panels.push(p);
        }
    }
    Figure {
        stem: stem.into(),
        title: format!("{title} · {}", plan.caption()),
        panels,
        cols: columns.len(),
        panel_size: (760, 400),
    }
}

fn pairs(x: &[f64], y: &[Option<f64>]) -> Vec<(f64, f64)> {
    x.iter()
        .zip(y)
        .map(|(x, y)| (*x, y.unwrap_or(f64::NAN)))
        .collect()
}

fn half<T: Clone>(v: &[T]) -> Vec<T> {
    v[..v.len() / 2].to_vec()
}

fn girder_m2_dist(o: &Outcome) -> Vec<(f64, f64)> {
    o.distributions
        .as_ref()
        .map_or(Vec::new(), |d| pairs(&d.girder_nodes_x, &d.girder_m2))
}
fn girder_n_dist(o: &Outcome) -> Vec<(f64, f64)> {
    o.distributions
        .as_ref()
        .map_or(Vec::new(), |d| pairs(&d.girder_x, &d.girder_n))
}
fn arch_m2_dist(o: &Outcome) -> Vec<(f64, f64)> {
    o.distributions.as_ref().map_or(Vec::new(), |d| {
        pairs(&half(&d.rib_nodes_x), &half(&d.arch_m2))
    })
}
fn arch_n_dist(o: &Outcome) -> Vec<(f64, f64)> {
    o.distributions
        .as_ref()
        .map_or(Vec::new(), |d| pairs(&half(&d.rib_x), &half(&d.arch_n)))
}
fn hanger_xs(r: &Results, o: &Outcome) -> Vec<f64> {
    // Hanger stations of the variant: equal steps L/(m+1).
    let n = o.distributions.as_ref().map_or(0, |d| d.hanger_n.len() / 2);
    let span = r.base.bridge.model.span;
    (1..=n)
        .map(|i| span * i as f64 / (n as f64 + 1.0))
        .collect()
}

/// Parameter curves over ϑ: one panel per (quantity, model), one shaded curve per value.
fn parameter_figure(r: &Results, plan: &Plan, study: &ParameterStudy<'_>) -> Figure {
    let ParameterStudy {
        stem,
        title,
        values,
        quantities,
        models,
        note: alpha_note,
    } = study;
    let mut panels = Vec::new();
    // Fig. 10 (Tables 1, 2) on the full grid, the others on every other speed.
    let thetas = if stem.starts_with("fig10") {
        &plan.thetas
    } else {
        &plan.param_thetas
    };
    let k = values.iter().find_map(|(_, job)| {
        let a = alpha_per_theta(r, &job(MassModel::Mfm, plan.thetas[0]));
        a.is_finite().then_some(a)
    });
    for (qname, y, value) in quantities.iter() {
        for &m in *models {
            let mut p = theta_panel(
                &format!("{qname}, {}", model_label(m.name())),
                y,
                k.unwrap_or(f64::NAN),
            );
            if k.is_none() {
                p.secondary_x = None;
            }
            let n = values.len().max(2) as f64 - 1.0;
            for (i, (label, job)) in values.iter().enumerate() {
                let colour = shade(model_colour(m.name()), 0.55 * (1.0 - i as f64 / n));
                if let Some(why) = thetas
                    .iter()
                    .find_map(|&t| r.get(&job(m, t)).and_then(failure_in_brief))
                {
                    p.notes
                        .push(format!("{label}: no result ({why}, see REPORT)"));
                }
                let c = curve(r, thetas, |t| job(m, t), *value);
                add_curve(&mut p, label.clone(), colour, Mark::nth(i), c);
            }
            p.notes.push(alpha_note.clone());
            finish(&mut p);
            panels.push(p);
        }
    }
    Figure {
        stem: (*stem).into(),
        title: format!(
            "{title} · solver {}{}",
            plan.solver.name(),
            if plan.quick { " · QUICK" } else { "" }
        ),
        panels,
        cols: models.len(),
        panel_size: (640, 440),
    }
}

/// One labelled passage family per parameter value.
fn values<'a, T: Copy + 'a>(
    items: &[T],
    label: impl Fn(T) -> String,
    job: impl Fn(MassModel, f64, T) -> Job + Copy + 'a,
) -> Vec<ParameterValue<'a>> {
    items
        .iter()
        .map(|&v| (label(v), Box::new(move |m, t| job(m, t, v)) as JobOf<'a>))
        .collect()
}

/// Fig. 7: the DAF distributions along the girder.
fn fig7(r: &Results, plan: &Plan) -> Figure {
    distribution_figure(
        r,
        plan,
        "fig07_girder_distributions",
        "Fig. 7: DAF distributions of bending moment M2 and axial force N along the girder",
        &[
            ("girder M2", "DAF Φ^M2 [-]", Mark::Line, &girder_m2_dist),
            ("girder N (live)", "DAF Φ^N [-]", Mark::Line, &girder_n_dist),
        ],
    )
}

/// Fig. 8: the DAF distributions along the arch.
fn fig8(r: &Results, plan: &Plan) -> Figure {
    distribution_figure(
        r,
        plan,
        "fig08_arch_distributions",
        "Fig. 8: DAF distributions of M2 and N along the arch (rib at X2 = −B/2, by X1)",
        &[
            ("arch M2", "DAF Φ^M2 [-]", Mark::Line, &arch_m2_dist),
            ("arch N (live)", "DAF Φ^N [-]", Mark::Line, &arch_n_dist),
        ],
    )
}

/// Fig. 9: the per-hanger DAFs of the total force and of its increment, at the hanger
/// stations of the variant.
fn fig9(r: &Results, plan: &Plan) -> Figure {
    let per_hanger = |pick: fn(&Distributions) -> &[Option<f64>]| {
        move |o: &Outcome| {
            o.distributions
                .as_ref()
                .map_or(Vec::new(), |d| pairs(&hanger_xs(r, o), &half(pick(d))))
        }
    };
    distribution_figure(
        r,
        plan,
        "fig09_hanger_distributions",
        "Fig. 9: DAF of the hanger axial force, per hanger (plane X2 = −B/2)",
        &[
            (
                "hanger force, total (paper's measure)",
                "DAF Φ^SH [-]",
                Mark::Circles,
                &per_hanger(|d| &d.hanger_n),
            ),
            (
                "hanger force increment (live)",
                "DAF Φ^ΔN [-]",
                Mark::Circles,
                &per_hanger(|d| &d.hanger_dn),
            ),
        ],
    )
}

/// The parameter studies of Figs. 10-14: each a figure of DAF curves over ϑ.
struct ParameterStudy<'a> {
    /// File stem.
    stem: &'a str,
    /// Figure title.
    title: String,
    /// The parameter's values and their passages.
    values: Vec<ParameterValue<'a>>,
    /// (panel title, y label, value) per quantity.
    quantities: &'a [(&'a str, &'a str, Value)],
    /// The models, one panel column each.
    models: &'a [MassModel],
    /// A note on every panel.
    note: String,
}

/// Figs. 10-14: the strip length, εF (twice) and the number of hangers.
fn parameter_studies(plan: &Plan) -> [ParameterStudy<'_>; 5] {
    let lp_values = || {
        values(
            &plan.lps,
            |lp| format!("L_p/L = {lp}"),
            move |m, t, lp| plan.fig10(m, t, lp),
        )
    };
    let ef_values = || {
        values(
            &plan.eps_f,
            |e| format!("εF = {e:.2}"),
            move |m, t, e| plan.fig11(m, t, e),
        )
    };
    let m_values = || {
        values(
            &plan.hangers,
            |h| format!("m = {h}"),
            move |m, t, h| plan.fig13(m, t, h),
        )
    };
    [
        ParameterStudy {
            stem: "fig10_strip_length",
            title: "Fig. 10: influence of the strip length L_p/L on Φ^U3 at X1/L = 0.75 (a) and 0.5 (b)".into(),
            values: lp_values(),
            quantities: &[
                ("(a) Φ^U3 at X1/L = 0.75", "DAF [-]", daf075),
                ("(b) Φ^U3 at X1/L = 0.50", "DAF [-]", daf050),
            ],
            models: &MODELS,
            note: "paper-300; the paper shows NSA only".into(),
        },
        ParameterStudy {
            stem: "fig11_eps_f_displacement",
            title: "Fig. 11: influence of εF on Φ^U3 at X1/L = 0.75 (a) and at the arch crown (b)".into(),
            values: ef_values(),
            quantities: &[
                ("(a) girder U3 at X1/L = 0.75", "DAF [-]", daf075),
                ("(b) arch crown U3", "DAF [-]", crown),
            ],
            models: &PARAM_MODELS,
            note: "α axis: the first εF's f1 (each εF has its own, see REPORT)".into(),
        },
        ParameterStudy {
            stem: "fig12_eps_f_forces",
            title: "Fig. 12: influence of εF on the largest DAF of M2 and N in the girder (a) and the arch (b)".into(),
            values: ef_values(),
            quantities: &[
                ("(a) girder max M2", "DAF [-]", girder_m2),
                ("(a) girder max N", "DAF [-]", girder_n),
                ("(b) arch max M2", "DAF [-]", arch_m2),
                ("(b) arch max N", "DAF [-]", arch_n),
            ],
            models: &PARAM_MODELS,
            note: "α axis: the first εF's f1".into(),
        },
        ParameterStudy {
            stem: "fig13_hangers_force",
            title: format!(
                "Fig. 13: influence of the number of hangers m on the largest per-hanger DAF of the hanger force ({})",
                fig13_stiffness()
            ),
            values: m_values(),
            quantities: &[
                (
                    "total force, largest per hanger (paper's Φ^SH)",
                    "DAF [-]",
                    hanger_total,
                ),
                (
                    "force increment, largest per hanger",
                    "DAF [-]",
                    hanger_increment,
                ),
            ],
            models: &PARAM_MODELS,
            note: format!("{}; α axis: the first m's f1", fig13_stiffness()),
        },
        ParameterStudy {
            stem: "fig14_hangers_moment",
            title: format!(
                "Fig. 14: influence of the number of hangers m on the largest girder M2 DAF ({})",
                fig13_stiffness()
            ),
            values: m_values(),
            quantities: &[("girder max M2 (Φ^M2G)", "DAF [-]", girder_m2)],
            models: &PARAM_MODELS,
            note: format!("{}; α axis: the first m's f1", fig13_stiffness()),
        },
    ]
}

/// Draws every figure into `dir`; returns the figures drawn.
pub fn draw_all(plan: &Plan, r: &Results, dir: &Path) -> Result<Vec<Figure>, Error> {
    let mut figs = vec![
        fig4(r),
        fig5(r, plan),
        fig6(r, plan),
        fig7(r, plan),
        fig8(r, plan),
        fig9(r, plan),
    ];
    figs.extend(
        parameter_studies(plan)
            .iter()
            .map(|study| parameter_figure(r, plan, study)),
    );
    for f in &figs {
        f.write(dir)
            .map_err(|e| InputError::invalid("--out", e, "a writable folder"))?;
    }
    Ok(figs)
}
