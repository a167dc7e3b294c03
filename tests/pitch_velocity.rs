//! A given rotation rate of the wheelset about its axle (`--pitch-velocity`, and
//! `WheelsetOnRails::pitch_velocity_rad_s`): free rolling by default, traction and braking
//! as a rate above or below it.

mod common;

fn patch(args: &[&str]) -> serde_json::Value {
    let (ok, out, err) =
        common::run_cli(&[&["contact", "--load", "50000", "--json"][..], args].concat());
    assert!(ok, "{err}");
    let json: serde_json::Value = serde_json::from_str(&out).unwrap();
    json["wheels"][0]["patches"][0].clone()
}

#[test]
fn the_pitch_velocity_sets_the_longitudinal_creepage() {
    let (v, r0) = (30.0, 0.46);
    let free = patch(&[]);
    // free rolling given explicitly: the same patch
    let same = patch(&["--pitch-velocity", &format!("{}", v / r0)]);
    let f = |p: &serde_json::Value, k: &str| p[k].as_f64().unwrap();
    for k in [
        "creepage_x",
        "creepage_y",
        "spin_1pm",
        "creep_force_x_n",
        "normal_force_n",
    ] {
        assert!(
            (f(&free, k) - f(&same, k)).abs() <= 1e-9 * f(&free, k).abs().max(1e-9),
            "{k}"
        );
    }
    // turning 1e-3 faster: the wheel's surface runs back at ω r, the creepage (V − ω r)/V
    // falls by 1e-3 r/r0, and the rail drives the wheel forward
    let eps = 1e-3;
    let faster = patch(&["--pitch-velocity", &format!("{}", (1.0 + eps) * v / r0)]);
    let r = f(&free, "rolling_radius_m");
    let change = f(&faster, "creepage_x") - f(&free, "creepage_x");
    assert!((change / (-eps * r / r0) - 1.0).abs() < 1e-3, "{change}");
    assert!(f(&faster, "creep_force_x_n") > f(&free, "creep_force_x_n"));
    // braking hard: sliding back at the friction limit
    let locked = patch(&["--pitch-velocity", "0"]);
    let mu_n = 0.3 * f(&locked, "normal_force_n");
    assert!(
        (f(&locked, "creep_force_x_n") + mu_n).abs() < 0.02 * mu_n,
        "{locked}"
    );
    // a rate no wheel turns at is refused
    let (ok, _, err) = common::run_cli(&["contact", "--load", "50000", "--pitch-velocity", "5e3"]);
    assert!(!ok && err.contains("--pitch-velocity"), "{err}");
}

#[test]
fn pressure_takes_the_pitch_velocity_into_the_exact_tangential_solution() {
    let run = |pitch: &str| {
        let (ok, out, err) = common::run_cli(&[
            "pressure",
            "--load",
            "10000",
            "--grid",
            "4e-4",
            "--tangential",
            "--json",
            "--pitch-velocity",
            pitch,
        ]);
        assert!(ok, "{err}");
        let json: serde_json::Value = serde_json::from_str(&out).unwrap();
        json["wheels"][0]["patches"][0]["tangential"]["creep_force_x_n"]
            .as_f64()
            .unwrap()
    };
    // driving (faster) pushes the wheel forward, braking (slower) back
    let (drive, brake) = (
        run(&format!("{}", 1.002 * 30.0 / 0.46)),
        run(&format!("{}", 0.998 * 30.0 / 0.46)),
    );
    assert!(drive > 0.0 && brake < 0.0, "{drive} {brake}");
}
