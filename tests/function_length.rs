//! No function of the library or the binary is longer than [`MAX_LINES`] lines (issue 15: a
//! front end is one function per subcommand, figure or panel, not one big function), but
//! those in generated data tables. A function's length is its body's, from the line of its
//! opening brace to that of its closing one, comments and literals included in the count,
//! their braces left out.

#[path = "support/rust_source.rs"]
mod rust_source;

use rust_source::{rust_files, split};
use std::fs;
use std::path::Path;

/// The longest a function may be, lines.
const MAX_LINES: usize = 120;

/// Files of generated data tables (none today): their functions are tables, not code.
const GENERATED: &[&str] = &[];

/// Every `fn` of `code` (comments dropped, literals blanked) with a body: its name, the
/// line of its `fn` and its length in lines.
fn functions(code: &str) -> Vec<(String, usize, usize)> {
    let bytes = code.as_bytes();
    let mut out = Vec::new();
    let mut from = 0;
    while let Some(at) = code[from..].find("fn ") {
        let start = from + at;
        from = start + 3;
        let word_start =
            start == 0 || !(bytes[start - 1].is_ascii_alphanumeric() || bytes[start - 1] == b'_');
        if !word_start {
            continue;
        }
        let name: String = code[from..]
            .chars()
            .take_while(|c| c.is_alphanumeric() || *c == '_')
            .collect();
        if name.is_empty() {
            continue;
        }
        // The body opens at the first `{` outside the signature's parentheses, brackets
        // and generics; a `;` first is a declaration without one.
        let mut depth = 0i32;
        let mut open = None;
        for (i, c) in code[from..].char_indices() {
            match c {
                '(' | '[' => depth += 1,
                ')' | ']' => depth -= 1,
                ';' if depth == 0 => break,
                '{' if depth == 0 => {
                    open = Some(from + i);
                    break;
                }
                _ => {}
            }
        }
        let Some(open) = open else {
            continue;
        };
        let mut braces = 0usize;
        let mut close = code.len();
        for (i, c) in code[open..].char_indices() {
            match c {
                '{' => braces += 1,
                '}' => {
                    braces -= 1;
                    if braces == 0 {
                        close = open + i;
                        break;
                    }
                }
                _ => {}
            }
        }
        let line_of = |at: usize| code[..at].matches('\n').count() + 1;
        out.push((name, line_of(start), line_of(close) - line_of(open) + 1));
    }
    out
}

#[test]
fn no_function_is_longer_than_120_lines() {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let mut files = Vec::new();
    rust_files(&src, &[], &mut files);
    let mut long = Vec::new();
    for file in files {
        let relative = file.strip_prefix(&src).expect("under src/");
        if GENERATED.iter().any(|g| relative.ends_with(g)) {
            continue;
        }
        let text = fs::read_to_string(&file).expect("a readable source file");
        // Character literals stay in the split code: their braces are no block.
        let code = split(&text)
            .code
            .replace("'{'", "' '")
            .replace("'}'", "' '");
        for (name, line, lines) in functions(&code) {
            if lines > MAX_LINES {
                long.push(format!(
                    "src/{}:{line} fn {name}: {lines} lines",
                    relative.display()
                ));
            }
        }
    }
    assert!(
        long.is_empty(),
        "functions over {MAX_LINES} lines:\n{}",
        long.join("\n")
    );
}

#[test]
fn the_scan_measures_a_body_from_brace_to_brace() {
    let code = "trait T { fn declared(&self); }\nfn f<const N: usize>(a: [u8; N]) -> u8 {\n    let s = \"  \";\n    { a[0] }\n}\n";
    let found = functions(code);
    assert_eq!(found, vec![("f".to_string(), 2, 4)]);
}
