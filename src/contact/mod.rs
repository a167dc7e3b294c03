//! Wheel–rail contact, laid out by its theory.
//!
//! * [`geometry`]: where a wheel touches a rail for any wheelset pose — placed profiles,
//!   wheel slices, the point search (two-point contact included), one patch per
//!   interpenetration zone, and the tracker that carries the search between steps.
//! * [`normal`]: the normal problem — Hertz from exact elliptic integrals, the pressure on
//!   elastic half-spaces (boundary elements), half-space laws for conformal points, the
//!   approaches implicit in a flexible rail's motion.
//! * [`tangential`]: creepages and creep forces — Kalker's linear theory with Shen–Hedrick–
//!   Elkins saturation, FASTSIM.
//! * [`subsurface`]: below the surface — the stresses under a patch (DC-FFT), first yield,
//!   elastic–perfectly-plastic contact, Johnson's shakedown map and the surface fatigue index.
//! * [`quasi_static`]: a wheelset standing on its rails — rigid contact, the loaded
//!   equilibrium, the rolling-radius difference and EN 15302 equivalent conicity.
//!
//! [`ContactModel`] ([`model`]) joins them: from a contact point and the wheelset's motion it
//! gives a [`Patch`] ([`patch`]): the normal force, the contact ellipse and the creep forces.
//! The wheel and rail profiles themselves are in [`crate::profile`].

pub mod geometry;
pub mod model;
pub mod normal;
pub mod patch;
pub mod quasi_static;
pub mod subsurface;
pub mod tangential;

pub use geometry::{
    ContactPoint, PatchModel, PlacedRail, SearchOptions, Side, Wheel, WheelsetPose,
};
pub use model::{ContactMaterial, ContactModel};
pub use normal::{ConformalContact, HertzContact, HertzGeometry};
pub use patch::{Patch, RailMotion, StepMotion, WheelsetMotion};
pub use tangential::{CreepForces, Creepages, KalkerTable, TangentialModel};
