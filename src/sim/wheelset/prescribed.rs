//! A wheelset following the rigid rails kinematically (the analytical model's assumption).

use rapier3d_f64::dynamics::RigidBodyHandle;
use rapier3d_f64::math::{Pose, Rotation, Vector};

use crate::track::Track;

/// A wheelset following the rigid rails kinematically (no contact forces): its axle stays at
/// its rest height above the rail top and it rolls without slip.
#[derive(Clone, Debug)]
pub struct PrescribedWheelset {
    /// The rapier body.
    pub body: RigidBodyHandle,
    /// Longitudinal offset from the vehicle centre \[m\].
    pub x_offset_m: f64,
    /// Lateral position \[m\].
    pub y_m: f64,
    /// Height of the axle over the rail top at rest \[m\].
    pub z_rest_m: f64,
    /// Nominal rolling radius \[m\].
    pub radius_m: f64,
    /// Orientation of the wheelset's link frame at rest.
    pub rest_rotation: Rotation,
}

impl PrescribedWheelset {
    /// Pose, linear and angular velocity at the vehicle station `x_m` (start `x0_m`) and speed.
    pub fn state(
        &self,
        track: &Track,
        x0_m: f64,
        x_m: f64,
        speed_m_s: f64,
    ) -> (Pose, Vector, Vector) {
        let s = x_m + self.x_offset_m;
        let frame = track.frame(s);
        let spin = (x_m - x0_m) / self.radius_m;
        let origin = frame.to_world(Vector::new(0.0, self.y_m, self.z_rest_m));
        let rot = frame.rotation * Rotation::from_rotation_y(spin) * self.rest_rotation;
        let slope = track.vertical.slope(s);
        let tangent = frame.rotation * Vector::X;
        let axle = frame.rotation * Vector::Y;
        (
            Pose::from_parts(origin, rot),
            tangent * speed_m_s + Vector::Z * (speed_m_s * slope),
            axle * (speed_m_s / self.radius_m),
        )
    }
}
