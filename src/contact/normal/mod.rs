//! The normal problem: how hard wheel and rail press on each other at a contact patch.
//!
//! * [`hertz`]: Hertz's ellipse (semi-axes, approach, peak pressure) from exact elliptic
//!   integrals.
//! * [`half_space`]: non-Hertzian contact, the pressure distribution on elastic half-spaces
//!   (boundary elements, FFT-accelerated constrained conjugate gradients).
//! * [`conformal`]: half-space laws for conformal points in the time loop, and their cache.
//! * [`implicit`]: the approaches of a wheel's points on a flexible rail, implicit in the
//!   rail's motion over the step.

pub mod conformal;
pub mod half_space;
pub mod hertz;
pub mod implicit;

pub use conformal::{ConformalContact, ConformalLaws};
pub use hertz::{HertzContact, HertzGeometry};
pub use implicit::implicit_approaches;
