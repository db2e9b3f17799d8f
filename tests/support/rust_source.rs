//! The crate's Rust sources read as text: the files under a folder, and each file split into
//! its code (comments dropped, literals blanked) and the characters of its string and
//! character literals (tests/layers.rs reads the code, tests/fonts.rs the literals).

use std::fs;
use std::path::{Path, PathBuf};

/// Every `.rs` file under `dir`, but those under a folder `skip` names.
pub fn rust_files(dir: &Path, skip: &[&str], out: &mut Vec<PathBuf>) {
    let mut entries: Vec<PathBuf> = fs::read_dir(dir)
        .expect("src/ is readable")
        .map(|entry| entry.expect("a directory entry").path())
        .collect();
    entries.sort();
    for path in entries {
        if path.is_dir() {
            if !skip.iter().any(|s| path.ends_with(s)) {
                rust_files(&path, skip, out);
            }
        } else if path.extension().is_some_and(|e| e == "rs") {
            out.push(path);
        }
    }
}

/// A Rust file split into code and literals.
#[derive(Debug, Default)]
pub struct Split {
    /// The code with its comments (line, doc and block) dropped and the contents of its
    /// string literals blanked out, lines kept: a `//` or a path inside a literal is no
    /// comment and no import. Character literals stay.
    pub code: String,
    /// The characters of the string and character literals, escapes decoded where they
    /// name a character (`\u{3D1}`), each with its line.
    pub literals: Vec<(char, usize)>,
    /// Line breaks in `code` so far.
    breaks: usize,
}

impl Split {
    fn push_code(&mut self, c: char) {
        self.breaks += usize::from(c == '\n');
        self.code.push(c);
    }

    fn line(&self) -> usize {
        self.breaks + 1
    }

    /// The string literal `c` (quotes and hashes included, `open` characters before its
    /// contents and `close` after them): its contents recorded, blanked in the code.
    fn push_string(&mut self, c: &[char], open: usize, close: usize, raw: bool) {
        let mut line = self.line();
        let body = &c[open..c.len() - close];
        let mut i = 0;
        while i < body.len() {
            if body[i] == '\\' && !raw {
                line += usize::from(body.get(i + 1) == Some(&'\n'));
                let (ch, len) = escape(&body[i + 1..]);
                self.literals.extend(ch.map(|ch| (ch, line)));
                i += 1 + len;
            } else {
                line += usize::from(body[i] == '\n');
                self.literals.push((body[i], line));
                i += 1;
            }
        }
        for &ch in c {
            self.push_code(if ch == '\n' { '\n' } else { ' ' });
        }
    }
}

/// The character an escape after a backslash names (`u{3D1}`, or none for `n`, `x41`, a
/// line continuation), and how many characters it takes.
fn escape(rest: &[char]) -> (Option<char>, usize) {
    match rest.first() {
        Some('u') if rest.get(1) == Some(&'{') => {
            let close = rest.iter().position(|&c| c == '}').unwrap_or(rest.len());
            let hex: String = rest[2..close].iter().collect();
            let ch = u32::from_str_radix(&hex, 16).ok().and_then(char::from_u32);
            (ch, (close + 1).min(rest.len()))
        }
        Some('x') => (None, 3.min(rest.len())),
        Some(_) => (None, 1),
        None => (None, 0),
    }
}

/// Splits the text of a Rust file into its code and its literals.
pub fn split(text: &str) -> Split {
    let c: Vec<char> = text.chars().collect();
    let mut out = Split::default();
    let mut i = 0;
    while i < c.len() {
        let next = c.get(i + 1).copied();
        if c[i] == '/' && next == Some('/') {
            while i < c.len() && c[i] != '\n' {
                i += 1;
            }
        } else if c[i] == '/' && next == Some('*') {
            let mut depth = 0;
            while i < c.len() {
                if c[i] == '/' && c.get(i + 1) == Some(&'*') {
                    depth += 1;
                    i += 2;
                } else if c[i] == '*' && c.get(i + 1) == Some(&'/') {
                    depth -= 1;
                    i += 2;
                    if depth == 0 {
                        break;
                    }
                } else {
                    if c[i] == '\n' {
                        out.push_code('\n');
                    }
                    i += 1;
                }
            }
        } else if c[i] == 'r'
            && matches!(next, Some('"' | '#'))
            && !is_ident(c.get(i.wrapping_sub(1)))
        {
            // A raw string r#"..."#: to the quote followed by as many hashes.
            let hashes = c[i + 1..].iter().take_while(|&&h| h == '#').count();
            let open = i + 1 + hashes;
            if c.get(open) != Some(&'"') {
                out.push_code(c[i]);
                i += 1;
                continue;
            }
            let mut j = open + 1;
            while j < c.len()
                && !(c[j] == '"'
                    && c[j + 1..]
                        .iter()
                        .take(hashes)
                        .filter(|&&h| h == '#')
                        .count()
                        == hashes)
            {
                j += 1;
            }
            let end = (j + 1 + hashes).min(c.len());
            out.push_string(&c[i..end], open + 1 - i, end - j.min(end), true);
            i = end;
        } else if c[i] == '"' {
            let mut j = i + 1;
            while j < c.len() && c[j] != '"' {
                j += if c[j] == '\\' { 2 } else { 1 };
            }
            let end = (j + 1).min(c.len());
            out.push_string(&c[i..end], 1, end - j.min(end), false);
            i = end;
        } else if c[i] == '\'' && (next == Some('\\') || c.get(i + 2) == Some(&'\'')) {
            // A character literal ('"', '\''), not a lifetime.
            let mut j = i + 1;
            if c[j] == '\\' {
                j += 2;
            }
            while j < c.len() && c[j] != '\'' {
                j += 1;
            }
            let end = (j + 1).min(c.len());
            let line = out.line();
            let ch = if c[i + 1] == '\\' {
                escape(&c[i + 2..end]).0
            } else {
                Some(c[i + 1])
            };
            out.literals.extend(ch.map(|ch| (ch, line)));
            c[i..end].iter().for_each(|&ch| out.push_code(ch));
            i = end;
        } else {
            out.push_code(c[i]);
            i += 1;
        }
    }
    out
}

/// Whether `c` is part of an identifier.
fn is_ident(c: Option<&char>) -> bool {
    c.is_some_and(|c| c.is_alphanumeric() || *c == '_')
}
