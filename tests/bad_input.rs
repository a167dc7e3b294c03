//! Every kind of bad vehicle file gives an error naming the file, the line, the element and
//! the value — never a panic.

mod common;

use common::repo;
use rapier_rail::vehicle::{VehicleError, VehicleModel};

fn coach_text() -> String {
    std::fs::read_to_string(repo("urdf/coach.urdf")).unwrap()
}

/// Replaces `from` (which must occur exactly once) and returns the text and the 1-based line of
/// the replacement.
fn edit(from: &str, to: &str) -> (String, u32) {
    let text = coach_text();
    assert_eq!(
        text.matches(from).count(),
        1,
        "`{from}` must occur once in coach.urdf"
    );
    let at = text.find(from).unwrap();
    let line = text[..at].matches('\n').count() as u32 + 1;
    (text.replacen(from, to, 1), line)
}

/// Loads edited text and checks the message names the file, the line, the element and value.
fn expect_error(from: &str, to: &str, element: &str, value: &str) -> VehicleError {
    let (text, line) = edit(from, to);
    let err = VehicleModel::from_urdf_str(&text, "bad.urdf").expect_err("must be rejected");
    let msg = err.to_string();
    println!("{msg}");
    assert!(
        msg.contains(&format!("bad.urdf:{line}")),
        "line {line} missing from: {msg}"
    );
    assert!(
        msg.contains(&format!("<{element}>")),
        "element <{element}> missing from: {msg}"
    );
    assert!(msg.contains(value), "value `{value}` missing from: {msg}");
    assert_eq!(err.line(), Some(line));
    err
}

#[test]
fn missing_file() {
    let err = VehicleModel::from_urdf_file("urdf/does_not_exist.urdf").unwrap_err();
    let msg = err.to_string();
    assert!(matches!(err, VehicleError::Io { .. }));
    assert!(msg.contains("urdf/does_not_exist.urdf"), "{msg}");
}

#[test]
fn not_xml() {
    let err = VehicleModel::from_urdf_str("this is not XML", "bad.urdf").unwrap_err();
    assert!(matches!(err, VehicleError::Xml { line: 1, .. }), "{err}");
    let text = "<?xml version=\"1.0\"?>\n<robot name=\"x\">\n  <link name=\"a\"/>\n  <link name=\"b\" </robot>";
    let err = VehicleModel::from_urdf_str(text, "bad.urdf").unwrap_err();
    let msg = err.to_string();
    assert!(matches!(err, VehicleError::Xml { line: 4, .. }), "{msg}");
    assert!(msg.starts_with("bad.urdf:4:"), "{msg}");
}

#[test]
fn unclosed_element() {
    let (text, _) = edit(
        "    </inertial>\n    <collision name=\"shell\">",
        "    <collision name=\"shell\">",
    );
    let err = VehicleModel::from_urdf_str(&text, "bad.urdf").unwrap_err();
    assert!(matches!(err, VehicleError::Xml { .. }), "{err}");
}

#[test]
fn root_is_not_robot() {
    let err = VehicleModel::from_urdf_str("<?xml version=\"1.0\"?>\n<car name=\"x\"/>", "bad.urdf")
        .unwrap_err();
    let msg = err.to_string();
    assert!(msg.contains("bad.urdf:2") && msg.contains("<car>"), "{msg}");
}

#[test]
fn unknown_link_in_joint() {
    expect_error(
        "<child link=\"wheelset_1\"/>",
        "<child link=\"wheelset_9\"/>",
        "child",
        "wheelset_9",
    );
}

#[test]
fn unknown_link_in_suspension() {
    expect_error(
        "name=\"primary_1_left\" parent=\"bogie_front\"",
        "name=\"primary_1_left\" parent=\"bogie_middle\"",
        "rail:suspension",
        "bogie_middle",
    );
}

#[test]
fn unknown_link_in_wheelset() {
    expect_error(
        "<rail:wheelset link=\"wheelset_1\"",
        "<rail:wheelset link=\"wheelset_7\"",
        "rail:wheelset",
        "wheelset_7",
    );
}

#[test]
fn duplicate_joint_name() {
    expect_error(
        "<joint name=\"bogie_rear_free\"",
        "<joint name=\"bogie_front_free\"",
        "joint",
        "bogie_front_free",
    );
}

#[test]
fn unknown_extension_element_and_attribute() {
    expect_error(
        "<rail:wheelset link=\"wheelset_4\"",
        "<rail:wheelsett link=\"wheelset_4\"",
        "rail:wheelsett",
        "wheelsett",
    );
    expect_error(
        "name=\"primary_1_left\" parent=\"bogie_front\"",
        "name=\"primary_1_left\" kzz=\"1\" parent=\"bogie_front\"",
        "rail:suspension",
        "kzz",
    );
}

#[test]
fn unsupported_joint_type() {
    expect_error(
        "<joint name=\"wheelset_1_free\" type=\"floating\">",
        "<joint name=\"wheelset_1_free\" type=\"revolute\">",
        "joint",
        "revolute",
    );
}

#[test]
fn missing_inertial() {
    let from = "  <link name=\"bogie_front\">\n    <inertial>\n      <origin xyz=\"0 0 0\" rpy=\"0 0 0\"/>\n      <mass value=\"3100\"/>\n      <inertia ixx=\"2247\" ixy=\"0\" ixz=\"0\" iyy=\"2806\" iyz=\"0\" izz=\"5045\"/>\n    </inertial>\n";
    expect_error(from, "  <link name=\"bogie_front\">\n", "link", "missing");
}

#[test]
fn mass_not_positive() {
    expect_error(
        "<mass value=\"42400\"/>",
        "<mass value=\"0\"/>",
        "mass",
        "0",
    );
    expect_error(
        "<mass value=\"42400\"/>",
        "<mass value=\"-42400\"/>",
        "mass",
        "-42400",
    );
}

#[test]
fn inertia_not_positive_definite() {
    let from = "<inertia ixx=\"7.06e5\" ixy=\"0\" ixz=\"0\" iyy=\"2.27e6\"";
    let err = expect_error(
        from,
        "<inertia ixx=\"-7.06e5\" ixy=\"0\" ixz=\"0\" iyy=\"2.27e6\"",
        "inertia",
        "ixx=-706000",
    );
    assert!(err.to_string().contains("positive definite"));
    // positive diagonal, but the products of inertia make it indefinite
    let err = expect_error(
        from,
        "<inertia ixx=\"7.06e5\" ixy=\"3e6\" ixz=\"0\" iyy=\"2.27e6\"",
        "inertia",
        "ixy=3e6",
    );
    assert!(err.to_string().contains("positive definite"));
    // positive definite but not a rigid body (triangle inequality)
    let err = expect_error(
        from,
        "<inertia ixx=\"1e5\" ixy=\"0\" ixz=\"0\" iyy=\"2.27e6\"",
        "inertia",
        "ixx=100000",
    );
    assert!(err.to_string().contains("triangle"));
}

#[test]
fn nan_and_infinite_numbers() {
    expect_error(
        "<mass value=\"42400\"/>",
        "<mass value=\"NaN\"/>",
        "mass",
        "NaN",
    );
    expect_error(
        "child=\"wheelset_1\" xyz=\"1.35 0.813 -0.27\"\n                   kx=\"2.8e7\"",
        "child=\"wheelset_1\" xyz=\"1.35 0.813 -0.27\"\n                   kx=\"inf\"",
        "rail:suspension",
        "inf",
    );
    expect_error(
        "<origin xyz=\"0 0 1.9\" rpy=\"0 0 0\"/>",
        "<origin xyz=\"0 nan 1.9\" rpy=\"0 0 0\"/>",
        "origin",
        "nan",
    );
    expect_error(
        "<mass value=\"42400\"/>",
        "<mass value=\"4e400\"/>",
        "mass",
        "4e400",
    );
    expect_error(
        "<mass value=\"42400\"/>",
        "<mass value=\"42,400\"/>",
        "mass",
        "42,400",
    );
}

#[test]
fn negative_stiffness_or_damping() {
    let from = "name=\"primary_1_left\" parent=\"bogie_front\" child=\"wheelset_1\" xyz=\"1.35 0.813 -0.27\"\n                   kx=\"2.8e7\"";
    let to = "name=\"primary_1_left\" parent=\"bogie_front\" child=\"wheelset_1\" xyz=\"1.35 0.813 -0.27\"\n                   kx=\"-2.8e7\"";
    expect_error(from, to, "rail:suspension", "-28000000");
    let (text, _) = edit(from, from);
    let line = text[..text.find(from).unwrap()].matches('\n').count() as u32 + 1;
    let bad = text.replacen(
        "name=\"primary_1_left\" parent=\"bogie_front\" child=\"wheelset_1\" xyz=\"1.35 0.813 -0.27\"\n                   kx=\"2.8e7\" ky=\"2.8e7\" kz=\"2.8e7\" cx=\"17700\"",
        "name=\"primary_1_left\" parent=\"bogie_front\" child=\"wheelset_1\" xyz=\"1.35 0.813 -0.27\"\n                   kx=\"2.8e7\" ky=\"2.8e7\" kz=\"2.8e7\" cx=\"-17700\"",
        1,
    );
    let msg = VehicleModel::from_urdf_str(&bad, "bad.urdf")
        .unwrap_err()
        .to_string();
    assert!(
        msg.contains(&format!("bad.urdf:{line}")) && msg.contains("-17700") && msg.contains("cx"),
        "{msg}"
    );
}

#[test]
fn wheelset_without_wheel_data() {
    let err = expect_error(
        "<rail:wheelset link=\"wheelset_2\" nominal_rolling_radius=\"0.43\"",
        "<rail:wheelset link=\"wheelset_2\"",
        "rail:wheelset",
        "missing",
    );
    assert!(err.to_string().contains("nominal_rolling_radius"));
}

#[test]
fn wheelset_at_the_wrong_height() {
    expect_error(
        "<rail:wheelset link=\"wheelset_2\" nominal_rolling_radius=\"0.43\"",
        "<rail:wheelset link=\"wheelset_2\" nominal_rolling_radius=\"0.46\"",
        "rail:wheelset",
        "0.46",
    );
}

#[test]
#[cfg(feature = "cli")]
fn cli_prints_the_error_and_exits_non_zero() {
    let (text, line) = edit("<mass value=\"42400\"/>", "<mass value=\"-1\"/>");
    let dir = std::env::temp_dir().join(format!("rapier-rail-bad-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("bad.urdf");
    std::fs::write(&file, text).unwrap();
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_rapier-rail"))
        .args(["modes", file.to_str().unwrap(), "--json"])
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success());
    assert!(out.stdout.is_empty());
    assert!(
        stderr.contains(&format!("bad.urdf:{line}"))
            && stderr.contains("<mass>")
            && stderr.contains("-1"),
        "{stderr}"
    );
    assert!(!stderr.contains("panicked"), "{stderr}");
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn a_closed_output_pipe_is_no_panic() {
    // `rapier-rail … | head -1`: the reader closes the pipe before the output is written
    // (the conicity sweep takes milliseconds, the pipe's read end is dropped at once); the
    // process ends quietly instead of panicking in `println!`
    for _ in 0..3 {
        let mut child = std::process::Command::new(env!("CARGO_BIN_EXE_rapier-rail"))
            .args(["conicity", "--json"])
            .stdout(std::process::Stdio::piped())
            .stderr(std::process::Stdio::piped())
            .spawn()
            .unwrap();
        drop(child.stdout.take());
        let out = child.wait_with_output().unwrap();
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert!(!stderr.contains("panicked"), "{stderr}");
        assert!(out.status.success(), "{:?}: {stderr}", out.status);
    }
}

/// The coach's URDF with `from` (once) replaced by `to`, read: its error's text.
fn coach_error(from: &str, to: &str) -> String {
    let text = std::fs::read_to_string(repo("urdf/coach.urdf")).unwrap();
    assert_eq!(text.matches(from).count(), 1, "`{from}` must occur once");
    let edited = text.replacen(from, to, 1);
    match VehicleModel::from_urdf_str(&edited, "c.urdf") {
        Ok(_) => panic!("`{to}` must be rejected"),
        Err(e) => e.to_string(),
    }
}

#[test]
fn urdf_messages_name_the_line_and_what_is_missing() {
    // urdf-rs said only "missing field `geometry`"
    let e = coach_error(
        "<link name=\"carbody\">",
        "<link name=\"carbody\"><visual/>",
    );
    println!("{e}");
    assert!(
        e.starts_with("c.urdf:")
            && e.contains("<visual> needs a <geometry>")
            && e.contains("carbody"),
        "{e}"
    );
    let e = coach_error(
        "<link name=\"carbody\">",
        "<link name=\"carbody\"><collision><geometry/></collision>",
    );
    assert!(e.contains("needs a shape"), "{e}");
    // "the vehicle has no <rail:wheelset> element" when the namespace's URI was another
    let e = coach_error(
        "xmlns:rail=\"https://rapier-rail.org/urdf/1\"",
        "xmlns:rail=\"https://example.org/other\"",
    );
    assert!(
        e.contains("https://example.org/other")
            && e.contains("declare xmlns:rail=\"https://rapier-rail.org/urdf/1\""),
        "{e}"
    );
}

#[test]
fn a_suspended_leaf_without_rail_wheelset_is_named_as_a_missing_wheelset() {
    use rapier_rail::analytical::LinearModel;
    let text = std::fs::read_to_string(repo("urdf/coach.urdf")).unwrap();
    let line = text
        .lines()
        .find(|l| l.contains("<rail:wheelset link=\"wheelset_4\""))
        .unwrap();
    let v = VehicleModel::from_urdf_str(&text.replace(line, ""), "c.urdf").unwrap();
    let e = LinearModel::new(&v, &Default::default())
        .unwrap_err()
        .to_string();
    println!("{e}");
    assert!(
        e.contains("wheelset_4") && e.contains("<rail:wheelset link=\"wheelset_4\">"),
        "{e}"
    );
}
