//! What the visualiser adds to the strip's mass models
//! (`tiedarch::loads::moving_strip::{MassModel, Terms}`): display names and the
//! explanations beside the term switches (their colours: [`super::style`]).

pub use crate::loads::moving_strip::{MassModel, Terms};

/// The model's name as the panels show it (upper case).
pub fn label(model: MassModel) -> String {
    model.name().to_ascii_uppercase()
}

/// What a mass model adds, in one sentence for the view's caption.
pub fn meaning(model: MassModel) -> &'static str {
    match model {
        MassModel::Mfm => "MFM: the load is a moving force; its mass is left out",
        MassModel::Sa => "SA: the load's mass rides on the deck and adds its inertia −λü",
        MassModel::Nsa => {
            "NSA: the moving mass also follows the deck's slope and curvature at speed c: \
             Coriolis −2λc u̇' and centripetal −λc²u'' act beside −λü"
        }
        MassModel::NsaC => {
            "NSA-C: NSA with the mass entering and leaving the span at the strip's front and \
             tail kept consistently"
        }
    }
}

/// One switchable term: its name, a short explanation, and its field.
pub struct TermInfo {
    /// Name shown beside the switch.
    pub name: &'static str,
    /// One-line explanation shown beside the switch.
    pub explanation: &'static str,
    /// Accessor of the switch.
    pub field: fn(&mut Terms) -> &mut bool,
}

/// The terms in the order of the panel.
pub const TERM_INFO: [TermInfo; 6] = [
    TermInfo {
        name: "gravity",
        explanation: "the strip's weight p per metre pushing the deck down",
        field: |t| &mut t.gravity,
    },
    TermInfo {
        name: "inertia",
        explanation: "m ü: the strip's mass accelerates with the deck under it",
        field: |t| &mut t.inertia,
    },
    TermInfo {
        name: "mass flux",
        explanation: "mass entering and leaving the span changes the momentum it carries",
        field: |t| &mut t.mass_flux,
    },
    TermInfo {
        name: "Coriolis",
        explanation: "2 m c u_t': moving at c over a deck that rotates as it deflects",
        field: |t| &mut t.coriolis,
    },
    TermInfo {
        name: "centripetal",
        explanation: "m c² u'': following the deck's curvature at speed c",
        field: |t| &mut t.centripetal,
    },
    TermInfo {
        name: "convective flux",
        explanation: "NSA only: (∂λ/∂t) c u' at the strip's front and tail (NSA-C drops it)",
        field: |t| &mut t.convective_flux,
    },
];
