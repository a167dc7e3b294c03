//! `rapier-rail pressure --subsurface`: the material options.

use crate::contact::subsurface::Steel;

/// The steel of `--yield-stress` and `--shear-yield` (R260 by default; k = σ_y/√3 unless
/// given).
pub fn steel_of(yield_stress: Option<f64>, shear_yield: Option<f64>) -> Result<Steel, String> {
    let mut s = yield_stress.map(Steel::from_yield).unwrap_or_default();
    if let Some(k) = shear_yield {
        s.shear_yield_pa = k;
    }
    s.validate()
        .map_err(|e| format!("invalid --yield-stress / --shear-yield: {e}"))?;
    Ok(s)
}
