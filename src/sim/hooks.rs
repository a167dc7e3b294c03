//! rapier's contact between wheels and rails is replaced by ours: collider tags and the
//! [`PhysicsHooks`] filter that drops exactly the wheel–rail pairs, combined with a user's own
//! hooks.

use rapier3d_f64::geometry::ColliderHandle;
use rapier3d_f64::pipeline::{ContactModificationContext, PairFilterContext, PhysicsHooks};
use rapier3d_f64::prelude::SolverFlags;

/// What a collider is, stored in the upper 64 bits of its `user_data`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[repr(u64)]
pub enum ColliderTag {
    /// Not ours.
    Other = 0,
    /// A wheelset's collider.
    Wheelset = 1,
    /// Another vehicle body's collider.
    Vehicle = 2,
    /// A rail.
    Rail = 3,
}

impl ColliderTag {
    /// `user_data` value for this tag and an index (body index in the vehicle model).
    pub fn user_data(self, index: u64) -> u128 {
        ((self as u128) << 64) | index as u128
    }

    /// The tag of a `user_data` value.
    pub fn of(user_data: u128) -> ColliderTag {
        match (user_data >> 64) as u64 {
            1 => ColliderTag::Wheelset,
            2 => ColliderTag::Vehicle,
            3 => ColliderTag::Rail,
            _ => ColliderTag::Other,
        }
    }
}

/// Physics hooks that remove rapier's contact between wheelset and rail colliders, leaving every
/// other pair (a box on the carbody, a buffer stop) to rapier — and to the user's own hooks `H`,
/// which see every pair but the wheel–rail ones: [`RailContactHooks::wrap`] combines them.
/// Colliders that need the filter carry [`ActiveHooks::FILTER_CONTACT_PAIRS`]; ours do.
///
/// [`ActiveHooks::FILTER_CONTACT_PAIRS`]: rapier3d_f64::pipeline::ActiveHooks::FILTER_CONTACT_PAIRS
#[derive(Clone, Copy, Debug, Default)]
pub struct RailContactHooks<H = ()> {
    user: H,
}

impl RailContactHooks<()> {
    /// Our filter alone.
    pub fn new() -> Self {
        Self { user: () }
    }
}

impl<H: PhysicsHooks> RailContactHooks<H> {
    /// Our filter in front of the user's hooks: wheel–rail pairs are dropped, every other pair
    /// goes to `user.filter_contact_pair`; intersection filters and contact modification are
    /// the user's.
    pub fn wrap(user: H) -> Self {
        Self { user }
    }

    /// The user's hooks.
    pub fn user(&self) -> &H {
        &self.user
    }

    /// The user's hooks, taken back.
    pub fn into_user(self) -> H {
        self.user
    }
}

/// Whether a pair is a wheelset's collider and a rail: rapier's contact for it is ours.
fn is_wheel_rail_pair(ctx: &PairFilterContext) -> bool {
    let tag = |h: ColliderHandle| {
        ctx.colliders
            .get(h)
            .map_or(ColliderTag::Other, |c| ColliderTag::of(c.user_data))
    };
    matches!(
        (tag(ctx.collider1), tag(ctx.collider2)),
        (ColliderTag::Wheelset, ColliderTag::Rail) | (ColliderTag::Rail, ColliderTag::Wheelset)
    )
}

impl<H: PhysicsHooks> PhysicsHooks for RailContactHooks<H> {
    fn filter_contact_pair(&self, ctx: &PairFilterContext) -> Option<SolverFlags> {
        if is_wheel_rail_pair(ctx) {
            None
        } else {
            self.user.filter_contact_pair(ctx)
        }
    }

    fn filter_intersection_pair(&self, ctx: &PairFilterContext) -> bool {
        self.user.filter_intersection_pair(ctx)
    }

    fn modify_solver_contacts(&self, ctx: &mut ContactModificationContext) {
        self.user.modify_solver_contacts(ctx)
    }
}
