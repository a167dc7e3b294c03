//! The wheelsets' contact evaluated on rayon's pool gives the run of the same evaluation one
//! wheelset after another, to the bit, on rigid and on flexible rails.

mod common;

use rapier_rail::prelude::*;

/// Every wheel's vertical force at every step of 0.5 s of the coach at 120 km/h over a
/// 5 mm, 3 m dip 11 m ahead (the front wheelsets bounce on it: the contacts differ).
fn wheel_loads(flexible: bool, parallel: bool) -> Vec<u64> {
    let dip = CosineDip {
        start_m: 11.0,
        length_m: 3.0,
        depth_m: 0.005,
    };
    let mut track = Track::straight(dip);
    if flexible {
        track = track.with_flexible_rails(FlexibleTrackConfig::default());
    }
    let system = RailSystem::builder(track)
        .parallel_contact(parallel)
        .build();
    let mut world = RailWorld::from_system(system, 2.5e-4).expect("valid step");
    let h = world
        .add_vehicle(
            &common::coach(),
            VehiclePlacement::at_m(0.0).speed_kmh(120.0),
        )
        .expect("coach inserts");
    let mut loads = Vec::new();
    world
        .run_until(0.5, |world| {
            let v = world.rail.vehicle(h).expect("vehicle");
            for ws in v.contact_wheelsets() {
                loads.extend(ws.wheel_loads_n().map(f64::to_bits));
            }
        })
        .expect("stable run");
    loads
}

#[test]
fn contact_on_the_pool_is_the_sequential_run_to_the_bit() {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(2)
        .build()
        .expect("pool");
    for flexible in [false, true] {
        let (seq, par) =
            pool.install(|| (wheel_loads(flexible, false), wheel_loads(flexible, true)));
        assert_eq!(seq.len(), par.len());
        assert!(seq.len() > 8 * 1000, "{} values", seq.len());
        let differ = seq.iter().zip(&par).filter(|(a, b)| a != b).count();
        assert_eq!(
            differ,
            0,
            "flexible {flexible}: {differ} of {} differ",
            seq.len()
        );
        // the dip moved the loads (the comparison is of a run with something in it)
        let f = |b: &u64| f64::from_bits(*b);
        let (lo, hi) = seq
            .iter()
            .map(f)
            .fold((f64::MAX, f64::MIN), |(l, h), x| (l.min(x), h.max(x)));
        assert!(hi - lo > 5e3, "loads {lo} … {hi} N");
    }
}
