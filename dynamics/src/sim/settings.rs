//! Settings of a simulation: the time step and the contact model with its parameters.

use serde::{Deserialize, Serialize};

use super::bilateral::BilateralSettings;
use super::pgs::PgsSettings;

/// Settings of the unilateral contact model.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct UnilateralSettings {
    /// The PGS solver and the friction set.
    pub pgs: PgsSettings,
    /// Baumgarte / ERP factor: the fraction of a penetration removed per step (the normal
    /// velocity target is `−erp · (gap + slop) / Δt` for a penetrating point).
    pub erp: f64,
    /// Penetration left uncorrected (m), so resting contacts do not jitter.
    pub slop: f64,
    /// Constraint force mixing ε of the soft contact (2.83), relative to the mean diagonal of
    /// the Delassus matrix: `A + ε·mean(diag A)·I`.
    pub cfm: f64,
    /// A point closer than this to a surface (m) is a contact candidate; a candidate above the
    /// surface only receives an impulse if it would reach the surface within the step
    /// (speculative contact: the normal velocity target is `−gap / Δt`).
    pub margin: f64,
    /// A point deeper than this below a surface (m) is taken to be beside it, not on it.
    pub max_depth: f64,
    /// Start each PGS solve from the previous step's impulses of the points that stay on the
    /// same surface.
    pub warm_start: bool,
}

impl Default for UnilateralSettings {
    fn default() -> Self {
        Self {
            pgs: PgsSettings::default(),
            erp: 0.2,
            slop: 1e-4,
            cfm: 1e-6,
            margin: 5e-3,
            max_depth: 0.05,
            warm_start: true,
        }
    }
}

/// The contact model of a simulation.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub enum ContactModel {
    /// Unilateral contacts with Coulomb friction, PGS.
    Unilateral(UnilateralSettings),
    /// The thesis's glued feet (4.22).
    Bilateral(BilateralSettings),
}

/// Settings of a simulation.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SimSettings {
    /// Time step Δt (s): 1 ms.
    pub dt: f64,
    /// Contact model.
    pub contact: ContactModel,
}

impl Default for SimSettings {
    fn default() -> Self {
        Self {
            dt: 1e-3,
            contact: ContactModel::Unilateral(UnilateralSettings::default()),
        }
    }
}
