//! Inserting a vehicle: its static contact (how far it sinks, its wheel loads and rolling
//! radii), its rapier bodies and colliders, its wheelsets, and its suspension bound to the bodies.

use std::collections::HashMap;
use std::sync::Arc;

use rapier3d_f64::dynamics::{RigidBodyBuilder, RigidBodyHandle, RigidBodySet};
use rapier3d_f64::geometry::{ColliderBuilder, ColliderSet, SharedShape};
use rapier3d_f64::math::{Pose, Vector};
use rapier3d_f64::parry::mass_properties::MassProperties;
use rapier3d_f64::pipeline::ActiveHooks;

use super::colliders::{collider_part, vehicle_collision_groups};
use super::wheelset::ContactWheelsetSpec;
use super::{
    ColliderTag, Colliders, ContactWheelset, Guidance, PrescribedWheelset, RailSystem, SimError,
    Start, VehicleHandle, VehicleInstance, VehiclePlacement,
};
use crate::analytical::{LinearModel, LinearModelOptions};
use crate::contact::quasi_static::WheelsetOnRails;
use crate::profile::WheelProfile;
use crate::suspension::{AntiRollElement, SuspensionElement};
use crate::track::TrackFrame;
use crate::vehicle::{BodyModel, BodyRole, VehicleModel};

/// A vehicle's static contact on the rails.
#[derive(Default)]
struct StaticContact {
    /// How far each wheelset's axle sits below its nominal rolling radius \[m\].
    sink_m: Vec<f64>,
    /// Static load of each wheel of each wheelset \[N\].
    wheel_loads_n: Vec<f64>,
    /// Mean rolling radius of each wheelset's patches, by model body \[m\].
    rolling_radius_m: HashMap<usize, f64>,
}

/// Checks that a placement's values are finite.
fn check_placement(placement: &VehiclePlacement) -> Result<(), SimError> {
    for (what, value) in [
        ("start position [m]", placement.x_m),
        ("speed [m/s]", placement.speed_m_s),
        ("instability limit [m]", placement.instability_limit_m),
        ("instability speed [m/s]", placement.instability_speed_m_s),
    ] {
        if !value.is_finite() {
            return Err(SimError::InvalidInput {
                what: what.into(),
                value,
            });
        }
    }
    Ok(())
}

impl RailSystem {
    /// A wheel profile by name, loaded once and shared.
    fn wheel_profile(
        &mut self,
        model: &VehicleModel,
        body: usize,
        name: &str,
    ) -> Result<Arc<WheelProfile>, SimError> {
        if let Some(p) = self.wheel_profiles.get(name) {
            return Ok(p.clone());
        }
        // read with the vehicle file (once, from the bytes its fingerprint holds)
        if let Some(p) = model.wheel_profiles.get(name) {
            self.wheel_profiles.insert(name.to_string(), p.clone());
            return Ok(p.clone());
        }
        let p = Arc::new(
            WheelProfile::load(name).map_err(|source| SimError::WheelProfile {
                vehicle: model.name.clone(),
                wheelset: model.bodies[body].name.clone(),
                source: Box::new(source),
            })?,
        );
        self.wheel_profiles.insert(name.to_string(), p.clone());
        Ok(p)
    }

    /// The static contact of every wheelset: each loaded by its share of the vehicle's weight
    /// (from the linear model's static wheel loads when preloaded), solved on the rigid rails.
    fn static_contact(
        &mut self,
        model: &VehicleModel,
        placement: &VehiclePlacement,
    ) -> Result<StaticContact, SimError> {
        let mut out = StaticContact::default();
        if placement.guidance != Guidance::Contact {
            return Ok(out);
        }
        let g = self.gravity_m_s2();
        let options = LinearModelOptions {
            gravity_m_s2: g,
            geometric_stiffness: false,
            ..Default::default()
        };
        let loads = LinearModel::new(model, &options)?.static_wheel_loads_n;
        for (w, ws) in model.wheelsets.iter().enumerate() {
            let name = model.bodies[ws.body].name.clone();
            let failed = |source| SimError::StaticContact {
                vehicle: model.name.clone(),
                wheelset: name.clone(),
                source,
            };
            let profile = self.wheel_profile(model, ws.body, &ws.wheel_profile)?;
            let pair = WheelsetOnRails::asymmetric(
                [(*profile).clone(), (*profile).clone()],
                [ws.nominal_rolling_radius_m; 2],
                2.0 * (ws.half_tread_datum_distance_m() - 0.070),
                self.track.rails.clone(),
                self.track.gauge_m,
                self.contact.clone(),
            )
            .map_err(failed)?;
            let load = match placement.start {
                Start::Preloaded => 0.5 * (loads[w].0 + loads[w].1),
                Start::FreeLength => 0.5 * model.total_mass_kg() * g / model.wheelsets.len() as f64,
            };
            let c = pair
                .loaded_contact(0.0, 0.0, load.max(1.0), placement.speed_m_s)
                .map_err(failed)?;
            out.sink_m.push(c.z_m - ws.nominal_rolling_radius_m);
            out.wheel_loads_n.push(load);
            let radii: Vec<f64> = c
                .patches
                .iter()
                .flatten()
                .map(|p| p.point.rolling_radius_m)
                .collect();
            let r = if radii.is_empty() {
                ws.nominal_rolling_radius_m
            } else {
                radii.iter().sum::<f64>() / radii.len() as f64
            };
            out.rolling_radius_m.insert(ws.body, r);
        }
        Ok(out)
    }

    /// Inserts a vehicle: one rapier body per model body (all dynamic; wheelsets kinematic with
    /// [`Guidance::Prescribed`]), one collider per body (in
    /// [`VEHICLE_GROUP`](super::VEHICLE_GROUP), tagged with [`ColliderTag`]) and the suspension
    /// elements, preloaded for static equilibrium unless the placement says otherwise. On the
    /// contact the whole vehicle is lowered by the static approach of the wheels and the
    /// wheelsets spin at the speed over their rolling radius, so it starts in equilibrium. On
    /// flexible rails the window is rebuilt around every vehicle's axles and set to its static
    /// deflection under their static loads (the rails' motion so far is dropped), and the new
    /// vehicle is lowered by the mean deflection under its axles, each wheelset by its own.
    pub fn insert_vehicle(
        &mut self,
        model: &VehicleModel,
        placement: VehiclePlacement,
        bodies: &mut RigidBodySet,
        colliders: &mut ColliderSet,
    ) -> Result<VehicleHandle, SimError> {
        check_placement(&placement)?;
        let preloads = match placement.start {
            Start::Preloaded => LinearModel::static_preloads(model, self.gravity_m_s2())?,
            Start::FreeLength => vec![Vector::ZERO; model.suspensions.len()],
        };
        let statics = self.static_contact(model, &placement)?;
        let dz = if statics.sink_m.is_empty() {
            0.0
        } else {
            statics.sink_m.iter().sum::<f64>() / statics.sink_m.len() as f64
        };
        let x0 = placement.x_m + placement.speed_m_s * self.time_s;
        // flexible rails: deflected statically under every axle; the vehicle sits that much lower
        let new_axles: Vec<(f64, f64)> = model
            .wheelsets
            .iter()
            .zip(&statics.wheel_loads_n)
            .map(|(ws, &load)| (x0 + model.bodies[ws.body].pose.translation.x, load))
            .collect();
        // each wheelset sits on its own rails' deflection, the rest of the vehicle on their mean
        // (a wheelset placed on the mean would start up to 4 kN out of equilibrium; the primary
        // springs take the difference, tens of newtons)
        let under = self.settle_flexible(&new_axles)?;
        let mean = if under.is_empty() {
            0.0
        } else {
            under.iter().sum::<f64>() / under.len() as f64
        };
        let dz = dz + mean;
        let own_dz = |i: usize| {
            model
                .wheelsets
                .iter()
                .position(|w| w.body == i)
                .and_then(|j| under.get(j))
                .map_or(0.0, |u| u - mean)
        };
        let mut instance = VehicleInstance {
            model: model.clone(),
            bodies: Vec::with_capacity(model.bodies.len()),
            suspension: Vec::new(),
            anti_roll: Vec::new(),
            wheelsets: Vec::new(),
            contact_wheelsets: Vec::new(),
            station_m: x0,
            placement,
            readings: Vec::new(),
            anti_roll_readings: Vec::new(),
            predictor: Default::default(),
        };
        for (i, b) in model.bodies.iter().enumerate() {
            let frame = self.track.frame(x0 + b.pose.translation.x);
            let spin_radius = statics.rolling_radius_m.get(&i).copied();
            let h = insert_body(
                b,
                i,
                &frame,
                dz + own_dz(i),
                &placement,
                spin_radius,
                bodies,
            );
            if placement.colliders == Colliders::FromUrdf {
                insert_collider(b, i, h, bodies, colliders);
            }
            self.attach_wheelset(&mut instance, i, h, frame, &statics)?;
            instance.bodies.push(h);
        }
        instance.suspension = bind_suspension(model, &instance.bodies, &preloads);
        instance.anti_roll = bind_anti_roll(model, &instance.bodies);
        self.vehicles.push(instance);
        let h = VehicleHandle(self.vehicles.len() - 1);
        self.place_wheelsets(bodies, self.time_s, super::forces::Placing::Teleport);
        Ok(h)
    }

    /// Makes body `i` of the vehicle a wheelset of its guidance, if it is one.
    fn attach_wheelset(
        &mut self,
        instance: &mut VehicleInstance,
        i: usize,
        body: RigidBodyHandle,
        frame: TrackFrame,
        statics: &StaticContact,
    ) -> Result<(), SimError> {
        let model = &instance.model;
        let Some(ws) = model.wheelset_of_body(i) else {
            return Ok(());
        };
        let b = &model.bodies[i];
        if instance.placement.guidance == Guidance::Prescribed {
            instance.wheelsets.push(PrescribedWheelset {
                body,
                x_offset_m: b.pose.translation.x,
                y_m: b.pose.translation.y,
                z_rest_m: b.pose.translation.z,
                radius_m: ws.nominal_rolling_radius_m,
                rest_rotation: b.pose.rotation,
            });
            return Ok(());
        }
        let wheel = self.wheel_profile(model, i, &ws.wheel_profile)?;
        let static_wheel_load_n = model
            .wheelsets
            .iter()
            .position(|w| w.body == i)
            .map_or(0.0, |w| statics.wheel_loads_n[w]);
        instance
            .contact_wheelsets
            .push(ContactWheelset::new(ContactWheelsetSpec {
                body,
                model_body: i,
                wheel,
                radius_m: ws.nominal_rolling_radius_m,
                datum_m: ws.half_tread_datum_distance_m(),
                com_local_m: b.com_local_m,
                station_m: instance.station_m + b.pose.translation.x,
                frame,
                static_wheel_load_n,
            }));
        Ok(())
    }
}

/// Inserts model body `i` as a rapier body at its place over the track (lowered by `dz`
/// \[m\]), moving at the placement's speed and, for a wheelset on the contact, spinning at the
/// speed over `spin_radius_m`.
fn insert_body(
    b: &BodyModel,
    i: usize,
    frame: &TrackFrame,
    dz: f64,
    placement: &VehiclePlacement,
    spin_radius_m: Option<f64>,
    bodies: &mut RigidBodySet,
) -> RigidBodyHandle {
    let mprops =
        MassProperties::with_inertia_matrix(b.com_local_m, b.mass_kg, b.inertia_local_kg_m2);
    let local = Vector::new(0.0, b.pose.translation.y, b.pose.translation.z + dz);
    let pose = Pose::from_parts(frame.to_world(local), frame.rotation * b.pose.rotation);
    let tangent = frame.rotation * Vector::X;
    let v = placement.speed_m_s;
    let builder = if b.role == BodyRole::Wheelset && placement.guidance == Guidance::Prescribed {
        RigidBodyBuilder::kinematic_position_based()
    } else {
        RigidBodyBuilder::dynamic()
    };
    let angvel = spin_radius_m.map_or(Vector::ZERO, |r| frame.rotation * Vector::Y * (v / r));
    let rb = builder
        .pose(pose)
        .additional_mass_properties(mprops)
        .linvel(tangent * v)
        .angvel(angvel)
        .can_sleep(false)
        // the force pass applies the gyroscopic torque with the predicted angular velocity
        // (rapier's explicit term lags half a step: first order in the step)
        .gyroscopic_forces_enabled(false)
        .user_data(i as u128)
        .build();
    bodies.insert(rb)
}

/// One collider for model body `i` (a compound when the link has several shapes: fewer
/// broad-phase entries, half the cost of a step with one collider per shape).
fn insert_collider(
    b: &BodyModel,
    i: usize,
    body: RigidBodyHandle,
    bodies: &mut RigidBodySet,
    colliders: &mut ColliderSet,
) {
    if b.collisions.is_empty() {
        return;
    }
    let mut parts: Vec<(Pose, SharedShape)> = b.collisions.iter().map(collider_part).collect();
    let builder = if parts.len() == 1 {
        let (pose, shape) = parts.remove(0);
        ColliderBuilder::new(shape).position(pose)
    } else {
        ColliderBuilder::compound(parts)
    };
    let (tag, hooks) = if b.role == BodyRole::Wheelset {
        (ColliderTag::Wheelset, ActiveHooks::FILTER_CONTACT_PAIRS)
    } else {
        (ColliderTag::Vehicle, ActiveHooks::empty())
    };
    colliders.insert_with_parent(
        builder
            .density(0.0)
            .collision_groups(vehicle_collision_groups())
            .active_hooks(hooks)
            .user_data(tag.user_data(i as u64)),
        body,
        bodies,
    );
}

/// The model's suspension elements bound to the rapier bodies, with their preloads.
fn bind_suspension(
    model: &VehicleModel,
    handles: &[RigidBodyHandle],
    preloads: &[Vector],
) -> Vec<SuspensionElement> {
    model
        .suspensions
        .iter()
        .zip(preloads)
        .enumerate()
        .map(|(i, (s, f0))| {
            let pp = &model.bodies[s.parent];
            let pc = &model.bodies[s.child];
            let a = pp.pose.transform_point(s.attachment_parent_m);
            SuspensionElement {
                model_index: i,
                parent: handles[s.parent],
                child: handles[s.child],
                attachment_parent_m: s.attachment_parent_m,
                attachment_child_m: pc.pose.inverse_transform_point(a),
                axes_parent: s.axes_parent,
                parent_com_m: pp.com_local_m,
                child_com_m: pc.com_local_m,
                stiffness_n_per_m: s.stiffness_n_per_m,
                damping_n_s_per_m: s.damping_n_s_per_m,
                preload_n: *f0,
                bump_stops: s.bump_stops,
                stiffness_tables: s.stiffness_tables.clone(),
                damping_tables: s.damping_tables.clone(),
                series_dampers: s.series_dampers,
                series_states: Default::default(),
                friction: s
                    .friction
                    .map(|f| f.map(|f| f.resolve(|e, axis| preloads[e][axis]))),
                friction_slip_m: [0.0; 3],
            }
        })
        .collect()
}

/// The model's anti-roll bars bound to the rapier bodies.
fn bind_anti_roll(model: &VehicleModel, handles: &[RigidBodyHandle]) -> Vec<AntiRollElement> {
    model
        .anti_roll_bars
        .iter()
        .enumerate()
        .map(|(i, bar)| {
            let (pp, pc) = (&model.bodies[bar.parent], &model.bodies[bar.child]);
            AntiRollElement::bind(
                bar,
                i,
                (handles[bar.parent], handles[bar.child]),
                (pp.com_local_m, pc.com_local_m),
                |a| pc.pose.inverse_transform_point(pp.pose.transform_point(a)),
            )
        })
        .collect()
}
