//! Every character the UI writes has a glyph: in egui's fonts or in DejaVu Sans' UI subset
//! (`assets/fonts/subset.py`), with the window's fonts and with the page's. A label with a
//! glyph outside both would be drawn as a box; this fails first.

#[path = "support/rust_source.rs"]
mod rust_source;

use eframe::egui::{self, FontDefinitions, FontFamily, FontId};
use rust_source::{rust_files, split};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use tiedarch::app::fonts;

/// The sources whose strings can reach the UI: every Rust file under src/ but the paper's
/// figures (drawn with the whole DejaVu Sans) and the command line (a terminal's fonts),
/// and the train the train editor starts from.
fn ui_sources() -> Vec<PathBuf> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut files = Vec::new();
    rust_files(&root.join("src"), &["paper", "cli"], &mut files);
    files.push(root.join("assets/trains/lm71-axles.toml"));
    files
}

/// Every non-ASCII character the UI's sources write, with the first place it is written.
fn ui_characters() -> BTreeMap<char, String> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut found = BTreeMap::new();
    for path in ui_sources() {
        let text = std::fs::read_to_string(&path).unwrap();
        let chars: Vec<(char, usize)> = if path.extension().is_some_and(|e| e == "rs") {
            split(&text).literals
        } else {
            text.chars().map(|c| (c, 0)).collect()
        };
        for (c, line) in chars {
            if !c.is_ascii() && !c.is_whitespace() {
                let place = path.strip_prefix(root).unwrap().display();
                found.entry(c).or_insert_with(|| format!("{place}:{line}"));
            }
        }
    }
    found
}

/// The characters of `wanted` that neither family of `definitions` plus the UI's fallback
/// has a glyph for, and the font each family draws ϑ with.
fn missing(
    definitions: FontDefinitions,
    wanted: &BTreeMap<char, String>,
) -> (Vec<String>, Vec<Vec<String>>) {
    let ctx = egui::Context::default();
    ctx.set_fonts(definitions);
    fonts::install_fallback(&ctx);
    // The first pass loads the fonts; its texture upload is not needed here.
    let mut output = ctx.run_ui(egui::RawInput::default(), |_| {});
    output.textures_delta.clear();
    let families = [FontFamily::Proportional, FontFamily::Monospace];
    ctx.fonts_mut(|f| {
        let mut lacking = Vec::new();
        for family in &families {
            for (&c, place) in wanted {
                if !f.has_glyph(&FontId::new(14.0, family.clone()), c) {
                    lacking.push(format!("{c:?} (U+{:04X}, {place}) in {family:?}", c as u32));
                }
            }
        }
        let theta = families
            .iter()
            .map(|family| f.characters(family).get(&'ϑ').cloned().unwrap_or_default())
            .collect();
        (lacking, theta)
    })
}

#[test]
fn the_scanner_finds_the_literals_and_skips_the_comments() {
    let src = "// ☐ comment\n/* ☑ /* nested ☒ */ */ let a = \"ϑ = 0.38\"; let b = 'ü';\n\
               let c = r#\"≤ \"quoted\"\"#; let d = '\\u{2212}'; fn f<'a>(x: &'a str) {}\n\
               let e = \"a \\\" b ±\";";
    let literals = split(src).literals;
    let found: String = literals
        .iter()
        .map(|&(c, _)| c)
        .filter(|c| !c.is_ascii())
        .collect();
    assert_eq!(found, "ϑü≤−±");
    assert_eq!(literals.last(), Some(&('±', 4)));
}

#[test]
fn every_character_of_the_ui_has_a_glyph_in_the_window_and_in_the_page() {
    let wanted = ui_characters();
    // The scan reaches the UI's strings: the paper's ϑ, the speed panel's ≤, the minus sign.
    for c in ['ϑ', '≤', '−', '×', '²'] {
        assert!(wanted.contains_key(&c), "{c} not found in the UI's strings");
    }
    for (name, definitions) in [
        ("the window", FontDefinitions::default()),
        ("the page", fonts::page_fonts()),
    ] {
        let (lacking, theta) = missing(definitions, &wanted);
        assert!(
            lacking.is_empty(),
            "{name}: no glyph for {} (add the code point to assets/fonts/subset.py's BLOCKS and run it)",
            lacking.join(", ")
        );
        // egui's fonts lack ϑ: it comes from the subset, in both families.
        for faces in theta {
            assert_eq!(faces, [fonts::FALLBACK], "{name}: ϑ drawn from {faces:?}");
        }
    }
}
