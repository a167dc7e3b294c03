//! The coach through a curve of the track file `tracks/curve_r1200.toml`: the lateral force of
//! the rails balances the cant deficiency, as quasi-static curving requires.

mod common;

use common::{coach, repo};
use rapier3d_f64::math::Vector;
use rapier_rail::prelude::*;
use rapier_rail::track::TrackFile;

/// Mean lateral force of the rails on all wheels in the curve, the quasi-static value it must
/// balance, and the leading wheelset's mean lateral creep force.
fn curving(tangential: rapier_rail::contact::TangentialModel) -> (f64, f64, f64) {
    let track = TrackFile::read(repo("tracks/curve_r1200.toml")).unwrap();
    let frame_mid = track.frame(400.0);
    let (radius, cant) = (1.0 / frame_mid.curvature_1pm, frame_mid.cant_rad);
    assert!((radius - 1200.0).abs() < 1e-6);
    let model = coach();
    let contact = ContactModel::default()
        .with_patches(PatchModel::Zones)
        .with_tangential(tangential);
    let system = RailSystem::builder(track).contact(contact).build();
    let mut world = RailWorld::from_system(system, 1e-4).unwrap();
    let v0 = 140.0 / 3.6;
    let h = world
        .add_vehicle(&model, VehiclePlacement::at_m(20.0).speed_m_s(v0))
        .unwrap();
    let carbody = world.rail.vehicle(h).unwrap().bodies()[0];
    let (mut fy, mut speed, mut n) = (0.0, 0.0, 0usize);
    let mut max_flange_angle: f64 = 0.0;
    let mut creep_lead = 0.0;
    world
        .run_until(520.0 / v0, |w| {
            let veh = w.rail.vehicle(h).unwrap();
            // all four wheelsets inside the circular curve (stations 200 … 600 m)
            if veh.station_m() > 330.0 && veh.station_m() < 560.0 {
                for ws in veh.contact_wheelsets() {
                    for k in 0..2 {
                        for p in ws.patches(k) {
                            fy += p.force_n.y;
                            max_flange_angle = max_flange_angle.max(p.point.contact_angle_rad);
                        }
                    }
                }
                let lead = &veh.contact_wheelsets()[0];
                creep_lead += (0..2)
                    .flat_map(|k| lead.patches(k))
                    .map(|p| p.creep.fy_n)
                    .sum::<f64>();
                speed += w.physics.bodies[carbody].linvel().length();
                n += 1;
            }
        })
        .unwrap();
    let (fy, v) = (fy / n as f64, speed / n as f64);
    let m = model.total_mass_kg();
    let expected =
        m * (v * v / radius * cant.cos() - rapier_rail::STANDARD_GRAVITY_M_S2 * cant.abs().sin());
    println!(
        "R {radius} m, cant {:.1} mm, v {:.2} m/s: mean lateral rail force on the wheels {fy:.0} N, m (v²/R cos φ − g sin φ) = {expected:.0} N ({:+.2} %); largest contact angle {:.1}°",
        1.5 * cant.abs().sin() * 1e3,
        v,
        100.0 * (fy / expected - 1.0),
        max_flange_angle.to_degrees()
    );
    (fy, expected, creep_lead / n as f64)
}

#[test]
fn steady_curving_force_balances_the_cant_deficiency() {
    let (fy, expected, _) = curving(Default::default());
    assert!((fy / expected - 1.0).abs() < 0.03);
}

#[test]
fn fastsim_in_the_time_loop_balances_the_cant_deficiency_too() {
    use rapier_rail::contact::TangentialModel;
    let (fy, expected, lead) = curving(TangentialModel::Fastsim {
        strips: 10,
        points: 10,
    });
    let (_, _, lead_she) = curving(TangentialModel::ShenHedrickElkins);
    println!(
        "FASTSIM: leading wheelset's lateral creep force {lead:.0} N; Shen–Hedrick–Elkins {lead_she:.0} N"
    );
    assert!((fy / expected - 1.0).abs() < 0.03);
    // the two saturation laws differ, but not in sign or order of magnitude
    assert!(lead * lead_she > 0.0 && (lead / lead_she - 1.0).abs() < 0.5);
}

/// The coach through the tight curve `tracks/curve_r400.toml` at 100 km/h: the curving
/// outputs (angle of attack, track shift force ΣY) against their closed forms.
#[test]
fn tight_curve_angles_of_attack_and_track_shift_forces() {
    let track = TrackFile::read(repo("tracks/curve_r400.toml")).unwrap();
    let mid = track.frame(250.0);
    let (radius, cant) = (1.0 / mid.curvature_1pm, mid.cant_rad);
    assert!((radius - 400.0).abs() < 1e-6);
    let model = coach();
    let mut world = RailWorld::new(track, 2.5e-4).unwrap();
    let v = 100.0 / 3.6;
    let h = world
        .add_vehicle(&model, VehiclePlacement::at_m(20.0).speed_m_s(v))
        .unwrap();
    // the wheelsets front first, and each one's station offset from the vehicle centre
    let (mut aoa, mut shift, mut n) = ([0.0f64; 4], [0.0f64; 4], 0usize);
    // each wheelset's yaw within its bogie, from the rapier bodies
    let mut in_bogie = [0.0f64; 4];
    world
        .run_until(330.0 / v, |w| {
            let veh = w.rail.vehicle(h).unwrap();
            // every wheelset in the circular curve (stations 120 … 370 m), past the flange's
            // first contact at its entry
            if veh.station_m() > 200.0 && veh.station_m() < 350.0 {
                let mut ws: Vec<_> = veh.contact_wheelsets().iter().collect();
                ws.sort_by(|a, b| b.station_m().total_cmp(&a.station_m()));
                for (j, wheelset) in ws.iter().enumerate() {
                    aoa[j] += wheelset.angle_of_attack_rad();
                    shift[j] += wheelset.track_shift_force_n();
                    let name = if j < 2 { "bogie_front" } else { "bogie_rear" };
                    let bogie = &w.physics.bodies[veh.body(name).unwrap()];
                    let body = &w.physics.bodies[wheelset.body()];
                    let axle = bogie.position().rotation.inverse()
                        * (body.position().rotation * Vector::Y);
                    in_bogie[j] += (-axle.x).atan2(axle.y);
                }
                n += 1;
            }
        })
        .unwrap();
    let (aoa, shift) = (aoa.map(|a| a / n as f64), shift.map(|s| s / n as f64));
    let in_bogie = in_bogie.map(|a| a / n as f64);
    // a bogie's two wheelsets, nearly parallel in it (stiff primary springs): their angles of
    // attack differ by the track's turn over the bogie's wheelbase, 2a/R, less their yaw
    // relative to each other within the bogie (the creep forces steer them a little)
    let mut xs: Vec<f64> = model
        .wheelsets
        .iter()
        .map(|w| model.bodies[w.body].pose.translation.x)
        .collect();
    xs.sort_by(|a, b| b.total_cmp(a));
    for b in 0..2 {
        let (lead, trail) = (aoa[2 * b], aoa[2 * b + 1]);
        let turn = (xs[2 * b] - xs[2 * b + 1]) / radius;
        // (yaw positive left; in this left curve a positive angle of attack is a yaw to the
        // right)
        let steer = in_bogie[2 * b] - in_bogie[2 * b + 1];
        let expected = turn - steer;
        println!(
            "bogie {}: angle of attack {:.2} / {:.2} mrad, difference {:.3} mrad against 2a/R = {:.3} mrad less the yaw within the bogie {:.3} mrad: {:.3} mrad",
            b + 1,
            lead * 1e3,
            trail * 1e3,
            (lead - trail) * 1e3,
            turn * 1e3,
            steer * 1e3,
            expected * 1e3
        );
        assert!(lead > 0.0 && lead > trail);
        assert!(((lead - trail) / expected - 1.0).abs() < 0.01);
        assert!(steer.abs() < 0.1 * turn);
    }
    // the wheelsets' track shift forces together balance the cant deficiency
    let total: f64 = shift.iter().sum();
    let expected = model.total_mass_kg()
        * (v * v / radius * cant.cos() - rapier_rail::STANDARD_GRAVITY_M_S2 * cant.abs().sin());
    let axle_load = model.total_mass_kg() * rapier_rail::STANDARD_GRAVITY_M_S2 / 4.0;
    let prud_homme = 1e4 + axle_load / 3.0;
    println!(
        "ΣY {:.1} / {:.1} / {:.1} / {:.1} kN, sum {:.1} kN against m (v²/R cos φ − g sin φ) = {:.1} kN; Prud'homme {:.1} kN",
        shift[0] * 1e-3,
        shift[1] * 1e-3,
        shift[2] * 1e-3,
        shift[3] * 1e-3,
        total * 1e-3,
        expected * 1e-3,
        prud_homme * 1e-3
    );
    assert!((total / expected - 1.0).abs() < 0.03);
    assert!(shift.iter().all(|&s| s > 0.0 && s < prud_homme));
}
