//! A library of trains as axle loads with their masses: LM71 (EN 1991-2, 6.3.2), the ten
//! HSLM-A universal trains (EN 1991-2, Annex E, Table E.1 and Figure E.2) and user trains
//! read from TOML (`[[axle]]` tables, see [`AxleTrain::parse_layout`]).
//!
//! Sources and what was checked:
//! - **LM71**: four 250 kN axles at 1.6 m and 80 kN/m of unlimited length on both sides,
//!   beginning 0.8 m from the outer axles. The same geometry is coded in the public
//!   structural library xcfem/xc (`python_modules/actions/railway_traffic/SIA_rail_load_models.py`,
//!   `LoadModel(1, 250e3, 4, 1.6, 80e3, 0.8)`: axle load, axles, spacing, q, gap); the text
//!   of EN 1991-2 itself was not available here. The distributed part is lumped into
//!   point loads q·s at spacing s (default 0.8 m), over one span length on each side, so the
//!   span is fully loaded whatever the axles' position.
//! - **HSLM-A**: Table E.1 as reproduced in the issue (N, D, d, P); the axle layout of
//!   Figure E.2 as coded in the public tool michalzeg/TrainLoad
//!   (`src/TrainLoad.Web/TrainLoadClientApp/src/common/trainLoadBuilders/HSLMABuilder.ts`):
//!   power car axles at 0, 3, 14, 17 m (3 m + 11 m + 3 m), 3.525 m to the end coach's
//!   first axle, its bogie of axle spacing d, then D − 1.5 d − 3.525/2 to the first axle
//!   of the first Jacobs bogie (bogie spacing d, centres D apart), N intermediate coaches,
//!   and the mirror image at the rear. (That builder applies `reverse()` in place, so its
//!   own rear is garbled; the mirror is meant and used here.) That gives 4 + 4 axles in
//!   the power cars, 2 + 2 in the end coaches' outer bogies and 2 (N + 1) in the Jacobs
//!   bogies: 2 (N + 7) axles, weight 2 (N + 7) P (9600 kN for A2, 7140 kN for A5), and a
//!   first-to-last-axle length of (N + 2) D + 37.525 m: 375.525 m (A9) to 398.525 m (A2),
//!   the stated 375.5 to 398.5 m to the stated precision (the 0.025 m is the 3.525 m gap's
//!   fraction; the stated lengths are first to last axle, not buffer to buffer). We could
//!   not see Figure E.2 itself; `tests/trains.rs` checks these totals.

use super::axle_train::{Axle, AxleTrain};
use crate::error::InputError;
use serde::Serialize;

/// The largest spacing of LM71's lumped distributed load on a span, m.
pub const LM71_LUMP_SPACING: f64 = 0.8;

/// A train of axles with its name and, for articulated trains, its coach length D.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Train {
    /// Name, e.g. `HSLM-A1`, `LM71` or the file's stem.
    pub name: String,
    /// Axles, positions behind the front (the first axle at 0).
    #[serde(skip)]
    pub axles: Vec<Axle>,
    /// Coach length D (regular spacing of the Jacobs bogies), m, where it has one.
    pub coach_length: Option<f64>,
    /// Bogie axle spacing d, m, where it has one.
    pub bogie_spacing: Option<f64>,
    /// The bodies the axles carry (power cars, coaches; LM71's locomotive group and its
    /// distributed part), for drawing; empty for a user's train of bare axles.
    #[serde(skip)]
    pub vehicles: Vec<Vehicle>,
}

/// What a vehicle of a train is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum VehicleKind {
    /// An HSLM-A power car (four axles, 3 m + 11 m + 3 m).
    PowerCar,
    /// An HSLM-A coach: an end coach or an intermediate coach of length D between the
    /// centres of its Jacobs bogies.
    Coach,
    /// LM71's group of four 250 kN axles.
    Locomotive,
    /// LM71's distributed 80 kN/m (lumped into point loads for the solver).
    Distributed,
}

/// One body of a train, from `front` to `rear` behind the train's front (its first axle
/// at 0), m; a body may overhang the first axle (negative `front`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Vehicle {
    /// What it is.
    pub kind: VehicleKind,
    /// Its front end behind the train's front, m.
    pub front: f64,
    /// Its rear end behind the train's front, m.
    pub rear: f64,
}

/// One row of EN 1991-2 Table E.1: the HSLM-A universal dynamic trains.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct HslmA {
    /// Number of intermediate coaches N.
    pub coaches: usize,
    /// Coach length D, m.
    pub coach_length: f64,
    /// Bogie axle spacing d, m.
    pub bogie_spacing: f64,
    /// Point force P, N.
    pub axle_load: f64,
}

/// Table E.1 (N, D [m], d [m], P [kN]) for A1 … A10.
pub const HSLM_A: [(usize, f64, f64, f64); 10] = [
    (18, 18.0, 2.0, 170.0),
    (17, 19.0, 3.5, 200.0),
    (16, 20.0, 2.0, 180.0),
    (15, 21.0, 3.0, 190.0),
    (14, 22.0, 2.0, 170.0),
    (13, 23.0, 2.0, 180.0),
    (13, 24.0, 2.0, 190.0),
    (12, 25.0, 2.5, 190.0),
    (11, 26.0, 2.0, 210.0),
    (11, 27.0, 2.0, 210.0),
];

/// Power car axles behind the front, m (Figure E.2: 3 m + 11 m + 3 m).
const POWER_CAR: [f64; 4] = [0.0, 3.0, 14.0, 17.0];
/// From the power car's last axle to the end coach's first axle, m (Figure E.2).
const POWER_TO_END_COACH: f64 = 3.525;

impl HslmA {
    /// Train A`i`, i = 1 … 10.
    pub fn number(i: usize) -> Result<Self, InputError> {
        let (coaches, coach_length, bogie_spacing, p) =
            *HSLM_A.get(i.wrapping_sub(1)).ok_or_else(|| {
                InputError::invalid("HSLM-A number", i, "a whole number from 1 to 10")
            })?;
        Ok(Self {
            coaches,
            coach_length,
            bogie_spacing,
            axle_load: p * 1e3,
        })
    }

    /// The axle positions behind the front (module documentation).
    pub fn positions(&self) -> Vec<f64> {
        let (n, dd, d) = (self.coaches, self.coach_length, self.bogie_spacing);
        let mut front: Vec<f64> = POWER_CAR.to_vec();
        let end_coach = POWER_CAR[3] + POWER_TO_END_COACH;
        front.extend([end_coach, end_coach + d]);
        // The first Jacobs bogie's first axle.
        let jacobs = end_coach + d + dd - 1.5 * d - POWER_TO_END_COACH / 2.0;
        let mut out = front.clone();
        for k in 0..=n {
            let a = jacobs + k as f64 * dd;
            out.extend([a, a + d]);
        }
        // The rear half mirrors the front about the middle of the Jacobs bogies.
        let last = jacobs + n as f64 * dd + d;
        let length = last + jacobs;
        out.extend(front.iter().rev().map(|x| length - x));
        out
    }

    /// The bodies over [`Self::positions`]: a power car from half the 3.525 m gap ahead of
    /// its first axle to half of it behind its last, an end coach from there to the centre
    /// of the first Jacobs bogie (length D), N intermediate coaches of length D between the
    /// Jacobs bogies' centres, and the mirror image at the rear.
    pub fn vehicles(&self) -> Vec<Vehicle> {
        let (n, dd, d) = (self.coaches, self.coach_length, self.bogie_spacing);
        let half_gap = POWER_TO_END_COACH / 2.0;
        let power_rear = POWER_CAR[3] + half_gap;
        let jacobs = POWER_CAR[3] + POWER_TO_END_COACH + d + dd - 1.5 * d - half_gap;
        let length = 2.0 * jacobs + n as f64 * dd + d;
        let body = |kind, front, rear| Vehicle { kind, front, rear };
        let mut out = vec![body(VehicleKind::PowerCar, -half_gap, power_rear)];
        let centres: Vec<f64> = (0..=n).map(|k| jacobs + k as f64 * dd + 0.5 * d).collect();
        out.push(body(VehicleKind::Coach, power_rear, centres[0]));
        out.extend(
            centres
                .windows(2)
                .map(|w| body(VehicleKind::Coach, w[0], w[1])),
        );
        out.push(body(VehicleKind::Coach, centres[n], length - power_rear));
        out.push(body(
            VehicleKind::PowerCar,
            length - power_rear,
            length + half_gap,
        ));
        out
    }

    /// The train's axles, masses P/g.
    pub fn train(&self, name: &str, gravity: f64) -> Train {
        Train {
            name: name.to_string(),
            axles: self
                .positions()
                .into_iter()
                .map(|position| Axle {
                    position,
                    load: self.axle_load,
                    mass: Some(self.axle_load / gravity),
                })
                .collect(),
            coach_length: Some(self.coach_length),
            bogie_spacing: Some(self.bogie_spacing),
            vehicles: self.vehicles(),
        }
    }
}

impl Train {
    /// HSLM-A`i` (i = 1 … 10) with axle masses P/g.
    pub fn hslm_a(i: usize, gravity: f64) -> Result<Self, InputError> {
        Ok(HslmA::number(i)?.train(&format!("HSLM-A{i}"), gravity))
    }

    /// The ten HSLM-A trains.
    pub fn hslm_a_all(gravity: f64) -> Vec<Self> {
        (1..=10)
            .map(|i| HslmA::number(i).map(|h| h.train(&format!("HSLM-A{i}"), gravity)))
            .collect::<Result<_, _>>()
            .unwrap_or_default()
    }

    /// LM71: 4 × 250 kN at 1.6 m, 80 kN/m from 0.8 m beyond the outer axles over `side` m
    /// on each side, lumped into loads of 80 kN/m · s every s m, s the largest spacing of at
    /// most `spacing` that divides `side`; masses load/g.
    pub fn lm71(side: f64, spacing: f64, gravity: f64) -> Result<Self, InputError> {
        if !(spacing.is_finite() && spacing > 0.0 && spacing <= 10.0) {
            return Err(InputError::invalid(
                "LM71 lumping spacing",
                spacing,
                "a spacing greater than 0 and at most 10 m",
            ));
        }
        let q = 80e3;
        // Whole lumps over exactly `side` m: the spacing shrinks to side / count.
        let count = (side.max(0.0) / spacing).ceil() as usize;
        let spacing = if count > 0 {
            side / count as f64
        } else {
            spacing
        };
        let mut positions: Vec<(f64, f64)> = Vec::new();
        // The leading distributed part ends 0.8 m before the first axle.
        let lead = count as f64 * spacing;
        for k in 0..count {
            positions.push((k as f64 * spacing + 0.5 * spacing, q * spacing));
        }
        let first = lead + 0.8;
        for k in 0..4 {
            positions.push((first + 1.6 * k as f64, 250e3));
        }
        let tail = first + 4.8 + 0.8;
        for k in 0..count {
            positions.push((tail + k as f64 * spacing + 0.5 * spacing, q * spacing));
        }
        let start = positions.first().map_or(0.0, |p| p.0);
        let body = |kind, front: f64, rear: f64| Vehicle {
            kind,
            front: front - start,
            rear: rear - start,
        };
        let vehicles = vec![
            body(VehicleKind::Distributed, 0.0, lead),
            body(VehicleKind::Locomotive, lead, tail),
            body(VehicleKind::Distributed, tail, tail + lead),
        ];
        Ok(Self {
            name: "LM71".into(),
            axles: positions
                .into_iter()
                .map(|(x, load)| Axle {
                    position: x - start,
                    load,
                    mass: Some(load / gravity),
                })
                .collect(),
            coach_length: None,
            bogie_spacing: None,
            vehicles,
        })
    }

    /// LM71 as the envelopes and the app load a span of `span` m: the distributed part over
    /// one span length on each side, lumped every [`LM71_LUMP_SPACING`] m at most.
    pub fn lm71_for_span(span: f64, gravity: f64) -> Result<Self, InputError> {
        Self::lm71(span, LM71_LUMP_SPACING, gravity)
    }

    /// A user train from a TOML file's text (`[[axle]]` with `position`, `load`, `mass`).
    pub fn from_toml(name: &str, source: &str, text: &str) -> Result<Self, InputError> {
        Ok(Self {
            name: name.to_string(),
            axles: AxleTrain::parse_layout(source, text)?,
            coach_length: None,
            bogie_spacing: None,
            vehicles: Vec::new(),
        })
    }

    /// Front to last axle, m.
    pub fn length(&self) -> f64 {
        let (lo, hi) = self
            .axles
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), a| {
                (lo.min(a.position), hi.max(a.position))
            });
        if lo.is_finite() { hi - lo } else { 0.0 }
    }

    /// Sum of the axle loads, N.
    pub fn weight(&self) -> f64 {
        self.axles.iter().map(|a| a.load).sum()
    }
}
