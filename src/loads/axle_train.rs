//! Trains of axles: each axle a point force and a point mass at its own position
//! (issue: "the same three models"; for a point mass the consistent form −m(g + D²Ū/Dt²)
//! is used, with the Hermite interpolation's slope and curvature at the point, so NSA and
//! NSA-C coincide for axles: a point mass has no ∂λ/∂t terms).

use super::moving_strip::{ElementLoad, PointMass, Terms, add_point_mass};
use crate::error::{self, InputError};
use crate::model::Model;
use crate::scenario::keys::{self, KeyKind, KeySpec};
use serde::{Deserialize, Serialize};

/// One axle.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Axle {
    /// Distance behind the train's front, m (≥ 0).
    pub position: f64,
    /// Axle load, N.
    pub load: f64,
    /// Axle mass moving with the load, kg (for SA/NSA; defaults to load / g).
    #[serde(default)]
    pub mass: Option<f64>,
}

/// A train of axles moving at constant speed, its front at X1 = c t.
#[derive(Debug, Clone, PartialEq)]
pub struct AxleTrain {
    /// The axles.
    pub axles: Vec<Axle>,
    /// Speed c, m/s.
    pub speed: f64,
    /// Eccentricity e, m.
    pub eccentricity: f64,
    /// Gravity, m/s² (for the default axle masses).
    pub gravity: f64,
    /// Which terms act (the ∂λ/∂t switches have no effect on point masses).
    pub terms: Terms,
}

/// The fields of an `[[axle]]` table with their ranges, checked as scenario keys are: an
/// axle at most 10 km behind the front (the longest beam span a scenario allows; no train
/// is longer), loads up to 1e8 N (`load.p`'s bound per metre; real axles carry under
/// 0.5 MN), masses up to 1e7 kg.
pub const AXLE_FIELDS: [KeySpec; 3] = [
    KeySpec {
        key: "position",
        kind: KeyKind::Float {
            min: 0.0,
            max: 10_000.0,
            min_open: false,
        },
        unit: "m",
        meaning: "distance of the axle behind the train's front",
        default: "-",
    },
    KeySpec {
        key: "load",
        kind: KeyKind::Float {
            min: 0.0,
            max: 1e8,
            min_open: true,
        },
        unit: "N",
        meaning: "axle load",
        default: "-",
    },
    KeySpec {
        key: "mass",
        kind: KeyKind::Float {
            min: 0.0,
            max: 1e7,
            min_open: false,
        },
        unit: "kg",
        meaning: "axle mass moving with the load",
        default: "load / g",
    },
];

/// Checks one field of axle `i` against its range; the error names `axle[i].field`.
fn check_field(i: usize, spec: &KeySpec, value: f64) -> Result<(), InputError> {
    keys::check(spec, &toml::Value::Float(value)).map_err(|_| {
        InputError::invalid(
            format!("axle[{i}].{}", spec.key),
            error::shown(value),
            keys::allowed(spec),
        )
    })
}

/// An axle layout file: `[[axle]]` tables with `position`, `load`, optional `mass`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
struct Layout {
    axle: Vec<Axle>,
}

impl AxleTrain {
    /// Reads an axle layout from TOML text (`[[axle]] position = .., load = .., mass = ..`).
    pub fn parse_layout(source: &str, text: &str) -> Result<Vec<Axle>, InputError> {
        let layout: Layout =
            toml::from_str(text).map_err(|e: toml::de::Error| InputError::Syntax {
                source_name: source.to_string(),
                message: e
                    .to_string()
                    .split_whitespace()
                    .collect::<Vec<_>>()
                    .join(" "),
            })?;
        for (i, a) in layout.axle.iter().enumerate() {
            let [position, load, mass] = &AXLE_FIELDS;
            check_field(i, position, a.position)?;
            check_field(i, load, a.load)?;
            if let Some(m) = a.mass {
                check_field(i, mass, m)?;
            }
        }
        if layout.axle.is_empty() {
            return Err(InputError::invalid("axle", "[]", "at least one [[axle]]"));
        }
        Ok(layout.axle)
    }

    /// The train's length from the front to the last axle, m.
    pub fn length(&self) -> f64 {
        self.axles.iter().map(|a| a.position).fold(0.0, f64::max)
    }

    /// The loads on the girder elements under an axle at time t.
    pub fn element_loads(&self, model: &Model, t: f64) -> Vec<ElementLoad> {
        let front = self.speed * t;
        let mut out: Vec<ElementLoad> = Vec::new();
        for axle in &self.axles {
            let x = front - axle.position;
            if !(0.0..=model.span).contains(&x) {
                continue;
            }
            let (e, _) = model.girder_element_at(x);
            let b = &model.beams[e];
            let x0 = model.nodes[b.nodes[0]].position.x;
            let index = match out.iter().position(|l| l.element == e) {
                Some(i) => i,
                None => {
                    out.push(ElementLoad::empty(e));
                    out.len() - 1
                }
            };
            let mass = axle.mass.unwrap_or(axle.load / self.gravity);
            add_point_mass(
                &mut out[index],
                &self.terms,
                PointMass {
                    x,
                    weight: axle.load,
                    mass,
                    speed: self.speed,
                    eccentricity: self.eccentricity,
                },
                x0,
                b.length,
            );
        }
        out
    }
}
