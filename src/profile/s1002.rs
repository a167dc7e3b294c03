//! EN 13715 S1002 wheel profile, from the standard's piecewise definition (sections A–H:
//! lines, circular arcs and polynomials in S \[mm\] giving F \[mm\]).

use super::CurvePoint;

// Section bounds [mm] and coefficients, EN 13715.
const B_HG: f64 = -62.764705882;
const B_GF: f64 = -49.662510381;
const B_FE: f64 = -39.764473993;
const B_ED: f64 = -38.426669071;
const B_DC: f64 = -35.0;
const B_CB: f64 = -26.0;
const B_BA: f64 = 32.15796;
const AA: f64 = 1.364_323_64;
const BA: f64 = 0.066_666_667;
const B_POLY: [f64; 9] = [
    0.0,
    -3.358_537_058e-2,
    1.565_681_624e-3,
    -2.810_427_944e-5,
    5.844_240_864e-8,
    -1.562_379_023e-8,
    5.309_217_349e-15,
    -5.957_839_843e-12,
    2.646_656_573e-13,
];
const C_POLY: [f64; 8] = [
    -4.320_221_063e3,
    -1.038_384_026e3,
    -1.065_501_873e2,
    -6.051_367_875,
    -2.054_332_446e-1,
    -4.169_739_389e-3,
    -4.687_195_829e-5,
    -2.252_755_54e-7,
];
const AD: f64 = 16.446;
const BD: f64 = 13.0;
const CD: f64 = 26.210_665;
const AE: f64 = 93.576_667_419;
const BE: f64 = 2.747_477_419;
const AF: f64 = 8.834_924_13;
const BF: f64 = 20.0;
const CF: f64 = 58.558_326_413;
const AG: f64 = 16.0;
const BG: f64 = 12.0;
const CG: f64 = 55.0;
const AH: f64 = 9.519_259_302;
const BH: f64 = 20.5;
const CH: f64 = 49.5;

/// Lower end of the definition \[mm\] (flange back).
pub const S_MIN_MM: f64 = -70.0;
/// Upper end of the definition \[mm\] (field side).
pub const S_MAX_MM: f64 = 60.0;

fn poly(c: &[f64], s: f64) -> (f64, f64, f64) {
    let (mut f, mut d, mut dd) = (0.0, 0.0, 0.0);
    for (k, &ck) in c.iter().enumerate().rev() {
        dd = dd * s + 2.0 * d;
        d = d * s + f;
        f = f * s + ck;
        let _ = k;
    }
    (f, d, dd)
}

/// `F = A ± sqrt(R² − (S + C)²)` with derivatives.
fn arc(a: f64, r: f64, c: f64, s: f64, sign: f64) -> (f64, f64, f64) {
    let u = s + c;
    let q = (r * r - u * u).max(1e-12);
    let sq = q.sqrt();
    (a + sign * sq, -sign * u / sq, -sign * r * r / (q * sq))
}

/// F, dF/dS and d²F/dS² at S, all in millimetres.
pub fn eval_mm(s: f64) -> (f64, f64, f64) {
    if s < B_HG {
        arc(AH, BH, CH, s, 1.0)
    } else if s < B_GF {
        arc(AG, BG, CG, s, 1.0)
    } else if s < B_FE {
        arc(AF, BF, CF, s, 1.0)
    } else if s < B_ED {
        (-AE - BE * s, -BE, 0.0)
    } else if s < B_DC {
        arc(AD, BD, CD, s, -1.0)
    } else if s < B_CB {
        poly(&C_POLY, s)
    } else if s < B_BA {
        poly(&B_POLY, s)
    } else {
        (AA - BA * s, -BA, 0.0)
    }
}

/// The same in metres: (F \[m\], dF/ds, d²F/ds² [1/m]) at s \[m\].
pub fn eval(s_m: f64) -> CurvePoint {
    let (f, d, dd) = eval_mm(s_m * 1e3);
    CurvePoint {
        z: f * 1e-3,
        dz: d,
        ddz: dd * 1e3,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn s1002_is_continuous_at_section_bounds() {
        for b in [
            -62.764705882,
            -49.662510381,
            -39.764473993,
            -38.426669071,
            -35.0,
            -26.0,
            32.15796,
        ] {
            let (l, _, _) = eval_mm(b - 1e-9);
            let (r, _, _) = eval_mm(b + 1e-9);
            assert!((l - r).abs() < 2e-4, "jump {} at {b}", l - r);
        }
        // flange tip F = 28 mm at S = −55 and tread datum F ≈ 0 at S = 0
        assert!((eval_mm(-55.0).0 - 28.0).abs() < 1e-9);
        assert!(eval_mm(0.0).0.abs() < 1e-12);
    }

    #[test]
    fn s1002_derivatives_match_finite_differences() {
        for k in 0..260 {
            let s = -69.0 + k as f64 * 0.5 + 0.013;
            let h = 1e-5;
            let (f0, d, dd) = eval_mm(s);
            let (fp, dp, _) = eval_mm(s + h);
            let (fm, dm, _) = eval_mm(s - h);
            let _ = f0;
            assert!(
                ((fp - fm) / (2.0 * h) - d).abs() < 1e-5 * (1.0 + d.abs()),
                "F' at {s}"
            );
            assert!(
                ((dp - dm) / (2.0 * h) - dd).abs() < 1e-4 * (1.0 + dd.abs()),
                "F'' at {s}"
            );
        }
    }
}
