//! Flange climb of one wheelset (`contact::quasi_static::climb`) against Nadal's theory: the
//! climb Y/Q lies above Nadal's limit, approaches it from above as the angle of attack grows
//! (the flange's lateral creep saturates), lies well above it at small angles of attack, and
//! falls with more friction (see the module documentation for the derivation).

use rapier_rail::contact::quasi_static::{climb::nadal_limit, Climb, ClimbCase, WheelsetOnRails};
use rapier_rail::contact::{ContactMaterial, ContactModel, TangentialModel};

fn climb(friction: f64, yaw_rad: f64) -> Climb {
    let model = ContactModel::new(ContactMaterial {
        friction,
        ..Default::default()
    })
    .with_tangential(TangentialModel::Fastsim {
        strips: 16,
        points: 16,
    });
    let ws = WheelsetOnRails::standard(0.46, model).expect("pair builds");
    let c = ws
        .flange_climb(&ClimbCase::new(50_000.0, yaw_rad))
        .unwrap_or_else(|e| panic!("μ {friction}, ψ {yaw_rad}: {e}"));
    println!(
        "μ {friction}, ψ {:.0} mrad: climbed {}, Y/Q {:.3} (Nadal {:.3}, ratio {:.3}), H {:.0} N at {:.2} mm, γ {:.3} rad, lift {:.2} mm",
        yaw_rad * 1e3,
        if c.tipped { "tipped".to_string() } else { c.climbed.to_string() },
        c.peak.y_q,
        c.nadal_limit,
        c.peak.y_q / c.nadal_limit,
        c.peak.lateral_force_n,
        c.peak.shift_m * 1e3,
        c.peak.contact_angle_rad,
        c.peak.wheel_lift_m[0] * 1e3
    );
    assert!(
        c.climbed || c.tipped,
        "μ {friction}, ψ {yaw_rad}: neither climbed nor tipped"
    );
    c
}

#[test]
fn climb_y_q_approaches_nadal_from_above_at_large_angles_of_attack() {
    for mu in [0.3, 0.4] {
        let (c10, c20) = (climb(mu, 0.010), climb(mu, 0.020));
        let nadal = nadal_limit(c10.max_flange_angle_rad, mu);
        assert!((c10.nadal_limit - nadal).abs() < 1e-12);
        for c in [&c10, &c20] {
            assert!(c.climbed && !c.tipped);
            // above the limit (the contact angle carries the wheelset's roll of 3 mrad: 0.5 %)
            assert!(c.peak.y_q > 0.995 * nadal && c.peak.y_q < 1.03 * nadal);
            // the climb starts where the flange is steepest
            assert!((c.peak.contact_angle_rad - c.max_flange_angle_rad).abs() < 0.01);
            // the wheel has lifted onto its flange
            assert!(c.peak.wheel_lift_m[0] > 1e-3);
        }
        assert!(c20.peak.y_q <= c10.peak.y_q + 1e-3);
    }
}

#[test]
fn climb_y_q_lies_well_above_nadal_at_small_angles_of_attack() {
    for mu in [0.3, 0.4] {
        // (at 1 mrad the wheelset may tip over its other wheel before the flange climbs: the
        // climb Y/Q is then above the peak's, still well above Nadal's limit)
        let small = climb(mu, 0.001);
        let large = climb(mu, 0.010);
        assert!(
            small.peak.y_q > 1.1 * small.nadal_limit,
            "μ {mu}: {} vs Nadal {}",
            small.peak.y_q,
            small.nadal_limit
        );
        assert!(small.peak.y_q > large.peak.y_q);
    }
}

#[test]
fn more_friction_climbs_earlier() {
    let (low, high) = (climb(0.3, 0.010), climb(0.4, 0.010));
    assert!(low.climbed && high.climbed);
    assert!(high.peak.lateral_force_n < 0.9 * low.peak.lateral_force_n);
    assert!(high.peak.y_q < low.peak.y_q);
    assert!(high.nadal_limit < low.nadal_limit);
}

#[test]
fn at_large_yaw_the_climb_sits_on_nadal_at_the_contact_angle_reached() {
    // a yawed flange meets the rail below its profile's steepest angle (30 mrad: 1.148 rad in
    // rigid contact against 1.222): Nadal's formula holds at the contact angle reached
    let c = climb(0.3, 0.030);
    let reached = c.max_contact_angle_rad();
    assert!(reached < c.max_flange_angle_rad - 0.05, "{reached}");
    let at_contact = nadal_limit(reached, 0.3);
    assert!(
        c.peak.y_q > 0.99 * at_contact && c.peak.y_q < 1.05 * at_contact,
        "Y/Q {} against Nadal {at_contact} at {reached} rad",
        c.peak.y_q
    );
}
