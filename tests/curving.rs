//! The coach through a curve of the track file `tracks/curve_r1200.toml`: the lateral force of
//! the rails balances the cant deficiency, as quasi-static curving requires.

mod common;

use common::{coach, repo};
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
