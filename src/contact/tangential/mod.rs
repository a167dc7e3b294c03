//! The tangential problem: creepages and the creep forces they raise in a patch.
//!
//! * [`Creepages`]: the one creepage type (longitudinal, lateral, spin), used by every model.
//! * [`kalker`]: Kalker's linear coefficients, saturated by Shen–Hedrick–Elkins.
//! * [`fastsim`]: Kalker's simplified theory (traction, stick and slip).
//! * [`exact`]: Kalker's exact theory on half-spaces (traction, stick and slip of steady
//!   rolling or a shift, on the normal solve's grid).
//! * [`transient`]: transient creep, the creepages relaxed over the patch's relaxation length
//!   (the time loop's, at any speed down to standstill).

pub mod exact;
pub mod fastsim;
pub mod kalker;
pub mod transient;

pub use kalker::{CreepForces, KalkerCoefficients, KalkerTable};

/// Creepages of a patch: the velocity of the wheel relative to the rail at the contact point
/// over the rolling speed, in the contact frame (x rolling, y lateral), and the relative
/// angular velocity about the contact normal over the rolling speed.
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize)]
pub struct Creepages {
    /// Longitudinal creepage νx [–].
    pub longitudinal: f64,
    /// Lateral creepage νy [–].
    pub lateral: f64,
    /// Spin creepage φ [1/m].
    pub spin_1pm: f64,
}

/// How the creep forces of a patch are computed.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum TangentialModel {
    /// Kalker's linear theory saturated by Shen–Hedrick–Elkins (default; see [`kalker`]).
    #[default]
    ShenHedrickElkins,
    /// FASTSIM on the Hertz ellipse with `strips` strips of `points` points (see [`fastsim`]).
    Fastsim {
        /// Strips across the ellipse.
        strips: usize,
        /// Points along each strip.
        points: usize,
    },
}

impl TangentialModel {
    /// Creep forces on the wheel (contact frame) of an ellipse of semi-axes `a_m` (rolling),
    /// `b_m` under normal force `normal_n`, with Kalker's coefficients `k` for its a/b, shear
    /// modulus `shear_pa` and friction coefficient `friction`.
    #[allow(clippy::too_many_arguments)]
    #[inline]
    pub fn creep_forces(
        &self,
        k: &KalkerCoefficients,
        shear_pa: f64,
        a_m: f64,
        b_m: f64,
        creepages: &Creepages,
        friction: f64,
        normal_n: f64,
    ) -> CreepForces {
        match *self {
            TangentialModel::ShenHedrickElkins => {
                kalker::creep_forces(k, shear_pa, a_m, b_m, creepages, friction, normal_n)
            }
            TangentialModel::Fastsim { strips, points } => {
                let flex = fastsim::Flexibility::kalker(k, shear_pa, a_m, b_m);
                fastsim::forces_on_ellipse(
                    &flex, a_m, b_m, normal_n, creepages, friction, strips, points,
                )
            }
        }
    }
}
