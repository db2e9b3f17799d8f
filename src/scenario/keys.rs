//! The table of every scenario key: its type, unit, meaning, allowed range and default.
//!
//! This one table drives the checks of scenario files and of `--set`, the error messages,
//! and the key reference in the README (`tiedarch keys --markdown`).

use crate::error::{self, InputError};

/// The type of a key's value.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum KeyKind {
    /// A real number in `[min, max]` (or `(min, max]` where `min_open`).
    Float {
        /// Lower bound.
        min: f64,
        /// Upper bound.
        max: f64,
        /// Whether `min` itself is excluded.
        min_open: bool,
    },
    /// A whole number in `[min, max]`.
    Int {
        /// Lower bound.
        min: i64,
        /// Upper bound.
        max: i64,
    },
    /// One of a fixed set of words.
    Choice(&'static [&'static str]),
    /// Free text.
    Text,
}

/// One documented scenario key.
#[derive(Debug, Clone, Copy)]
pub struct KeySpec {
    /// Dotted key, `table.name`.
    pub key: &'static str,
    /// The value's type and range.
    pub kind: KeyKind,
    /// SI unit, or `-` for a dimensionless number.
    pub unit: &'static str,
    /// What it means, in the paper's or the spec's words.
    pub meaning: &'static str,
    /// The default (paper-300's value where it has one), as written in TOML.
    pub default: &'static str,
}

const fn float(min: f64, max: f64) -> KeyKind {
    KeyKind::Float {
        min,
        max,
        min_open: false,
    }
}

const fn positive(max: f64) -> KeyKind {
    KeyKind::Float {
        min: 0.0,
        max,
        min_open: true,
    }
}

/// Every key a scenario file may contain.
pub const KEYS: &[KeySpec] = &[
    KeySpec {
        key: "name",
        kind: KeyKind::Text,
        unit: "-",
        meaning: "scenario name shown in outputs",
        default: "\"paper-300\"",
    },
    KeySpec {
        key: "kind",
        kind: KeyKind::Choice(&["tied-arch", "beam"]),
        unit: "-",
        meaning: "structure: the paper's tied-arch bridge or a simply supported girder alone",
        default: "\"tied-arch\"",
    },
    // Bridge geometry and dimensionless inputs (paper eq. 10-12, spec table 1).
    KeySpec {
        key: "bridge.span",
        kind: float(50.0, 600.0),
        unit: "m",
        meaning: "span L (with paper-300's other values at least about 115 m: below, the weight rule of eq. 10 leaves the arch a negative weight, refused unless overrides.arch_dead_load is given)",
        default: "300.0",
    },
    KeySpec {
        key: "bridge.rise_ratio",
        kind: float(0.125, 0.25),
        unit: "-",
        meaning: "arch rise ratio f/L",
        default: "0.2",
    },
    KeySpec {
        key: "bridge.width_ratio",
        kind: KeyKind::Float {
            min: 0.0,
            max: 0.5,
            min_open: true,
        },
        unit: "-",
        meaning: "deck width ratio B/L (B must be at least 5 m)",
        default: "0.0666667",
    },
    KeySpec {
        key: "bridge.eps_f",
        kind: float(0.01, 1.0),
        unit: "-",
        meaning: "bending stiffness ratio εF = I2^A / I2^G (per rib); paper range 0.05-0.20",
        default: "0.1",
    },
    KeySpec {
        key: "bridge.eps_a",
        kind: float(0.1, 5.0),
        unit: "-",
        meaning: "axial stiffness ratio εA = A^A / A^G (per rib); paper range 0.5-2.0",
        default: "1.0",
    },
    KeySpec {
        key: "bridge.hangers",
        kind: KeyKind::Int { min: 3, max: 99 },
        unit: "-",
        meaning: "hangers per arch plane m; hanger step Δ = L/(m+1)",
        default: "15",
    },
    KeySpec {
        key: "bridge.hanger_strain",
        kind: positive(0.01),
        unit: "-",
        meaning: "hanger allowable strain S_a^H / E^H",
        default: "0.002",
    },
    KeySpec {
        key: "bridge.live_dead_ratio",
        kind: float(0.05, 5.0),
        unit: "-",
        meaning: "live-to-dead load ratio p / g^G",
        default: "0.67",
    },
    KeySpec {
        key: "bridge.nonstructural_ratio",
        kind: float(0.0, 5.0),
        unit: "-",
        meaning: "non-structural dead load over live load g_nnstr^G / p",
        default: "0.95",
    },
    KeySpec {
        key: "bridge.weight_ratio_a",
        kind: float(0.0, 0.9),
        unit: "-",
        meaning: "constant term of the weight ratio R = a + b·L[ft] (eq. 10)",
        default: "0.088",
    },
    KeySpec {
        key: "bridge.weight_ratio_b",
        kind: float(0.0, 0.01),
        unit: "1/ft",
        meaning: "slope of the weight ratio R = a + b·L[ft] (spec: 0.000321, the printed 0.00321 gives R > 1)",
        default: "0.000321",
    },
    KeySpec {
        key: "bridge.girder_i2",
        kind: positive(1000.0),
        unit: "m^4",
        meaning: "girder vertical bending inertia I2^G, calibrated to the paper's 0.325 Hz",
        default: "2.230",
    },
    // Material.
    KeySpec {
        key: "steel.e",
        kind: positive(1e13),
        unit: "Pa",
        meaning: "Young's modulus E of all members",
        default: "210e9",
    },
    KeySpec {
        key: "steel.nu",
        kind: float(0.0, 0.499),
        unit: "-",
        meaning: "Poisson's ratio ν (G = E / 2(1+ν))",
        default: "0.3",
    },
    KeySpec {
        key: "steel.unit_weight",
        kind: positive(1e6),
        unit: "N/m^3",
        meaning: "unit weight γs",
        default: "78.5e3",
    },
    KeySpec {
        key: "steel.gravity",
        kind: positive(100.0),
        unit: "m/s^2",
        meaning: "gravity g",
        default: "9.81",
    },
    // Bracing struts.
    KeySpec {
        key: "struts.area",
        kind: positive(100.0),
        unit: "m^2",
        meaning: "strut area (one strut between the ribs at every hanger station)",
        default: "0.05",
    },
    KeySpec {
        key: "struts.i2",
        kind: positive(100.0),
        unit: "m^4",
        meaning: "strut bending inertia I2",
        default: "0.02",
    },
    KeySpec {
        key: "struts.i3",
        kind: positive(100.0),
        unit: "m^4",
        meaning: "strut bending inertia I3",
        default: "0.02",
    },
    KeySpec {
        key: "struts.j",
        kind: positive(100.0),
        unit: "m^4",
        meaning: "strut torsion constant J",
        default: "0.04",
    },
    // Explicit overrides of derived values.
    KeySpec {
        key: "overrides.girder_area",
        kind: positive(100.0),
        unit: "m^2",
        meaning: "girder area A^G (default g_tie^G / γs)",
        default: "derived",
    },
    KeySpec {
        key: "overrides.girder_i3",
        kind: positive(1e5),
        unit: "m^4",
        meaning: "girder lateral bending inertia I3^G (default A^G (B/2)² / 2)",
        default: "derived",
    },
    KeySpec {
        key: "overrides.girder_j",
        kind: positive(1e5),
        unit: "m^4",
        meaning: "girder torsion constant J^G (default 2 I2^G)",
        default: "derived",
    },
    KeySpec {
        key: "overrides.girder_mass",
        kind: positive(1e7),
        unit: "kg/m",
        meaning: "girder mass μ^G (default g^G / g)",
        default: "derived",
    },
    KeySpec {
        key: "overrides.girder_torsional_mass",
        kind: positive(1e9),
        unit: "kg m^2/m",
        meaning: "girder torsional mass inertia (default μ^G B² / 12)",
        default: "derived",
    },
    KeySpec {
        key: "overrides.girder_dead_load",
        kind: positive(1e8),
        unit: "N/m",
        meaning: "girder dead load g^G (default p / (p/g^G))",
        default: "derived",
    },
    KeySpec {
        key: "overrides.arch_dead_load",
        kind: positive(1e8),
        unit: "N/m",
        meaning: "arch dead load g^A, both ribs, per metre of arch axis (default from R, eq. 10)",
        default: "derived",
    },
    KeySpec {
        key: "overrides.rib_area",
        kind: positive(100.0),
        unit: "m^2",
        meaning: "arch rib area A^A (default εA A^G)",
        default: "derived",
    },
    KeySpec {
        key: "overrides.rib_i2",
        kind: positive(1e5),
        unit: "m^4",
        meaning: "arch rib in-plane bending inertia I2^A (default εF I2^G)",
        default: "derived",
    },
    KeySpec {
        key: "overrides.rib_i3",
        kind: positive(1e5),
        unit: "m^4",
        meaning: "arch rib out-of-plane bending inertia I3^A (default I2^A)",
        default: "derived",
    },
    KeySpec {
        key: "overrides.rib_j",
        kind: positive(1e5),
        unit: "m^4",
        meaning: "arch rib torsion constant J^A (default I2^A)",
        default: "derived",
    },
    KeySpec {
        key: "overrides.rib_mass",
        kind: positive(1e7),
        unit: "kg/m",
        meaning: "arch rib mass μ^A per metre of axis (default g^A / 2g)",
        default: "derived",
    },
    KeySpec {
        key: "overrides.hanger_area",
        kind: positive(10.0),
        unit: "m^2",
        meaning: "hanger area A^H (default (g^G/2) Δ / S_g^H)",
        default: "derived",
    },
    KeySpec {
        key: "overrides.hanger_mass",
        kind: positive(1e6),
        unit: "kg/m",
        meaning: "hanger mass per metre (default γs A^H / g)",
        default: "derived",
    },
    // Simply supported girder alone (kind = "beam").
    KeySpec {
        key: "beam.span",
        kind: positive(10_000.0),
        unit: "m",
        meaning: "span of the simply supported girder (kind = \"beam\")",
        default: "30.0",
    },
    KeySpec {
        key: "beam.ei",
        kind: positive(1e15),
        unit: "N m^2",
        meaning: "bending stiffness EI (vertical and lateral)",
        default: "1.0e10",
    },
    KeySpec {
        key: "beam.mass",
        kind: positive(1e8),
        unit: "kg/m",
        meaning: "mass per metre μ",
        default: "10000.0",
    },
    KeySpec {
        key: "beam.elements",
        kind: KeyKind::Int { min: 2, max: 2000 },
        unit: "-",
        meaning: "number of beam elements along the span",
        default: "40",
    },
    // Moving load.
    KeySpec {
        key: "load.p",
        kind: positive(1e8),
        unit: "N/m",
        meaning: "weight p of the moving strip per metre (LM71 distributed part)",
        default: "80e3",
    },
    KeySpec {
        key: "load.lp_ratio",
        kind: KeyKind::Float {
            min: 0.0,
            max: 10.0,
            min_open: true,
        },
        unit: "-",
        meaning: "strip length over span L_p / L",
        default: "1.0",
    },
    KeySpec {
        key: "load.eccentricity",
        kind: float(-1000.0, 1000.0),
        unit: "m",
        meaning: "eccentricity e of the strip from the girder axis (|e| ≤ B/2)",
        default: "0.0",
    },
    // Damping and time integration.
    KeySpec {
        key: "damping.rayleigh_a",
        kind: float(0.0, 100.0),
        unit: "1/s",
        meaning: "Rayleigh mass coefficient a (C = aM + bK)",
        default: "0.1393",
    },
    KeySpec {
        key: "damping.rayleigh_b",
        kind: float(0.0, 10.0),
        unit: "s",
        meaning: "Rayleigh stiffness coefficient b (C = aM + bK)",
        default: "0.0155",
    },
    KeySpec {
        key: "run.rho_inf",
        kind: float(0.0, 1.0),
        unit: "-",
        meaning: "generalized-α spectral radius ρ∞ at infinite frequency",
        default: "1/3 (the paper's α = 0.25)",
    },
    KeySpec {
        key: "run.dt",
        kind: positive(10.0),
        unit: "s",
        meaning: "time step (default: the spec's rule, T6/20 and one girder element per step)",
        default: "rule",
    },
    KeySpec {
        key: "run.free_vibration_s",
        kind: float(0.0, 1000.0),
        unit: "s",
        meaning: "time observed after the tail leaves (default: one fundamental vertical period)",
        default: "rule",
    },
    KeySpec {
        key: "run.method",
        kind: KeyKind::Choice(&["direct", "modal"]),
        unit: "-",
        meaning: "time integration of a linearised passage: the reduced model (the prestressed modes the track line reaches, with the static correction), or the whole finite-element model; a passage with the full tangent is always direct",
        default: "\"modal\"",
    },
    KeySpec {
        key: "run.modal_cutoff_hz",
        kind: positive(1e6),
        unit: "Hz",
        meaning: "the reduced model keeps every prestressed mode below this frequency that the track line reaches, the rest enter through the static correction (default: the lowest 6 f6 × 2^k, f6 the sixth mode's frequency (the one that sets the time step), at least 6.5 c/L, 10 c/L for a moving mass, 15 c/L for NSA's point terms)",
        default: "rule",
    },
    KeySpec {
        key: "run.max_steps",
        kind: KeyKind::Int {
            min: 1,
            max: 1_000_000,
        },
        unit: "-",
        meaning: "the most time steps a passage may take: a longer one (a small run.dt, a slow speed, a long free vibration) is refused before it starts, with its count; paper-300 at ϑ = 0.38 takes 207",
        default: "50000",
    },
    // Mesh density.
    KeySpec {
        key: "mesh.girder_per_panel",
        kind: KeyKind::Int { min: 1, max: 64 },
        unit: "-",
        meaning: "girder elements per hanger panel Δ",
        default: "4",
    },
    KeySpec {
        key: "mesh.arch_per_panel",
        kind: KeyKind::Int { min: 1, max: 64 },
        unit: "-",
        meaning: "arch rib elements per hanger panel (equal steps in X1)",
        default: "16",
    },
    KeySpec {
        key: "mesh.hanger_elements",
        kind: KeyKind::Int { min: 1, max: 128 },
        unit: "-",
        meaning: "cable elements per hanger (so hanger-local modes exist)",
        default: "8",
    },
    KeySpec {
        key: "mesh.strut_elements",
        kind: KeyKind::Int { min: 1, max: 64 },
        unit: "-",
        meaning: "beam elements per bracing strut",
        default: "1",
    },
];

/// Looks a key up.
pub fn spec(key: &str) -> Option<&'static KeySpec> {
    KEYS.iter().find(|k| k.key == key)
}

/// The allowed values of a key, in words (used in every error message).
pub fn allowed(spec: &KeySpec) -> String {
    let unit = if spec.unit == "-" {
        String::new()
    } else {
        format!(" {}", spec.unit)
    };
    match spec.kind {
        KeyKind::Float { min, max, min_open } => {
            if min_open {
                format!("a number greater than {min} and at most {max}{unit}")
            } else {
                format!("a number from {min} to {max}{unit}")
            }
        }
        KeyKind::Int { min, max } => format!("a whole number from {min} to {max}"),
        KeyKind::Choice(words) => format!("one of {}", words.join(", ")),
        KeyKind::Text => "a quoted string".to_string(),
    }
}

/// A value as an error message shows it: numbers as [`error::shown`] writes them
/// (`1e300`, where TOML's own form has 301 digits), anything else as TOML writes it.
pub fn shown(value: &toml::Value) -> String {
    match value {
        toml::Value::Float(x) => error::shown(*x),
        v => v.to_string(),
    }
}

/// Checks a TOML value against its key's type and range.
pub fn check(spec: &KeySpec, value: &toml::Value) -> Result<(), InputError> {
    let bad = || InputError::invalid(spec.key, shown(value), allowed(spec));
    match (spec.kind, value) {
        (KeyKind::Float { min, max, min_open }, v) => {
            let x = match v {
                toml::Value::Float(x) => *x,
                toml::Value::Integer(i) => *i as f64,
                _ => return Err(bad()),
            };
            let low_ok = if min_open { x > min } else { x >= min };
            if x.is_finite() && low_ok && x <= max {
                Ok(())
            } else {
                Err(bad())
            }
        }
        (KeyKind::Int { min, max }, toml::Value::Integer(i)) if (min..=max).contains(i) => Ok(()),
        (KeyKind::Choice(words), toml::Value::String(s)) if words.contains(&s.as_str()) => Ok(()),
        (KeyKind::Text, toml::Value::String(_)) => Ok(()),
        _ => Err(bad()),
    }
}

/// Parses a `--set` value for a key: numbers as numbers, words as strings, so that
/// `--set bridge.span=abc` is reported as a bad number for `bridge.span`. A number out of
/// range is named as it was typed (`-infinity`, not Rust's `-inf`).
pub fn parse_value(spec: &KeySpec, text: &str) -> Result<toml::Value, InputError> {
    let bad = || InputError::invalid(spec.key, format!("`{text}`"), allowed(spec));
    let value = match spec.kind {
        KeyKind::Float { .. } => toml::Value::Float(text.trim().parse::<f64>().map_err(|_| bad())?),
        KeyKind::Int { .. } => toml::Value::Integer(text.trim().parse::<i64>().map_err(|_| bad())?),
        KeyKind::Choice(_) | KeyKind::Text => {
            toml::Value::String(text.trim().trim_matches('"').to_string())
        }
    };
    check(spec, &value).map_err(|e| match spec.kind {
        KeyKind::Float { .. } | KeyKind::Int { .. } => {
            InputError::invalid(spec.key, text.trim(), allowed(spec))
        }
        KeyKind::Choice(_) | KeyKind::Text => e,
    })?;
    Ok(value)
}

/// The key reference as a Markdown table (for the README).
pub fn markdown_table() -> String {
    let mut out =
        String::from("| key | unit | meaning | allowed | default |\n|---|---|---|---|---|\n");
    for k in KEYS {
        out.push_str(&format!(
            "| `{}` | {} | {} | {} | {} |\n",
            k.key,
            k.unit,
            k.meaning,
            allowed(k),
            k.default
        ));
    }
    out
}
