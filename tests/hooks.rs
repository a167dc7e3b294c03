//! rapier's own contact is replaced for wheel–rail pairs only: a box dropped on the carbody lands
//! on it, the wheels roll on our contact with rail colliders present.

mod common;

use common::coach;
use rapier3d_f64::prelude::*;
use rapier_rail::prelude::*;

#[test]
fn wheel_rail_pairs_are_dropped_and_other_pairs_collide() {
    let model = coach();
    let v = 100.0 / 3.6;
    let mut world = RailWorld::new(Level, 1e-4).unwrap();
    let h = world
        .add_vehicle(&model, VehiclePlacement::at_m(0.0).speed_m_s(v))
        .unwrap();
    let rails = world.add_rail_colliders(-50.0, 150.0);
    assert_eq!(rails.len(), 40);
    // a 200 kg box 1 m above the carbody roof (roof at 1.9 + 0.6 + 1.45 = 3.95 m)
    let b = world.physics.bodies.insert(
        RigidBodyBuilder::dynamic()
            .translation(Vector::new(0.0, 0.0, 5.45))
            .linvel(Vector::new(v, 0.0, 0.0))
            .can_sleep(false)
            .build(),
    );
    let p = &mut world.physics;
    p.colliders.insert_with_parent(
        ColliderBuilder::cuboid(0.5, 0.5, 0.5).density(200.0),
        b,
        &mut p.bodies,
    );
    let mut wheel_rail_contacts = 0;
    world
        .run_until(2.0, |w| {
            for pair in w.physics.narrow_phase.contact_pairs() {
                let (c1, c2) = (
                    &w.physics.colliders[pair.collider1],
                    &w.physics.colliders[pair.collider2],
                );
                let tags = [ColliderTag::of(c1.user_data), ColliderTag::of(c2.user_data)];
                if tags.contains(&ColliderTag::Wheelset)
                    && tags.contains(&ColliderTag::Rail)
                    && pair.has_any_active_contact()
                {
                    wheel_rail_contacts += 1;
                }
            }
        })
        .unwrap();
    let boxz = world.physics.bodies[b].translation().z;
    let roof = world.physics.bodies[world.rail.vehicle(h).unwrap().body("carbody").unwrap()]
        .translation()
        .z
        + 0.6
        + 1.45;
    println!("box centre {boxz:.4} m, carbody roof {roof:.4} m; wheel–rail rapier contacts seen: {wheel_rail_contacts}");
    // the box rests on the roof (rapier's contact, within its small allowed penetration)
    assert!(
        (boxz - (roof + 0.5)).abs() < 0.01,
        "box at {boxz}, roof at {roof}"
    );
    // no rapier contact between wheels and rails ever
    assert_eq!(wheel_rail_contacts, 0);
    // the wheels carry the coach and the box on our contact
    let loads: f64 = world
        .rail
        .vehicle(h)
        .unwrap()
        .contact_wheelsets()
        .iter()
        .map(|w| w.wheel_loads_n().iter().sum::<f64>())
        .sum();
    let weight = (model.total_mass_kg() + 200.0) * rapier_rail::STANDARD_GRAVITY_M_S2;
    assert!((loads / weight - 1.0).abs() < 0.01, "{loads} vs {weight}");
}

#[test]
fn without_the_hooks_rapier_would_make_wheel_rail_contacts() {
    // the same scene stepped with no hooks: rapier's own contacts appear between the wheel and
    // rail colliders (so the test above can fail)
    let model = coach();
    let mut world = RailWorld::new(Level, 1e-4).unwrap();
    world
        .add_vehicle(&model, VehiclePlacement::at_m(0.0))
        .unwrap();
    world.add_rail_colliders(-20.0, 20.0);
    let params = world.physics.integration_parameters;
    world
        .rail
        .before_step(&mut world.physics.bodies, &params)
        .unwrap();
    world.physics.step();
    let n = world
        .physics
        .narrow_phase
        .contact_pairs()
        .filter(|pair| {
            let t = [
                ColliderTag::of(world.physics.colliders[pair.collider1].user_data),
                ColliderTag::of(world.physics.colliders[pair.collider2].user_data),
            ];
            t.contains(&ColliderTag::Wheelset)
                && t.contains(&ColliderTag::Rail)
                && pair.has_any_active_contact()
        })
        .count();
    assert!(n > 0);
}

/// A user's hooks: a contact-modification hook that makes every contact of its own crate
/// frictionless, and an intersection filter that counts the sensor's pairs.
#[derive(Default)]
struct UserHooks {
    modified: std::sync::atomic::AtomicUsize,
    sensed: std::sync::atomic::AtomicUsize,
    filtered_wheel_rail: std::sync::atomic::AtomicUsize,
}

impl PhysicsHooks for UserHooks {
    fn filter_contact_pair(&self, ctx: &PairFilterContext) -> Option<SolverFlags> {
        let tag = |h: ColliderHandle| ColliderTag::of(ctx.colliders[h].user_data);
        let tags = [tag(ctx.collider1), tag(ctx.collider2)];
        if tags.contains(&ColliderTag::Wheelset) && tags.contains(&ColliderTag::Rail) {
            // ours drops these before the user's filter is asked
            self.filtered_wheel_rail
                .fetch_add(1, std::sync::atomic::Ordering::Relaxed);
        }
        Some(SolverFlags::COMPUTE_RIGID_IMPULSES)
    }

    fn filter_intersection_pair(&self, _ctx: &PairFilterContext) -> bool {
        self.sensed
            .fetch_add(1, std::sync::atomic::Ordering::Relaxed);
        true
    }

    fn modify_solver_contacts(&self, ctx: &mut ContactModificationContext) {
        if let Some(m) = ctx.rigid_mut() {
            *m.friction = 0.0;
        }
        self.modified
            .fetch_add(1, std::sync::atomic::Ordering::Relaxed);
    }
}

#[test]
fn user_hooks_wrapped_with_ours_still_fire_and_wheel_rail_pairs_are_still_dropped() {
    // the user's own loop: the coach on rail colliders, a crate on the roof whose collider asks
    // for contact modification, and a sensor beside the track asking for intersection filtering
    let model = coach();
    let v = 20.0 / 3.6;
    let mut rail = RailSystem::builder(Level).build();
    let (mut bodies, mut colliders) = (RigidBodySet::new(), ColliderSet::new());
    let h = rail
        .insert_vehicle(
            &model,
            VehiclePlacement::at_m(0.0).speed_m_s(v),
            &mut bodies,
            &mut colliders,
        )
        .unwrap();
    rapier_rail::sim::insert_rail_colliders(rail.track(), &mut colliders, -20.0, 40.0, 10.0);
    let cube = bodies.insert(
        RigidBodyBuilder::dynamic()
            .translation(Vector::new(0.0, 0.0, 4.45))
            .linvel(Vector::new(v, 0.0, 0.0))
            .can_sleep(false),
    );
    colliders.insert_with_parent(
        ColliderBuilder::cuboid(0.5, 0.5, 0.5)
            .density(200.0)
            .active_hooks(ActiveHooks::MODIFY_SOLVER_CONTACTS | ActiveHooks::FILTER_CONTACT_PAIRS),
        cube,
        &mut bodies,
    );
    // a sensor the carbody passes through (the carbody's collider spans ±12 m)
    colliders.insert(
        ColliderBuilder::cuboid(0.5, 0.5, 0.5)
            .translation(Vector::new(5.0, 0.0, 2.5))
            .sensor(true)
            .active_hooks(ActiveHooks::FILTER_INTERSECTION_PAIR),
    );
    let hooks = RailContactHooks::wrap(UserHooks::default());
    let params = rapier_rail::sim::integration_parameters(2.5e-4);
    let (mut islands, mut bp, mut np) = (
        IslandManager::new(),
        BroadPhaseBvh::new(),
        NarrowPhase::new(),
    );
    let (mut ij, mut mj, mut sb, mut ccd) = (
        ImpulseJointSet::new(),
        MultibodyJointSet::new(),
        SoftBodySet::new(),
        CCDSolver::new(),
    );
    let mut pipeline = PhysicsPipeline::new();
    let mut wheel_rail_contacts = 0;
    for _ in 0..4000 {
        rail.before_step(&mut bodies, &params).unwrap();
        pipeline.step(
            rail.gravity(),
            &params,
            &mut islands,
            &mut bp,
            &mut np,
            &mut bodies,
            &mut colliders,
            &mut ij,
            &mut mj,
            &mut sb,
            &mut ccd,
            &hooks,
            &(),
        );
        rail.after_step(&bodies, params.dt).unwrap();
        for pair in np.contact_pairs() {
            let tags = [
                ColliderTag::of(colliders[pair.collider1].user_data),
                ColliderTag::of(colliders[pair.collider2].user_data),
            ];
            if tags.contains(&ColliderTag::Wheelset)
                && tags.contains(&ColliderTag::Rail)
                && pair.has_any_active_contact()
            {
                wheel_rail_contacts += 1;
            }
        }
    }
    let user = hooks.user();
    let load = |a: &std::sync::atomic::AtomicUsize| a.load(std::sync::atomic::Ordering::Relaxed);
    println!(
        "user hooks: {} contact modifications, {} sensor pairs filtered, {} wheel–rail pairs reached the user",
        load(&user.modified),
        load(&user.sensed),
        load(&user.filtered_wheel_rail)
    );
    // the crate lands on the roof: the user's contact-modification hook fires
    assert!(load(&user.modified) > 0);
    // the carbody passes the sensor: the user's intersection filter fires
    assert!(load(&user.sensed) > 0);
    // wheel–rail pairs are dropped by ours before the user's filter, and rapier makes no
    // contact for them
    assert_eq!(load(&user.filtered_wheel_rail), 0);
    assert_eq!(wheel_rail_contacts, 0);
    // and the wheels carry the coach and the crate on our contact
    let loads: f64 = rail.wheel_loads_n(h).unwrap().iter().flatten().sum();
    let weight = (model.total_mass_kg() + 200.0) * rapier_rail::STANDARD_GRAVITY_M_S2;
    assert!((loads / weight - 1.0).abs() < 0.02, "{loads} vs {weight}");
}

#[test]
fn before_step_refuses_substeps() {
    let mut world = RailWorld::new(Level, 1e-4).unwrap();
    world
        .add_vehicle(&coach(), VehiclePlacement::at_m(0.0))
        .unwrap();
    let mut params = world.physics.integration_parameters;
    params.num_solver_iterations = 4;
    let e = world
        .rail
        .before_step(&mut world.physics.bodies, &params)
        .unwrap_err();
    assert!(matches!(e, SimError::SolverIterations { found: 4 }), "{e}");
    assert!(e.to_string().contains("num_solver_iterations is 4"), "{e}");
    world.physics.integration_parameters.num_solver_iterations = 2;
    assert!(world.step().is_err());
}
