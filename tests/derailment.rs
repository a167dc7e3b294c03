//! Flange climb in the time loop: a lateral load on the coach's leading wheelset makes its
//! left wheel climb its flange, past the flange's largest angle, onto the tip and off; the run
//! follows it without NaN and stops with `SimError::Derailed`.

mod common;

use rapier3d_f64::math::Vector;
use rapier_rail::prelude::*;
use rapier_rail::profile::WheelProfile;
use rapier_rail::sim::{BodyLoad, Derailed, SimError};

#[test]
fn a_pushed_wheelset_climbs_its_flange_and_the_run_stops_derailed() {
    let coach = common::coach();
    let mut world = RailWorld::new(Level, 2.5e-4).expect("world");
    let h = world
        .add_vehicle(
            &coach,
            VehiclePlacement::at_m(50.0)
                .speed_kmh(30.0)
                .without_colliders(),
        )
        .expect("coach");
    let push = BodyLoad {
        force_n: Vector::new(0.0, 2.5e5, 0.0),
        from_s: 0.2,
        ramp_s: 2.0,
        until_s: f64::INFINITY,
    };
    world.rail.add_load(h, "wheelset_1", push).expect("load");
    // a body that does not exist is an error naming it
    let err = world
        .rail
        .add_load(h, "wheelset_9", push)
        .expect_err("no such body");
    assert!(err.to_string().contains("wheelset_9"), "{err}");
    let (mut max_angle, mut last_angle, mut max_lift) = (0.0f64, 0.0f64, 0.0f64);
    let flange = WheelProfile::s1002().flange().expect("a flange");
    let res = world.run_until(4.0, |w| {
        let v = w.rail.vehicle(h).expect("vehicle");
        let ws = v
            .contact_wheelsets()
            .iter()
            .max_by(|a, b| a.station_m().total_cmp(&b.station_m()))
            .expect("wheelsets");
        let angle = ws
            .all_patches(0)
            .map(|p| p.point.contact_angle_rad)
            .fold(f64::NEG_INFINITY, f64::max);
        assert!(ws.all_patches(0).all(|p| p.force_n.is_finite()));
        if angle.is_finite() {
            max_angle = max_angle.max(angle);
            last_angle = angle;
        }
        max_lift = max_lift.max(ws.wheel_lift_m(0));
    });
    match res {
        Err(SimError::Derailed(d)) => {
            let Derailed {
                wheelset,
                side,
                time_s,
                wheel_lift_m,
                y_q_max,
                y_q_duration_s,
                ..
            } = *d;
            println!(
                "derailed at {time_s:.3} s: {wheelset} {side}, lift {:.1} mm, largest Y/Q {y_q_max:.3}, above Nadal for {y_q_duration_s:.3} s; largest contact angle {max_angle:.3} rad (flange {:.3}), last {last_angle:.3}",
                wheel_lift_m * 1e3,
                flange.max_angle_rad
            );
            assert_eq!(wheelset, "wheelset_1");
            assert_eq!(side, "left");
            assert!(time_s > 0.2 && time_s < 4.0);
            assert!(wheel_lift_m > 0.02);
            // Nadal at 69° and μ 0.3: 1.30; the climb passes it
            assert!(y_q_max > 1.0, "{y_q_max}");
            assert!(y_q_duration_s > 0.0 && y_q_duration_s < time_s);
        }
        other => panic!("expected a derailment, got {other:?}"),
    }
    // the contact ran up the flange to its steepest angle and past it towards the tip
    assert!(
        (max_angle - flange.max_angle_rad).abs() < 0.05,
        "{max_angle}"
    );
    assert!(last_angle < max_angle - 0.2, "{last_angle}");
    assert!(max_lift > 0.02);
}
