//! Scenario files: every input of a run, in TOML, checked key by key.
//!
//! A scenario is read as a TOML table, `--set key=value` overrides are applied to that
//! table, every key is checked against [`keys::KEYS`] (unknown keys and bad values are
//! rejected with one line naming the key, the value and what is allowed), and the table is
//! then turned into a typed [`Scenario`]. Missing keys take paper-300's values.

pub mod derived;
pub mod keys;

use crate::error::InputError;
use serde::{Deserialize, Serialize};
use std::path::Path;

/// The built-in scenarios, `(name, TOML text)`.
pub const BUILTINS: &[(&str, &str)] = &[
    (
        "paper-300",
        include_str!("../../assets/scenarios/paper-300.toml"),
    ),
    ("beam", include_str!("../../assets/scenarios/beam.toml")),
];

/// Which structure a scenario builds.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum StructureKind {
    /// The paper's tied-arch bridge (girder, two ribs, hangers, struts).
    #[serde(rename = "tied-arch")]
    TiedArch,
    /// A simply supported girder alone, for the classic moving-load problem.
    #[serde(rename = "beam")]
    Beam,
}

/// A complete, checked scenario. Field names are the keys of the scenario file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Scenario {
    /// Name shown in outputs.
    pub name: String,
    /// Which structure to build.
    pub kind: StructureKind,
    /// The tied-arch bridge's inputs.
    pub bridge: Bridge,
    /// Steel properties.
    pub steel: Steel,
    /// Bracing struts between the ribs.
    pub struts: Struts,
    /// Explicit values that replace derived ones.
    pub overrides: Overrides,
    /// The simply supported girder alone.
    pub beam: Beam,
    /// The moving strip.
    pub load: Load,
    /// Rayleigh damping.
    pub damping: Damping,
    /// Time integration.
    pub run: Run,
    /// Mesh density.
    pub mesh: Mesh,
}

/// The tied-arch bridge's dimensionless inputs (paper eq. 10-12).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Bridge {
    /// Span L, m.
    pub span: f64,
    /// Rise ratio f/L.
    pub rise_ratio: f64,
    /// Width ratio B/L.
    pub width_ratio: f64,
    /// εF = I2^A / I2^G.
    pub eps_f: f64,
    /// εA = A^A / A^G.
    pub eps_a: f64,
    /// Hangers per arch plane, m.
    pub hangers: usize,
    /// S_a^H / E^H.
    pub hanger_strain: f64,
    /// p / g^G.
    pub live_dead_ratio: f64,
    /// g_nnstr^G / p.
    pub nonstructural_ratio: f64,
    /// Constant term a of R = a + b L[ft].
    pub weight_ratio_a: f64,
    /// Slope b of R = a + b L[ft], 1/ft.
    pub weight_ratio_b: f64,
    /// I2^G, m⁴.
    pub girder_i2: f64,
}

impl Default for Bridge {
    fn default() -> Self {
        Self {
            span: 300.0,
            rise_ratio: 0.2,
            width_ratio: 1.0 / 15.0,
            eps_f: 0.1,
            eps_a: 1.0,
            hangers: 15,
            hanger_strain: 0.002,
            live_dead_ratio: 0.67,
            nonstructural_ratio: 0.95,
            weight_ratio_a: 0.088,
            weight_ratio_b: 0.000321,
            girder_i2: 2.230,
        }
    }
}

/// Steel, all members.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Steel {
    /// Young's modulus, Pa.
    pub e: f64,
    /// Poisson's ratio.
    pub nu: f64,
    /// Unit weight γs, N/m³.
    pub unit_weight: f64,
    /// Gravity g, m/s².
    pub gravity: f64,
}

impl Default for Steel {
    fn default() -> Self {
        Self {
            e: 210e9,
            nu: 0.3,
            unit_weight: 78.5e3,
            gravity: 9.81,
        }
    }
}

/// Bracing struts (spec: one straight strut between the ribs at every hanger station).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Struts {
    /// Area, m².
    pub area: f64,
    /// Bending inertia I2, m⁴.
    pub i2: f64,
    /// Bending inertia I3, m⁴.
    pub i3: f64,
    /// Torsion constant J, m⁴.
    pub j: f64,
}

impl Default for Struts {
    fn default() -> Self {
        Self {
            area: 0.05,
            i2: 0.02,
            i3: 0.02,
            j: 0.04,
        }
    }
}

/// Explicit values replacing the spec's derived ones (SI units, see the key table).
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
#[allow(missing_docs)]
pub struct Overrides {
    #[serde(skip_serializing_if = "Option::is_none")]
    pub girder_area: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub girder_i3: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub girder_j: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub girder_mass: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub girder_torsional_mass: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub girder_dead_load: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub arch_dead_load: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub rib_area: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub rib_i2: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub rib_i3: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub rib_j: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub rib_mass: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub hanger_area: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub hanger_mass: Option<f64>,
}

/// The simply supported girder alone.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Beam {
    /// Span, m.
    pub span: f64,
    /// Bending stiffness EI, N m².
    pub ei: f64,
    /// Mass per metre, kg/m.
    pub mass: f64,
    /// Number of elements.
    pub elements: usize,
}

impl Default for Beam {
    fn default() -> Self {
        Self {
            span: 30.0,
            ei: 1.0e10,
            mass: 10_000.0,
            elements: 40,
        }
    }
}

/// The moving strip (spec "Moving system").
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Load {
    /// Weight per metre p, N/m.
    pub p: f64,
    /// L_p / L.
    pub lp_ratio: f64,
    /// Eccentricity e, m.
    pub eccentricity: f64,
}

impl Default for Load {
    fn default() -> Self {
        Self {
            p: 80e3,
            lp_ratio: 1.0,
            eccentricity: 0.0,
        }
    }
}

/// Rayleigh damping C = aM + bK (paper Section 3).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Damping {
    /// a, 1/s.
    pub rayleigh_a: f64,
    /// b, s.
    pub rayleigh_b: f64,
}

impl Default for Damping {
    fn default() -> Self {
        Self {
            rayleigh_a: 0.1393,
            rayleigh_b: 0.0155,
        }
    }
}

/// Time integration settings.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Run {
    /// Generalized-α ρ∞.
    pub rho_inf: f64,
    /// Time step, s (None: the spec's rule).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub dt: Option<f64>,
    /// Free vibration observed after the tail leaves, s (None: one fundamental period).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub free_vibration_s: Option<f64>,
    /// How a passage integrates the equations of motion.
    pub method: Method,
    /// Modal superposition: the modes below this frequency, Hz (None: the default cut-off).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub modal_cutoff_hz: Option<f64>,
    /// The most time steps a passage may take; a longer one is refused before it starts
    /// ([`crate::solvers::transient::Schedule::new`]).
    pub max_steps: usize,
}

/// The default of `run.max_steps`: 50 000 steps, 240 times paper-300's passage at
/// ϑ = 0.38 (207 steps) and 32 times its slowest curve point (ϑ = 0.02, 1 570 steps).
/// Measured in release on paper-300 (2-core machine, one passage, NSA): 0.65 ms a step on
/// the reduced model, 4.6 ms linearised, 11 ms nonlinear, and 34 kB of recorded history a
/// step, so the longest passage allowed takes about 30 s, 4 min and 9 min and holds 1.7 GB.
pub const DEFAULT_MAX_STEPS: usize = 50_000;

impl Default for Run {
    fn default() -> Self {
        Self {
            rho_inf: 1.0 / 3.0,
            dt: None,
            free_vibration_s: None,
            method: Method::Modal,
            modal_cutoff_hz: None,
            max_steps: DEFAULT_MAX_STEPS,
        }
    }
}

/// How a linearised passage integrates the equations of motion (a passage with the full
/// tangent is always direct).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
pub enum Method {
    /// Generalized-α on the whole finite-element model (Newton, sparse LU every step).
    #[serde(rename = "direct")]
    Direct,
    /// The reduced model ([`crate::solvers::reduced`]): the prestressed modes the track
    /// line reaches, with the static correction.
    #[default]
    #[serde(rename = "modal")]
    Modal,
}

impl Method {
    /// The method's name as written in scenario files and on the command line.
    pub fn name(self) -> &'static str {
        match self {
            Self::Direct => "direct",
            Self::Modal => "modal",
        }
    }
}

/// Mesh density.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Mesh {
    /// Girder elements per hanger panel.
    pub girder_per_panel: usize,
    /// Arch rib elements per hanger panel.
    pub arch_per_panel: usize,
    /// Cable elements per hanger.
    pub hanger_elements: usize,
    /// Beam elements per strut.
    pub strut_elements: usize,
}

impl Default for Mesh {
    fn default() -> Self {
        Self {
            girder_per_panel: 4,
            arch_per_panel: 16,
            hanger_elements: 8,
            strut_elements: 1,
        }
    }
}

impl Default for Scenario {
    fn default() -> Self {
        Self {
            name: "paper-300".into(),
            kind: StructureKind::TiedArch,
            bridge: Bridge::default(),
            steel: Steel::default(),
            struts: Struts::default(),
            overrides: Overrides::default(),
            beam: Beam::default(),
            load: Load::default(),
            damping: Damping::default(),
            run: Run::default(),
            mesh: Mesh::default(),
        }
    }
}

/// Folds a parser message to one line.
fn one_line(message: &str) -> String {
    message.split_whitespace().collect::<Vec<_>>().join(" ")
}

impl Scenario {
    /// Loads a built-in by name, or else a TOML file by path, then applies `--set`
    /// overrides (`key=value`).
    pub fn load(name_or_path: &str, sets: &[String]) -> Result<Self, InputError> {
        let (source_name, text) = match BUILTINS.iter().find(|(n, _)| *n == name_or_path) {
            Some((n, t)) => (n.to_string(), t.to_string()),
            None => {
                let path = Path::new(name_or_path);
                let text =
                    std::fs::read_to_string(path).map_err(|_| InputError::MissingScenario {
                        name: name_or_path.to_string(),
                        path: path.to_path_buf(),
                        builtins: BUILTINS
                            .iter()
                            .map(|(n, _)| *n)
                            .collect::<Vec<_>>()
                            .join(", "),
                    })?;
                (name_or_path.to_string(), text)
            }
        };
        Self::from_toml(&source_name, &text, sets)
    }

    /// Parses TOML text, applies `--set` overrides and checks every key.
    pub fn from_toml(source_name: &str, text: &str, sets: &[String]) -> Result<Self, InputError> {
        let mut table: toml::Table =
            text.parse()
                .map_err(|e: toml::de::Error| InputError::Syntax {
                    source_name: source_name.to_string(),
                    message: one_line(&e.to_string()),
                })?;
        for arg in sets {
            let (key, value) = arg
                .split_once('=')
                .ok_or_else(|| InputError::SetSyntax { arg: arg.clone() })?;
            let key = key.trim();
            let spec = keys::spec(key).ok_or_else(|| unknown_key(key, value.trim()))?;
            set_path(&mut table, key, keys::parse_value(spec, value)?);
        }
        check_table(&table, "")?;
        let scenario: Scenario =
            toml::Value::Table(table)
                .try_into()
                .map_err(|e: toml::de::Error| InputError::Syntax {
                    source_name: source_name.to_string(),
                    message: one_line(e.message()),
                })?;
        scenario.check_consistency()?;
        Ok(scenario)
    }

    /// Checks that relate several keys (ranges of single keys are in [`keys::KEYS`]).
    fn check_consistency(&self) -> Result<(), InputError> {
        if self.kind == StructureKind::TiedArch {
            let b = self.bridge.width_ratio * self.bridge.span;
            if b < 5.0 {
                return Err(InputError::invalid(
                    "bridge.width_ratio",
                    self.bridge.width_ratio,
                    format!(
                        "a ratio giving a deck width B = B/L·L of at least 5 m (here B = {b:.3} m)"
                    ),
                ));
            }
            if self.load.eccentricity.abs() > b / 2.0 {
                return Err(InputError::invalid(
                    "load.eccentricity",
                    self.load.eccentricity,
                    format!("|e| at most B/2 = {:.3} m", b / 2.0),
                ));
            }
            // The spec's weight rules (eq. 10) subtract: a short span, a light live load or a
            // heavy non-structural one leaves a tie or an arch of negative weight (and so of
            // negative mass, which no analysis can use).
            let d = derived::TiedArchProperties::from_scenario(self);
            if !(d.tie_load.is_finite() && d.tie_load > 0.0) && self.overrides.girder_area.is_none()
            {
                return Err(InputError::invalid(
                    "bridge.nonstructural_ratio",
                    self.bridge.nonstructural_ratio,
                    format!(
                        "a ratio below 1 / bridge.live_dead_ratio = {1:.3}, so that the tie weighs g_tie = g^G − g_nnstr > 0 (here {0:.1} N/m), or overrides.girder_area",
                        d.tie_load,
                        1.0 / self.bridge.live_dead_ratio
                    ),
                ));
            }
            if !(d.arch_dead_load.is_finite() && d.arch_dead_load > 0.0) {
                return Err(InputError::invalid(
                    "bridge.span",
                    self.bridge.span,
                    format!(
                        "a span (with bridge.live_dead_ratio, bridge.nonstructural_ratio and bridge.weight_ratio_a, _b) whose arch dead load from eq. 10, g^A = R (g_nnstr + 1.1 p) / (1 − R) − g_tie with R = {:.3}, is positive (here {:.1} N/m; a longer span, or overrides.arch_dead_load)",
                        d.weight_ratio, d.arch_dead_load
                    ),
                ));
            }
        }
        Ok(())
    }
}

fn unknown_key(key: &str, value: &str) -> InputError {
    let (table, _) = key.rsplit_once('.').unwrap_or(("", key));
    let allowed: Vec<&str> = keys::KEYS
        .iter()
        .filter(|k| k.key.rsplit_once('.').map_or("", |(t, _)| t) == table)
        .map(|k| k.key)
        .collect();
    let allowed = if allowed.is_empty() {
        keys::KEYS
            .iter()
            .map(|k| k.key.split('.').next().unwrap_or(k.key))
            .collect::<std::collections::BTreeSet<_>>()
            .into_iter()
            .collect::<Vec<_>>()
            .join(", ")
    } else {
        allowed.join(", ")
    };
    InputError::UnknownKey {
        key: key.to_string(),
        value: value.to_string(),
        allowed,
    }
}

fn set_path(table: &mut toml::Table, key: &str, value: toml::Value) {
    match key.split_once('.') {
        Some((head, rest)) => {
            let entry = table
                .entry(head.to_string())
                .or_insert_with(|| toml::Value::Table(toml::Table::new()));
            if !entry.is_table() {
                *entry = toml::Value::Table(toml::Table::new());
            }
            if let toml::Value::Table(sub) = entry {
                set_path(sub, rest, value);
            }
        }
        None => {
            table.insert(key.to_string(), value);
        }
    }
}

fn check_table(table: &toml::Table, prefix: &str) -> Result<(), InputError> {
    for (name, value) in table {
        let key = if prefix.is_empty() {
            name.clone()
        } else {
            format!("{prefix}.{name}")
        };
        let is_table_name = keys::KEYS
            .iter()
            .any(|k| k.key.starts_with(&format!("{key}.")));
        match (value, keys::spec(&key)) {
            (toml::Value::Table(sub), None) if is_table_name => check_table(sub, &key)?,
            (v, Some(spec)) => keys::check(spec, v)?,
            (v, None) => return Err(unknown_key(&key, &v.to_string())),
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn builtins_parse_and_defaults_are_paper_300() {
        let paper = Scenario::load("paper-300", &[]).unwrap();
        let defaults = Scenario::from_toml("empty", "", &[]).unwrap();
        assert_eq!(paper.bridge, defaults.bridge);
        assert_eq!(paper.mesh, defaults.mesh);
        assert_eq!(
            Scenario::load("beam", &[]).unwrap().kind,
            StructureKind::Beam
        );
    }

    #[test]
    fn every_documented_key_can_be_set() {
        for k in keys::KEYS {
            let value = match k.kind {
                keys::KeyKind::Float { min, max, .. } => {
                    format!("{}", if max > 1.0 && min < 1.0 { 1.0 } else { max })
                }
                keys::KeyKind::Int { min, .. } => format!("{}", min.max(3)),
                keys::KeyKind::Choice(w) => w[0].to_string(),
                keys::KeyKind::Text => "x".to_string(),
            };
            let set = format!("{}={value}", k.key);
            // Cross-field checks may reject a value on its own; the key itself must be known.
            match Scenario::from_toml("t", "", std::slice::from_ref(&set)) {
                Ok(_) => {}
                Err(InputError::UnknownKey { .. }) | Err(InputError::Syntax { .. }) => {
                    panic!("{set} rejected")
                }
                Err(_) => {}
            }
        }
    }

    #[test]
    fn set_overrides_the_file() {
        let s = Scenario::load(
            "paper-300",
            &["bridge.eps_f=0.15".into(), "bridge.hangers=19".into()],
        )
        .unwrap();
        assert_eq!(s.bridge.eps_f, 0.15);
        assert_eq!(s.bridge.hangers, 19);
    }

    #[test]
    fn wrong_types_are_named() {
        let e = Scenario::from_toml("t", "[bridge]\nhangers = 15.5\n", &[]).unwrap_err();
        assert!(e.to_string().contains("bridge.hangers"), "{e}");
        let e = Scenario::from_toml("t", "kind = \"suspension\"\n", &[]).unwrap_err();
        assert!(e.to_string().contains("tied-arch, beam"), "{e}");
    }
}
