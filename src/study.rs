//! Study files: a sweep's parameter product as TOML, so one file runs on a laptop
//! (`tiedarch sweep --study FILE.toml`), as shards (`--shard I/N`) or on a cluster.
//!
//! The keys are the sweep's flags, with lists as TOML arrays:
//!
//! ```toml
//! scenario = "beam"                # built-in name or scenario file
//! models = ["mfm", "nsa"]          # or "mfm,nsa"
//! speed = "20:40:10"               # one of theta, speed (m/s), kmh: A:B:STEP or a list
//! lp_ratio = [0.5, 1.0]            # strip lengths L_p/L
//! integration = "linearised"      # reduced (default), linearised or nonlinear
//!
//! [set]                            # the axes: scenario keys and their values
//! "beam.ei" = [1.0e10, 2.0e10]
//! ```
//!
//! A study becomes the sweep's own arguments ([`Study::sets`], [`Values::text`]), so it
//! runs through the sweep's code path and nothing else.

use crate::error::InputError;
use serde::Deserialize;

/// A list of values, as a TOML string (`"20:40:10"`, `"mfm,nsa"`) or array.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(untagged)]
pub enum Values {
    /// The flag's own text.
    Text(String),
    /// An array of numbers or names.
    List(Vec<toml::Value>),
}

impl Values {
    /// The text of the sweep's flag: the string as it is, an array comma-joined.
    pub fn text(&self) -> String {
        match self {
            Self::Text(t) => t.clone(),
            Self::List(items) => items.iter().map(scalar).collect::<Vec<_>>().join(","),
        }
    }
}

/// A scalar as `--set` takes it: strings without quotes, numbers as TOML writes them.
fn scalar(v: &toml::Value) -> String {
    match v {
        toml::Value::String(s) => s.clone(),
        other => other.to_string(),
    }
}

/// A study: the sweep's flags as a file (see the module's documentation).
#[derive(Debug, Clone, Default, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Study {
    /// Built-in scenario name or scenario file (default paper-300).
    pub scenario: Option<String>,
    /// Moving-load models (default mfm, sa, nsa).
    pub models: Option<Values>,
    /// ϑ values.
    pub theta: Option<Values>,
    /// Speeds, m/s.
    pub speed: Option<Values>,
    /// Speeds, km/h.
    pub kmh: Option<Values>,
    /// Strip lengths L_p/L.
    pub lp_ratio: Option<Values>,
    /// The time integration (default: reduced).
    pub integration: Option<crate::solvers::transient::Integration>,
    /// The axes: scenario keys (dotted, or as nested tables) and their values.
    #[serde(default)]
    pub set: toml::Table,
}

impl Study {
    /// Reads a study file.
    pub fn read(path: &std::path::Path) -> Result<Self, InputError> {
        let text = std::fs::read_to_string(path).map_err(|e| {
            InputError::invalid(
                "--study",
                path.display(),
                format!("a readable TOML study file ({e})"),
            )
        })?;
        Self::parse(&path.display().to_string(), &text)
    }

    /// Parses a study's TOML text; `name` names it in errors.
    pub fn parse(name: &str, text: &str) -> Result<Self, InputError> {
        toml::from_str(text).map_err(|e| {
            InputError::invalid(
                "--study",
                name,
                format!(
                    "a TOML study file of the sweep's keys ({})",
                    e.message().replace('\n', " ")
                ),
            )
        })
    }

    /// The axes as the sweep's `--set KEY=V1,V2` arguments, dotted keys in sorted order
    /// (the order of the variants in the case list).
    pub fn sets(&self) -> Vec<String> {
        let mut out = Vec::new();
        flatten("", &self.set, &mut out);
        out
    }
}

fn flatten(prefix: &str, table: &toml::Table, out: &mut Vec<String>) {
    for (key, value) in table {
        let key = if prefix.is_empty() {
            key.clone()
        } else {
            format!("{prefix}.{key}")
        };
        match value {
            toml::Value::Table(inner) => flatten(&key, inner, out),
            toml::Value::Array(items) => out.push(format!(
                "{key}={}",
                items.iter().map(scalar).collect::<Vec<_>>().join(",")
            )),
            other => out.push(format!("{key}={}", scalar(other))),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_study_becomes_the_sweeps_flags() {
        let s = Study::parse(
            "s.toml",
            "scenario = \"beam\"\nmodels = [\"mfm\", \"nsa\"]\nspeed = \"20:40:10\"\nlp_ratio = [0.5, 1]\n[set]\n\"beam.ei\" = [1.0e10, 2e10]\nbeam.elements = 20\n",
        )
        .unwrap();
        assert_eq!(s.scenario.as_deref(), Some("beam"));
        assert_eq!(s.models.unwrap().text(), "mfm,nsa");
        assert_eq!(s.speed.unwrap().text(), "20:40:10");
        assert_eq!(s.lp_ratio.unwrap().text(), "0.5,1");
        let mut sets = Study::parse(
            "s",
            "[set]\n\"beam.ei\" = [1.0e10, 2e10]\nbeam.elements = 20\n",
        )
        .unwrap()
        .sets();
        sets.sort();
        assert_eq!(
            sets,
            ["beam.ei=10000000000.0,20000000000.0", "beam.elements=20"]
        );
    }

    #[test]
    fn an_unknown_key_is_named() {
        let e = Study::parse("s.toml", "speeds = [1]")
            .unwrap_err()
            .to_string();
        assert!(e.contains("s.toml") && e.contains("speeds"), "{e}");
    }
}
