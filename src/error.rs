//! Errors as values. Every message is one line that names the field, the value and what is
//! allowed, so the CLI can print it as it is and the UI can show it beside the widget.

use std::path::PathBuf;

/// Why an equilibrium state is not stable, typed where a caller reads more than the words
/// (the paper's report and panels read the compressed hangers).
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum Instability {
    /// Hangers in compression in a zero configuration (a cable cannot carry it, and a
    /// compressed hanger's negative initial-stress stiffness makes K_T0 indefinite).
    CompressedHangers {
        /// Compressed hangers in all, both planes counted.
        count: usize,
        /// The most compressed hanger of every station with one, by ascending X1.
        hangers: Vec<CompressedHanger>,
    },
    /// Anything else, in words.
    Other {
        /// What is unstable and why.
        detail: String,
    },
}

/// A station's most compressed hanger.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct CompressedHanger {
    /// Its number in its plane, counted from X1 = 0.
    pub number: usize,
    /// Its station, m.
    pub x1_m: f64,
    /// Its axial force, N (≤ 0).
    pub force_n: f64,
    /// Whether the hangers of both planes at the station are in compression.
    pub both_planes: bool,
}

/// How many compressed stations the message names.
const NAMED_STATIONS: usize = 4;

impl std::fmt::Display for Instability {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Self::CompressedHangers { count, hangers } => {
                let named: Vec<String> = hangers
                    .iter()
                    .take(NAMED_STATIONS)
                    .map(|h| {
                        format!(
                            "hanger {} at X1 = {:.2} m: {:.1} kN{}",
                            h.number,
                            h.x1_m,
                            h.force_n / 1e3,
                            if h.both_planes {
                                " (both planes)"
                            } else {
                                " (one plane)"
                            }
                        )
                    })
                    .collect();
                write!(
                    f,
                    "{count} hanger(s) in compression ({}{}): holding every anchor at zero displacement (eq. 1-2) needs compressed hangers here, which a cable cannot carry; their negative initial-stress stiffness makes K_T0 indefinite, so even a moving force grows without bound",
                    named.join("; "),
                    if hangers.len() > named.len() {
                        "; …"
                    } else {
                        ""
                    }
                )
            }
            Self::Other { detail } => f.write_str(detail),
        }
    }
}

/// A rejected input: a scenario key, a command-line value or a file.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum InputError {
    /// A scenario key that the program does not know.
    #[error("unknown key `{key}` = {value} (allowed keys here: {allowed})")]
    UnknownKey {
        /// Dotted key, e.g. `bridge.spam`.
        key: String,
        /// The value as written.
        value: String,
        /// The keys allowed in that table.
        allowed: String,
    },
    /// A value of the wrong type or outside its range.
    #[error("invalid value for `{key}`: {value} (allowed: {allowed})")]
    InvalidValue {
        /// Dotted key, e.g. `bridge.span`.
        key: String,
        /// The value as written.
        value: String,
        /// What the key accepts, with its unit.
        allowed: String,
    },
    /// A scenario file that is not valid TOML.
    #[error("scenario `{source_name}` is not valid TOML: {message}")]
    Syntax {
        /// File name or built-in name.
        source_name: String,
        /// The parser's message, folded to one line.
        message: String,
    },
    /// A scenario name or path that names nothing.
    #[error(
        "scenario `{name}` not found: no built-in of that name ({builtins}) and no readable file at {path:?}"
    )]
    MissingScenario {
        /// What the user gave.
        name: String,
        /// The path tried.
        path: PathBuf,
        /// The built-in names.
        builtins: String,
    },
    /// A set of shard files that does not make one whole run (`tiedarch merge`).
    #[error("cannot merge {files}: {problem}")]
    ShardSet {
        /// The shard files concerned.
        files: String,
        /// What is wrong with them.
        problem: String,
    },
    /// A `--set` argument without `=`.
    #[error("invalid --set `{arg}`: expected key=value, e.g. bridge.span=300")]
    SetSyntax {
        /// The argument as given.
        arg: String,
    },
}

impl InputError {
    /// Shorthand for [`InputError::InvalidValue`].
    pub fn invalid(
        key: impl Into<String>,
        value: impl ToString,
        allowed: impl Into<String>,
    ) -> Self {
        Self::InvalidValue {
            key: key.into(),
            value: value.to_string(),
            allowed: allowed.into(),
        }
    }
}

/// A number as an error message shows it: Rust's shortest round-trip form (`1e300`, where
/// the plain form has 301 digits).
pub fn shown(v: f64) -> String {
    format!("{v:?}")
}

/// A numerical failure: a singular or indefinite matrix, a Newton iteration that does not
/// converge, a diverging transient.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SolverError {
    /// The factorisation of a system matrix failed.
    #[error(
        "{what}: the matrix could not be factorised ({detail}); the structure is unstable or under-constrained"
    )]
    Singular {
        /// Which matrix.
        what: String,
        /// The factorisation's message.
        detail: String,
    },
    /// Newton-Raphson did not reach its tolerance.
    #[error(
        "{what}: Newton-Raphson did not converge in {iterations} iterations (residual {residual:.3e}, tolerance {tolerance:.1e})"
    )]
    NoConvergence {
        /// Which iteration.
        what: String,
        /// Iterations made.
        iterations: usize,
        /// The last residual norm.
        residual: f64,
        /// The tolerance asked for.
        tolerance: f64,
    },
    /// A transient run that stopped because its response diverged.
    #[error("diverged at t = {time:.3} s (step {step}): {cause}")]
    Diverged {
        /// Time reached, s.
        time: f64,
        /// Step index.
        step: usize,
        /// What happened and its likely cause.
        cause: String,
    },
    /// A transient run stopped from outside (a cancelled sweep, a new bridge) before its end.
    #[error("cancelled at t = {time:.3} s (step {step})")]
    Cancelled {
        /// Time reached, s.
        time: f64,
        /// Step index.
        step: usize,
    },
    /// A continuation (load stepping) that could not reach the whole load.
    #[error(
        "{what}: load stepping stopped at load factor {reached:.4} of 1 (an increment of {increment:.2e} failed: {cause})"
    )]
    Continuation {
        /// Which solution.
        what: String,
        /// The largest load factor reached with a converged state.
        reached: f64,
        /// The smallest increment tried from there.
        increment: f64,
        /// Why that last increment failed.
        cause: String,
    },
    /// An equilibrium state that is not stable.
    #[error("{what} is not a stable equilibrium: {detail}")]
    Unstable {
        /// Which state, of which structure.
        what: String,
        /// What is unstable and why.
        detail: Instability,
    },
    /// A non-finite number appeared.
    #[error("{what}: a non-finite value appeared ({detail})")]
    NonFinite {
        /// Where.
        what: String,
        /// Details.
        detail: String,
    },
}

/// Any error of the program.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum Error {
    /// Bad input.
    #[error(transparent)]
    Input(#[from] InputError),
    /// A numerical failure.
    #[error(transparent)]
    Solver(#[from] SolverError),
}

/// Result with [`Error`].
pub type Result<T, E = Error> = std::result::Result<T, E>;
