//! The committed DejaVu Sans (`assets/fonts/`, with its licence): the text of the paper's
//! figures, and the visualiser's fallback for the glyphs egui's fonts lack (the paper's ϑ).

/// DejaVu Sans, TrueType.
pub static DEJAVU_SANS: &[u8] = include_bytes!("../assets/fonts/DejaVuSans.ttf");
