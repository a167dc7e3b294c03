//! Measured irregularity files: `distance, value` rows.

use std::path::Path;

use super::{IrregularityError, Profile1d};

/// Reads a measured profile: CSV lines `distance, value` (value × scale in metres), `#`
/// comments and one header line allowed, distances strictly ascending.
pub fn read_profile(path: &Path, scale: f64) -> Result<Profile1d, IrregularityError> {
    let file = path.display().to_string();
    let text = crate::limits::read_text(path).map_err(|source| IrregularityError::Io {
        file: file.clone(),
        source,
    })?;
    let mut x = Vec::new();
    let mut v = Vec::new();
    let mut header_seen = false;
    for (i, line) in text.lines().enumerate() {
        let fail = |problem: String| IrregularityError::Format {
            file: file.clone(),
            line: i + 1,
            problem,
        };
        let t = line.split('#').next().unwrap_or("").trim();
        if t.is_empty() {
            continue;
        }
        let cols: Vec<&str> = t
            .split(|c: char| c == ',' || c == ';' || c.is_whitespace())
            .filter(|s| !s.is_empty())
            .collect();
        let nums: Option<Vec<f64>> = cols.iter().map(|c| c.parse::<f64>().ok()).collect();
        let Some(nums) = nums else {
            if x.is_empty() && !header_seen {
                header_seen = true;
                continue;
            }
            return Err(fail(format!("not two numbers: `{t}`")));
        };
        if nums.len() < 2 {
            return Err(fail(format!("expected distance and value, got `{t}`")));
        }
        let (d, val) = (nums[0], nums[1] * scale);
        if !(d.is_finite() && val.is_finite()) {
            return Err(fail(format!("non-finite number in `{t}`")));
        }
        if let Some(&last) = x.last() {
            if !(d > last) {
                return Err(fail(format!(
                    "distance {d} m does not increase (previous {last} m)"
                )));
            }
        }
        if x.len() >= crate::limits::MAX_IRREGULARITY_ROWS {
            return Err(fail(format!(
                "more than {} rows",
                crate::limits::MAX_IRREGULARITY_ROWS
            )));
        }
        x.push(d);
        v.push(val);
    }
    if x.len() < 2 {
        return Err(IrregularityError::Format {
            file,
            line: 0,
            problem: "fewer than two points".into(),
        });
    }
    Ok(Profile1d::from_points(x, v))
}
