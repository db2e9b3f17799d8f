//! The bridge code beside the computed DAFs: EN 1991-2's dynamic factors Φ2 and Φ3 with the
//! determinant lengths of the members, the real-train factor 1 + φ' + φ''/2 of Annex C, the
//! deck-acceleration limits with their frequency band, and the resonance and cancellation
//! speeds of trains of equal loads.
//!
//! Sources, and what could and could not be checked here (the text of EN 1991-2 was not
//! available; these are the forms as they are commonly reproduced, checked against
//! independent public code found with the code search):
//! - Φ2 = 1.44/(√LΦ − 0.2) + 0.82, 1.00 ≤ Φ2 ≤ 1.67 (carefully maintained track, 6.4.5.2):
//!   the same form and clamps in xcfem/xc, `python_modules/actions/railway_traffic/SIA_rail_load_models.py`
//!   (`dynamicFactor`; SIA 261 uses the Eurocode's Φ2).
//! - Φ3 = 2.16/(√LΦ − 0.2) + 0.73, 1.00 ≤ Φ3 ≤ 2.00 (standard maintenance): the form in a
//!   public script that reproduces a design report's Φ3 = 1.1079 at LΦ = 35 m (indexed
//!   without its repository name); we checked that value by hand. The clamps are the
//!   issue's; we found no source text for them.
//! - Annex C (real trains): φ = 1 + φ' + ½φ'' (carefully maintained track; 1 + φ' + φ''
//!   for standard maintenance), φ' = K/(1 − K + K⁴) for K < 0.76 and 1.325 for K ≥ 0.76,
//!   K = v/(2 LΦ n0), φ'' = (α/100)[56 e^{−(LΦ/10)²} + 50 (LΦ n0/80 − 1) e^{−(LΦ/20)²}] ≥ 0,
//!   α = v/22 for v ≤ 22 m/s and 1 above: as coded in a public engineering module (`dfact`,
//!   modes `stan`/`clea`, indexed without its repository name). Note two corrections to
//!   the wording: the "v ≤ 22 m/s" condition belongs to α, and φ' has the K ≥ 0.76
//!   cap 1.325.
//! - Determinant lengths (Table 6.2): not found in any source we could reach; from
//!   memory of the table, to be checked against the standard: main girders of a simply
//!   supported span LΦ = span (case 4.1), the arch of a tied arch / stiffened arch half the
//!   span (case 5.5), hangers four times the longitudinal hanger spacing (case 5.6).
//! - Deck acceleration (EN 1990 Annex A2, A2.4.4.2.1): 3.5 m/s² on ballasted track, 5 m/s²
//!   for direct fastening, for frequencies up to the greater of 30 Hz, 1.5 times the first
//!   natural frequency and the third mode's frequency (the statement; not checked
//!   against the text).
//! - Cancellation (Yang, Yau & Hsu, "Vibration of simple beams due to trains moving at high
//!   speeds", Eng. Struct. 19 (1997) 936–944, from memory): a single force crossing a
//!   simply supported span L leaves the first mode's free vibration with amplitude
//!   ∝ |cos(π n0 L / v)|, zero when L/v = (i − ½)/n0, i.e. v = 2 n0 L/(2i − 1). Resonance of
//!   loads at spacing D is at v = n0 D / j; both at once when L/D = (2i − 1)/(2j): for
//!   j = 1, L/D = 0.5, 1.5, 2.5, …, where the resonant build-up is cancelled (derivation in
//!   the README; checked on the beam in `tests/trains.rs`).

use crate::bridge::prestressed::PrestressedBridge;
use rustfft::num_complex::Complex;
use rustfft::{Fft, FftPlanner};
use serde::Serialize;
use std::sync::Arc;

/// Ballasted track deck-acceleration limit, m/s².
pub const BALLASTED_LIMIT: f64 = 3.5;
/// Direct fastening deck-acceleration limit, m/s².
pub const DIRECT_FASTENING_LIMIT: f64 = 5.0;

/// Φ2 = 1.44/(√LΦ − 0.2) + 0.82, clamped to 1.00 … 1.67 (carefully maintained track).
pub fn phi2(l_phi: f64) -> f64 {
    clamp_factor(1.44, 0.82, 1.67, l_phi)
}

/// Φ3 = 2.16/(√LΦ − 0.2) + 0.73, clamped to 1.00 … 2.00 (standard maintenance).
pub fn phi3(l_phi: f64) -> f64 {
    clamp_factor(2.16, 0.73, 2.00, l_phi)
}

fn clamp_factor(a: f64, b: f64, max: f64, l_phi: f64) -> f64 {
    let root = l_phi.max(0.0).sqrt() - 0.2;
    if root <= 0.0 {
        return max;
    }
    (a / root + b).clamp(1.0, max)
}

/// The parts of Annex C's real-train factor.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct RealTrain {
    /// K = v / (2 LΦ n0).
    pub k: f64,
    /// φ′ (eq. C.3).
    pub phi_prime: f64,
    /// φ″ (eq. C.4).
    pub phi_double_prime: f64,
    /// 1 + φ' + ½φ'' (carefully maintained track).
    pub careful: f64,
    /// 1 + φ' + φ'' (standard maintenance).
    pub standard: f64,
}

/// Annex C's factor for a real train at `speed` m/s on a member of determinant length
/// `l_phi` m whose first natural frequency is `n0` Hz (module documentation).
pub fn real_train(speed: f64, l_phi: f64, n0: f64) -> RealTrain {
    let k = speed / (2.0 * l_phi * n0);
    let phi_prime = if k < 0.76 {
        k / (1.0 - k + k.powi(4))
    } else {
        1.325
    };
    let alpha = if speed <= 22.0 { speed / 22.0 } else { 1.0 };
    let phi_double_prime = (alpha / 100.0
        * (56.0 * (-(l_phi / 10.0).powi(2)).exp()
            + 50.0 * (l_phi * n0 / 80.0 - 1.0) * (-(l_phi / 20.0).powi(2)).exp()))
    .max(0.0);
    RealTrain {
        k,
        phi_prime,
        phi_double_prime,
        careful: 1.0 + phi_prime + 0.5 * phi_double_prime,
        standard: 1.0 + phi_prime + phi_double_prime,
    }
}

/// A member with its determinant length.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Member {
    /// The girder (tie, main girder of a simply supported span): LΦ = L.
    Girder,
    /// The arch ribs of a tied arch: LΦ = L/2.
    Arch,
    /// The hangers: LΦ = 4 × the hanger spacing.
    Hanger,
}

impl Member {
    /// LΦ for a span L with hangers every `hanger_spacing` m (Table 6.2, module
    /// documentation).
    pub fn determinant_length(self, span: f64, hanger_spacing: f64) -> f64 {
        match self {
            Self::Girder => span,
            Self::Arch => 0.5 * span,
            Self::Hanger => 4.0 * hanger_spacing,
        }
    }

    /// LΦ of this member of `bridge` (hangers every L / (m + 1)).
    pub fn determinant_length_of(self, bridge: &PrestressedBridge) -> f64 {
        let span = bridge.model.span;
        self.determinant_length(span, span / (bridge.scenario.bridge.hangers as f64 + 1.0))
    }

    /// Name in outputs.
    pub fn name(self) -> &'static str {
        match self {
            Self::Girder => "girder",
            Self::Arch => "arch",
            Self::Hanger => "hanger",
        }
    }
}

/// The upper frequency of the deck-acceleration check: max(30 Hz, 1.5 f1, f3), f1 the first
/// and f3 the third vertical frequency.
pub fn acceleration_band_hz(vertical_hz: &[f64]) -> f64 {
    let f1 = vertical_hz.first().copied().unwrap_or(0.0);
    let f3 = vertical_hz.get(2).copied().unwrap_or(0.0);
    30.0_f64.max(1.5 * f1).max(f3)
}

/// Zero-phase brick-wall low-pass of a sampled history: the record (mean kept) zero-padded
/// to at least twice its length, transformed, every bin above `cutoff_hz` zeroed, and
/// transformed back. A cut-off at or above the Nyquist frequency returns the record as is.
pub fn low_pass(samples: &[f64], dt: f64, cutoff_hz: f64) -> Vec<f64> {
    LowPass::new(samples.len(), dt, cutoff_hz).apply(samples)
}

/// [`low_pass`] for many records of one length and time step: the FFT plans are made once.
pub struct LowPass {
    /// The forward and inverse transforms, or None where the filter passes the records as
    /// they are.
    plans: Option<[Arc<dyn Fft<f64>>; 2]>,
    size: usize,
    /// Bin spacing, Hz.
    df: f64,
    cutoff_hz: f64,
}

impl LowPass {
    /// The filter of records of `len` samples every `dt` s, cut off at `cutoff_hz`.
    pub fn new(len: usize, dt: f64, cutoff_hz: f64) -> Self {
        let size = (2 * len).next_power_of_two();
        if len < 4 || !(dt.is_finite() && dt > 0.0) || cutoff_hz >= 0.5 / dt {
            return Self {
                plans: None,
                size,
                df: 0.0,
                cutoff_hz,
            };
        }
        let mut planner = FftPlanner::new();
        Self {
            plans: Some([
                planner.plan_fft_forward(size),
                planner.plan_fft_inverse(size),
            ]),
            size,
            df: 1.0 / (size as f64 * dt),
            cutoff_hz,
        }
    }

    /// The filtered record (of the length the filter was made for).
    pub fn apply(&self, samples: &[f64]) -> Vec<f64> {
        let Some([forward, inverse]) = &self.plans else {
            return samples.to_vec();
        };
        let size = self.size;
        let mut buffer: Vec<Complex<f64>> = samples
            .iter()
            .map(|&x| Complex::new(x, 0.0))
            .chain(std::iter::repeat(Complex::new(0.0, 0.0)))
            .take(size)
            .collect();
        forward.process(&mut buffer);
        for (k, b) in buffer.iter_mut().enumerate() {
            if k.min(size - k) as f64 * self.df > self.cutoff_hz {
                *b = Complex::new(0.0, 0.0);
            }
        }
        inverse.process(&mut buffer);
        buffer[..samples.len()]
            .iter()
            .map(|c| c.re / size as f64)
            .collect()
    }
}

/// A marked speed on an envelope.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct MarkedSpeed {
    /// Speed, m/s.
    pub speed_mps: f64,
    /// km/h.
    pub kmh: f64,
    /// The frequency it belongs to, Hz.
    pub frequency_hz: f64,
    /// i (resonance: v = n D / i; cancellation: v = 2 n L / (2i − 1)).
    pub order: usize,
}

/// The highest order i the marked speeds go to.
pub const MAX_ORDER: usize = 3;

/// Resonance speeds v = n_k D / i (i = 1 … [`MAX_ORDER`]) of loads repeating every
/// `coach_length` m, for the given frequencies, inside `[low, high]` m/s.
pub fn resonance_speeds(
    frequencies_hz: &[f64],
    coach_length: f64,
    low: f64,
    high: f64,
) -> Vec<MarkedSpeed> {
    marked(frequencies_hz, low, high, |f, i| {
        f * coach_length / i as f64
    })
}

/// Cancellation speeds v = 2 n L / (2i − 1) (i = 1 … [`MAX_ORDER`]) of a simply supported
/// span L, inside `[low, high]` m/s.
pub fn cancellation_speeds(
    frequencies_hz: &[f64],
    span: f64,
    low: f64,
    high: f64,
) -> Vec<MarkedSpeed> {
    marked(frequencies_hz, low, high, |f, i| {
        2.0 * f * span / (2 * i - 1) as f64
    })
}

fn marked(
    frequencies_hz: &[f64],
    low: f64,
    high: f64,
    speed: impl Fn(f64, usize) -> f64,
) -> Vec<MarkedSpeed> {
    let mut out = Vec::new();
    for &f in frequencies_hz {
        for i in 1..=MAX_ORDER {
            let v = speed(f, i);
            if v < low {
                break;
            }
            if v <= high {
                out.push(MarkedSpeed {
                    speed_mps: v,
                    kmh: v * 3.6,
                    frequency_hz: f,
                    order: i,
                });
            }
        }
    }
    out.sort_by(|a, b| a.speed_mps.total_cmp(&b.speed_mps));
    out
}
