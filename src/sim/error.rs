//! Errors of the simulation.

use super::VehicleHandle;
use crate::analytical::LinearModelError;
use crate::contact::quasi_static::EquilibriumError;
use crate::profile::ProfileError;
use crate::track::flexible::ConfigError;

/// Errors of the simulation.
#[derive(Debug, thiserror::Error)]
pub enum SimError {
    /// The linear static solve for the preloads failed.
    #[error(transparent)]
    Static(#[from] LinearModelError),
    /// A value given to the simulation is out of range.
    #[error("invalid {what}: {value}")]
    InvalidInput {
        /// What the value is.
        what: String,
        /// The value.
        value: f64,
    },
    /// The simulation went unstable.
    #[error("simulation unstable at t = {time_s:.6} s (x = {x_m:.3} m): body `{body}` of vehicle `{vehicle}`: {what}")]
    Unstable {
        /// Simulated time \[s\].
        time_s: f64,
        /// Position of the vehicle along the track \[m\].
        x_m: f64,
        /// Vehicle name.
        vehicle: String,
        /// Body name.
        body: String,
        /// What was detected.
        what: String,
    },
    /// A wheel derailed (see [`WheelOnRail::derailed`](super::WheelOnRail::derailed)): the
    /// run stops here; what was recorded up to now is valid.
    #[error("{0}")]
    Derailed(Box<Derailed>),
    /// The time step is beyond the explicit step's stability limit for one of the vehicle's
    /// couplings (see [`step_limit`](super::step_limit)).
    #[error("time step {dt_s:e} s too long at t = {dt_s:e} s for {what} of vehicle `{vehicle}`: ω = {} rad/s, ω·dt = {} > 2, the explicit step's stability limit; use dt_s below {limit_s:.2e} s", crate::limits::show_short(*omega_rad_s), crate::limits::show_short(omega_rad_s * dt_s))]
    StepTooLong {
        /// Vehicle name.
        vehicle: String,
        /// The coupling: a suspension element's axis or a wheelset's contact.
        what: String,
        /// Its angular frequency \[rad/s\].
        omega_rad_s: f64,
        /// The time step \[s\].
        dt_s: f64,
        /// The longest stable step for it \[s\].
        limit_s: f64,
    },
    /// The nonlinear static solve did not converge.
    #[error("vehicle `{vehicle}`: no static equilibrium found: the residual is still {residual_n:.3e} N after {iterations} Newton iterations (a load beyond what the suspension can carry, or a body held by nothing?)")]
    NoStaticEquilibrium {
        /// Vehicle name.
        vehicle: String,
        /// Largest residual force or moment [N, N·m].
        residual_n: f64,
        /// Iterations made.
        iterations: usize,
    },
    /// A handle that is not in this system.
    #[error("no vehicle with handle {0:?}")]
    NoSuchVehicle(VehicleHandle),
    /// rapier's integration parameters would integrate the force elements wrongly.
    #[error("rapier's num_solver_iterations is {found}: rapier-rail's force elements need exactly 1 (with substeps rapier holds external forces constant across them, which is not symplectic: stiff elements gain energy); use rapier_rail::sim::integration_parameters")]
    SolverIterations {
        /// The value found.
        found: usize,
    },
    /// A wheel profile named by the vehicle could not be loaded.
    #[error("vehicle `{vehicle}`, wheelset `{wheelset}`: {source}")]
    WheelProfile {
        /// Vehicle name.
        vehicle: String,
        /// Wheelset link name.
        wheelset: String,
        /// Cause.
        source: Box<ProfileError>,
    },
    /// The static contact of a wheelset could not be found.
    #[error("vehicle `{vehicle}`, wheelset `{wheelset}`: no static wheel–rail contact: {source}")]
    StaticContact {
        /// Vehicle name.
        vehicle: String,
        /// Wheelset link name.
        wheelset: String,
        /// Cause.
        source: EquilibriumError,
    },
    /// The track's flexible-rail parameters are out of range.
    #[error(transparent)]
    FlexibleTrack(#[from] ConfigError),
    /// An axle is no longer inside the modelled window of flexible rail.
    #[error("at t = {time_s:.6} s an axle at x = {x_m:.3} m is outside the flexible track window {start_m:.1}…{end_m:.1} m (vehicles running backwards or spreading apart are not followed)")]
    OutsideFlexibleTrack {
        /// Simulated time \[s\].
        time_s: f64,
        /// Station of the axle \[m\].
        x_m: f64,
        /// Window start \[m\].
        start_m: f64,
        /// Window end \[m\].
        end_m: f64,
    },
}

/// Where and how a wheel derailed ([`SimError::Derailed`]; also `summary.json`'s `derailed`).
#[derive(Clone, Debug, PartialEq, thiserror::Error, serde::Serialize, serde::Deserialize)]
#[error("derailment at t = {time_s:.4} s, station {station_m:.3} m: the {side} wheel of wheelset `{wheelset}` of vehicle `{vehicle}` {how} (wheel lift {wheel_lift_m:.4} m); its largest Y/Q {y_q_max:.3}, above Nadal's limit for {y_q_duration_s:.3} s at most")]
pub struct Derailed {
    /// Simulated time \[s\].
    pub time_s: f64,
    /// Station of the wheelset's axle \[m\].
    pub station_m: f64,
    /// Vehicle name.
    pub vehicle: String,
    /// Wheelset link name.
    pub wheelset: String,
    /// `left` or `right`.
    pub side: String,
    /// What happened: the flange tip on the rail head, or the wheel lifted past the flange's
    /// height.
    pub how: String,
    /// Lift of the wheel \[m\].
    pub wheel_lift_m: f64,
    /// The wheel's largest Y/Q up to now.
    pub y_q_max: f64,
    /// The longest time its Y/Q stayed above Nadal's limit (at the contact angle of the
    /// moment) \[s\].
    pub y_q_duration_s: f64,
}
