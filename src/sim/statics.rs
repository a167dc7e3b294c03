//! The static equilibrium under gravity and extra static loads, with every force element at
//! its operating point: the rapier force elements evaluated exactly (finite rotations,
//! piecewise-linear tables, bump stops that close, anti-roll bars) and Newton's method on
//! the residual forces of the free bodies, its tangent by central differences.
//!
//! The wheelsets stand on level rigid rails (held); every other body is free. Without extra
//! loads the preloaded rest geometry is the equilibrium (no iteration). Series dampers carry
//! no static load (their strokes relax) and friction elements are taken relaxed (a static
//! friction force is indeterminate: it depends on how the load was applied).

use nalgebra::{DMatrix, DVector};
use rapier3d_f64::dynamics::RigidBodySet;
use rapier3d_f64::math::{Pose, Rotation, Vector};

use super::{RailWorld, SimError, VehicleHandle, VehiclePlacement};
use crate::analytical::{Axis, Coordinate, LinearModel};
use crate::suspension::{AntiRollReading, SuspensionReading};
use crate::track::Level;
use crate::vehicle::VehicleModel;

/// A static force on a body's centre of mass, track frame (x along, y left, z up) \[N\].
#[derive(Clone, Debug, PartialEq)]
pub struct StaticLoad {
    /// Body (link) name.
    pub body: String,
    /// The force \[N\].
    pub force_n: Vector,
}

/// The vehicle at its static equilibrium.
#[derive(Clone, Debug)]
pub struct StaticEquilibrium {
    /// Vertical load of each wheel `[left, right]` per wheelset \[N\].
    pub wheel_loads_n: Vec<[f64; 2]>,
    /// The force each wheelset puts on the rails in their plane, `[longitudinal, lateral]`
    /// (track frame: x along, y to the left) \[N\]: what a load with a lateral or
    /// longitudinal part puts on the wheelsets, which stand held on the rails (flange, friction
    /// or a brake carry it in reality; a static model cannot say which).
    pub rail_tangential_forces_n: Vec<[f64; 2]>,
    /// Each suspension element's reading, in the model's order.
    pub elements: Vec<SuspensionReading>,
    /// Each anti-roll bar's reading, in the model's order.
    pub anti_roll_bars: Vec<AntiRollReading>,
    /// Each body's pose (link frame in the track frame).
    pub poses: Vec<Pose>,
    /// Newton iterations made.
    pub iterations: usize,
    /// Largest residual force or moment at the end [N, N·m].
    pub residual_n: f64,
}

/// Generalised forces on every body (force, torque about the centre of mass; world axes).
type BodyForces = Vec<[Vector; 2]>;

/// Solves the static equilibrium of `vehicle` under gravity and `loads` (see the module doc).
pub fn static_equilibrium(
    vehicle: &VehicleModel,
    loads: &[StaticLoad],
) -> Result<StaticEquilibrium, SimError> {
    let mut extra = vec![Vector::ZERO; vehicle.bodies.len()];
    for l in loads {
        let b = vehicle
            .body_index(&l.body)
            .ok_or_else(|| SimError::InvalidInput {
                what: format!("static load on `{}`: no such body", l.body),
                value: f64::NAN,
            })?;
        if !l.force_n.is_finite() {
            return Err(SimError::InvalidInput {
                what: format!("static load on `{}` [N]", l.body),
                value: l.force_n.x + l.force_n.y + l.force_n.z,
            });
        }
        extra[b] += l.force_n;
    }
    let lin = LinearModel::new(vehicle, &Default::default())?;
    let mut world = RailWorld::new(Level, 1e-4)?;
    let h = world.add_vehicle(
        vehicle,
        VehiclePlacement::at_m(0.0).prescribed().without_colliders(),
    )?;
    let RailWorld { physics, rail } = &mut world;
    let bodies = &mut physics.bodies;
    let solver = Solver::new(rail, bodies, h, vehicle, &lin, extra)?;
    let n = lin.n_free();
    let mut q = DVector::zeros(n);
    let scale = vehicle.total_mass_kg() * crate::STANDARD_GRAVITY_M_S2;
    let mut r = solver.residual(bodies, &q);
    let mut iterations = 0;
    while r.amax() > 1e-9 * scale && iterations < 50 {
        iterations += 1;
        let k = solver.tangent(bodies, &q);
        let Some(dq) = k.lu().solve(&r) else { break };
        // damped: halve the step while the residual grows (kinks of stops and tables)
        let mut step = 1.0;
        loop {
            let trial = &q + &dq * step;
            let rt = solver.residual(bodies, &trial);
            if rt.amax() < r.amax() || step < 1e-3 {
                q = trial;
                r = rt;
                break;
            }
            step *= 0.5;
        }
    }
    let residual_n = r.amax();
    if residual_n > 1e-6 * scale {
        return Err(SimError::NoStaticEquilibrium {
            vehicle: vehicle.name.clone(),
            residual_n,
            iterations,
        });
    }
    solver.place(bodies, &q);
    Ok(solver.report(bodies, iterations, residual_n))
}

/// The free bodies' rest state and the vehicle's elements, for the residual.
struct Solver<'a> {
    world_veh: &'a super::VehicleInstance,
    vehicle: &'a VehicleModel,
    free: Vec<(usize, Axis)>,
    rest: Vec<Pose>,
    extra: Vec<Vector>,
}

impl<'a> Solver<'a> {
    fn new(
        rail: &'a super::RailSystem,
        bodies: &RigidBodySet,
        h: VehicleHandle,
        vehicle: &'a VehicleModel,
        lin: &LinearModel,
        extra: Vec<Vector>,
    ) -> Result<Self, SimError> {
        let veh = rail.vehicle(h).ok_or(SimError::NoSuchVehicle(h))?;
        let rest = veh
            .bodies()
            .iter()
            .map(|&b| bodies.get(b).map_or(Pose::IDENTITY, |rb| *rb.position()))
            .collect();
        let free = lin
            .free
            .iter()
            .filter_map(|c| match *c {
                Coordinate::Body { body, axis } => Some((body, axis)),
                Coordinate::Rail { .. } => None,
            })
            .collect();
        Ok(Self {
            world_veh: veh,
            vehicle,
            free,
            rest,
            extra,
        })
    }

    /// Moves the free bodies to the rest geometry plus `q` (centre-of-mass displacements and
    /// rotation vectors about the centres of mass).
    fn place(&self, bodies: &mut RigidBodySet, q: &DVector<f64>) {
        let nb = self.vehicle.bodies.len();
        let mut shift = vec![[Vector::ZERO; 2]; nb];
        for (k, &(b, axis)) in self.free.iter().enumerate() {
            let o = axis.offset();
            shift[b][o / 3][o % 3] += q[k];
        }
        for (b, [dx, theta]) in shift.iter().enumerate() {
            let Some(rb) = bodies.get_mut(self.world_veh.bodies()[b]) else {
                continue;
            };
            if !rb.is_dynamic() {
                continue;
            }
            let rest = self.rest[b];
            let com_local = self.vehicle.bodies[b].com_local_m;
            let com = rest.transform_point(com_local) + *dx;
            let rot = Rotation::from_scaled_axis(*theta) * rest.rotation;
            rb.set_position(Pose::from_parts(com - rot * com_local, rot), false);
        }
    }

    /// Forces and torques (about each centre of mass) of gravity, the extra loads and every
    /// force element except friction, at the bodies' current poses.
    fn body_forces(&self, bodies: &RigidBodySet) -> BodyForces {
        let g = crate::STANDARD_GRAVITY_M_S2;
        let com: Vec<Vector> = self
            .world_veh
            .bodies()
            .iter()
            .zip(&self.vehicle.bodies)
            .map(|(&h, b)| {
                bodies.get(h).map_or(Vector::ZERO, |rb| {
                    rb.position().transform_point(b.com_local_m)
                })
            })
            .collect();
        let mut out: BodyForces = self
            .vehicle
            .bodies
            .iter()
            .zip(&self.extra)
            .map(|(b, e)| [Vector::new(0.0, 0.0, -b.mass_kg * g) + *e, Vector::ZERO])
            .collect();
        let mut push = |parent: usize, child: usize, f: Vector, p: Vector| {
            out[parent][0] += f;
            out[parent][1] += (p - com[parent]).cross(f);
            out[child][0] -= f;
            out[child][1] -= (p - com[child]).cross(f);
        };
        for e in self.world_veh.suspension() {
            let s = &self.vehicle.suspensions[e.model_index];
            let (Some(r), Some(pb)) = (e.evaluate(bodies), bodies.get(e.parent)) else {
                continue;
            };
            let axes = pb.rotation() * e.axes_parent;
            let f = axes * (r.force_on_parent_n - r.friction_force_n);
            push(s.parent, s.child, f, r.point_world_m);
        }
        for bar in self.world_veh.anti_roll_bars() {
            let m = &self.vehicle.anti_roll_bars[bar.model_index];
            let [l, r] = &bar.links;
            let (Some(rl), Some(rr), Some(pb)) =
                (l.evaluate(bodies), r.evaluate(bodies), bodies.get(l.parent))
            else {
                continue;
            };
            let reading = bar.reading(rl.deflection_m.z, rr.deflection_m.z);
            let f = pb.rotation() * l.axes_parent * Vector::Z * reading.link_force_n;
            push(m.parent, m.child, f, rl.point_world_m);
            push(m.parent, m.child, -f, rr.point_world_m);
        }
        out
    }

    /// The residual (generalised forces on the free coordinates) at `q`.
    fn residual(&self, bodies: &mut RigidBodySet, q: &DVector<f64>) -> DVector<f64> {
        self.place(bodies, q);
        let f = self.body_forces(bodies);
        DVector::from_iterator(
            self.free.len(),
            self.free.iter().map(|&(b, axis)| {
                let o = axis.offset();
                f[b][o / 3][o % 3]
            }),
        )
    }

    /// The tangent stiffness −∂R/∂q by central differences.
    fn tangent(&self, bodies: &mut RigidBodySet, q: &DVector<f64>) -> DMatrix<f64> {
        let n = q.len();
        let mut k = DMatrix::zeros(n, n);
        for j in 0..n {
            let eps = if self.free[j].1.offset() < 3 {
                1e-6
            } else {
                1e-7
            };
            let mut qp = q.clone();
            qp[j] += eps;
            let rp = self.residual(bodies, &qp);
            qp[j] -= 2.0 * eps;
            let rm = self.residual(bodies, &qp);
            k.set_column(j, &(-(rp - rm) / (2.0 * eps)));
        }
        k
    }

    /// The report at the bodies' current (equilibrium) poses.
    fn report(
        &self,
        bodies: &RigidBodySet,
        iterations: usize,
        residual_n: f64,
    ) -> StaticEquilibrium {
        let f = self.body_forces(bodies);
        let wheel_loads_n = self
            .vehicle
            .wheelsets
            .iter()
            .map(|ws| {
                // the rails carry what the wheelset's elements, weight and load put on it:
                // R_l + R_r = −F_z, h (R_l − R_r) = −M_x
                let [force, moment] = f[ws.body];
                let (total, diff) = (-force.z, -moment.x / ws.half_tread_datum_distance_m());
                [0.5 * (total + diff), 0.5 * (total - diff)]
            })
            .collect();
        let rail_tangential_forces_n = self
            .vehicle
            .wheelsets
            .iter()
            .map(|ws| {
                // the wheelset's own forces (its elements, weight and load): the rails hold
                // it against them, so this is what it puts on the rails
                let force = f[ws.body][0];
                [force.x, force.y]
            })
            .collect();
        StaticEquilibrium {
            wheel_loads_n,
            rail_tangential_forces_n,
            elements: self
                .world_veh
                .suspension()
                .iter()
                .filter_map(|e| e.evaluate(bodies))
                .collect(),
            anti_roll_bars: self
                .world_veh
                .anti_roll_bars()
                .iter()
                .filter_map(|b| b.evaluate(bodies))
                .collect(),
            poses: self
                .world_veh
                .bodies()
                .iter()
                .map(|&h| bodies.get(h).map_or(Pose::IDENTITY, |rb| *rb.position()))
                .collect(),
            iterations,
            residual_n,
        }
    }
}
