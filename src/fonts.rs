//! The committed DejaVu Sans (`assets/fonts/`, with its licence): the whole font for the
//! text of the paper's figures, and a subset of it as the visualiser's fallback for the
//! glyphs egui's fonts lack (the paper's ϑ).

/// DejaVu Sans, TrueType, whole: the paper's figures (native only).
#[cfg(not(target_arch = "wasm32"))]
pub static DEJAVU_SANS: &[u8] = include_bytes!("../assets/fonts/DejaVuSans.ttf");

/// DejaVu Sans cut to the glyphs of the UI's blocks that egui's Ubuntu-Light and egui-icons
/// lack (Greek symbols, combining accents, sub- and superscripts, math operators, arrows,
/// the playback triangles), outlines and hinting unchanged: 47 KB instead of 760 KB in the
/// page. `assets/fonts/subset.py` regenerates it; `tests/fonts.rs` checks that it and
/// egui's fonts cover every character of the UI's strings.
pub static DEJAVU_SANS_UI: &[u8] = include_bytes!("../assets/fonts/DejaVuSans-UI.ttf");
