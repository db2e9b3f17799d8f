//! The visualiser's colours and bands in one place: the plots, keys, labels and the 3D
//! view's inputs take them from here, so that one quantity has one colour everywhere.

use crate::analyses::bridge_code::{self, Member};
use crate::loads::moving_strip::MassModel;
use eframe::egui::Color32;
use egui_plot::{Axis, PlotUi, Span};

/// Φ2's colour on every plot.
pub const PHI2_COLOUR: Color32 = Color32::from_rgb(90, 200, 120);
/// Φ3's colour.
pub const PHI3_COLOUR: Color32 = Color32::from_rgb(200, 120, 220);
/// The colour of resonance-speed markers.
pub const RESONANCE_COLOUR: Color32 = Color32::from_rgba_premultiplied(230, 80, 80, 150);
/// The band of the DAF-versus-ϑ plot past the stability limit (whole span loaded).
pub const STABILITY_LIMIT_FILL: Color32 = Color32::from_rgba_unmultiplied_const(220, 60, 60, 30);
/// The natural frequencies' lines on the amplitude spectrum.
pub const NATURAL_FREQUENCY_COLOUR: Color32 =
    Color32::from_rgba_unmultiplied_const(250, 200, 60, 120);
/// Each member's colour on the code check's DAF-versus-speed plot.
pub const MEMBER_COLOURS: [(Member, Color32); 3] = [
    (Member::Girder, Color32::from_rgb(240, 150, 60)),
    (Member::Arch, Color32::from_rgb(90, 160, 240)),
    (Member::Hanger, Color32::from_rgb(200, 200, 90)),
];
/// Text of an error or of a check that fails.
pub const ERROR_TEXT: Color32 = Color32::from_rgb(255, 110, 110);
/// Text of a check that passes.
pub const OK_TEXT: Color32 = Color32::from_rgb(120, 220, 120);
/// The fill of a warning banner.
pub const BANNER_FILL: Color32 = Color32::from_rgb(120, 20, 20);
/// The 3D view's background.
pub const VIEW_BACKGROUND: Color32 = Color32::from_rgb(27, 27, 30);
/// Colours (sRGB, [0, 1] per channel) of the inertial-force parts: standard, Coriolis,
/// centripetal.
pub const INERTIAL_COLOURS: [[f32; 3]; 3] =
    [[0.30, 0.75, 1.0], [0.95, 0.35, 0.85], [1.0, 0.85, 0.25]];

/// A fixed display colour (sRGB) of a model, for comparisons.
pub fn colour(model: MassModel) -> [f32; 3] {
    match model {
        MassModel::Mfm => [0.60, 0.60, 0.60],
        MassModel::Sa => [0.20, 0.55, 0.95],
        MassModel::Nsa => [0.95, 0.45, 0.10],
        MassModel::NsaC => [0.35, 0.80, 0.35],
    }
}

/// An sRGB colour of the renderer ([0, 1] per channel) as egui's colour type.
pub fn rgb32(c: [f32; 3]) -> Color32 {
    Color32::from_rgb(
        (c[0] * 255.0) as u8,
        (c[1] * 255.0) as u8,
        (c[2] * 255.0) as u8,
    )
}

/// [`colour`] as egui's colour type, for plots and keys.
pub fn colour32(model: MassModel) -> Color32 {
    rgb32(colour(model))
}

/// The deck-acceleration limits (EN 1990 A2.4.4.2.1) as bands: below 3.5 m/s², up to
/// 5 m/s² (ballasted track exceeded), above (direct fastening exceeded), to `top`.
pub fn acceleration_bands(p: &mut PlotUi, top: f64) {
    let (ballasted, direct) = (
        bridge_code::BALLASTED_LIMIT,
        bridge_code::DIRECT_FASTENING_LIMIT,
    );
    let top = top.max(1.2 * direct);
    p.span(
        Span::new(format!("≤ {ballasted} m/s²"), 0.0..=ballasted)
            .axis(Axis::Y)
            .fill(Color32::from_rgba_unmultiplied(60, 160, 80, 28)),
    );
    p.span(
        Span::new(
            format!("> {ballasted} m/s²: ballasted limit"),
            ballasted..=direct,
        )
        .axis(Axis::Y)
        .fill(Color32::from_rgba_unmultiplied(230, 170, 40, 40)),
    );
    p.span(
        Span::new(
            format!("> {direct} m/s²: direct-fastening limit"),
            direct..=top,
        )
        .axis(Axis::Y)
        .fill(Color32::from_rgba_unmultiplied(220, 60, 60, 40)),
    );
}
