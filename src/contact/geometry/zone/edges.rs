//! The edges of an interpenetration zone (where the gap along the wheel turns clear) and the
//! saddle between two of its minima.

use super::super::slice::brent;
use super::{EDGE_FIRST_STEP_M, EDGE_MAX_STEP_M, EDGE_TOLERANCE_M, EDGE_WARM_STEP_M};

/// A slice with no rail under it (a NaN gap) counts as clear.
fn clear(g: f64) -> bool {
    !(g < 0.0)
}

/// A gap as a number (NaN, no rail under the slice: 0).
pub(super) fn num(g: f64) -> f64 {
    if g.is_nan() {
        0.0
    } else {
        g
    }
}

/// Steps from `from` (inside the zone) in direction `dir` by `h0`, the step multiplied by
/// `grow` (growing by at most [`EDGE_MAX_STEP_M`]), until clear: the last inside and first
/// clear place and gap, or None if still inside at `limit`.
fn march_out(
    f: &dyn Fn(f64) -> f64,
    from: (f64, f64),
    dir: f64,
    limit: f64,
    h0: f64,
    grow: f64,
) -> Option<(f64, f64, f64, f64)> {
    let (mut inside, mut g_in) = from;
    let mut h = h0;
    loop {
        let s = from.0 + dir * h;
        if dir * (s - limit) >= 0.0 {
            let g = f(limit);
            return clear(g).then_some((inside, g_in, limit, num(g)));
        }
        let g = f(s);
        if clear(g) {
            return Some((inside, g_in, s, num(g)));
        }
        (inside, g_in) = (s, g);
        h = (grow * h).min(h + EDGE_MAX_STEP_M);
    }
}

/// Where the interpenetration ends, going from the penetrating minimum at `s0` in direction
/// `dir` (±1) up to the wheel profile's end `limit`; `guess` is where it ended at the last
/// evaluation (the search starts there, with small steps).
/// Returns the edge and the gap's slope there (|dg/ds|; infinite at the profile's end).
#[inline]
pub(super) fn edge(
    f: &dyn Fn(f64) -> f64,
    s0: f64,
    dir: f64,
    limit: f64,
    guess: Option<f64>,
) -> (f64, f64) {
    let (mut inside, mut g_in, mut outside, mut g_out);
    let guess = guess.filter(|&s| dir * (s - s0) > 0.0 && dir * (s - limit) <= 0.0);
    let bracket = match guess.map(|s1| (s1, f(s1))) {
        Some((s1, g1)) if clear(g1) => {
            // step back towards the minimum until inside
            (outside, g_out) = (s1, num(g1));
            let mut h = EDGE_WARM_STEP_M;
            loop {
                let s = s1 - dir * h;
                if dir * (s - s0) <= 0.0 {
                    (inside, g_in) = (s0, f(s0));
                    break;
                }
                let g = f(s);
                if !clear(g) {
                    (inside, g_in) = (s, g);
                    break;
                }
                (outside, g_out) = (s, num(g));
                h = (4.0 * h).min(h + EDGE_MAX_STEP_M);
            }
            Some((inside, g_in, outside, g_out))
        }
        Some((s1, g1)) => march_out(f, (s1, g1), dir, limit, EDGE_WARM_STEP_M, 4.0),
        None => march_out(f, (s0, f(s0)), dir, limit, EDGE_FIRST_STEP_M, 2.0),
    };
    let Some(b) = bracket else {
        return (limit, f64::INFINITY);
    };
    (inside, g_in, outside, g_out) = b;
    // Illinois on [inside, outside] (the raw gaps kept for the slope)
    let (mut raw_in, mut raw_out) = (g_in, g_out);
    let mut side = 0i8;
    for _ in 0..60 {
        if (outside - inside).abs() < EDGE_TOLERANCE_M {
            break;
        }
        // the secant's point, or the middle where it would not narrow the bracket (a clear
        // end at exactly zero: a slice without rail under it counts as zero)
        let secant = (inside * g_out - outside * g_in) / (g_out - g_in);
        let (a, b) = (inside.min(outside), inside.max(outside));
        let s = if g_out - g_in > 0.0 && secant > a && secant < b {
            secant
        } else {
            0.5 * (inside + outside)
        };
        let g = f(s);
        if !clear(g) {
            inside = s;
            g_in = g;
            raw_in = g;
            if side == -1 {
                g_out *= 0.5;
            }
            side = -1;
        } else {
            outside = s;
            g_out = num(g);
            raw_out = g_out;
            if side == 1 {
                g_in *= 0.5;
            }
            side = 1;
        }
    }
    let slope = if outside != inside {
        ((raw_out - raw_in) / (outside - inside)).abs()
    } else {
        f64::INFINITY
    };
    (0.5 * (inside + outside), slope)
}

/// The highest gap between two minima at `a` < `b` (place, gap): the best of five samples,
/// refined by Brent's method between its neighbours (to 1 µm on the wheel profile: the
/// saddle's level decides how a zone is shared, so it must move smoothly with the pose).
#[inline]
pub(super) fn saddle(g: &dyn Fn(f64) -> f64, a: f64, b: f64) -> (f64, f64) {
    let h = (b - a) / 6.0;
    let best = (1..6)
        .map(|k| a + h * k as f64)
        .map(|s| (s, g(s)))
        .fold((a, f64::NEG_INFINITY), |x, y| if y.1 > x.1 { y } else { x });
    if !best.1.is_finite() {
        return best;
    }
    let (x, (neg, ())) = brent(|s| (-g(s), ()), best.0 - h, best.0 + h, 1e-6, 30);
    if -neg > best.1 {
        (x, -neg)
    } else {
        best
    }
}

/// The saddle between minima at `a` < `b` followed from its last place `q`: the vertex of the
/// parabola through the gap at `q` and 0.1 mm either side (its level is exact to the square of
/// the vertex's error, and moves smoothly with the pose), or None where the gap is not concave
/// there or the vertex lies beyond one step (then the full search, [`saddle`]).
#[inline]
pub(super) fn saddle_near(g: &dyn Fn(f64) -> f64, a: f64, b: f64, q: f64) -> Option<(f64, f64)> {
    let h = SADDLE_STEP_M.min(0.25 * (q - a)).min(0.25 * (b - q));
    if !(h > 0.0) {
        return None;
    }
    let (gm, g0, gp) = (g(q - h), g(q), g(q + h));
    let curv = gp - 2.0 * g0 + gm;
    if !(curv < 0.0) {
        return None;
    }
    let ds = -0.5 * h * (gp - gm) / curv;
    if !(ds.abs() <= h) {
        return None;
    }
    let s = q + ds;
    let gs = g(s);
    Some(if gs >= g0 { (s, gs) } else { (q, g0) })
}

/// The step of [`saddle_near`]'s parabola \[m\].
const SADDLE_STEP_M: f64 = 1e-4;

#[cfg(test)]
mod tests {
    use super::{edge, saddle, saddle_near};

    #[test]
    fn a_followed_saddle_is_the_searched_one() {
        // g(s) = 1e-5 − 0.5 (s − c)² (per metre): the saddle at c, level 1e-5
        for c in [1e-3, 1.05e-3, 0.97e-3] {
            let g = |s: f64| 1e-5 - 0.5 * (s - c) * (s - c) + 3.0 * (s - c).powi(3);
            let full = saddle(&g, 0.0, 2e-3);
            let near = saddle_near(&g, 0.0, 2e-3, 1e-3).expect("concave");
            assert!((near.1 - full.1).abs() < 1e-13, "{near:?} {full:?}");
            assert!((near.0 - c).abs() < 1e-6, "{near:?}");
        }
        // a convex gap there: no saddle to follow
        let convex = |s: f64| (s - 1e-3) * (s - 1e-3);
        assert!(saddle_near(&convex, 0.0, 2e-3, 1e-3).is_none());
    }

    #[test]
    fn edges_and_saddles_of_a_known_gap() {
        // g(s) = s² − 1 (per mm): edges at ±1 mm, slope 2e-3 per metre of s there
        let g = |s: f64| (s * 1e3).powi(2) * 1e-6 - 1e-6;
        for guess in [None, Some(0.9e-3), Some(1.2e-3), Some(3e-3)] {
            let (r, slope) = edge(&g, 0.0, 1.0, 0.05, guess);
            assert!((r - 1e-3).abs() < 1e-6, "{guess:?}: {r}");
            assert!((slope / 2e-3 - 1.0).abs() < 1e-2, "{slope}");
            let (l, _) = edge(&g, 0.0, -1.0, -0.05, guess.map(|x| -x));
            assert!((l + 1e-3).abs() < 1e-6, "{guess:?}: {l}");
        }
        // still inside at the profile's end: the end, no slope
        assert_eq!(edge(&g, 0.0, 1.0, 0.5e-3, None), (0.5e-3, f64::INFINITY));
        // no rail beyond 0.8 mm (NaN): clear there
        let cut = |s: f64| if s > 0.8e-3 { f64::NAN } else { g(s) };
        let (r, _) = edge(&cut, 0.0, 1.0, 0.05, None);
        assert!((r - 0.8e-3).abs() < 2e-6, "{r}");
        // the highest gap between two minima of g(s) = −cos(2π s / 4 mm): at 2 mm, +1
        let w = |s: f64| -(2.0 * std::f64::consts::PI * s / 4e-3).cos() * 1e-5;
        let (x, top) = saddle(&w, 0.0, 4e-3);
        assert!(
            (x - 2e-3).abs() < 2e-6 && (top - 1e-5).abs() < 1e-12,
            "{x} {top}"
        );
    }
}
