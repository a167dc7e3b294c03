//! One evaluation of a wheelset's contact: its pose in the local track frame, each wheel's
//! contact points on the stock rail and a switch blade, the normal approaches implicit in a
//! flexible rail's motion, and the patches' forces.

use rapier3d_f64::dynamics::{RigidBody, RigidBodySet};
use rapier3d_f64::math::Vector;
use smallvec::SmallVec;

use super::ContactWheelset;
use crate::contact::geometry::ContactTracker;
use crate::contact::geometry::{ContactPoint, PlacedRail, RailKind, Side, Wheel, WheelsetPose};
use crate::contact::normal::{implicit_approaches, ConformalLaws, HertzContact};
use crate::contact::tangential::transient::CreepMemory;
use crate::contact::{ContactModel, RailMotion, StepMotion, WheelsetMotion};
use crate::track::flexible::{FlexibleTrack, RailDeflection};
use crate::track::Track;

/// The contact points of one wheel, with their rail and half-space law (None: Hertz).
type Found = SmallVec<[(ContactPoint, RailKind, Option<HertzContact>); 4]>;

/// The implicit approaches of a wheel's points and the Hertz law each was solved with.
type Approaches = (SmallVec<[f64; 4]>, SmallVec<[HertzContact; 4]>);

impl ContactWheelset {
    /// Pose and motion of the wheelset in the local track frame at its station, and its motion
    /// over the step just taken (see [`ContactWheelset::set_step_mean_velocity`]).
    fn local_state(
        &mut self,
        track: &Track,
        rb: &RigidBody,
    ) -> (WheelsetPose, WheelsetMotion, StepMotion) {
        let pose = rb.position();
        let centre = pose.translation;
        self.station_m = track.alignment.project(centre, self.station_m);
        self.frame = track.frame(self.station_m);
        let inv = self.frame.rotation.inverse();
        let local = WheelsetPose {
            centre_m: self.frame.to_local(centre),
            axle: inv * (pose.rotation * Vector::Y),
        };
        let motion = WheelsetMotion {
            velocity_m_s: inv * rb.linvel(),
            angular_velocity_rad_s: inv * rb.angvel(),
        };
        let (lin, ang) = self
            .step_mean_velocity
            .take()
            .unwrap_or((rb.linvel(), rb.angvel()));
        let step = StepMotion {
            mean_world: WheelsetMotion {
                velocity_m_s: lin,
                angular_velocity_rad_s: ang,
            },
            local_to_world: self.frame.rotation,
        };
        (local, motion, step)
    }

    /// Evaluates the contact from the body's current state (on the rails of `flexible` when
    /// given, deflected), `dt_s` \[s\] after the last evaluation (the patches' transient creep
    /// relaxes over it), stores the patches and returns the total force and torque (about the
    /// centre of mass) on the wheelset in the world.
    pub fn evaluate(
        &mut self,
        track: &Track,
        origins: &[f64; 2],
        model: &ContactModel,
        bodies: &RigidBodySet,
        flexible: Option<&FlexibleTrack>,
        dt_s: f64,
    ) -> Option<(Vector, Vector)> {
        let rb = bodies.get(self.body)?;
        let (pose, motion, mean) = self.local_state(track, rb);
        self.axle_local = pose.axle;
        let mut force = Vector::ZERO;
        let mut torque = Vector::ZERO;
        for (k, side) in Side::BOTH.into_iter().enumerate() {
            let d = self.rail_geometry(k, track, flexible);
            self.update_flange_state(k, track, origins[k], &d, &pose);
            let mut found = Found::new();
            self.find_points(k, side, track, origins[k], &d, &pose, model, &mut found);
            let speed = motion.velocity_m_s.x;
            let approaches = flexible.map(|f| self.approaches(k, f, &found, model));
            let velocity = d.convective_velocity_m_s(speed);
            self.patches[k].clear();
            self.switch_patches[k].clear();
            let mut memory: [SmallVec<[CreepMemory; 4]>; 2] = Default::default();
            for (i, (p, on, law)) in found.iter().enumerate() {
                let rail_motion = RailMotion {
                    velocity_m_s: velocity,
                    approach_m: approaches.as_ref().map(|a| a.0[i]),
                    hertz: approaches.as_ref().map(|a| a.1[i]).or(*law),
                };
                let r = *on as usize;
                let before = same_patch(&self.creep_memory[k][r], p.s_wheel_m);
                let (patch, now) = model.patch_relaxed(
                    p,
                    pose.centre_m,
                    &motion,
                    &mean,
                    speed,
                    &rail_motion,
                    before,
                    dt_s,
                );
                memory[r].push(now);
                force += patch.force_n;
                torque += (patch.point.rail_point_m - pose.centre_m).cross(patch.force_n)
                    + patch.moment_nm;
                match on {
                    RailKind::Stock => self.patches[k].push(patch),
                    RailKind::Blade => self.switch_patches[k].push(patch),
                }
            }
            self.creep_memory[k] = memory;
        }
        let (f, t) = (self.frame.rotation * force, self.frame.rotation * torque);
        let centre = rb.position().translation;
        let com = rb.position().transform_point(self.com_local_m);
        Some((f, t + (centre - com).cross(f)))
    }

    /// Rail `k` under the axle: its deflection (kept for the outputs) plus the track's
    /// irregularity there.
    fn rail_geometry(
        &mut self,
        k: usize,
        track: &Track,
        flexible: Option<&FlexibleTrack>,
    ) -> RailDeflection {
        let d = flexible.map_or_else(RailDeflection::default, |f| {
            f.contact_deflection(k, self.station_m)
        });
        self.rail_deflection[k] = d;
        let mut d = d;
        if let Some(irr) = &track.irregularity {
            let r = irr.rail(k, self.station_m);
            d.vertical_m += r.vertical_m;
            d.lateral_m += r.lateral_m;
            d.vertical_slope += r.vertical_slope;
            d.lateral_slope += r.lateral_slope;
        }
        d
    }

    /// The contact points of wheel `k` on its stock rail (moved outwards on a turnout's switch
    /// panel, or absent there) and on the switch blade, each with its half-space law, into
    /// `found` (filled in place: the points are large, and this is the step loop).
    #[allow(clippy::too_many_arguments)]
    fn find_points(
        &mut self,
        k: usize,
        side: Side,
        track: &Track,
        origin_m: f64,
        d: &RailDeflection,
        pose: &WheelsetPose,
        model: &ContactModel,
        found: &mut Found,
    ) {
        let wheel = Wheel {
            profile: &self.wheel,
            side,
            datum_m: self.datum_m,
            radius_m: self.radius_m,
        };
        let origin = origin_m + side.sign() * d.lateral_m;
        let panel = track
            .turnout
            .as_ref()
            .filter(|t| t.transfer_rail == k)
            .and_then(|t| t.at(self.station_m));
        let stock = match panel {
            Some(p) => p.stock_offset_m.map(|o| origin + o),
            None => Some(origin),
        };
        if let Some(o) = stock {
            let rail = PlacedRail {
                profile: &track.rails[k],
                side,
                origin_m: o,
                height_m: d.vertical_m,
                blend: None,
            };
            let (tracker, laws) = (&mut self.trackers[k], &mut self.conformal_laws);
            let on = RailOf {
                k,
                kind: RailKind::Stock,
            };
            points_on(tracker, laws, model, on, &wheel, &rail, pose, found);
        }
        if let Some(p) = panel {
            let (a, b, t, lowering) = p.blade;
            let blade = PlacedRail {
                profile: a,
                side,
                origin_m: origin,
                height_m: d.vertical_m - lowering,
                blend: Some((b, t)),
            };
            let (tracker, laws) = (&mut self.switch_trackers[k], &mut self.conformal_laws);
            let on = RailOf {
                k,
                kind: RailKind::Blade,
            };
            points_on(tracker, laws, model, on, &wheel, &blade, pose, found);
        }
    }

    /// On a flexible rail: the normal approaches of wheel `k`'s points implicit in the rail's
    /// motion (the rail at the end of its step to now, the instant of the wheel's position, and
    /// how it gives way under the contact forces: see [`crate::track::flexible`]), and the Hertz
    /// law of each point evaluated once at a reference approach.
    fn approaches(
        &self,
        k: usize,
        f: &FlexibleTrack,
        found: &Found,
        model: &ContactModel,
    ) -> Approaches {
        let x = self.station_m;
        let (cv, cl) = f.contact_compliance(k, x, x);
        let free = f.contact_motion(k, x);
        // (a part of a shared zone deepens by its gain of the rail's motion)
        let delta: SmallVec<[f64; 4]> = found
            .iter()
            .map(|(p, _, _)| -p.gap_m + p.approach_gain * free.dot(p.normal))
            .collect();
        let hertz: SmallVec<[HertzContact; 4]> = found
            .iter()
            .map(|(p, _, law)| law.unwrap_or_else(|| model.hertz_geometry(p).at_approach(1e-4)))
            .collect();
        let stiffness: SmallVec<[f64; 4]> = hertz
            .iter()
            .zip(found)
            .map(|(h, (p, _, _))| {
                p.weight * h.normal_force_n / (h.approach_m * h.approach_m.sqrt())
            })
            .collect();
        let c = |i: usize, j: usize| {
            let (a, b) = (found[i].0.normal, found[j].0.normal);
            found[i].0.approach_gain * (a.z * b.z * cv + a.y * b.y * cl)
        };
        (implicit_approaches(&delta, &stiffness, &c), hertz)
    }
}

/// The memory of the last evaluation's patch at the same place on the wheel profile (the
/// nearest within [`SAME_PATCH_M`] of `s_wheel_m`), if any.
fn same_patch(memory: &[CreepMemory], s_wheel_m: f64) -> Option<&CreepMemory> {
    memory
        .iter()
        .map(|m| ((m.s_wheel_m - s_wheel_m).abs(), m))
        .filter(|(d, _)| *d < SAME_PATCH_M)
        .min_by(|a, b| a.0.total_cmp(&b.0))
        .map(|(_, m)| m)
}

/// How far a patch may move on the wheel profile between two evaluations and still be the
/// same patch \[m\] (a wheelset moves by well under 0.1 mm a step; a wheel's patches are
/// centimetres apart).
const SAME_PATCH_M: f64 = 3e-3;

/// Which rail of which side a search is on.
#[derive(Clone, Copy)]
struct RailOf {
    /// Side index (0 left, 1 right).
    k: usize,
    /// Stock rail or blade.
    kind: RailKind,
}

/// The tracked contact points of `wheel` on `rail`, each with its half-space law (conformal
/// points, when the model has the laws), into `found`.
#[allow(clippy::too_many_arguments)]
fn points_on(
    tracker: &mut ContactTracker,
    laws: &mut ConformalLaws,
    model: &ContactModel,
    on: RailOf,
    wheel: &Wheel,
    rail: &PlacedRail,
    pose: &WheelsetPose,
    found: &mut Found,
) {
    for p in tracker.contact_points(wheel, rail, pose, model.search()) {
        let law = model.conformal().and_then(|c| {
            let e = model.e_star_pa();
            laws.law(&c, e, on.k, on.kind, wheel, rail, pose, &p)
        });
        found.push((p, on.kind, law));
    }
}
