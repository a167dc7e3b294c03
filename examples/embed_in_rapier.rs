//! A user's own rapier scene with the coach on the track, a crate dropped onto the carbody and a
//! sensor of the user's beside the track: rapier's own contact and the user's hooks still work
//! for every pair but wheel–rail.
//!
//! `cargo run --release --example embed_in_rapier`
//!
//! The rail plugin is built once (`RailSystem::builder`: track, gravity, contact model) and
//! needs two calls around rapier's step: `before_step` (checks the integration parameters,
//! re-applies the suspension and wheel–rail contact forces) and `after_step` (advances its
//! clock, stops with a message if the run goes unstable). The user's hooks go into the step
//! wrapped in `RailContactHooks::wrap`, which drops rapier's contact between wheels and rails
//! and hands every other pair to them.
//!
//! The printout shows the crate coming to rest on the roof (its bottom at the roof's height),
//! the wheel–rail forces carrying the coach plus the crate (the sum of the vertical wheel
//! forces against (coach + crate) × g), and how many pairs the user's own filter saw.

use std::sync::atomic::{AtomicUsize, Ordering};

use rapier3d_f64::prelude::*;
use rapier_rail::prelude::*;
use rapier_rail::sim::{insert_rail_colliders, integration_parameters};

/// The user's own hooks: count the contact pairs they are asked about (and let them collide).
#[derive(Default)]
struct CountingHooks {
    pairs: AtomicUsize,
}

impl PhysicsHooks for CountingHooks {
    fn filter_contact_pair(&self, _ctx: &PairFilterContext) -> Option<SolverFlags> {
        self.pairs.fetch_add(1, Ordering::Relaxed);
        Some(SolverFlags::COMPUTE_RIGID_IMPULSES)
    }
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    // the user's world
    let mut bodies = RigidBodySet::new();
    let mut colliders = ColliderSet::new();
    let mut impulse_joints = ImpulseJointSet::new();
    let mut multibody_joints = MultibodyJointSet::new();
    let mut soft_bodies = SoftBodySet::new();
    let mut islands = IslandManager::new();
    let mut broad_phase = BroadPhaseBvh::new();
    let mut narrow_phase = NarrowPhase::new();
    let mut ccd = CCDSolver::new();
    let mut pipeline = PhysicsPipeline::new();
    let params = integration_parameters(2.5e-4);

    // the rail plugin: the coach at 20 km/h on rigid straight track
    let coach =
        VehicleModel::from_urdf_file(concat!(env!("CARGO_MANIFEST_DIR"), "/urdf/coach.urdf"))?;
    let speed = 20.0 / 3.6;
    let mut rail = RailSystem::builder(Level)
        .contact(ContactModel::default().with_patches(PatchModel::Zones))
        .build();
    let h = rail.insert_vehicle(
        &coach,
        VehiclePlacement::at_m(0.0).speed_m_s(speed),
        &mut bodies,
        &mut colliders,
    )?;
    // rail colliders too (rapier's contact with the wheels is dropped by the hooks)
    insert_rail_colliders(rail.track(), &mut colliders, -20.0, 60.0, 10.0);
    let carbody = rail
        .vehicle(h)
        .and_then(|v| v.body("carbody"))
        .ok_or("no carbody")?;
    // the roof: the carbody shell is a 2.9 m high box 0.6 m above the centre of gravity
    let roof = bodies[carbody].translation().z + 0.6 + 1.45;

    // the user's own body: a 500 kg crate dropped from 1 m above the roof, moving with the
    // coach; its collider asks for the contact-pair filter, so the user's hooks see it
    let crate_mass = 500.0;
    let cube = bodies.insert(
        RigidBodyBuilder::dynamic()
            .translation(Vector::new(0.0, 0.0, roof + 1.0 + 0.5))
            .linvel(Vector::new(speed, 0.0, 0.0)),
    );
    colliders.insert_with_parent(
        ColliderBuilder::cuboid(0.5, 0.5, 0.5)
            .mass(crate_mass)
            .friction(0.6)
            .active_hooks(ActiveHooks::FILTER_CONTACT_PAIRS),
        cube,
        &mut bodies,
    );

    let hooks = RailContactHooks::wrap(CountingHooks::default());
    let g = -rail.gravity().z;
    for step in 1..=16_000 {
        rail.before_step(&mut bodies, &params)?;
        pipeline.step(
            rail.gravity(),
            &params,
            &mut islands,
            &mut broad_phase,
            &mut narrow_phase,
            &mut bodies,
            &mut colliders,
            &mut impulse_joints,
            &mut multibody_joints,
            &mut soft_bodies,
            &mut ccd,
            &hooks, // drops rapier's wheel–rail contact; every other pair goes to the user's
            &(),
        );
        rail.after_step(&bodies, params.dt)?;
        if step % 2_000 == 0 {
            let roof_now = bodies[carbody].translation().z + 0.6 + 1.45;
            let bottom = bodies[cube].translation().z - 0.5;
            let wheels: f64 = rail.wheel_loads_n(h)?.iter().flatten().sum();
            println!(
                "t = {:.1} s: crate bottom {:+.4} m above the roof; vertical wheel forces {:.0} N, (coach + crate) g = {:.0} N; pairs seen by the user's filter {}",
                rail.time_s(),
                bottom - roof_now,
                wheels,
                (coach.total_mass_kg() + crate_mass) * g,
                hooks.user().pairs.load(Ordering::Relaxed)
            );
        }
    }
    Ok(())
}
