//! The crate's layers, defined once here, and the check that every path into another
//! top-level module of `src/` goes down or sideways, never up: a core module never names a
//! front end, a solver never names an analysis (README "How the code is laid out").
//!
//! What counts as an import is every `crate::<module>` path in the library's code and every
//! `tiedarch::<module>` path in the binary's (`use` lines, grouped `crate::{..}` lists and
//! paths written inline alike), comments left out. A `super::` path stays inside its
//! top-level module, so a top-level module file may use `super::` only inside an inline
//! `mod` (its tests).

#[path = "support/rust_source.rs"]
mod rust_source;

use rust_source::{rust_files, split};
use std::collections::BTreeSet;
use std::fs;
use std::path::Path;

/// The layers, lowest first: a module may name the modules of its own layer and of the
/// layers below it. Every top-level module of `src/` (a `src/<name>.rs` or a `src/<name>/`)
/// must be in exactly one.
const LAYERS: &[(&str, &[&str])] = &[
    // Errors as values, the atomic file writes every output goes through, and CSV text.
    ("foundation", &["error", "atomic_file", "csv_text"]),
    // The input: scenarios, their keys and derived properties.
    ("scenario", &["scenario"]),
    // Pure element kernels.
    ("elements", &["elements"]),
    // The finite-element model built from a scenario.
    ("model", &["model"]),
    // Its sparse assembly, and the moving loads on its track line.
    ("assembly and loads", &["assembly", "loads"]),
    // Linear systems, static Newton-Raphson and the eigensolver on an assembled system.
    ("numerics", &["numerics"]),
    // The prestressed bridge: its zero configuration, probes and response measurement.
    ("bridge", &["bridge"]),
    // The transient runs: they step a bridge and record its responses.
    ("solvers", &["solvers"]),
    // Modes, passages and their DAFs, sweeps, envelopes, the code check, spectra.
    ("analyses", &["analyses"]),
    // Studies, their split into shards, and running many cases in parallel with a
    // progress bar and Ctrl-C.
    ("studies", &["study", "shard", "progress"]),
    // Front ends from here up: nothing below may name them.
    ("fonts", &["fonts"]),
    ("paper and renderer", &["paper", "render"]),
    ("visualiser", &["app"]),
    ("command line", &["cli", "main"]),
];

/// The lowest front-end layer: the layers below it are the numerical core.
const FIRST_FRONT_END: &str = "fonts";

/// The layer index of a top-level module.
fn layer_of(module: &str) -> Option<usize> {
    LAYERS
        .iter()
        .position(|(_, modules)| modules.contains(&module))
}

fn front_end_start() -> usize {
    LAYERS
        .iter()
        .position(|(name, _)| *name == FIRST_FRONT_END)
        .expect("FIRST_FRONT_END names a layer")
}

/// The identifier at the start of `text`.
fn identifier(text: &str) -> &str {
    let end = text
        .find(|c: char| !(c.is_alphanumeric() || c == '_'))
        .unwrap_or(text.len());
    &text[..end]
}

/// The top-level modules that `code` names through `prefix` (`crate::` or `tiedarch::`),
/// each with its line.
fn named_modules(code: &str, prefix: &str) -> Vec<(String, usize)> {
    let mut out = Vec::new();
    let mut from = 0;
    while let Some(at) = code[from..].find(prefix) {
        let start = from + at;
        from = start + prefix.len();
        let before = code[..start].chars().next_back();
        if before.is_some_and(|c| c.is_alphanumeric() || c == '_' || c == ':' || c == '$') {
            continue;
        }
        let line = code[..start].matches('\n').count() + 1;
        let rest = &code[from..];
        if let Some(group) = rest.strip_prefix('{') {
            // `crate::{a::b, c}`: the first segment of every item at the group's top level.
            let (mut depth, mut item_start) = (0usize, true);
            for (i, c) in group.char_indices() {
                match c {
                    '{' => depth += 1,
                    '}' if depth == 0 => break,
                    '}' => depth -= 1,
                    ',' if depth == 0 => item_start = true,
                    c if item_start && depth == 0 && (c.is_alphanumeric() || c == '_') => {
                        out.push((identifier(&group[i..]).to_string(), line));
                        item_start = false;
                    }
                    c if !c.is_whitespace() => item_start = false,
                    _ => {}
                }
            }
        } else {
            let name = identifier(rest);
            if !name.is_empty() {
                out.push((name.to_string(), line));
            }
        }
    }
    out
}

/// The top-level module a file of `src/` belongs to, and whether the file is that module's
/// own file (`src/<name>.rs` or `src/<name>/mod.rs`).
fn top_module(src: &Path, file: &Path) -> (String, bool) {
    let relative = file.strip_prefix(src).expect("a file under src/");
    let parts: Vec<String> = relative
        .iter()
        .map(|p| p.to_string_lossy().into_owned())
        .collect();
    let top = parts[0].trim_end_matches(".rs").to_string();
    let own = parts.len() == 1 || (parts.len() == 2 && parts[1] == "mod.rs");
    (top, own)
}

/// Where a module's own file uses `super::` before any inline `mod`: that `super` is the
/// crate root, and the path must be written `crate::` so that this check sees it.
fn root_super(code: &str) -> Option<usize> {
    for (i, line) in code.lines().enumerate() {
        let t = line.trim_start();
        let t = t.strip_prefix("pub ").unwrap_or(t);
        if t.starts_with("mod ") && t.trim_end().ends_with('{') {
            return None;
        }
        if line.contains("super::") {
            return Some(i + 1);
        }
    }
    None
}

/// Every import of `src/` that goes up a layer, or from the core into a front end, or
/// names a module no layer holds, as readable lines.
fn violations(src: &Path) -> Vec<String> {
    let front_end = front_end_start();
    let mut files = Vec::new();
    rust_files(src, &[], &mut files);
    files.sort();
    let mut found = Vec::new();
    for file in &files {
        if file == &src.join("lib.rs") {
            continue;
        }
        let (top, own) = top_module(src, file);
        let shown = file.display();
        let Some(layer) = layer_of(&top) else {
            found.push(format!(
                "{shown}: module `{top}` is in no layer of tests/layers.rs"
            ));
            continue;
        };
        let code = split(&fs::read_to_string(file).expect("a readable file")).code;
        if own && let Some(line) = root_super(&code) {
            found.push(format!(
                "{shown}:{line}: `super::` from a top-level module: write `crate::`"
            ));
        }
        let binary = matches!(top.as_str(), "main" | "cli");
        let prefix = if binary { "tiedarch::" } else { "crate::" };
        for (name, line) in named_modules(&code, prefix) {
            let Some(other) = layer_of(&name) else {
                found.push(format!(
                    "{shown}:{line}: names `{name}`, which is in no layer of tests/layers.rs"
                ));
                continue;
            };
            if other > layer {
                let why = if layer < front_end && other >= front_end {
                    "a core module names a front end"
                } else {
                    "a lower layer names a higher one"
                };
                found.push(format!(
                    "{shown}:{line}: `{top}` (layer {}) names `{name}` (layer {}): {why}",
                    LAYERS[layer].0, LAYERS[other].0
                ));
            }
        }
    }
    found
}

#[test]
fn every_layer_imports_only_its_own_and_lower_layers() {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let found = violations(&src);
    assert!(
        found.is_empty(),
        "imports against the layers:\n{}",
        found.join("\n")
    );
}

#[test]
fn every_listed_module_exists_once() {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let mut seen = BTreeSet::new();
    for (_, modules) in LAYERS {
        for m in *modules {
            assert!(seen.insert(*m), "`{m}` is in two layers");
            assert!(
                src.join(format!("{m}.rs")).is_file() || src.join(m).is_dir(),
                "`{m}` is listed in a layer but src/ has no such module"
            );
        }
    }
}

#[test]
fn the_parser_sees_every_form_of_path() {
    let code = split(
        "use crate::{error::Error, model::{self, Model}};\n\
         // use crate::app::style;\n\
         /// [`crate::render::scene`]\n\
         let s = \"// not a comment\"; let q = '\"'; let x = crate::loads::MovingLoad::Strip;\n\
         let r = r#\"crate::app \" // \"#; let y: crate::numerics::X<'_>;\n\
         fn f() -> $crate::paper::X {}\n",
    )
    .code;
    let names: Vec<String> = named_modules(&code, "crate::")
        .into_iter()
        .map(|(n, _)| n)
        .collect();
    assert_eq!(names, ["error", "model", "loads", "numerics"]);
}
