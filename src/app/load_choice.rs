//! The moving load a run uses: the scenario's uniform strip (the paper's load, L_p/L), one
//! of the code's trains as axle loads (`tiedarch::loads::trains`): LM71 and the HSLM-A
//! universal trains of EN 1991-2 Annex E, or the user's own train, written in the panel as
//! the same TOML `[[axle]]` tables `tiedarch run --axles` and `tiedarch envelope --trains`
//! read.

use crate::bridge::prestressed::PrestressedBridge;
use crate::error::InputError;
use crate::loads::trains::Train;
use std::sync::Arc;

/// The name of the user's train in the picker and the plots.
pub const USER_TRAIN_NAME: &str = "your train";

/// The load of a run.
#[derive(Debug, Clone, PartialEq, Default)]
pub enum LoadChoice {
    /// The scenario's strip: load.p over L_p = load.lp_ratio · L.
    #[default]
    Strip,
    /// LM71 (EN 1991-2 6.3.2): 4 × 250 kN with 80 kN/m over the span on both sides.
    Lm71,
    /// HSLM-A1 … A10 (EN 1991-2 Annex E, Table E.1).
    HslmA(u8),
    /// The user's train (parsed by [`UserTrain::parse`]).
    User(Arc<Train>),
}

impl LoadChoice {
    /// Every built-in choice, in the picker's order.
    pub fn all() -> Vec<Self> {
        let mut out = vec![Self::Strip, Self::Lm71];
        out.extend((1..=10).map(Self::HslmA));
        out
    }

    /// Name in the picker and the plots.
    pub fn label(&self) -> String {
        match self {
            Self::Strip => "strip (the paper's load)".into(),
            Self::Lm71 => "LM71".into(),
            Self::HslmA(i) => format!("HSLM-A{i}"),
            Self::User(t) => t.name.clone(),
        }
    }

    /// The train on `bridge` (LM71's distributed parts over the span on each side); None
    /// for the strip.
    pub fn train(&self, bridge: &PrestressedBridge) -> Result<Option<Train>, InputError> {
        let gravity = bridge.scenario.steel.gravity;
        Ok(match self {
            Self::Strip => None,
            Self::Lm71 => Some(Train::lm71_for_span(bridge.model.span, gravity)?),
            Self::HslmA(i) => Some(Train::hslm_a(usize::from(*i), gravity)?),
            Self::User(t) => Some(Train::clone(t)),
        })
    }
}

/// The panel's editor of the user's train: its TOML text and why it was last refused.
#[derive(Debug, Clone)]
pub struct UserTrain {
    /// `[[axle]]` tables with `position` (m behind the front), `load` (N) and optional
    /// `mass` (kg; load / g where left out).
    pub text: String,
    /// The last parse error, naming the field.
    pub error: Option<String>,
}

impl Default for UserTrain {
    /// The example layout (LM71's four axles) to start from.
    fn default() -> Self {
        Self {
            text: include_str!("../../assets/trains/lm71-axles.toml").into(),
            error: None,
        }
    }
}

impl UserTrain {
    /// The text as a train (the same parser as the CLI's), or None with the error kept.
    pub fn parse(&mut self) -> Option<LoadChoice> {
        match Train::from_toml(USER_TRAIN_NAME, "your train's TOML", &self.text) {
            Ok(t) => {
                self.error = None;
                Some(LoadChoice::User(Arc::new(t)))
            }
            Err(e) => {
                self.error = Some(e.to_string());
                None
            }
        }
    }
}
