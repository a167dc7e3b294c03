//! Physics that is absurd must not run to exit 0: values no wheel, rail or track can have are
//! rejected with the option or the key (file and line), the value and what is expected. Each
//! case is a value that once ran to a result (the result in the comment).
#![cfg(feature = "cli")]

mod common;

use common::hostile::scratch;

#[test]
fn a_wheel_profile_file_is_taken_from_the_urdf_folder_and_checked_when_read() {
    use rapier_rail::vehicle::VehicleModel;
    let d = scratch("wheel-profile");
    let coach = std::fs::read_to_string(common::repo("urdf/coach.urdf")).unwrap();
    std::fs::copy(common::repo("tracks/profiles/S1002.csv"), d.join("own.csv")).unwrap();
    let urdf = d.join("coach.urdf");
    std::fs::write(
        &urdf,
        coach.replace("wheel_profile=\"S1002\"", "wheel_profile=\"own.csv\""),
    )
    .unwrap();
    // the tests run in the package's folder, where no own.csv is: found beside the URDF
    assert!(!std::path::Path::new("own.csv").exists());
    let v = VehicleModel::from_urdf_file(&urdf).expect("the profile beside the URDF is found");
    assert!(v
        .wheelsets
        .iter()
        .all(|w| w.wheel_profile == d.join("own.csv").display().to_string()));
    // a missing one is an error of the vehicle file when it is read, with its line
    std::fs::write(
        &urdf,
        coach.replacen("wheel_profile=\"S1002\"", "wheel_profile=\"gone.csv\"", 1),
    )
    .unwrap();
    let err = VehicleModel::from_urdf_file(&urdf).unwrap_err().to_string();
    println!("{err}");
    assert!(
        err.contains("coach.urdf:184") && err.contains("gone.csv") && err.contains("wheelset_1"),
        "{err}"
    );
}
