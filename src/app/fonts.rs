//! The visualiser's fonts: egui's own, then DejaVu Sans' UI subset
//! ([`crate::fonts::DEJAVU_SANS_UI`]) for the glyphs they lack (the paper's ϑ, U+03D1).

use eframe::egui::{self, FontData, FontDefinitions, FontFamily, FontTweak};
use std::sync::Arc;

/// The name the subset is installed under.
pub const FALLBACK: &str = "DejaVuSans-UI";

/// Adds DejaVu Sans' UI subset after the fonts `ctx` already has, in both families: a
/// character egui's fonts lack is drawn from it, natively and in the page alike.
pub fn install_fallback(ctx: &egui::Context) {
    let lowest = |family| egui::epaint::text::InsertFontFamily {
        family,
        priority: egui::epaint::text::FontPriority::Lowest,
    };
    ctx.add_font(egui::epaint::text::FontInsert::new(
        FALLBACK,
        FontData::from_static(crate::fonts::DEJAVU_SANS_UI),
        vec![
            lowest(FontFamily::Proportional),
            lowest(FontFamily::Monospace),
        ],
    ));
}

/// The page's fonts: egui's defaults without its monospace Hack (309 KB of wasm):
/// Ubuntu-Light for both families, then the icons egui draws with, as egui's defaults order
/// them. The page's monospace text (the train editor) is then proportional.
pub fn page_fonts() -> FontDefinitions {
    let mut fonts = FontDefinitions::empty();
    fonts.font_data.insert(
        "Ubuntu-Light".into(),
        Arc::new(FontData::from_static(epaint_default_fonts::UBUNTU_LIGHT)),
    );
    fonts.font_data.insert(
        "egui-icons".into(),
        Arc::new(
            FontData::from_static(epaint_default_fonts::EGUI_ICONS).tweak(FontTweak {
                scale: 0.90,
                ..Default::default()
            }),
        ),
    );
    for family in [FontFamily::Proportional, FontFamily::Monospace] {
        fonts
            .families
            .insert(family, vec!["Ubuntu-Light".into(), "egui-icons".into()]);
    }
    fonts
}
