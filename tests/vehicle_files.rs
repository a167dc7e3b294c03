//! The shipped vehicle files: plain URDF tools read them, our loader gets Table 1 out of them,
//! and `rapier-rail modes` prints the contract JSON.

mod common;

use common::{coach, repo};
use rapier_rail::vehicle::{BodyRole, VehicleModel};

#[test]
fn plain_urdf_rs_reads_the_vehicle_files() {
    for (file, links, joints) in [
        ("urdf/coach.urdf", 8, 7),
        ("urdf/two_axle_wagon.urdf", 4, 3),
        ("urdf/locomotive_co_co.urdf", 10, 9),
    ] {
        let robot = urdf_rs::read_file(repo(file)).unwrap_or_else(|e| panic!("{file}: {e}"));
        assert_eq!(robot.links.len(), links, "{file}");
        assert_eq!(robot.joints.len(), joints, "{file}");
        assert!(robot
            .joints
            .iter()
            .all(|j| j.joint_type == urdf_rs::JointType::Floating));
    }
}

#[test]
fn coach_has_table_1_values() {
    let v = coach();
    assert_eq!(v.bodies.len(), 7);
    assert_eq!(v.total_mass_kg(), 56_000.0);
    let by_role = |r: BodyRole| v.bodies_with_role(r).count();
    assert_eq!(
        (
            by_role(BodyRole::Carbody),
            by_role(BodyRole::Bogie),
            by_role(BodyRole::Wheelset)
        ),
        (1, 2, 4)
    );
    let carbody = &v.bodies[v.body_index("carbody").unwrap()];
    let i = carbody.inertia_vehicle_kg_m2();
    assert_eq!(
        (i.x_axis.x, i.y_axis.y, i.z_axis.z),
        (7.06e5, 2.27e6, 2.08e6)
    );
    assert!((carbody.com_vehicle_m().z - 1.9).abs() < 1e-12);
    let bogie = &v.bodies[v.body_index("bogie_rear").unwrap()];
    let i = bogie.inertia_vehicle_kg_m2();
    assert_eq!(
        (bogie.mass_kg, i.x_axis.x, i.y_axis.y, i.z_axis.z),
        (3100.0, 2247.0, 2806.0, 5045.0)
    );
    assert!(
        (bogie.com_vehicle_m() - rapier3d_f64::math::Vector::new(-8.75, 0.0, 0.7)).length() < 1e-12
    );
    let ws = &v.bodies[v.body_index("wheelset_4").unwrap()];
    assert!(
        (ws.com_vehicle_m() - rapier3d_f64::math::Vector::new(-10.1, 0.0, 0.43)).length() < 1e-12
    );
    assert_eq!(v.suspensions.len(), 12);
    let sec = v
        .suspensions
        .iter()
        .find(|s| s.name == "secondary_front_left")
        .unwrap();
    assert_eq!(sec.stiffness_n_per_m.to_array(), [1.45e5, 2.05e5, 1.48e5]);
    assert_eq!(sec.damping_n_s_per_m.to_array(), [3.43e5, 2.45e4, 3.16e4]);
    let prim = v
        .suspensions
        .iter()
        .find(|s| s.name == "primary_3_right")
        .unwrap();
    assert_eq!(prim.damping_n_s_per_m.to_array(), [1.77e4; 3]);
    assert_eq!(v.wheelsets.len(), 4);
    for w in &v.wheelsets {
        assert_eq!(w.nominal_rolling_radius_m, 0.43);
        assert!((w.half_tread_datum_distance_m() - 0.75).abs() < 1e-12);
        assert_eq!(w.wheel_profile, "S1002");
    }
}

#[test]
fn fixed_joints_merge_mass_properties() {
    let text = r#"<robot name="tank_wagon" xmlns:rail="https://rapier-rail.org/urdf/1">
  <link name="track"/>
  <link name="frame"><inertial><mass value="1000"/><inertia ixx="100" ixy="0" ixz="0" iyy="200" iyz="0" izz="250"/></inertial></link>
  <link name="tank"><inertial><origin xyz="0 0 0.5"/><mass value="3000"/><inertia ixx="300" ixy="0" ixz="0" iyy="600" iyz="0" izz="600"/></inertial></link>
  <link name="ws"><inertial><mass value="1000"/><inertia ixx="500" ixy="0" ixz="0" iyy="100" iyz="0" izz="500"/></inertial></link>
  <joint name="frame_free" type="floating"><parent link="track"/><child link="frame"/><origin xyz="0 0 1.0"/></joint>
  <joint name="tank_on_frame" type="fixed"><parent link="frame"/><child link="tank"/><origin xyz="2.0 0 0.5"/></joint>
  <joint name="ws_free" type="floating"><parent link="frame"/><child link="ws"/><origin xyz="0 0 -0.5"/></joint>
  <rail:wheelset link="ws" nominal_rolling_radius="0.5" flange_back_distance="1.36"/>
  <rail:suspension name="s" parent="tank" child="ws" xyz="-2 0.9 -1.0" kx="1e6" ky="1e6" kz="1e6"/>
</robot>"#;
    let v = VehicleModel::from_urdf_str(text, "tank.urdf").unwrap();
    assert_eq!(v.bodies.len(), 2, "the tank merges into the frame");
    let frame = &v.bodies[v.body_index("frame").unwrap()];
    assert_eq!(frame.mass_kg, 4000.0);
    // tank centre in the frame's link frame: (2, 0, 1.0); combined centre 3/4 of the way
    let com = frame.com_local_m;
    assert!(
        (com - rapier3d_f64::math::Vector::new(1.5, 0.0, 0.75)).length() < 1e-12,
        "{com:?}"
    );
    // parallel axis about the combined centre: frame at distance (−1.5, 0, −0.75), tank (0.5, 0, 0.25)
    let i = frame.inertia_local_kg_m2;
    let iyy = 200.0
        + 600.0
        + 1000.0 * (1.5f64.powi(2) + 0.75f64.powi(2))
        + 3000.0 * (0.5f64.powi(2) + 0.25f64.powi(2));
    assert!((i.y_axis.y - iyy).abs() < 1e-9, "{} vs {iyy}", i.y_axis.y);
    let ixz = -(1000.0 * (-1.5) * (-0.75) + 3000.0 * 0.5 * 0.25);
    assert!((i.z_axis.x - ixz).abs() < 1e-9, "{} vs {ixz}", i.z_axis.x);
    // the suspension given in the tank's frame is moved into the frame body's frame
    let s = &v.suspensions[0];
    assert_eq!(v.bodies[s.parent].name, "frame");
    assert!(
        (s.attachment_parent_m - rapier3d_f64::math::Vector::new(0.0, 0.9, -0.5)).length() < 1e-12
    );
}

#[test]
#[cfg(feature = "cli")]
fn modes_command_prints_the_contract_json() {
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_rapier-rail"))
        .args(["modes", repo("urdf/coach.urdf").to_str().unwrap(), "--json"])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let json: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let modes = json["modes"].as_array().unwrap();
    assert_eq!(modes.len(), 18, "18 free coordinates on rigid rails");
    let mut last = 0.0;
    for m in modes {
        let f = m["frequency_hz"].as_f64().unwrap();
        assert!(f >= last, "sorted by frequency");
        last = f;
        assert!(m["damping_ratio"].as_f64().unwrap() > 0.0);
        assert!(!m["label"].as_str().unwrap().is_empty());
    }
    let bounce = modes
        .iter()
        .find(|m| m["label"] == "carbody bounce")
        .unwrap();
    // closed form of the carbody on 4 secondary springs in series with the stiff primary
    let k = 4.0 * 1.48e5;
    let f_single = (k / 42_400.0f64).sqrt() / (2.0 * std::f64::consts::PI);
    let f = bounce["frequency_hz"].as_f64().unwrap();
    assert!((f / f_single - 1.0).abs() < 0.01, "{f} vs {f_single}");

    // with contact springs the wheelsets' bounce and roll join in
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_rapier-rail"))
        .args([
            "modes",
            repo("urdf/coach.urdf").to_str().unwrap(),
            "--contact-stiffness",
            "1.5e9",
            "--json",
        ])
        .output()
        .unwrap();
    let json: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(json["modes"].as_array().unwrap().len(), 26);
    assert!(json["modes"]
        .as_array()
        .unwrap()
        .iter()
        .any(|m| m["label"].as_str().unwrap().starts_with("wheelsets bounce")));
}

#[test]
fn other_vehicles_have_modes() {
    for file in ["urdf/two_axle_wagon.urdf", "urdf/locomotive_co_co.urdf"] {
        let v = VehicleModel::from_urdf_file(repo(file)).unwrap();
        let lin = rapier_rail::analytical::LinearModel::new(&v, &Default::default()).unwrap();
        let modes = lin.modes().expect("modes");
        assert_eq!(modes.len(), 6 * (v.bodies.len() - v.wheelsets.len()));
        assert!(modes
            .iter()
            .all(|m| m.frequency_hz > 0.0 && m.frequency_hz.is_finite()));
    }
}

#[test]
fn bump_stops_are_read_from_the_suspension_element_and_checked() {
    let text = std::fs::read_to_string(common::repo("urdf/coach.urdf")).expect("coach");
    let with = |attrs: &str| {
        text.replacen(
            "<rail:suspension name=\"secondary_front_left\"",
            &format!("<rail:suspension name=\"secondary_front_left\" {attrs}"),
            1,
        )
    };
    let v = VehicleModel::from_urdf_str(&with("stop_z=\"0.04\" kstop_z=\"5e6\""), "stops.urdf")
        .expect("a vehicle with a bump stop");
    let s = v
        .suspensions
        .iter()
        .find(|s| s.name == "secondary_front_left")
        .expect("element");
    let stop = s.bump_stops[2].expect("a vertical bump stop");
    assert_eq!((stop.clearance_m, stop.stiffness_n_per_m), (0.04, 5e6));
    assert!(s.bump_stops[0].is_none() && s.bump_stops[1].is_none());
    // half a stop, or a negative play, is an error naming the file, the element and the value
    let e = VehicleModel::from_urdf_str(&with("stop_y=\"0.01\""), "half.urdf")
        .expect_err("a stop without its stiffness");
    let msg = e.to_string();
    assert!(
        msg.contains("half.urdf") && msg.contains("kstop_y"),
        "{msg}"
    );
    let e = VehicleModel::from_urdf_str(&with("stop_x=\"-0.01\" kstop_x=\"1e6\""), "neg.urdf")
        .expect_err("a negative play");
    let msg = e.to_string();
    assert!(
        msg.contains("neg.urdf") && msg.contains("-0.01") && msg.contains("secondary_front_left"),
        "{msg}"
    );
}

#[test]
fn a_loaded_carbody_settles_on_its_bump_stops_as_the_closed_form_says() {
    // vertical stops on the four secondary springs: 30 mm of play, then 5 MN/m
    let text = std::fs::read_to_string(common::repo("urdf/coach.urdf")).expect("coach");
    let stops = text.replace(
        "kz=\"1.48e5\" cx=\"3.43e5\"",
        "kz=\"1.48e5\" stop_z=\"0.03\" kstop_z=\"5e6\" cx=\"3.43e5\"",
    );
    assert_eq!(stops.matches("kstop_z").count(), 4);
    let coach = VehicleModel::from_urdf_str(&stops, "stops.urdf").expect("coach with stops");
    let (extra, k, c, ks) = (2e5, 1.48e5, 0.03, 5e6);
    // four springs in parallel: 4 k d = F up to the play, then 4 (k + ks) beyond it
    let expected = c + (extra - 4.0 * k * c) / (4.0 * (k + ks));
    let settled = settled_under(&coach, extra);
    assert_eq!(settled.len(), 4);
    for (name, d) in settled {
        println!(
            "{name}: deflection {:.3} mm against {:.3} mm (without stops {:.1} mm)",
            d * 1e3,
            expected * 1e3,
            extra / (4.0 * k) * 1e3
        );
        assert!((d / expected - 1.0).abs() < 0.01);
    }
}

/// The secondary springs' deflections [m] (compression positive) of `coach` settled for 5 s on
/// level track under `extra_n` more on its carbody, ramped in over a second.
fn settled_under(coach: &VehicleModel, extra_n: f64) -> Vec<(String, f64)> {
    use rapier3d_f64::math::Vector;
    use rapier_rail::prelude::*;
    use rapier_rail::sim::BodyLoad;
    let mut world = RailWorld::new(Level, 2.5e-4).expect("world");
    let h = world
        .add_vehicle(coach, VehiclePlacement::at_m(50.0).without_colliders())
        .expect("coach");
    let load = BodyLoad {
        force_n: Vector::new(0.0, 0.0, -extra_n),
        from_s: 0.0,
        ramp_s: 1.0,
        until_s: f64::INFINITY,
    };
    world.rail.add_load(h, "carbody", load).expect("load");
    world.run_until(5.0, |_| {}).expect("stable");
    let readings = world
        .rail
        .suspension_readings(h, &world.physics.bodies)
        .expect("readings");
    let veh = world.rail.vehicle(h).expect("vehicle");
    veh.suspension()
        .iter()
        .zip(&readings)
        .map(|(e, r)| {
            (
                coach.suspensions[e.model_index].name.clone(),
                -r.deflection_m.z,
            )
        })
        .filter(|(n, _)| n.starts_with("secondary"))
        .collect()
}

#[test]
fn a_progressive_spring_table_carries_the_load_like_the_same_stiffness_with_stops() {
    // the secondary vertical spring as a table: 1.48e5 N/m over ±30 mm, then 5.148e6 N/m
    // (the bump-stop test's spring and stops in one characteristic)
    let text = std::fs::read_to_string(common::repo("urdf/coach.urdf")).expect("coach");
    let (k, c, ks) = (1.48e5, 0.03, 5e6);
    let (f1, f2) = (k * c, k * c + (k + ks) * 0.05);
    let table = format!(
        "table_z=\"-0.08:{} -0.03:{} 0:0 0.03:{f1} 0.08:{f2}\"",
        -f2, -f1
    );
    let progressive = text.replace("kz=\"1.48e5\" cx", &format!("{table} cx"));
    assert_eq!(progressive.matches("table_z").count(), 4);
    let coach = VehicleModel::from_urdf_str(&progressive, "table.urdf").expect("coach");
    // the linear model sees the slope at zero
    let s = &coach.suspensions[0];
    assert!(s.name.starts_with("secondary") && (s.stiffness_n_per_m.z - k).abs() < 1e-6);
    let extra = 2e5;
    let expected = c + (extra - 4.0 * k * c) / (4.0 * (k + ks));
    let d = settled_under(&coach, extra)[0].1;
    println!(
        "table: deflection {:.3} mm against {:.3} mm",
        d * 1e3,
        expected * 1e3
    );
    assert!((d / expected - 1.0).abs() < 0.01);
    // both attributes at once, or a table off the origin, name the file and the attribute
    let both = text.replacen(
        "kz=\"1.48e5\" cx",
        "kz=\"1.48e5\" table_z=\"0:0 1:1\" cx",
        1,
    );
    let msg = VehicleModel::from_urdf_str(&both, "both.urdf")
        .expect_err("both")
        .to_string();
    assert!(
        msg.contains("both.urdf") && msg.contains("table_z"),
        "{msg}"
    );
    let off = text.replacen("kz=\"1.48e5\" cx", "table_z=\"0:5 1:6\" cx", 1);
    let msg = VehicleModel::from_urdf_str(&off, "off.urdf")
        .expect_err("off the origin")
        .to_string();
    assert!(msg.contains("off.urdf") && msg.contains("0:0"), "{msg}");
}
