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
/// or large (`1e-12`, not `0.000000000001`; `1e300`, not 301 digits).
pub fn show(v: f64) -> String {
    if v != 0.0 && v.is_finite() && !(1e-4..1e15).contains(&v.abs()) {
        format!("{v:e}")
    } else {
        v.to_string()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn budget_names_the_size() {
        assert!(check_budget("x", 1e6, "").is_ok());
        let e = check_budget("the rail window", 6.4e11, "window_m too large").unwrap_err();
        assert!(e.contains("640.000 GB") && e.contains("window_m"), "{e}");
        assert!(check_budget("x", f64::NAN, "").is_err());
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
