//! The coach through the switch panel of the 1200 m turnout on both routes: the wheel passing
//! from the stock rail to the blade, and the beam of variable section under it.

mod common;

use rapier3d_f64::math::Vector;
use rapier_rail::contact::ConformalContact;
use rapier_rail::prelude::*;
use rapier_rail::track::beam::{Section, SectionTable};
use rapier_rail::track::flexible::{FlexibleTrack, FoundationKind};
use rapier_rail::track::turnout::Route;
use rapier_rail::track::TrackFile;

const TOE_M: f64 = 100.0;

/// One sample of the transfer-side wheel of the leading wheelset.
struct Sample {
    /// Distance of the axle from the toe [m].
    d_m: f64,
    /// Vertical force of the stock rail and of the blade on the wheel [N].
    stock_n: f64,
    blade_n: f64,
    /// Normal force of the blade [N].
    blade_normal_n: f64,
    /// Vertical force on both wheels of the axle [N].
    axle_n: f64,
    /// Vertical force of the rails on all wheels of the coach [N].
    total_n: f64,
}

fn run(route: Route, speed_kmh: f64, from_m: f64, to_m: f64) -> Vec<Sample> {
    let track = TrackFile::read_route(common::repo("tracks/turnout_r1200.toml"), Some(route))
        .expect("turnout file");
    let k = track.turnout.as_ref().expect("a turnout").transfer_rail;
    let mut world = RailWorld::new(track, 2.5e-4).expect("valid step");
    let h = world
        .add_vehicle(
            &common::coach(),
            VehiclePlacement::at_m(TOE_M + from_m - 10.0).speed_kmh(speed_kmh),
        )
        .expect("coach inserts");
    let mut out = Vec::new();
    let v = speed_kmh / 3.6;
    world
        .run_until((to_m - from_m) / v, |w| {
            let all = &w.rail.vehicle(h).expect("vehicle").contact_wheelsets();
            let total_n = all
                .iter()
                .map(|ws| ws.wheel_loads_n().iter().sum::<f64>())
                .sum();
            let ws = &all[0];
            let (q, b) = (ws.wheel_loads_n(), ws.switch_loads_n());
            out.push(Sample {
                d_m: ws.station_m() - TOE_M,
                stock_n: q[k] - b[k],
                blade_n: b[k],
                blade_normal_n: ws.switch_patches(k).iter().map(|p| p.normal_force_n).sum(),
                axle_n: q[0] + q[1],
                total_n,
            });
        })
        .expect("stable run");
    out.retain(|s| s.d_m <= to_m);
    out
}

#[test]
fn stock_rail_and_blade_share_the_wheel_load_quasi_statically() {
    let share = 56_000.0 * rapier_rail::STANDARD_GRAVITY_M_S2 / 8.0;
    // on the diverging route the flange runs against the blade's gauge corner first and the
    // load passes through the conformal flange root (one patch per interpenetration zone keeps
    // it continuous)
    for route in [Route::Through, Route::Diverging] {
        let s = run(route, 10.0, -3.0, 13.5);
        // where both carry at least 5 % of the wheel load
        let shared: Vec<&Sample> = s
            .iter()
            .filter(|x| x.stock_n > 0.05 * share && x.blade_n > 0.05 * share)
            .collect();
        assert!(
            !shared.is_empty(),
            "{route:?}: no zone where stock rail and blade both carry the wheel"
        );
        let after: Vec<&Sample> = s.iter().filter(|x| x.d_m > 12.5).collect();
        assert!(
            !after.is_empty()
                && after
                    .iter()
                    .all(|x| x.stock_n == 0.0 && x.blade_n > 0.5 * share),
            "{route:?}: the wheel is not on the blade past the panel"
        );
        let (from, to) = (shared[0].d_m, shared[shared.len() - 1].d_m);
        let total_worst = shared
            .iter()
            .map(|x| (x.total_n / (8.0 * share) - 1.0).abs())
            .fold(0.0, f64::max);
        let wheel_worst = shared
            .iter()
            .map(|x| ((x.stock_n + x.blade_n) / share - 1.0).abs())
            .fold(0.0, f64::max);
        let axle_worst = shared
            .iter()
            .map(|x| (x.axle_n / (2.0 * share) - 1.0).abs())
            .fold(0.0, f64::max);
        println!(
            "{route:?}, 10 km/h: stock rail and blade share the wheel from {from:.2} to {to:.2} m past the toe; there the \
             eight wheels carry the coach's weight within {:.3} %, the axle its share within {:.2} %, stock + blade the wheel's share within {:.2} %",
            100.0 * total_worst,
            100.0 * axle_worst,
            100.0 * wheel_worst
        );
        // nothing lost or counted twice between the two rails of the panel
        assert!(total_worst < 0.002);
        // the stiffer panel beam lifts the leading axle a little against the trailing one (the
        // primary springs are stiff: 56 MN/m per axle), so the axle's share moves by about 1 %
        assert!(axle_worst < 0.03 && wheel_worst < 0.05);
    }
}

#[test]
fn normal_force_on_the_blade_rises_in_the_transfer_zone_above_plain_track() {
    for route in [Route::Through, Route::Diverging] {
        for v in [230.0, 350.0] {
            let s = run(route, v, -15.0, 12.0);
            let plain: Vec<f64> = s
                .iter()
                .filter(|x| x.d_m < -2.0)
                .map(|x| x.stock_n)
                .collect();
            let mean = plain.iter().sum::<f64>() / plain.len() as f64;
            let zone: Vec<&Sample> = s
                .iter()
                .filter(|x| x.d_m >= 0.0 && x.blade_normal_n > 0.0)
                .collect();
            assert!(
                !zone.is_empty(),
                "{route:?} {v} km/h: the wheel never touches the blade"
            );
            let peak = zone
                .iter()
                .max_by(|a, b| a.blade_normal_n.total_cmp(&b.blade_normal_n))
                .expect("samples");
            let first = zone[0].d_m;
            println!(
                "{route:?}, {v} km/h: plain-track wheel load {mean:.0} N; blade from {first:.2} m past the toe, its normal force peaks at {:.0} N ({:+.1} %) at {:.2} m",
                peak.blade_normal_n,
                100.0 * (peak.blade_normal_n / mean - 1.0),
                peak.d_m
            );
            assert!(peak.blade_normal_n > mean);
        }
    }
}

#[test]
fn variable_section_beam_deflects_as_its_local_section_says() {
    // a static load on a continuous foundation where E I doubles over 20 m: against the Winkler
    // closed form with the local E I (the section varies slowly against 1/β ≈ 0.8 m)
    let config = FlexibleTrackConfig {
        foundation: FoundationKind::Continuous,
        ..Default::default()
    };
    let (ei, m) = (config.ei_vertical_n_m2(), config.rail_mass_kg_per_m);
    let table = SectionTable {
        x_m: vec![0.0, 20.0],
        sections: vec![
            Section {
                ei_n_m2: ei,
                mass_per_m_kg: m,
            },
            Section {
                ei_n_m2: 2.0 * ei,
                mass_per_m_kg: m,
            },
        ],
    };
    let lateral = SectionTable {
        x_m: vec![0.0],
        sections: vec![Section {
            ei_n_m2: config.ei_lateral_n_m2(),
            mass_per_m_kg: m,
        }],
    };
    let k = config.foundation_modulus_n_m2();
    for x in [5.0, 10.0, 15.0] {
        let mut flex = FlexibleTrack::with_rail_sections(
            config.clone(),
            x,
            x,
            [Some((table.clone(), lateral.clone())), None],
        )
        .expect("valid");
        flex.add_force(0, x, Vector::new(0.0, 0.0, -1e5));
        flex.settle();
        let (g, _) = flex.coupling_compliance_now(0, x, x);
        let w = -(flex.deflection(0, x).vertical_m - g * 1e5);
        let local = ei * (1.0 + x / 20.0);
        let beta = (k / (4.0 * local)).powf(0.25);
        let exact = 1e5 * beta / (2.0 * k);
        let uniform = 1e5 * (k / (4.0 * ei)).powf(0.25) / (2.0 * k);
        println!("x = {x} m, E I = {:.3e} N·m²: w = {:.4} mm vs local closed form {:.4} mm ({:+.2} %; the uniform rail's {:.4} mm)", local, w * 1e3, exact * 1e3, 100.0 * (w / exact - 1.0), uniform * 1e3);
        assert!((w / exact - 1.0).abs() < 0.01);
    }
}

/// How the contact is searched and its normal problem solved in [`diverging_outer_wheel`].
#[derive(Clone, Copy, Debug, PartialEq)]
enum Contact {
    /// One Hertz point per minimum of the gap.
    PointHertz,
    /// One point per minimum, conformal points with their half-space laws.
    PointHalfSpace,
    /// One equivalent patch per interpenetration zone (the default of the time simulation).
    Zones,
}

/// Largest and mean normal force of the front wheelset's outer (right) wheel on the diverging
/// route at 100 km/h from 5 m before to 40 m past the toe.
fn diverging_outer_wheel(contact: Contact) -> (f64, f64) {
    let track = TrackFile::read_route(
        common::repo("tracks/turnout_r1200.toml"),
        Some(Route::Diverging),
    )
    .expect("turnout file");
    let patches = if contact == Contact::Zones {
        PatchModel::Zones
    } else {
        PatchModel::Points
    };
    let conformal = (contact == Contact::PointHalfSpace).then(ConformalContact::default);
    let model = ContactModel::default()
        .with_patches(patches)
        .with_conformal(conformal);
    let system = RailSystem::builder(track).contact(model).build();
    let mut world = RailWorld::from_system(system, 2.5e-4).expect("valid step");
    let v = 100.0 / 3.6;
    let h = world
        .add_vehicle(
            &common::coach(),
            VehiclePlacement::at_m(TOE_M - 15.0)
                .speed_m_s(v)
                .without_colliders(),
        )
        .expect("coach inserts");
    let (mut max, mut sum, mut n) = (0.0f64, 0.0, 0usize);
    world
        .run_until(45.0 / v, |w| {
            let ws = &w.rail.vehicle(h).expect("vehicle").contact_wheelsets()[0];
            let d = ws.station_m() - TOE_M;
            if (-5.0..40.0).contains(&d) {
                let f: f64 = ws.all_patches(1).map(|p| p.normal_force_n).sum();
                max = max.max(f);
                if d > 15.0 {
                    sum += f;
                    n += 1;
                }
            }
        })
        .expect("stable run");
    (max, sum / n.max(1) as f64)
}

#[test]
fn zone_patches_and_half_space_laws_cut_the_conformal_spike_on_the_diverging_route() {
    // where the outer wheel's flange root runs against the curved blade the contact is
    // conformal: one Hertz point there has an ellipse metres wide and far too stiff. One patch
    // per interpenetration zone (the simulation's default) removes the spike; the half-space
    // law of a conformal point does not add one. Away from it nothing changes: the steady
    // curving load of the outer wheel is the same
    let (hertz_max, hertz_mean) = diverging_outer_wheel(Contact::PointHertz);
    let (hs_max, hs_mean) = diverging_outer_wheel(Contact::PointHalfSpace);
    let (zone_max, zone_mean) = diverging_outer_wheel(Contact::Zones);
    println!(
        "outer wheel, diverging at 100 km/h: largest normal force point Hertz {:.1} kN, half-space laws {:.1} kN, zone patches {:.1} kN; mean past 15 m {:.2} / {:.2} / {:.2} kN",
        hertz_max / 1e3,
        hs_max / 1e3,
        zone_max / 1e3,
        hertz_mean / 1e3,
        hs_mean / 1e3,
        zone_mean / 1e3
    );
    // (the point search's largest force here is where the flange's minimum is found against
    // the rising blade, 5.6 m past the toe: a jump of a new point, not the conformal spike, so
    // the half-space laws do not change it; the zones, continuous there too, remove both)
    assert!(hs_max <= 1.01 * hertz_max, "{hs_max} vs {hertz_max}");
    assert!(zone_max < 0.75 * hertz_max, "{zone_max} vs {hertz_max}");
    assert!((hs_mean / hertz_mean - 1.0).abs() < 0.01);
    // (the zone's mean normal on the flange root is not the point's: 2 %)
    assert!((zone_mean / hertz_mean - 1.0).abs() < 0.02);
}
