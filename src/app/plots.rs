//! The live plots (egui_plot), all with axes, units and legends: the time history with
//! its quasi-static reference and the running DAF, the DAF-versus-ϑ curves of the four
//! mass models (computed in the background; a click on a point plays its passage), the
//! amplitude spectrum with the natural frequencies, and the mode viewer.

use super::curves;
use super::load_choice::LoadChoice;
use super::model_choice::{MassModel, label};
use super::solver::{AccelerationView, Command, DafPoint, History, Snapshot};
use super::style::{
    NATURAL_FREQUENCY_COLOUR, PHI2_COLOUR, PHI3_COLOUR, RESONANCE_COLOUR, STABILITY_LIMIT_FILL,
    acceleration_bands, colour32 as colour,
};
use super::{PlotTab, Response, TiedArchApp};
use crate::analyses::bridge_code::{self, Member};
use eframe::egui;
use egui_plot::{
    Axis, AxisHints, Corner, HLine, Legend, Line, LineStyle, Plot, PlotPoint, PlotUi, Points, Span,
    VLine, VPlacement, log_grid_spacer,
};

/// The member whose determinant length LΦ applies to a response: the girder's
/// deflections to the girder, the crown's to the arch.
fn member_of(r: Response) -> Member {
    match r {
        Response::Crown => Member::Arch,
        _ => Member::Girder,
    }
}

/// Horizontal lines at the code's Φ2 and Φ3 (EN 1991-2 6.4.5.2) of `member` of the
/// snapshot's bridge.
pub fn phi_lines(p: &mut PlotUi, snap: &Snapshot, member: Member) {
    let Some(bridge) = snap.bridge.as_ref() else {
        return;
    };
    let l_phi = member.determinant_length_of(bridge);
    p.hline(
        HLine::new(
            format!(
                "Φ2 = {:.3} ({}, LΦ = {l_phi:.0} m)",
                bridge_code::phi2(l_phi),
                member.name()
            ),
            bridge_code::phi2(l_phi),
        )
        .color(PHI2_COLOUR)
        .style(LineStyle::dashed_dense()),
    );
    p.hline(
        HLine::new(
            format!("Φ3 = {:.3}", bridge_code::phi3(l_phi)),
            bridge_code::phi3(l_phi),
        )
        .color(PHI3_COLOUR)
        .style(LineStyle::dotted_dense()),
    );
}

/// How many vertical frequencies the DAF curve marks resonances of.
const MARKED_FREQUENCIES: usize = 2;

/// Resonance speeds v = n_k D / i of the run's train (D its coach length, n_k the first
/// [`MARKED_FREQUENCIES`] vertical frequencies), inside `[0, theta_max]` in ϑ.
fn resonance_speeds(snap: &Snapshot, theta_max: f64) -> Vec<bridge_code::MarkedSpeed> {
    let (Some(d), Some(facts)) = (snap.coach_length, snap.facts.as_ref()) else {
        return Vec::new();
    };
    let mut vertical = facts.vertical_frequencies_hz();
    vertical.truncate(MARKED_FREQUENCIES);
    bridge_code::resonance_speeds(&vertical, d, 0.0, theta_max * snap.speed_scale)
}

/// The top of the DAF curves' ϑ axis: the curves' last speed, or the current ϑ beyond it.
fn theta_max(snap: &Snapshot) -> f64 {
    let last = curve_thetas(snap).last().copied().unwrap_or(1.0);
    last.max(snap.settings.theta)
}

/// The curves' speeds of the snapshot's bridge and load (as the solver computes them).
fn curve_thetas(snap: &Snapshot) -> Vec<f64> {
    let (Some(bridge), Some(facts)) = (snap.bridge.as_ref(), snap.facts.as_ref()) else {
        return Vec::new();
    };
    let scale = bridge.properties.as_ref().map(|p| p.speed_scale);
    let per_alpha = 2.0 * facts.first_vertical_hz * bridge.model.span;
    curves::thetas(&snap.settings.load, scale, per_alpha)
}

/// A curve point's DAF of the selected response.
fn curve_daf(point: &DafPoint, r: Response) -> Option<f64> {
    let d = &point.dafs;
    match r {
        Response::GirderMid => d.girder_u3_050,
        Response::GirderThreeQuarter => d.girder_u3_075,
        Response::Crown => d.arch_u3_crown,
    }
    .filter(|v| v.is_finite())
}

/// The DAF of `model`'s curve at `theta`, linear between its neighbouring points (None
/// outside the curve or across a gap wider than two speeds).
fn curve_at(points: &[[f64; 2]], theta: f64, gap: f64) -> Option<f64> {
    let i = points.partition_point(|p| p[0] < theta);
    match (i.checked_sub(1).map(|j| points[j]), points.get(i)) {
        (_, Some(b)) if (b[0] - theta).abs() < 1e-9 => Some(b[1]),
        (Some(a), Some(b)) if b[0] - a[0] <= gap => {
            Some(a[1] + (b[1] - a[1]) * (theta - a[0]) / (b[0] - a[0]))
        }
        _ => None,
    }
}

fn series(h: &History, r: Response) -> &[f64] {
    match r {
        Response::GirderMid => &h.girder_u3_050,
        Response::GirderThreeQuarter => &h.girder_u3_075,
        Response::Crown => &h.crown_u3,
    }
}

/// The acceleration view of the girder point nearest the response `r` (the crown's
/// vertical acceleration is not recorded: the girder's midspan stands in for it).
fn acceleration(snap: &Snapshot, r: Response) -> &AccelerationView {
    match r {
        Response::GirderThreeQuarter => &snap.accelerations[1],
        _ => &snap.accelerations[0],
    }
}

/// Points `(t, v)` with non-finite values dropped (never draw NaN).
fn points(t: &[f64], v: &[f64], scale: f64) -> Vec<[f64; 2]> {
    t.iter()
        .zip(v)
        .filter(|(a, b)| a.is_finite() && b.is_finite())
        .map(|(a, b)| [*a, b * scale])
        .collect()
}

/// Running DAF: max |u| so far over max |u_qs| so far.
fn running_daf(run: &[f64], reference: &[f64], t: &[f64]) -> Vec<[f64; 2]> {
    let (mut a, mut b) = (0.0f64, 0.0f64);
    let mut out = Vec::with_capacity(t.len());
    for ((x, r), t) in run.iter().zip(reference).zip(t) {
        a = a.max(x.abs());
        b = b.max(r.abs());
        if b > 1e-9 && a.is_finite() {
            out.push([*t, a / b]);
        }
    }
    out
}

/// The bottom panel.
pub fn plots_ui(ui: &mut egui::Ui, app: &mut TiedArchApp, snap: &Snapshot) {
    ui.horizontal(|ui| {
        for tab in PlotTab::ALL {
            ui.selectable_value(&mut app.view.tab, tab, tab.label());
        }
        ui.separator();
        egui::ComboBox::from_label("response")
            .selected_text(app.view.response.label())
            .show_ui(ui, |ui| {
                for r in Response::ALL {
                    ui.selectable_value(&mut app.view.response, r, r.label());
                }
            });
    });
    match app.view.tab {
        PlotTab::History => history_ui(ui, app, snap),
        PlotTab::DafCurve => daf_curve_ui(ui, app, snap),
        PlotTab::Spectrum => spectrum_ui(ui, app, snap),
        PlotTab::Modes => modes_ui(ui, app, snap),
        PlotTab::CodeCheck => {
            let timings = !app.deterministic;
            super::code_check::code_check_ui(ui, &mut app.code_check, snap, timings);
        }
    }
}

fn history_ui(ui: &mut egui::Ui, app: &TiedArchApp, snap: &Snapshot) {
    let r = app.view.response;
    let h = &snap.history;
    let q = &snap.reference;
    let run = points(&h.t, series(h, r), 1e3);
    let reference = points(&q.t, series(q, r), 1e3);
    let daf = running_daf(series(h, r), series(q, r), &h.t);
    let width = ui.available_width();
    ui.horizontal(|ui| {
        Plot::new("history")
            .height(210.0)
            .width(width * 0.62)
            .legend(Legend::default())
            .x_axis_label("t [s]")
            .x_grid_spacer(log_grid_spacer(5))
            .y_axis_label(format!("{} [mm]", r.label()))
            .include_x(0.0)
            .include_x(snap.end_time)
            .show(ui, |p| {
                p.line(
                    Line::new(
                        format!(
                            "{} ϑ={:.2}",
                            label(snap.settings.model),
                            snap.settings.theta
                        ),
                        run,
                    )
                    .color(colour(snap.settings.model))
                    .width(2.0),
                );
                for track in snap.comparison.iter() {
                    let h = &track.history;
                    let name = match &track.diverged {
                        Some((t, _)) => format!("{} (diverged at {t:.2} s)", label(track.model)),
                        None => label(track.model),
                    };
                    p.line(
                        Line::new(name, points(&h.t, series(h, r), 1e3))
                            .color(colour(track.model))
                            .width(1.5),
                    );
                }
                p.line(
                    Line::new("quasi-static reference", reference)
                        .color(egui::Color32::LIGHT_GRAY)
                        .style(LineStyle::dashed_loose()),
                );
            });
        Plot::new("running_daf")
            .height(210.0)
            .legend(Legend::default())
            .x_axis_label("t [s]")
            .x_grid_spacer(log_grid_spacer(5))
            .y_axis_label("running DAF [-]")
            .include_y(1.0)
            .include_x(0.0)
            .include_x(snap.end_time)
            .show(ui, |p| {
                p.line(
                    Line::new("max|u| / max|u_qs| so far", daf).color(colour(snap.settings.model)),
                );
                phi_lines(p, snap, member_of(r));
            });
    });
}

/// How near a click must be to a curve's point to play it, px.
const CLICK_RADIUS: f32 = 12.0;

/// The point (model, ϑ) of `points` (with their screen positions) nearest `at`, within
/// `radius` px.
fn point_under(
    points: impl Iterator<Item = (MassModel, f64, egui::Pos2)>,
    at: egui::Pos2,
    radius: f32,
) -> Option<(MassModel, f64)> {
    points
        .map(|(m, theta, pos)| (pos.distance(at), m, theta))
        .filter(|c| c.0 <= radius)
        .min_by(|a, b| a.0.total_cmp(&b.0))
        .map(|(_, m, theta)| (m, theta))
}

/// The DAF curves over ϑ of every model, the current passage and the resonance speeds;
/// a click on a point plays its passage.
fn daf_curve_ui(ui: &mut egui::Ui, app: &mut TiedArchApp, snap: &Snapshot) {
    let r = app.view.response;
    let strip = snap.settings.load == LoadChoice::Strip;
    let thetas = curve_thetas(snap);
    // The band past the stability limit applies where the strip covers the whole span.
    let limit = snap.whole_span_limit();
    daf_curve_caption_ui(ui, snap, &thetas, strip, limit);
    let top = theta_max(snap);
    let shown = Plot::new("daf_curve")
        .legend(
            // Away from the points: a train's speeds fill the right, the strip's the left.
            Legend::default()
                .position(if strip {
                    Corner::LeftTop
                } else {
                    Corner::RightTop
                })
                .text_style(egui::TextStyle::Small),
        )
        .custom_x_axes(speed_axes(snap.speed_scale))
        .y_axis_label(format!("DAF of {} [-]", r.label()))
        // The x-range is the sweep's (and the current passage's), not from zero.
        .include_x(
            thetas
                .first()
                .copied()
                .unwrap_or(0.0)
                .min(snap.settings.theta),
        )
        .include_x(top)
        .include_y(1.0)
        .show(ui, |p| daf_curve_plot(p, snap, r, &thetas, limit));
    if let Some((model, theta)) = shown.inner {
        let mut settings = app.settings.clone();
        settings.model = model;
        settings.terms = model.terms();
        settings.theta = theta;
        app.set_settings(settings);
        app.solver.send(Command::Play);
    }
}

/// What the curves show: their speeds, progress and the stability limit.
fn daf_curve_caption_ui(
    ui: &mut egui::Ui,
    snap: &Snapshot,
    thetas: &[f64],
    strip: bool,
    limit: Option<f64>,
) {
    ui.horizontal_wrapped(|ui| {
        let what = match (thetas.first(), thetas.last(), strip) {
            (Some(a), Some(b), true) => format!("ϑ = {a:.2} … {b:.2}"),
            (Some(a), Some(b), false) => format!(
                "{:.0} … {:.0} km/h, {}",
                a * snap.speed_scale * 3.6,
                b * snap.speed_scale * 3.6,
                snap.settings.load.label()
            ),
            _ => String::new(),
        };
        match (snap.curve_progress, snap.curves) {
            (Some(s), _) => ui.label(format!(
                "curves: {}/{} passages ({what}, reduced model)",
                s.done, s.total
            )),
            (None, true) => ui.label(format!(
                "curves of MFM, SA, NSA, NSA-C at {} speeds ({what}, reduced model)",
                thetas.len()
            )),
            (None, false) => ui.label(format!("finished passages only ({what}: curves off)")),
        };
        ui.small("Click a point to play its passage.");
        if let Some(l) = limit {
            ui.small(format!(
                "Past ϑ = {l:.3} the whole span loaded has no stable equilibrium under the centripetal term: NSA and NSA-C are not run there (no design value)."
            ));
        }
    });
}

/// The ϑ axis and, where the speed scale is known, a second speed axis in km/h (ϑ is
/// eq. 13's scale, far from train speeds).
fn speed_axes(scale: f64) -> Vec<AxisHints<'static>> {
    let mut axes = vec![AxisHints::new_x().label("ϑ [-]")];
    if scale > 0.0 {
        axes.push(
            AxisHints::new_x()
                .label("speed [km/h]")
                .placement(VPlacement::Top)
                .formatter(move |mark, _| format!("{:.0}", mark.value * scale * 3.6)),
        );
    }
    axes
}

/// The curves' plot: the stability band, each model's curve, the current passage, the
/// code's φ lines, the real-train curve and the resonance speeds; returns the point
/// clicked, if any.
fn daf_curve_plot(
    p: &mut PlotUi,
    snap: &Snapshot,
    r: Response,
    thetas: &[f64],
    limit: Option<f64>,
) -> Option<(MassModel, f64)> {
    let top = theta_max(snap);
    let step = thetas
        .get(1)
        .zip(thetas.first())
        .map_or(0.0, |(b, a)| b - a);
    let curve_of = |m: MassModel| -> Vec<[f64; 2]> {
        snap.daf_curve
            .iter()
            .filter(|d| d.model == m)
            .filter_map(|d| curve_daf(d, r).map(|v| [d.theta, v]))
            .collect()
    };
    if let Some(l) = limit {
        p.span(
            Span::new(
                "past the stability limit (whole span loaded)",
                l..=top.max(l),
            )
            .axis(Axis::X)
            .fill(STABILITY_LIMIT_FILL),
        );
    }
    for m in MassModel::ALL {
        let pts = curve_of(m);
        if pts.is_empty() {
            continue;
        }
        // One name for the line and its points: one legend entry.
        p.line(Line::new(label(m), pts.clone()).color(colour(m)));
        p.points(Points::new(label(m), pts).color(colour(m)).radius(2.5));
    }
    // The current passage: a line at its ϑ and a marker on its model's curve.
    let theta = snap.settings.theta;
    let current = format!("current ϑ = {theta:.3}");
    p.vline(VLine::new(current.clone(), theta).color(egui::Color32::YELLOW));
    if let Some(v) = curve_at(&curve_of(snap.settings.model), theta, 2.5 * step) {
        p.points(
            Points::new(current, vec![[theta, v]])
                .color(egui::Color32::YELLOW)
                .radius(6.0),
        );
    }
    phi_lines(p, snap, member_of(r));
    real_train_curve(p, snap, top);
    // One legend entry for every marker (the same name groups them).
    let marks = resonance_speeds(snap, top);
    let name = format!(
        "resonance v = n·D/i, n1 and n2 ({}, D = {:.0} m)",
        snap.settings.load.label(),
        snap.coach_length.unwrap_or(0.0)
    );
    for m in marks {
        p.vline(
            VLine::new(name.clone(), m.speed_mps / snap.speed_scale)
                .color(RESONANCE_COLOUR)
                .style(LineStyle::dashed_loose()),
        );
    }
    // The point under a click.
    let clicked = p.response().clicked();
    let at = p.response().interact_pointer_pos().filter(|_| clicked)?;
    let on_screen = snap.daf_curve.iter().filter_map(|d| {
        let v = curve_daf(d, r)?;
        Some((
            d.model,
            d.theta,
            p.screen_from_plot(PlotPoint::new(d.theta, v)),
        ))
    });
    point_under(on_screen, at, CLICK_RADIUS)
}

/// Annex C's real-train factor 1 + φ' + φ''/2 of the girder against ϑ (n0 the first
/// vertical frequency).
fn real_train_curve(p: &mut PlotUi, snap: &Snapshot, theta_max: f64) {
    let (Some(bridge), Some(facts)) = (snap.bridge.as_ref(), snap.facts.as_ref()) else {
        return;
    };
    if snap.speed_scale <= 0.0 {
        return;
    }
    let l_phi = Member::Girder.determinant_length_of(bridge);
    let pts: Vec<[f64; 2]> = (1..=120)
        .map(|k| theta_max * f64::from(k) / 120.0)
        .map(|theta| {
            let v = theta * snap.speed_scale;
            let f = bridge_code::real_train(v, l_phi, facts.first_vertical_hz);
            [theta, f.careful]
        })
        .filter(|q| q[1].is_finite())
        .collect();
    p.line(
        Line::new("1 + φ' + φ''/2 (Annex C, real trains)", pts)
            .color(PHI2_COLOUR)
            .width(1.0)
            .style(LineStyle::dotted_loose()),
    );
}

fn spectrum_ui(ui: &mut egui::Ui, app: &TiedArchApp, snap: &Snapshot) {
    let r = app.view.response;
    let view = acceleration(snap, r);
    let (filtered, band_hz) = (&view.low_passed, view.band_hz);
    let width = ui.available_width();
    let peak = filtered.iter().fold(0.0f64, |m, a| m.max(a.abs()));
    ui.horizontal(|ui| {
        Plot::new("acceleration")
            .height(210.0)
            .width(width * 0.45)
            .legend(Legend::default())
            .x_axis_label("t [s]")
            .x_grid_spacer(log_grid_spacer(5))
            .y_axis_label(format!("|a| at {} [m/s²]", r.label()))
            .include_x(0.0)
            .include_x(snap.end_time)
            .include_y(0.0)
            .include_y(1.2 * bridge_code::DIRECT_FASTENING_LIMIT)
            .show(ui, |p| {
                acceleration_bands(p, 1.2 * peak);
                let abs: Vec<f64> = filtered.iter().map(|a| a.abs()).collect();
                p.line(
                    Line::new(
                        format!(
                            "|a| low-passed to {:.0} Hz (peak {peak:.2} m/s²)",
                            band_hz.unwrap_or(0.0)
                        ),
                        points(&snap.history.t, &abs, 1.0),
                    )
                    .color(egui::Color32::LIGHT_BLUE),
                );
            });
        spectrum_plot(ui, snap, view.spectrum.as_ref());
    });
}

fn spectrum_plot(
    ui: &mut egui::Ui,
    snap: &Snapshot,
    spectrum: Option<&crate::analyses::spectrum::AmplitudeSpectrum>,
) {
    Plot::new("spectrum")
        .height(210.0)
        .legend(Legend::default())
        .x_axis_label("f [Hz]")
        .y_axis_label("amplitude of the acceleration [m/s²]")
        .include_x(0.0)
        .include_x(3.0)
        .show(ui, |p| {
            if let Some(s) = spectrum {
                let pts: Vec<[f64; 2]> = s
                    .frequencies_hz
                    .iter()
                    .zip(&s.amplitudes)
                    .filter(|(f, a)| f.is_finite() && a.is_finite() && **f <= 3.0)
                    .map(|(f, a)| [*f, *a])
                    .collect();
                p.line(
                    Line::new("acceleration spectrum at the selected point", pts)
                        .color(egui::Color32::LIGHT_BLUE),
                );
            }
            // One legend entry for all the lines (the same name groups them).
            let name = format!("natural frequencies, modes 1-{}", snap.modes.len());
            for m in snap.modes.iter().filter(|m| m.frequency_hz.is_finite()) {
                p.vline(VLine::new(name.clone(), m.frequency_hz).color(NATURAL_FREQUENCY_COLOUR));
            }
        });
}

fn modes_ui(ui: &mut egui::Ui, app: &mut TiedArchApp, snap: &Snapshot) {
    ui.horizontal(|ui| {
        ui.checkbox(&mut app.view.animate_mode, "animate");
        ui.label("The 3D view shows the selected mode while this tab is open (coloured by displacement).");
    });
    egui::ScrollArea::vertical().show(ui, |ui| {
        egui::Grid::new("modes")
            .striped(true)
            .num_columns(4)
            .show(ui, |ui| {
                ui.strong("mode");
                ui.strong("f [Hz]");
                ui.strong("T [s]");
                ui.strong("class");
                ui.end_row();
                for (i, m) in snap.modes.iter().enumerate() {
                    if ui
                        .selectable_label(app.view.mode == i, format!("{}", m.index))
                        .clicked()
                    {
                        app.view.mode = i;
                    }
                    ui.label(format!("{:.4}", m.frequency_hz));
                    ui.label(format!("{:.3}", m.period_s));
                    ui.label(m.class.name());
                    ui.end_row();
                }
            });
    });
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_marker_interpolates_between_neighbours_and_not_across_a_gap() {
        let pts = [[0.1, 1.0], [0.2, 2.0], [0.6, 3.0]];
        assert_eq!(curve_at(&pts, 0.15, 0.25), Some(1.5));
        assert_eq!(curve_at(&pts, 0.2, 0.25), Some(2.0));
        // 0.2 … 0.6 is wider than the gap allowed: no marker there.
        assert_eq!(curve_at(&pts, 0.4, 0.25), None);
        assert_eq!(curve_at(&pts, 0.05, 0.25), None);
        assert_eq!(curve_at(&pts, 0.7, 0.25), None);
    }

    #[test]
    fn a_click_takes_the_nearest_point_within_the_radius() {
        let pts = [
            (MassModel::Mfm, 0.1, egui::pos2(100.0, 100.0)),
            (MassModel::Sa, 0.1, egui::pos2(100.0, 108.0)),
            (MassModel::Nsa, 0.2, egui::pos2(200.0, 100.0)),
        ];
        let under = |x, y| point_under(pts.into_iter(), egui::pos2(x, y), CLICK_RADIUS);
        assert_eq!(under(101.0, 106.0), Some((MassModel::Sa, 0.1)));
        assert_eq!(under(99.0, 101.0), Some((MassModel::Mfm, 0.1)));
        assert_eq!(under(150.0, 100.0), None);
    }
}
