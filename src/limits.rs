//! Bounds on every input, checked before anything is allocated or simulated.
//!
//! A typo (`window_m = 1e9`) or a hostile file must end in an error naming the file, the line
//! and the value, not in an abort when an allocation fails or a stack overflows. Every reader
//! of the crate checks its input against these bounds first; sizes derived from several inputs
//! (the rail window's elements, a random irregularity's samples) are checked against
//! [`MEMORY_BUDGET_BYTES`] by [`check_budget`].
//!
//! The bounds are far beyond any railway input: they exist to fail fast, not to restrict use.

use std::path::Path;

/// The largest text file any reader accepts (URDF, TOML, profiles, irregularities) \[bytes\]:
/// 64 MiB (a measured irregularity at 1 cm over 100 km is about 20 MB).
pub const MAX_TEXT_BYTES: u64 = 64 << 20;

/// The deepest element nesting of an XML (URDF) file; a URDF needs 4 (robot, link, inertial,
/// mass), the parsers behind it recurse per level.
pub const MAX_XML_DEPTH: usize = 64;

/// Most attributes one XML element may have (a URDF element has a handful; 400 000 on one
/// element took the XML parsers minutes, each checked against every earlier one).
pub const MAX_XML_ATTRIBUTES: usize = 256;

/// The most XML nodes (elements, attributes' text, comments) in a URDF file.
pub const MAX_XML_NODES: u32 = 1_000_000;

/// The most points of a wheel or rail profile file (measured profiles have 100 to 2 600;
/// 130 000 zig-zagging points took 0.5 s to reject).
pub const MAX_PROFILE_POINTS: usize = 50_000;

/// The widest wheel or rail profile \[m\] (real ones span about 0.15 m; they are tabulated
/// at 0.05 mm).
pub const MAX_PROFILE_WIDTH_M: f64 = 1.0;

/// The most rows of a measured irregularity file.
pub const MAX_IRREGULARITY_ROWS: usize = 10_000_000;

/// The most segments of a track file.
pub const MAX_SEGMENTS: usize = 100_000;

/// The longest track \[m\]: 2 000 km.
pub const MAX_TRACK_LENGTH_M: f64 = 2.0e6;

/// The highest speed a scenario may run at \[km/h\]: 600, above the rail speed record of
/// 574.8 km/h (TGV V150, 3 April 2007); the wheel–rail models are not meant beyond it.
pub const MAX_SPEED_KMH: f64 = 600.0;

/// Smallest time step a run may take \[s\] (a twelfth of the step studies' 12.5 µs reference:
/// below it a run is a mistake — `dt_s = 1e-12` would take about 20 days for 5 m).
pub const MIN_DT_S: f64 = 1e-6;

/// Most time steps one run may take (about 14 h at 50 µs a step).
pub const MAX_STEPS: f64 = 1e9;

/// The most coordinates of a vehicle's linear model (6 per body, and the rail inputs): its
/// matrices are dense and its eigenvalue problems are solved in full, so time grows with the
/// cube. 600 coordinates are 100 bodies (a rake of 14 coaches of 7 bodies); at the limit the
/// modes at a speed take about 5 s and the critical-speed scan about 15 s on 2 cores, at 330
/// bodies the modes at a speed took 4 minutes, and 3 000 wheelsets aborted on a failed
/// allocation. The linear model also gives the static loads a run starts from, so one vehicle
/// of a run is bounded by it too.
pub const MAX_LINEAR_COORDINATES: usize = 600;

/// Coulomb friction of wheel and rail: below this \[–\] (dry steel about 0.6; no measured
/// wheel–rail value reaches 1; a climb at μ = 5 is not one).
pub const MAX_FRICTION: f64 = 2.0;

/// The heaviest vertical load on one wheel \[N\]: 1 MN (a 40 t axle carries 196 kN a wheel;
/// impact peaks stay within a few times that).
pub const MAX_WHEEL_LOAD_N: f64 = 1.0e6;

/// Wheel radii \[m\]: 0.05 … 1.5 (scaled rig models to the largest locomotive wheels,
/// 1.25 m; a radius of 1 µm is a unit error).
pub const WHEEL_RADIUS_M: (f64, f64) = (0.05, 1.5);

/// Young's modulus of wheel and rail \[Pa\]: 1 GPa … 1 TPa (polymers of scaled rigs to
/// hard metals; steel is 210 GPa).
pub const YOUNGS_MODULUS_PA: (f64, f64) = (1.0e9, 1.0e12);

/// A steel's yield stress in tension or shear \[Pa\]: 10 MPa … 10 GPa (rail steels are
/// 480–1 200 MPa).
pub const YIELD_STRESS_PA: (f64, f64) = (1.0e7, 1.0e10);

/// The smallest rail inclination n of 1 : n (0 excepted: the profile as given): 1 : 5 is
/// 11°, more than any rail is laid at; below it the value is read as a slope given instead of
/// n (`0.025` for 1 : 40 would lay the rail at 88.6°).
pub const MIN_RAIL_INCLINATION_N: f64 = 5.0;

/// Checks that `value` lies in `[lo, hi]` (finite); the error names `what` (an option or a
/// key), the value and the range with its `unit`.
pub fn check_range(what: &str, value: f64, (lo, hi): (f64, f64), unit: &str) -> Result<(), String> {
    if value.is_finite() && value >= lo && value <= hi {
        return Ok(());
    }
    let (lo, hi) = (show(lo), show(hi));
    Err(format!(
        "invalid {what} {}: give {lo} … {hi}{}",
        show(value),
        unit_suffix(unit)
    ))
}

/// Checks that `value` is positive and at most `hi` (finite); the error as [`check_range`]'s.
pub fn check_positive(what: &str, value: f64, hi: f64, unit: &str) -> Result<(), String> {
    if value.is_finite() && value > 0.0 && value <= hi {
        return Ok(());
    }
    Err(format!(
        "invalid {what} {}: give more than 0 and at most {}{}",
        show(value),
        show(hi),
        unit_suffix(unit)
    ))
}

/// " unit", or nothing for a dimensionless value.
fn unit_suffix(unit: &str) -> String {
    if unit.is_empty() {
        String::new()
    } else {
        format!(" {unit}")
    }
}

/// Checks a rail inclination n of 1 : n: 0 (as given) or at least [`MIN_RAIL_INCLINATION_N`].
pub fn check_rail_inclination(what: &str, n: f64) -> Result<(), String> {
    if n == 0.0 || (n.is_finite() && n >= MIN_RAIL_INCLINATION_N) {
        return Ok(());
    }
    let hint = if n > 0.0 && n < MIN_RAIL_INCLINATION_N {
        format!(
            " (a slope? 1 : 40 is given as 40; {} would be 1 : {})",
            show(n),
            show(1.0 / n)
        )
    } else {
        String::new()
    };
    Err(format!(
        "invalid {what} {}: give the n of 1 : n, at least {}, or 0 for the profile as given{hint}",
        show(n),
        show(MIN_RAIL_INCLINATION_N)
    ))
}

/// The memory the sizes derived from inputs may need together \[bytes\]: 4 GiB.
pub const MEMORY_BUDGET_BYTES: f64 = 4.0 * (1u64 << 30) as f64;

/// Checks that `bytes` (estimated from the inputs) fit in [`MEMORY_BUDGET_BYTES`]; the error
/// says what would need how much and `why` (which inputs make it large).
pub fn check_budget(what: &str, bytes: f64, why: &str) -> Result<(), String> {
    if bytes.is_finite() && bytes <= MEMORY_BUDGET_BYTES {
        Ok(())
    } else {
        Err(format!(
            "{what} would need {:.3} GB (budget {:.1} GB): {why}",
            bytes / 1e9,
            MEMORY_BUDGET_BYTES / 1e9
        ))
    }
}

/// Reads a UTF-8 text file of at most [`MAX_TEXT_BYTES`], its size checked before it is read.
pub fn read_text(path: &Path) -> std::io::Result<String> {
    use std::io::{Error, ErrorKind, Read};
    // a FIFO would block the open, a device (/dev/zero) read without end: only regular files
    if !std::fs::metadata(path)?.is_file() {
        return Err(Error::new(
            ErrorKind::InvalidInput,
            "not a regular file (a device, a pipe or a directory)",
        ));
    }
    let file = std::fs::File::open(path)?;
    let len = file.metadata()?.len();
    if len > MAX_TEXT_BYTES {
        return Err(Error::new(
            ErrorKind::InvalidData,
            format!("{len} bytes, more than the {MAX_TEXT_BYTES} bytes any input may have"),
        ));
    }
    let mut bytes = Vec::with_capacity(len as usize);
    // a file growing while read is cut at the limit, then rejected
    file.take(MAX_TEXT_BYTES + 1).read_to_end(&mut bytes)?;
    if bytes.len() as u64 > MAX_TEXT_BYTES {
        return Err(Error::new(
            ErrorKind::InvalidData,
            format!("more than the {MAX_TEXT_BYTES} bytes any input may have"),
        ));
    }
    String::from_utf8(bytes).map_err(|e| {
        Error::new(
            ErrorKind::InvalidData,
            format!(
                "not UTF-8 text (invalid byte at offset {})",
                e.utf8_error().valid_up_to()
            ),
        )
    })
}

/// A number for a message: its shortest round-trip form, in exponent notation when very small
/// or large (`1e-12`, not `0.000000000001`; `1e300`, not 301 digits; `1.5e6` from a million
/// on).
pub fn show(v: f64) -> String {
    if v != 0.0 && v.is_finite() && !(1e-4..1e6).contains(&v.abs()) {
        format!("{v:e}")
    } else {
        v.to_string()
    }
}

/// A value for a message to four significant digits: fixed between 1e-3 and 1e6, with an
/// exponent otherwise (`1621`, `2.031`, `4.341e103`).
pub fn show_short(v: f64) -> String {
    if v != 0.0 && v.is_finite() && !(1e-3..1e6).contains(&v.abs()) {
        format!("{v:.3e}")
    } else {
        let digits = if v == 0.0 || !v.is_finite() {
            0
        } else {
            (3 - v.abs().log10().floor() as i32).max(0) as usize
        };
        format!("{v:.digits$}")
    }
}

/// `file:line` for a message, or `file` alone for line 0 (a value no key of the file set).
pub(crate) fn at(file: &str, line: usize) -> String {
    match line {
        0 => file.to_string(),
        l => format!("{file}:{l}"),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn short_values_keep_four_digits() {
        assert_eq!(show_short(1621.37), "1621");
        assert_eq!(show_short(2.0312), "2.031");
        assert_eq!(show_short(4.3411e103), "4.341e103");
        assert_eq!(show_short(0.0), "0");
    }

    #[test]
    fn budget_names_the_size() {
        assert!(check_budget("x", 1e6, "").is_ok());
        let e = check_budget("the rail window", 6.4e11, "window_m too large").unwrap_err();
        assert!(e.contains("640.000 GB") && e.contains("window_m"), "{e}");
        assert!(check_budget("x", f64::NAN, "").is_err());
    }

    #[test]
    fn ranges_and_inclinations_name_the_value() {
        assert!(check_range("--load", 6e4, (0.0, MAX_WHEEL_LOAD_N), "N").is_ok());
        let e = check_positive("--load", 1e12, MAX_WHEEL_LOAD_N, "N").unwrap_err();
        assert_eq!(e, "invalid --load 1e12: give more than 0 and at most 1e6 N");
        assert!(check_positive("--load", 0.0, MAX_WHEEL_LOAD_N, "N").is_err());
        let e = check_range("--friction", 5.0, (0.0, MAX_FRICTION), "").unwrap_err();
        assert_eq!(e, "invalid --friction 5: give 0 … 2");
        assert!(check_range("x", f64::NAN, (0.0, 1.0), "").is_err());
        assert!(check_rail_inclination("rail_inclination", 40.0).is_ok());
        assert!(check_rail_inclination("rail_inclination", 0.0).is_ok());
        let e = check_rail_inclination("rail_inclination", 0.025).unwrap_err();
        assert!(e.contains("0.025") && e.contains("1 : 40"), "{e}");
        assert!(check_rail_inclination("rail_inclination", -3.0).is_err());
    }

    #[test]
    fn invalid_utf8_is_an_error() {
        let p = std::env::temp_dir().join(format!("rr-limits-{}.txt", std::process::id()));
        std::fs::write(&p, b"ok\xff\xfe").unwrap();
        let e = read_text(&p).unwrap_err().to_string();
        let _ = std::fs::remove_file(&p);
        assert!(e.contains("not UTF-8") && e.contains("offset 2"), "{e}");
    }
}
