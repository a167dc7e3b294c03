//! Creep forces at low speed: the creepages are the sliding velocity over the rolling speed
//! down to the 0.1 m/s floor (they were referred to at least 5 m/s, which scaled every creep
//! force below 18 km/h down), and the time loop's transient creep keeps a slow vehicle stable
//! with the forces of steady rolling.

mod common;

use std::path::Path;

use rapier_rail::contact::quasi_static::WheelsetOnRails;
use rapier_rail::contact::{KalkerTable, Patch};
use rapier_rail::prelude::*;
use rapier_rail::track::TrackFile;

/// The benchmark wheelset (S1002 on 60E1 1:40) at 1.2 mrad of yaw and 1 mm of shift, rolling
/// freely at `speed` [m/s]: each wheel's first patch.
fn patches_at(speed: f64) -> Vec<Patch> {
    let ws = WheelsetOnRails::standard(0.46, ContactModel::default()).expect("wheelset");
    let loaded = ws
        .loaded_contact(1e-3, 1.2e-3, 50e3, speed)
        .expect("loaded contact");
    loaded
        .patches
        .iter()
        .map(|w| w.first().copied().expect("a patch"))
        .collect()
}

#[test]
fn creepages_and_creep_forces_are_the_same_at_2_and_30_m_s() {
    let (slow, fast) = (patches_at(2.0), patches_at(30.0));
    for (s, f) in slow.iter().zip(&fast) {
        let rel = |a: f64, b: f64| (a - b).abs() / b.abs().max(1e-30);
        // the creepage of the yaw is 1.2e-3 whatever the speed (it was 0.4 × that at 2 m/s)
        assert!(f.creepage.lateral.abs() > 1e-3, "{:?}", f.creepage);
        for (a, b) in [
            (s.creepage.longitudinal, f.creepage.longitudinal),
            (s.creepage.lateral, f.creepage.lateral),
            (s.creepage.spin_1pm, f.creepage.spin_1pm),
            (s.creep.fx_n, f.creep.fx_n),
            (s.creep.fy_n, f.creep.fy_n),
            (s.creep.mz_nm, f.creep.mz_nm),
        ] {
            assert!(rel(a, b) < 1e-6, "{a} at 2 m/s against {b} at 30 m/s");
        }
    }
}

/// A depot curve: 150 m radius to the left without cant, 20 m clothoids.
const CURVE_R150: &str = r#"
name = "curve_r150"
gauge_m = 1.435
rail_profile = "60E1"
rail_inclination = 40
[[segment]]
type = "straight"
length_m = 40.0
[[segment]]
type = "transition"
length_m = 20.0
end_radius_m = 150.0
direction = "left"
end_cant_m = 0.0
[[segment]]
type = "curve"
length_m = 150.0
radius_m = 150.0
direction = "left"
cant_m = 0.0
[[segment]]
type = "transition"
length_m = 20.0
end_radius_m = 0.0
end_cant_m = 0.0
[[segment]]
type = "straight"
length_m = 80.0
"#;

/// The coach through the 150 m curve at 10 km/h (2.8 m/s) at the scenarios' step: it runs
/// stably, and in the circular curve every patch's creep forces (the time loop's, transient)
/// are those of steady rolling at its creepages (the quasi-static law), within 1 % of μN;
/// the rails' net lateral force balances m v²/R.
#[test]
fn the_coach_through_a_150_m_curve_at_10_kmh_has_the_steady_creep_forces() {
    let track = TrackFile::parse(CURVE_R150, Path::new("curve_r150.toml")).expect("track");
    let model = common::coach();
    let contact = ContactModel::default().with_patches(PatchModel::Zones);
    let (mu, nu) = (contact.material().friction, contact.material().poisson);
    let (shear, tangential) = (contact.shear_pa(), contact.tangential());
    let kalker = KalkerTable::new(nu);
    let system = RailSystem::builder(track).contact(contact).build();
    let mut world = RailWorld::from_system(system, 2.5e-4).expect("world");
    let v = 10.0 / 3.6;
    let h = world
        .add_vehicle(&model, VehiclePlacement::at_m(20.0).speed_m_s(v))
        .expect("coach");
    let (mut worst, mut checked, mut fy, mut n) = (0.0f64, 0usize, 0.0, 0usize);
    let mut above = 0usize;
    let mut yaw_creepage = (0.0, 0.0);
    let mut speed = 0.0;
    let carbody = world.rail.vehicle(h).expect("vehicle").bodies()[0];
    let mut largest_creepage = 0.0f64;
    world
        .run_until(170.0 / v, |w| {
            let veh = w.rail.vehicle(h).expect("vehicle");
            // every wheelset in the circular curve (60 … 210 m), past the entry
            if !(veh.station_m() > 100.0 && veh.station_m() < 190.0) {
                return;
            }
            let mut sum = 0.0;
            // the leading wheelset's inner (left) wheel runs on its tread: there the lateral
            // creepage of steady curving is the angle of attack (ẏ = 0, ν_y = −ψ)
            let lead = veh
                .contact_wheelsets()
                .iter()
                .max_by(|a, b| a.station_m().total_cmp(&b.station_m()))
                .expect("wheelsets");
            if let Some(p) = lead.patches(0).first() {
                yaw_creepage.0 += p.creepage.lateral;
                yaw_creepage.1 += lead.angle_of_attack_rad();
            }
            for ws in veh.contact_wheelsets() {
                for k in 0..2 {
                    for p in ws.all_patches(k) {
                        sum += p.force_n.y;
                        let kc = kalker.at_ln(p.hertz.ln_a_over_b);
                        let (a, b) = (p.hertz.a_m, p.hertz.b_m);
                        let steady = tangential.creep_forces(
                            &kc,
                            shear,
                            a,
                            b,
                            &p.creepage,
                            mu,
                            p.normal_force_n,
                        );
                        let d = (p.creep.fx_n - steady.fx_n).hypot(p.creep.fy_n - steady.fy_n);
                        let r = d / (mu * p.normal_force_n);
                        above += usize::from(r > 1e-3);
                        worst = worst.max(r);
                        largest_creepage = largest_creepage.max(p.creepage.lateral.abs());
                        checked += 1;
                    }
                }
            }
            fy += sum;
            speed += w.physics.bodies[carbody].linvel().length_squared();
            n += 1;
        })
        .expect("the run stays stable");
    assert!(checked > 10_000, "{checked} patches");
    // (the coach rolls freely: the curve's drag slows it from 2.8 to about 1.1 m/s)
    let expected = model.total_mass_kg() * (speed / n as f64) / 150.0;
    println!("{above} of the patches differ by more than 0.1 % of μN");
    let fy = fy / n as f64;
    println!(
        "{checked} patches: largest difference from steady creep {:.3} % of μN; largest lateral \
         creepage {largest_creepage:.4}; net lateral rail force {fy:.0} N against m v²/R = \
         {expected:.0} N",
        100.0 * worst
    );
    // the curve needs large creepages (the wheelsets' yaw), the rolling speed's: referred to
    // 5 m/s they were 0.56 of the angle of attack at 2.8 m/s, and less as the coach slowed
    let (nu_y, aoa) = yaw_creepage;
    println!("leading inner wheel: lateral creepage {nu_y:.5} against the angle of attack {aoa:.5} (sums)");
    assert!(
        aoa > 0.0 && (nu_y / aoa - 1.0).abs() < 0.03,
        "{nu_y} against {aoa}"
    );
    assert!(largest_creepage > 0.01);
    assert!(worst < 0.01, "{worst}");
    assert!(
        (fy / expected - 1.0).abs() < 0.05,
        "{fy} against {expected}"
    );
}

/// Through standstill: the coach placed at rest, and rolling at 0.05 m/s (below the floor),
/// on straight rigid track at the scenarios' step stays on its static wheel loads (the creep
/// forces' stiffness at rest, not a damper of G c² C / v, which no explicit step would carry).
#[test]
fn the_coach_at_rest_and_creeping_stays_stable() {
    let model = common::coach();
    for v in [0.0, 0.05] {
        let mut world = RailWorld::new(Level, 2.5e-4).expect("world");
        let h = world
            .add_vehicle(&model, VehiclePlacement::at_m(0.0).speed_m_s(v))
            .expect("coach");
        let q0 =
            world.rail.vehicle(h).expect("vehicle").contact_wheelsets()[0].static_wheel_load_n();
        let mut worst = 0.0f64;
        world
            .run_until(2.0, |w| {
                for ws in w.rail.vehicle(h).expect("vehicle").contact_wheelsets() {
                    for q in ws.wheel_loads_n() {
                        worst = worst.max((q / q0 - 1.0).abs());
                    }
                }
            })
            .expect("stable at rest");
        let x = world.rail.vehicle(h).expect("vehicle").station_m();
        println!(
            "{v} m/s: wheel loads within {:.2e} of the static load; station {x:.4} m",
            worst
        );
        assert!(worst < 1e-3, "{v} m/s: {worst}");
        assert!((x - v * 2.0).abs() < 1e-3, "{v} m/s: at {x} m");
    }
}
