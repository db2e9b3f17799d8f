//! The mass models of the moving strip and their inertial terms, as the visualiser offers
//! them. These mirror `tiedarch::loads::moving_strip::{MassModel, Terms}`, which the
//! transient solver brings; until it is merged they only label the run.

/// A preset of the strip's mass model.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum MassModel {
    /// Moving force model: gravity only, no strip mass.
    Mfm,
    /// Standard approach: gravity and the strip's inertia m ü.
    Sa,
    /// Non-standard approach: adds the mass-flux, Coriolis and centripetal terms.
    Nsa,
    /// NSA plus the convective flux term.
    NsaC,
}

impl MassModel {
    /// Every preset, in the order of the selector.
    pub const ALL: [Self; 4] = [Self::Mfm, Self::Sa, Self::Nsa, Self::NsaC];

    /// Short name.
    pub fn name(self) -> &'static str {
        match self {
            Self::Mfm => "MFM",
            Self::Sa => "SA",
            Self::Nsa => "NSA",
            Self::NsaC => "NSA-C",
        }
    }

    /// The terms the preset switches on.
    pub fn terms(self) -> Terms {
        let all = Terms {
            gravity: true,
            inertia: true,
            mass_flux: true,
            coriolis: true,
            centripetal: true,
            convective_flux: true,
        };
        match self {
            Self::Mfm => Terms {
                inertia: false,
                mass_flux: false,
                coriolis: false,
                centripetal: false,
                convective_flux: false,
                ..all
            },
            Self::Sa => Terms {
                mass_flux: false,
                coriolis: false,
                centripetal: false,
                convective_flux: false,
                ..all
            },
            Self::Nsa => Terms {
                convective_flux: false,
                ..all
            },
            Self::NsaC => all,
        }
    }

    /// A fixed display colour (sRGB) for comparisons.
    pub fn colour(self) -> [f32; 3] {
        match self {
            Self::Mfm => [0.60, 0.60, 0.60],
            Self::Sa => [0.20, 0.55, 0.95],
            Self::Nsa => [0.95, 0.45, 0.10],
            Self::NsaC => [0.35, 0.80, 0.35],
        }
    }
}

/// Which terms of the strip's loading are switched on.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct Terms {
    /// The strip's weight p per metre.
    pub gravity: bool,
    /// Inertia m ü of the strip moving with the girder.
    pub inertia: bool,
    /// The mass-flux term from mass entering and leaving the span.
    pub mass_flux: bool,
    /// The Coriolis term 2 m c u̇'.
    pub coriolis: bool,
    /// The centripetal term m c² u''.
    pub centripetal: bool,
    /// The convective flux term of NSA-C.
    pub convective_flux: bool,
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
        explanation: "NSA-C: the flux of the convective momentum at the strip's ends",
        field: |t| &mut t.convective_flux,
    },
];
