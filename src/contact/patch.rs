//! A contact patch with its forces, and the motions of wheelset and rail it is evaluated for.

use rapier3d_f64::math::Vector;

use super::geometry::ContactPoint;
use super::normal::HertzContact;
use super::tangential::{CreepForces, Creepages};

/// Motion of a wheelset in the local track frame (rigid rails at rest).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WheelsetMotion {
    /// Velocity of the axle centre [m/s].
    pub velocity_m_s: Vector,
    /// Angular velocity [rad/s].
    pub angular_velocity_rad_s: Vector,
}

/// The wheelset's motion over the step just taken, for the transient creep (see
/// [`crate::contact::tangential::transient`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StepMotion {
    /// The wheelset's mean velocities over the step, world frame.
    pub mean_world: WheelsetMotion,
    /// The rotation of the evaluation's local track frame into the world.
    pub local_to_world: rapier3d_f64::math::Rotation,
}

/// How a flexible rail moves under a contact point (all zero for a rigid rail).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct RailMotion {
    /// Velocity of the rail surface at the contact point, local track frame [m/s].
    pub velocity_m_s: Vector,
    /// The normal approach to use instead of the geometric one \[m\] (see
    /// [`implicit_approaches`](super::normal::implicit_approaches)).
    pub approach_m: Option<f64>,
    /// The Hertz contact of this point at some positive approach, if already evaluated (saves
    /// evaluating the elliptic integrals again).
    pub hertz: Option<HertzContact>,
}

/// One contact patch with its forces.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Patch {
    /// Geometry of the contact point.
    pub point: ContactPoint,
    /// Hertz solution (of the elastic part of the normal force).
    pub hertz: HertzContact,
    /// Normal force including damping \[N\].
    pub normal_force_n: f64,
    /// Creepages (contact frame).
    pub creepage: Creepages,
    /// Creep forces on the wheel in the contact frame.
    pub creep: CreepForces,
    /// Rolling direction of the contact frame (unit, local track frame).
    pub tangent_x: Vector,
    /// Lateral direction of the contact frame (unit, local track frame).
    pub tangent_y: Vector,
    /// Total force on the wheel (normal + creep), local track frame \[N\].
    pub force_n: Vector,
    /// Spin moment on the wheel about the normal, local track frame [N·m].
    pub moment_nm: Vector,
}

impl Patch {
    /// Wear number `Tγ = Fx νx + Fy νy` \[N\] (energy dissipated per metre rolled).
    pub fn wear_number_n(&self) -> f64 {
        (self.creep.fx_n * self.creepage.longitudinal + self.creep.fy_n * self.creepage.lateral)
            .abs()
    }
}

impl crate::contact::normal::half_space::HertzPatch for Patch {
    fn point(&self) -> &ContactPoint {
        &self.point
    }
    fn hertz(&self) -> &HertzContact {
        &self.hertz
    }
    fn normal_force_n(&self) -> f64 {
        self.normal_force_n
    }
}
