//! The coach's wheel passing from the stock rail onto a real switch blade: the top widths and
//! the two known top heights of the CN 1:18 turnout 07(009) blade (`../shared/reference`),
//! cut from our 60E1 head. Skips, saying so, when `../shared` is absent (a fresh clone).

mod common;

use rapier_rail::prelude::*;
use rapier_rail::profile::RailProfile;
use rapier_rail::track::alignment::Direction;
use rapier_rail::track::turnout::{BladeRow, Route, Turnout, TurnoutSpec};

const TOE_M: f64 = 100.0;

/// (distance from the toe [m], top width [m], top height relative to the stock rail [m] where
/// given) from the CSV.
fn cn_blade() -> Option<Vec<(f64, f64, Option<f64>)>> {
    let path = common::repo("../shared/reference/profiles/switch_crossing/CN_07009_1in18_switch_rail/key_section_positions.csv");
    let Ok(text) = std::fs::read_to_string(&path) else {
        println!(
            "SKIPPED: {} not found (../shared is absent on a fresh clone)",
            path.display()
        );
        return None;
    };
    let mut rows = Vec::new();
    for line in text
        .lines()
        .filter(|l| !l.starts_with('#') && !l.starts_with("top_width"))
    {
        let f: Vec<&str> = line.split(',').collect();
        let (Some(w), Some(x)) = (
            f.first().and_then(|s| s.parse::<f64>().ok()),
            f.get(1).and_then(|s| s.parse::<f64>().ok()),
        ) else {
            continue;
        };
        let z = f
            .get(2)
            .and_then(|s| s.parse::<f64>().ok())
            .map(|z| z * 1e-3);
        rows.push((x, w * 1e-3, z));
    }
    Some(rows)
}

#[test]
fn wheel_passes_onto_the_real_blade_and_the_rails_carry_the_coach() {
    let Some(cn) = cn_blade() else { return };
    let inc = (1.0f64 / 40.0).atan();
    let rail = RailProfile::e60e1().inclined_by(inc);
    // the lowering that puts our cut head's top at the table's height where it is given, linear
    // in between, none from the next station on
    let natural = |w: f64| rail.blade_section(w).curve.highest().1;
    let known: Vec<(f64, f64)> = cn
        .iter()
        .filter_map(|&(x, w, z)| z.map(|z| (x, (natural(w) - z).max(0.0))))
        .collect();
    assert!(known.len() >= 2, "the table gives two blade-top heights");
    let (k0, k1) = (known[0], known[known.len() - 1]);
    let last_known = cn.iter().position(|r| r.0 == k1.0).expect("station");
    let level_from = cn.get(last_known + 1).map_or(k1.0 + 1.0, |r| r.0);
    let lowering = |x: f64| {
        if x <= k0.0 {
            k0.1
        } else if x <= k1.0 {
            k0.1 + (x - k0.0) / (k1.0 - k0.0) * (k1.1 - k0.1)
        } else {
            (k1.1 * (level_from - x) / (level_from - k1.0)).max(0.0)
        }
    };
    let full = cn.iter().map(|r| r.1).fold(0.0, f64::max);
    let blade: Vec<BladeRow> = cn
        .iter()
        .map(|&(x, w, _)| {
            // section properties assumed as in tracks/turnout_r1200.toml
            let f = w / full;
            BladeRow {
                x_m: x,
                top_width_m: w,
                lowering_m: lowering(x),
                ei_vertical_n_m2: 6.38e6 * (0.7 + 0.3 * f),
                ei_lateral_n_m2: 1.0758e6 * (0.6 + 0.4 * f),
                mass_kg_per_m: 60.21 * (0.75 + 0.25 * f),
            }
        })
        .collect();
    let spec = TurnoutSpec {
        toe_m: TOE_M,
        radius_m: 1100.0,
        hand: Direction::Left,
        route: Route::Through,
        curve_length_m: 200.0,
        blade,
    };
    let mut track = Track::straight(Level).with_flexible_rails(FlexibleTrackConfig::default());
    track.turnout = Some(Turnout::new(spec, &track.rails[0]).expect("valid blade"));
    let k = 0; // the through route of a left-hand turnout: the left wheel takes the blade
    let mut world = RailWorld::new(track, 2.5e-4).expect("valid step");
    let h = world
        .add_vehicle(
            &common::coach(),
            VehiclePlacement::at_m(TOE_M - 13.0).speed_kmh(100.0),
        )
        .expect("coach inserts");
    let share = 56_000.0 * rapier_rail::STANDARD_GRAVITY_M_S2 / 8.0;
    let (mut shared, mut total_worst, mut onto_blade, mut peak, mut plain) = (
        (f64::INFINITY, f64::NEG_INFINITY),
        0.0f64,
        None,
        0.0f64,
        Vec::new(),
    );
    world
        .run_until(30.0 / (100.0 / 3.6), |w| {
            let all = &w.rail.vehicle(h).expect("vehicle").contact_wheelsets();
            let ws = &all[0];
            let d = ws.station_m() - TOE_M;
            let (q, b) = (ws.wheel_loads_n(), ws.switch_loads_n());
            let stock = q[k] - b[k];
            if d < -1.0 {
                plain.push(stock);
            }
            if stock > 0.05 * share && b[k] > 0.05 * share {
                shared = (shared.0.min(d), shared.1.max(d));
                let total: f64 = all
                    .iter()
                    .map(|ws| ws.wheel_loads_n().iter().sum::<f64>())
                    .sum();
                total_worst = total_worst.max((total / (8.0 * share) - 1.0).abs());
            }
            if onto_blade.is_none() && stock == 0.0 && b[k] > 0.5 * share {
                onto_blade = Some(d);
            }
            if d > 0.0 && d < 16.0 {
                peak = peak.max(
                    ws.switch_patches(k)
                        .iter()
                        .map(|p| p.normal_force_n)
                        .sum::<f64>(),
                );
            }
        })
        .expect("stable run");
    let mean = plain.iter().sum::<f64>() / plain.len().max(1) as f64;
    let onto = onto_blade.expect("the wheel ends up on the blade alone");
    println!(
        "CN 1:18 blade (lowering {:.2} mm at {:.3} m … {:.2} mm at {:.3} m), 100 km/h through: stock rail and blade share the wheel \
         from {:.2} to {:.2} m past the toe, the blade alone from {onto:.2} m; eight wheels carry the coach within {:.3} %; \
         blade normal force peaks at {peak:.0} N against {mean:.0} N on plain track ({:+.1} %)",
        k0.1 * 1e3,
        k0.0,
        k1.1 * 1e3,
        k1.0,
        shared.0,
        shared.1,
        100.0 * total_worst,
        100.0 * (peak / mean - 1.0)
    );
    assert!(shared.0 < shared.1 && shared.1 <= onto);
    assert!(total_worst < 0.01);
    assert!(peak > mean);
}
