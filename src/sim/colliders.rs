//! Colliders: the vehicle's from its URDF shapes (in their own group, tagged), and fixed rail
//! colliders along the track for the hooks' filter and anything else that may hit the rails.

use rapier3d_f64::geometry::{
    ColliderBuilder, ColliderHandle, ColliderSet, Group, InteractionGroups, InteractionTestMode,
    SharedShape,
};
use rapier3d_f64::math::{Pose, Rotation, Vector};
use rapier3d_f64::pipeline::ActiveHooks;

use super::ColliderTag;
use crate::track::Track;
use crate::vehicle::{CollisionShape, ShapeGeometry};

/// Collision group of every vehicle collider. Vehicle colliders do not collide with each other
/// (the suspension joins them) but do with anything else.
pub const VEHICLE_GROUP: Group = Group::GROUP_32;

/// Collision groups given to vehicle colliders.
pub fn vehicle_collision_groups() -> InteractionGroups {
    InteractionGroups::new(
        VEHICLE_GROUP,
        Group::ALL.difference(VEHICLE_GROUP),
        InteractionTestMode::And,
    )
}

/// A URDF collision shape as a rapier shape and its pose in the link frame.
pub(super) fn collider_part(shape: &CollisionShape) -> (Pose, SharedShape) {
    match shape.geometry {
        ShapeGeometry::Cuboid { half_extents_m: e } => {
            (shape.pose, SharedShape::cuboid(e.x, e.y, e.z))
        }
        // rapier's cylinder axis is y, URDF's is z: turn y onto z
        ShapeGeometry::Cylinder { radius_m, length_m } => (
            shape.pose
                * Pose::from_rotation(Rotation::from_rotation_x(std::f64::consts::FRAC_PI_2)),
            SharedShape::cylinder(0.5 * length_m, radius_m),
        ),
        ShapeGeometry::Capsule { radius_m, length_m } => {
            (shape.pose, SharedShape::capsule_z(0.5 * length_m, radius_m))
        }
        ShapeGeometry::Ball { radius_m } => (shape.pose, SharedShape::ball(radius_m)),
    }
}

/// Inserts fixed rail colliders (boxes of `piece_m` length following the alignment: head width
/// 72 mm, height 172 mm, top at the rail top) from station `from_m` to `to_m`, tagged
/// [`ColliderTag::Rail`]. Returns their handles.
pub fn insert_rail_colliders(
    track: &Track,
    colliders: &mut ColliderSet,
    from_m: f64,
    to_m: f64,
    piece_m: f64,
) -> Vec<ColliderHandle> {
    let mut out = Vec::new();
    let n = ((to_m - from_m) / piece_m).ceil().max(1.0) as usize;
    let len = (to_m - from_m) / n as f64;
    for i in 0..n {
        let s = from_m + (i as f64 + 0.5) * len;
        let frame = track.frame(s);
        for side in [1.0, -1.0] {
            let centre = Vector::new(0.0, side * (0.5 * track.gauge_m + 0.036), -0.086);
            let pose = Pose::from_parts(frame.to_world(centre), frame.rotation);
            let c = ColliderBuilder::cuboid(0.5 * len, 0.036, 0.086)
                .position(pose)
                .collision_groups(InteractionGroups::all())
                .active_hooks(ActiveHooks::FILTER_CONTACT_PAIRS)
                .user_data(ColliderTag::Rail.user_data(0))
                .build();
            out.push(colliders.insert(c));
        }
    }
    out
}
