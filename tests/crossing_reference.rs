//! Multi-rail contact on real switch-and-crossing geometry: the wheel over the nose and the
//! wing rail of a real UK crossing (56E1-R245-1:9.25, the switches-and-crossings benchmark's
//! profile slices in `../shared/reference`), where one cross-section holds two running
//! surfaces. Our contact search (spline profiles, tracked minima) against an independent
//! brute-force calculation: the vertical gap on a 0.05 mm grid of the wheel, the benchmark's
//! S1002 points and the slice's points joined by straight lines. Skips, saying so, when
//! `../shared` is absent (a fresh clone).

mod common;

use std::path::PathBuf;

use rapier_rail::contact::{
    geometry, PatchModel, PlacedRail, SearchOptions, Side, Wheel, WheelsetPose,
};
use rapier_rail::profile::curve::Curve;
use rapier_rail::profile::{RailProfile, WheelProfile};

use common::shared;

/// Rows of numbers of a text file (comment and header lines skipped).
fn numbers(path: &PathBuf, sep: char) -> Vec<Vec<f64>> {
    let text = std::fs::read_to_string(path).expect("readable");
    text.lines()
        .filter_map(|l| {
            let v: Vec<f64> = l
                .split(|c: char| c == sep || c.is_whitespace())
                .filter(|t| !t.is_empty())
                .map(|t| t.parse::<f64>())
                .collect::<Result<_, _>>()
                .ok()?;
            (!v.is_empty()).then_some(v)
        })
        .collect()
}

/// Linear interpolation in a table sorted by x (None outside).
fn lerp(t: &[(f64, f64)], x: f64) -> Option<f64> {
    let i = t.partition_point(|p| p.0 < x);
    if i == 0 || i >= t.len() {
        return None;
    }
    let (a, b) = (t[i - 1], t[i]);
    Some(a.1 + (b.1 - a.1) * (x - a.0) / (b.0 - a.0))
}

/// Local minima `(s, vertical gap)` of the brute-force gap with a gap below `max_gap`.
fn brute_minima(
    wheel: &[(f64, f64)],
    rail: &[(f64, f64)],
    origin: f64,
    axle_z: f64,
    max_gap: f64,
) -> Vec<(f64, f64)> {
    let (r0, datum) = (0.46, 0.75);
    let g: Vec<(f64, f64)> = (-1380..=1200)
        .filter_map(|i| {
            let s = i as f64 * 5e-5;
            let f = lerp(wheel, s)?;
            let zr = lerp(rail, datum + s - origin)?;
            Some((s, axle_z - (r0 + f) - zr))
        })
        .collect();
    // the ends of the wheel profile (s from −69 to +60 mm, as ours) count: an edge can touch
    let at = |i: usize| g.get(i).map_or(f64::INFINITY, |p| p.1);
    let minima: Vec<usize> = (0..g.len())
        .filter(|&i| {
            let left = if i == 0 { f64::INFINITY } else { at(i - 1) };
            g[i].1 <= left && g[i].1 < at(i + 1) && g[i].1 < max_gap
        })
        .collect();
    // the straight lines between the slice's points (0.1 mm apart) leave kinks that make
    // minima a few µm deep in a flat valley: two minima whose saddle rises less than 20 µm
    // above the shallower are one
    let mut out: Vec<usize> = Vec::new();
    for i in minima {
        if let Some(&j) = out.last() {
            let saddle = g[j..=i]
                .iter()
                .map(|p| p.1)
                .fold(f64::NEG_INFINITY, f64::max);
            if saddle < g[i].1.max(g[j].1) + 2e-5 {
                if g[i].1 < g[j].1 {
                    out.pop();
                    out.push(i);
                }
                continue;
            }
        }
        out.push(i);
    }
    out.into_iter().map(|i| g[i]).collect()
}

/// The benchmark's S1002 points [m] (S towards the field, F the radius increase, sorted), and
/// the crossing's slices where the nose and the wing rail are both in the cross-section: number,
/// profile, and points shifted to the profile's origin (the highest point of the spline through
/// them). None, saying so, without `../shared`.
#[allow(clippy::type_complexity)]
fn crossing() -> Option<(Vec<(f64, f64)>, Vec<(usize, RailProfile, Vec<(f64, f64)>)>)> {
    let slcs = shared("profiles/switch_crossing/uk_crossing.slcs")?;
    let s1002_csv = shared("profiles/S1002_MBench_v3_yz.csv")?;
    let dir = slcs.parent().expect("folder").to_path_buf();
    let mut wheel_pts: Vec<(f64, f64)> = numbers(&s1002_csv, ',')
        .iter()
        .filter(|v| v.len() >= 2)
        .map(|v| (v[0] * 1e-3, v[1] * 1e-3))
        .collect();
    wheel_pts.sort_by(|a, b| a.0.total_cmp(&b.0));
    let slices = [45, 55, 60, 65, 70, 75, 80]
        .into_iter()
        .map(|k| {
            let file = dir.join(format!("uk_crossing/Crossing_{k}.txt"));
            // CONTACT's slices: y [m] with the gauge side negative, z [m] downwards
            let raw: Vec<(f64, f64)> = numbers(&file, ' ').iter().map(|v| (v[0], -v[1])).collect();
            let rail = RailProfile::from_points(&format!("Crossing_{k}"), &raw, 0.0)
                .expect("the slice makes a profile");
            let top = raw
                .iter()
                .copied()
                .max_by(|a, b| a.1.total_cmp(&b.1))
                .expect("points");
            let (hy, hz) = Curve::from_points(&raw, Some(top.0))
                .expect("curve")
                .highest();
            let shifted: Vec<(f64, f64)> = raw.iter().map(|&(y, z)| (y - hy, z - hz)).collect();
            (k, rail, shifted)
        })
        .collect();
    Some((wheel_pts, slices))
}

/// The wheel's places over a slice, the tread datum at 25 places across the nose and the wing
/// rail: (datum [m], the rail placed under it, the axle height at which the wheel's lowest
/// point just touches by brute force [m]).
fn positions<'a>(
    wheel_pts: &'a [(f64, f64)],
    rail: &'a RailProfile,
    shifted: &'a [(f64, f64)],
) -> impl Iterator<Item = (f64, PlacedRail<'a>, f64)> + 'a {
    (0..=24).filter_map(move |j| {
        let y_datum = shifted[0].0
            + 0.03
            + j as f64 * (shifted[shifted.len() - 1].0 - shifted[0].0 - 0.1) / 24.0;
        let origin = 0.75 - y_datum;
        let placed = PlacedRail {
            profile: rail,
            side: Side::Left,
            origin_m: origin,
            height_m: 0.0,
            blend: None,
        };
        let first = brute_minima(wheel_pts, shifted, origin, 1.0, f64::INFINITY);
        let lowest = first.iter().map(|m| m.1).min_by(f64::total_cmp)?;
        Some((y_datum, placed, 1.0 - lowest))
    })
}

#[test]
fn contact_on_the_nose_and_the_wing_rail_of_a_real_crossing() {
    let Some((wheel_pts, slices)) = crossing() else {
        return;
    };
    let wp = WheelProfile::s1002();
    let wheel = Wheel {
        profile: &wp,
        side: Side::Left,
        datum_m: 0.75,
        radius_m: 0.46,
    };
    // the nose runs up to 4 mm below the wing rail's top and the flange meets the nose's
    // flank deeper still: the rail is searched to 25 mm below its highest point
    let opts = SearchOptions {
        max_gap_m: 2e-3,
        max_depth_m: 0.025,
        ..SearchOptions::default()
    };
    let (mut cases, mut two_point, mut worst_gap, mut worst_s) = (0, 0, 0.0f64, 0.0f64);
    for (k, rail, shifted) in &slices {
        // the wheel let down 0.5 mm past touching (brute force), over the nose and the wing rail
        for (y_datum, placed, touch_z) in positions(&wheel_pts, rail, shifted) {
            let origin = placed.origin_m;
            let axle_z = touch_z - 0.5e-3;
            let brute = brute_minima(&wheel_pts, shifted, origin, axle_z, 1.5e-3);
            let pose = WheelsetPose::from_shift(0.0, axle_z, 0.0, 0.0);
            let ours = geometry::contact_points(&wheel, &placed, &pose, &opts);
            cases += 1;
            // the brute-force gap at any wheel coordinate
            let gap_at = |s: f64| {
                let f = lerp(&wheel_pts, s)?;
                let zr = lerp(shifted, 0.75 + s - origin)?;
                Some(axle_z - (0.46 + f) - zr)
            };
            // every minimum of ours within 0.3 mm of touching: its gap is the brute-force gap
            // there, and no brute-force point within 3 mm of it lies deeper
            // (two of ours in one interpenetration zone share its depth, see
            // `contact::geometry`: their gaps are not the raw gap, so only their places count)
            let shared_zone = |a: f64| {
                ours.iter().any(|q| {
                    let b = q.s_wheel_m;
                    (b - a).abs() > 1e-6
                        && (0..=40)
                            .all(|t| gap_at(a + (b - a) * t as f64 / 40.0).is_some_and(|g| g < 0.0))
                })
            };
            for p in ours.iter().filter(|p| p.gap_m / p.normal.z < 3e-4) {
                if shared_zone(p.s_wheel_m) {
                    continue;
                }
                let g = p.gap_m / p.normal.z;
                let here = gap_at(p.s_wheel_m).expect("on both profiles");
                let deepest = brute
                    .iter()
                    .filter(|m| (m.0 - p.s_wheel_m).abs() < 3e-3)
                    .map(|m| m.1)
                    .fold(here, f64::min);
                worst_gap = worst_gap.max((g - here).abs());
                assert!(
                    (g - here).abs() < 3e-5 && deepest > g - 3e-5,
                    "slice {k}, datum at {y_datum:.4} m: ours s = {:.2} mm gap {:.4} mm; brute force there {:.4} mm, deepest within 3 mm {:.4} mm",
                    p.s_wheel_m * 1e3,
                    g * 1e3,
                    here * 1e3,
                    deepest * 1e3
                );
            }
            // every brute-force minimum within 0.2 mm of touching is one of ours
            for &(s, gb) in brute.iter().filter(|m| m.1 < 2e-4) {
                let found = ours.iter().find(|p| {
                    (p.s_wheel_m - s).abs() < 3e-3
                        && (p.gap_m / p.normal.z < gb + 3e-5 || shared_zone(p.s_wheel_m))
                });
                assert!(
                    found.is_some(),
                    "slice {k}, datum at {y_datum:.4} m: brute-force minimum at s = {:.2} mm (gap {:.4} mm) not found; ours {:?}",
                    s * 1e3,
                    gb * 1e3,
                    ours.iter().map(|p| (p.s_wheel_m * 1e3, p.gap_m / p.normal.z * 1e3)).collect::<Vec<_>>()
                );
                if let Some(p) = found {
                    worst_s = worst_s.max((p.s_wheel_m - s).abs());
                }
            }
            // two running surfaces under one wheel: on the nose and on the wing rail
            let touching: Vec<f64> = ours
                .iter()
                .filter(|p| p.gap_m / p.normal.z < 3e-4)
                .map(|p| p.y_rail_m)
                .collect();
            if touching.len() >= 2 {
                let spread = touching.iter().fold(f64::NEG_INFINITY, |m, &v| m.max(v))
                    - touching.iter().fold(f64::INFINITY, |m, &v| m.min(v));
                if spread > 0.03 {
                    two_point += 1;
                }
            }
        }
    }
    println!(
        "UK crossing, 7 slices × 25 wheel positions ({cases} cases): our minima against brute force within {:.1} µm in gap and {:.2} mm in place; {two_point} cases with the wheel on nose and wing rail within 0.3 mm at once",
        worst_gap * 1e6,
        worst_s * 1e3
    );
    assert!(cases > 100);
    assert!(
        two_point > 0,
        "no position puts the wheel on both the nose and the wing rail"
    );
}

#[test]
fn zone_patches_hold_the_interpenetration_of_nose_and_wing_rail() {
    // the wheel let 0.1 mm into the crossing's slices: the interpenetration area of our zone
    // patches (I₀ = 4/3 δ c with c = √(δ/B), each patch's equivalent parabola; 8 Gauss points
    // per zone between edges found by root-finding) against the integral of the overlap,
    // ∫ max(0, −g) dy, on a 0.01 mm grid of the same spline profiles (the zones' quadrature,
    // edges and multi-zone bookkeeping), and on the 0.05 mm grid of the raw points (the
    // benchmark's S1002 and the slice, straight lines between points: the profiles'
    // representation too, which moves the gap by up to 10 µm on steep flanks)
    let Some((wheel_pts, slices)) = crossing() else {
        return;
    };
    let wp = WheelProfile::s1002();
    let wheel = Wheel {
        profile: &wp,
        side: Side::Left,
        datum_m: 0.75,
        radius_m: 0.46,
    };
    let opts = SearchOptions {
        max_depth_m: 0.025,
        patches: PatchModel::Zones,
        ..SearchOptions::default()
    };
    let (mut cases, mut two_zones, mut worst, mut worst_raw) = (0, 0, 0.0f64, 0.0f64);
    for (k, rail, shifted) in &slices {
        for (y_datum, placed, touch_z) in positions(&wheel_pts, rail, shifted) {
            let origin = placed.origin_m;
            let axle_z = touch_z - 1e-4;
            let overlap: f64 = (-1380..=1200)
                .filter_map(|i| {
                    let s = i as f64 * 5e-5;
                    let f = lerp(&wheel_pts, s)?;
                    let zr = lerp(shifted, 0.75 + s - origin)?;
                    Some((-(axle_z - (0.46 + f) - zr)).max(0.0) * 5e-5)
                })
                .sum();
            let pose = WheelsetPose::from_shift(0.0, axle_z, 0.0, 0.0);
            let ours = geometry::contact_points(&wheel, &placed, &pose, &opts);
            let (lo, hi) = (wp.curve.y_min(), wp.curve.y_max());
            let (rlo, rhi) = (rail.curve.y_min(), rail.curve.y_max());
            let dense: f64 = (0..)
                .map(|i| lo + (i as f64 + 0.5) * 1e-5)
                .take_while(|&s| s < hi)
                .filter_map(|s| {
                    let y = 0.75 + s - origin;
                    (rlo..=rhi).contains(&y).then(|| {
                        (-(axle_z - (0.46 + wp.curve.z(s)) - rail.curve.z(y))).max(0.0) * 1e-5
                    })
                })
                .sum();
            if ours.is_empty() {
                continue;
            }
            // (a zone of several minima yields its parts and itself taken as one, weighted)
            let area: f64 = ours
                .iter()
                .map(|p| {
                    let d = -p.gap_m;
                    p.weight * 4.0 / 3.0 * d * (d / p.b_curv).sqrt()
                })
                .sum();
            cases += 1;
            if ours.len() >= 2 {
                two_zones += 1;
            }
            let (e, e_raw) = (area / dense - 1.0, area / overlap - 1.0);
            worst = worst.max(e.abs());
            worst_raw = worst_raw.max(e_raw.abs());
            assert!(
                e.abs() < 0.01 && e_raw.abs() < 0.15,
                "slice {k}, datum at {y_datum:.4} m: zone area {:.4} mm² vs {:.4} mm² on the same profiles, {:.4} mm² on the raw points ({} patches)",
                area * 1e6,
                dense * 1e6,
                overlap * 1e6,
                ours.len()
            );
        }
    }
    println!(
        "UK crossing, wheel 0.1 mm into 7 slices × 25 positions ({cases} cases, {two_zones} with two zones): zone interpenetration area within {:.2} % of the dense integral on the same profiles, {:.1} % of the raw points'",
        100.0 * worst,
        100.0 * worst_raw
    );
    assert!(cases > 100 && two_zones > 0);
}
