//! # rapier-rail
//!
//! Railway vehicle–track dynamics as a plugin for the [rapier](https://rapier.rs) physics engine
//! (f64 build: `rapier3d-f64`, `parry3d-f64`).
//!
//! A rail vehicle (carbody, bogies, wheelsets, in any topology) is read from a URDF file with
//! rail-specific extension elements ([`vehicle`]), inserted into a rapier [`RigidBodySet`] as
//! dynamic bodies, and connected by linear spring–damper force elements ([`suspension`]). The
//! [`sim`] module holds the stepping loop ([`sim::RailWorld`]) and the plugin that a rapier user
//! adds to an existing `PhysicsPipeline` loop ([`sim::RailSystem`]). The [`analytical`] module
//! derives the linear reference model (M, C, K) from the same vehicle description, with its
//! eigenvalues and time response, against which the rapier model is tested. The wheelsets run
//! on the rails through the wheel–rail contact ([`contact`], laid out by its theory: geometry,
//! normal, tangential, quasi-static; on the wheel and rail profiles of [`profile`]); the
//! [`track`] is rigid or flexible
//! (both rails as Euler–Bernoulli beams on discrete supports over a window that follows the
//! vehicles, [`track::flexible`]), with an optional turnout switch panel ([`track::turnout`])
//! and irregularities ([`track::irregularity`]).
//!
//! The application — scenario and study files, CSV/JSON/PNG output, the command line — is in
//! `app`, behind the default cargo feature `cli`; `--no-default-features` builds the physics
//! library alone (without clap, indicatif, plotters, rayon, csv and serde_json).
//!
//! ## Frames and units
//! SI units throughout. The track frame is right-handed: x along the track, y to the left,
//! z up; its origin is on the track centre line at the top-of-rail level. A vehicle's own frame
//! (the URDF model frame) is the track frame under the vehicle's centre at rest.
//!
//! ## Embedding in a rapier loop
//! ```no_run
//! use rapier3d_f64::prelude::*;
//! use rapier_rail::prelude::*;
//!
//! let coach = VehicleModel::from_urdf_file("urdf/coach.urdf")?;
//! let mut bodies = RigidBodySet::new();
//! let mut colliders = ColliderSet::new();
//! let mut rail = RailSystem::builder(Level).build(); // .gravity(..), .contact(..)
//! let _h = rail.insert_vehicle(&coach, VehiclePlacement::default(), &mut bodies, &mut colliders)?;
//! let params = rapier_rail::sim::integration_parameters(1e-4); // one solver iteration
//! let hooks = rail.hooks(); // or RailContactHooks::wrap(your_hooks)
//! # let (mut pipeline, mut islands, mut bp, mut np) = (PhysicsPipeline::new(), IslandManager::new(), BroadPhaseBvh::new(), NarrowPhase::new());
//! # let (mut ij, mut mj, mut sb, mut ccd) = (ImpulseJointSet::new(), MultibodyJointSet::new(), SoftBodySet::new(), CCDSolver::new());
//! for _ in 0..10_000 {
//!     rail.before_step(&mut bodies, &params)?;
//!     pipeline.step(rail.gravity(), &params, &mut islands, &mut bp, &mut np,
//!         &mut bodies, &mut colliders, &mut ij, &mut mj, &mut sb, &mut ccd, &hooks, &());
//!     rail.after_step(&bodies, params.dt)?;
//! }
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
//!
//! [`RigidBodySet`]: rapier3d_f64::dynamics::RigidBodySet
#![warn(missing_docs)]
// `!(x > 0.0)` is the NaN-rejecting range check used on every input here.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

/// The rapier build this crate is made with (f64), re-exported so that a user's bodies and
/// vectors are of the same version.
pub use rapier3d_f64;

pub mod analytical;
pub mod contact;
pub mod fingerprint;
pub mod limits;
pub mod profile;
pub mod sim;
pub mod suspension;
pub mod track;
pub mod vehicle;

#[cfg(feature = "cli")]
pub mod app;

/// The crate's version (its Cargo.toml's).
pub const VERSION: &str = env!("CARGO_PKG_VERSION");

/// Standard gravitational acceleration used throughout [m/s²].
pub const STANDARD_GRAVITY_M_S2: f64 = 9.81;

/// Standard gauge \[m\].
pub const STANDARD_GAUGE_M: f64 = 1.435;

/// The Rust code of `docs/embedding.md`, compiled and run by `cargo test --doc`.
#[cfg(doctest)]
#[doc = include_str!("../docs/embedding.md")]
pub struct EmbeddingDoctests;

/// The Rust code of the README, compiled and run by `cargo test --doc`.
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
pub struct ReadmeDoctests;

/// The most used types, for `use rapier_rail::prelude::*`.
pub mod prelude {
    pub use crate::analytical::{LinearModel, LinearModelOptions, Mode};
    pub use crate::contact::{ContactMaterial, ContactModel, PatchModel, SearchOptions};
    pub use crate::sim::{
        BodyLoad, ColliderTag, Guidance, RailContactHooks, RailSystem, RailSystemBuilder,
        RailWorld, SimError, VehicleHandle, VehiclePlacement,
    };
    pub use crate::suspension::{SpringDamper, SuspensionReading};
    pub use crate::track::flexible::FlexibleTrackConfig;
    pub use crate::track::{CosineDip, Level, Track, TrackFile, VerticalGeometry};
    pub use crate::vehicle::{BodyModel, BodyRole, VehicleError, VehicleModel, WheelsetModel};
}
