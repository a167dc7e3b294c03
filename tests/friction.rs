//! Friction elements in the time loop: a carbody bouncing on secondary springs with friction
//! dampers decays linearly, by `2F/k` of stroke every half cycle, and stops in the dead band
//! `|d| ≤ F/k` — Coulomb damping's closed form.

mod common;

use common::repo;
use rapier3d_f64::math::Vector;
use rapier_rail::analytical::{Axis, Coordinate};
use rapier_rail::prelude::*;

/// The coach without its viscous dampers, a 500 N friction damper (stick stiffness 10⁸ N/m)
/// beside each vertical secondary spring.
fn friction_coach() -> VehicleModel {
    let text = std::fs::read_to_string(repo("urdf/coach.urdf")).unwrap();
    let text = text.replace(
        "cz=\"31600\"/>",
        "cz=\"31600\" friction_z=\"500\" kstick_z=\"1e8\"/>",
    );
    VehicleModel::from_urdf_str(&text, "friction_coach.urdf")
        .expect("loads")
        .without_damping()
}

#[test]
fn a_carbody_on_friction_dampers_decays_linearly_by_coulombs_closed_form() {
    let model = friction_coach();
    let s = &model.suspensions[0];
    assert!(s.friction[2].is_some(), "{s:?}");
    let (f, k) = (500.0, s.stiffness_n_per_m.z);
    let dt = 2e-4;
    let mut world = RailWorld::new(Level, dt).unwrap();
    let h = world
        .add_vehicle(&model, VehiclePlacement::default().prescribed())
        .unwrap();
    let carbody = world.rail.vehicle(h).unwrap().body("carbody").unwrap();
    let rb = &mut world.physics.bodies[carbody];
    rb.set_translation(rb.translation() + Vector::new(0.0, 0.0, 0.04), false);
    let mut d = Vec::new();
    let mut slip_seen = 0.0f64;
    for _ in 0..(8.0 / dt) as usize {
        world.step().unwrap();
        let r = world.rail.vehicle(h).unwrap().readings()[0];
        d.push(r.deflection_m.z);
        slip_seen = slip_seen.max(r.friction_slip_m.z.abs());
        assert!(r.friction_force_n.z.abs() <= f * (1.0 + 1e-12));
    }
    // turning points of the secondary stroke
    let peaks: Vec<f64> = (1..d.len() - 1)
        .filter(|&i| (d[i] - d[i - 1]) * (d[i + 1] - d[i]) < 0.0 && (d[i] - d[i - 1]).abs() > 1e-9)
        .map(|i| d[i])
        .collect();
    let drops: Vec<f64> = peaks
        .windows(2)
        .map(|w| w[0].abs() - w[1].abs())
        .filter(|x| *x > 1e-4)
        .collect();
    let expected = 2.0 * f / k;
    println!(
        "stroke at the turning points {:?} mm; drops {:?} mm, 2F/k = {:.3} mm",
        peaks
            .iter()
            .map(|p| (p * 1e5).round() / 100.0)
            .collect::<Vec<_>>(),
        drops
            .iter()
            .map(|p| (p * 1e5).round() / 100.0)
            .collect::<Vec<_>>(),
        expected * 1e3
    );
    assert!(drops.len() >= 3, "{drops:?}");
    for x in &drops[..drops.len() - 1] {
        assert!((x / expected - 1.0).abs() < 0.02, "{x} vs {expected}");
    }
    // at rest in the dead band, the slip point moved (it slid)
    let last = *d.last().unwrap();
    assert!(last.abs() <= f / k * 1.02, "{last}");
    assert!(slip_seen > 0.01, "{slip_seen}");
}

#[test]
fn friction_from_a_preload_and_bad_friction_attributes() {
    // μ 0.1 of the element's own vertical preload (a quarter of the carbody's weight)
    let text = std::fs::read_to_string(repo("urdf/coach.urdf")).unwrap();
    let with = text.replacen(
        "cz=\"31600\"/>",
        "cz=\"31600\" mu_y=\"0.1\" normal_y=\"secondary_front_left:z\"/>",
        1,
    );
    let model = VehicleModel::from_urdf_str(&with, "mu.urdf").expect("loads");
    let lin = rapier_rail::analytical::LinearModel::new(&model, &Default::default()).unwrap();
    let plain = rapier_rail::analytical::LinearModel::new(
        &VehicleModel::from_urdf_str(&text, "plain.urdf").unwrap(),
        &Default::default(),
    )
    .unwrap();
    // stuck in the linear model: the stick stiffness F / 0.1 mm adds to the carbody's lateral
    let preload = lin.suspension_preloads_n[0].z.abs();
    assert!((preload - 42400.0 * rapier_rail::STANDARD_GRAVITY_M_S2 / 4.0).abs() < 1.0);
    let f = 0.1 * preload;
    let lateral = lin
        .free_position(Coordinate::Body {
            body: model.body_index("carbody").unwrap(),
            axis: Axis::Y,
        })
        .unwrap();
    let added = lin.k[(lateral, lateral)] - plain.k[(lateral, lateral)];
    assert!((added / (f / 1e-4) - 1.0).abs() < 1e-6, "{added}");
    for (bad, what) in [
        (
            "friction_z=\"500\" mu_z=\"0.1\" normal_z=\"secondary_front_left:z\"",
            "not both",
        ),
        ("mu_z=\"0.1\" normal_z=\"nowhere:z\"", "no rail:suspension"),
        (
            "mu_z=\"0.1\" normal_z=\"secondary_front_left:w\"",
            "x, y or z",
        ),
        ("kstick_z=\"1e8\"", "without a friction force"),
        ("friction_z=\"-3\"", "friction_z"),
    ] {
        let t = text.replacen("cz=\"31600\"/>", &format!("cz=\"31600\" {bad}/>"), 1);
        let msg = VehicleModel::from_urdf_str(&t, "bad.urdf")
            .unwrap_err()
            .to_string();
        assert!(
            msg.contains("bad.urdf") && msg.contains(what),
            "{bad}: {msg}"
        );
    }
}
