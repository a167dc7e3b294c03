//! The contact search's patches solved on half-spaces, and the half-space law of a conformal
//! point for the time loop.

use crate::contact::geometry::{ContactPoint, PlacedRail, Wheel, WheelsetPose};
use crate::contact::normal::HertzContact;

use super::gap::{check_element, tangent};
use super::{
    solve_normal, solve_normal_approach, solve_normal_from, GapGrid, PressureError,
    PressureOptions, PressureSolution, ProfileGap,
};

/// The normal contact law of a point on half-spaces, in the form of a [`HertzContact`] at the
/// approach `approach_m` (the force, the equivalent ellipse of the contact area — a from its
/// length in the rolling direction, b = area / (π a) —, the largest pressure as p₀), so that
/// `at_approach` scales it as Hertz would (N ∝ δ^{3/2}). Used in the time loop for conformal
/// points, where a single Hertz ellipse is far off (see [`ConformalContact`](crate::contact::ConformalContact)).
/// `None` if the solve fails.
pub fn half_space_law(
    wheel: &Wheel,
    rail: &PlacedRail,
    pose: &WheelsetPose,
    point: &ContactPoint,
    e_star_pa: f64,
    element_m: f64,
    approach_m: f64,
) -> Option<HertzContact> {
    check_element(element_m).ok()?;
    let gap = ProfileGap::new(wheel, rail, pose, point);
    let mut reach = 1.3 * approach_m;
    for _ in 0..3 {
        let ((lo, hi), xh) = gap.extent(reach, 0.25 * element_m);
        let grid = gap.grid(
            xh + element_m,
            (lo - element_m, hi + element_m),
            element_m,
            10.0 * reach,
        );
        let s =
            solve_normal_approach(grid, approach_m, e_star_pa, &PressureOptions::default()).ok()?;
        if s.touches_edge {
            reach *= 1.8;
            continue;
        }
        if !(s.normal_force_n > 0.0) {
            return None;
        }
        let g = &s.grid;
        let (mut x0, mut x1) = (f64::INFINITY, f64::NEG_INFINITY);
        for ix in 0..g.nx {
            for iy in 0..g.ny {
                if s.pressure_pa[ix * g.ny + iy] > 0.0 {
                    let (x, _) = g.centre(ix, iy);
                    (x0, x1) = (x0.min(x), x1.max(x));
                }
            }
        }
        let a = 0.5 * (x1 - x0 + g.dx);
        let b = s.area_m2 / (std::f64::consts::PI * a);
        return Some(HertzContact {
            normal_force_n: s.normal_force_n,
            a_m: a,
            b_m: b,
            approach_m,
            p0_pa: s.p_max_pa,
            ln_a_over_b: (a / b).ln(),
        });
    }
    None
}

/// A Hertz patch of the contact search that the half-space solution is compared with (the
/// contact's [`Patch`](crate::contact::Patch) is one).
pub trait HertzPatch {
    /// Its contact point.
    fn point(&self) -> &ContactPoint;
    /// Its Hertz solution.
    fn hertz(&self) -> &HertzContact;
    /// Its normal force \[N\].
    fn normal_force_n(&self) -> f64;
}

/// A patch solved both ways: Hertz (as the time loop uses it) and on half-spaces.
#[derive(Clone, Debug, PartialEq)]
pub struct PatchPressure {
    /// The Hertz solution of the patch (of the most loaded one when several are merged).
    pub hertz: HertzContact,
    /// Indices of the contact search's patches this solution covers: Hertz patches whose
    /// interpenetration zones join are one contact on half-spaces.
    pub patches: Vec<usize>,
    /// Largest Hertz peak pressure of those patches \[Pa\].
    pub hertz_p0_pa: f64,
    /// Sum of their Hertz ellipse areas π a b \[m²\].
    pub hertz_area_m2: f64,
    /// The boundary-element solution under the same normal force.
    pub solution: PressureSolution,
    /// Lateral position of the centre of pressure in the track frame \[m\].
    pub centre_y_track_m: f64,
    /// Wall time of the solve (grid, kernel and iteration) \[s\].
    pub solve_time_s: f64,
}

/// Solves the normal problem of a patch found by the contact search, under the patch's normal
/// force, on square elements of `element_m`, in two stages: a coarse solve (elements 3 × as
/// large) over the region where the undeformed gap is below 1.3 times the Hertz approach
/// (enlarged when the contact reaches its edge), then the fine solve over the coarse contact
/// area plus a margin, started from the coarse pressure.
pub fn solve_patch(
    wheel: &Wheel,
    rail: &PlacedRail,
    pose: &WheelsetPose,
    patch: &impl HertzPatch,
    e_star_pa: f64,
    element_m: f64,
    opts: &PressureOptions,
) -> Result<PatchPressure, PressureError> {
    let gap = ProfileGap::new(wheel, rail, pose, patch.point());
    solve_group(&gap, &[patch], &[0], e_star_pa, element_m, opts)
}

/// The patches of one wheel on one rail on half-spaces: patches whose contact points lie in
/// one connected region where the undeformed gap (about the most loaded one) is below 1.3
/// times the largest Hertz approach are solved together, under their summed normal force;
/// each solution lists the patches it covers. Most loaded first.
pub fn solve_wheel(
    wheel: &Wheel,
    rail: &PlacedRail,
    pose: &WheelsetPose,
    patches: &[impl HertzPatch],
    e_star_pa: f64,
    element_m: f64,
    opts: &PressureOptions,
) -> Result<Vec<PatchPressure>, PressureError> {
    check_element(element_m)?;
    let mut order: Vec<usize> = (0..patches.len())
        .filter(|&i| patches[i].normal_force_n() > 0.0)
        .collect();
    order.sort_by(|&a, &b| {
        patches[b]
            .normal_force_n()
            .total_cmp(&patches[a].normal_force_n())
    });
    let reach = 1.3
        * patches
            .iter()
            .map(|p| p.hertz().approach_m)
            .fold(1e-7, f64::max);
    let mut done = vec![false; patches.len()];
    let mut out = Vec::new();
    for &i in &order {
        if done[i] {
            continue;
        }
        let main = &patches[i];
        let gap = ProfileGap::new(wheel, rail, pose, main.point());
        let ((lo, hi), _) = gap.extent(reach, 0.25 * element_m);
        let (ty, tz, c) = tangent(main.point());
        let mut group = vec![i];
        for &j in &order {
            if j == i || done[j] {
                continue;
            }
            let q = patches[j].point().rail_point_m;
            let eta = (q.y - c.y) * ty + (q.z - c.z) * tz;
            if eta >= lo && eta <= hi {
                group.push(j);
            }
        }
        for &j in &group {
            done[j] = true;
        }
        let members: Vec<&dyn HertzPatch> = group.iter().map(|&j| &patches[j] as _).collect();
        out.push(solve_group(
            &gap, &members, &group, e_star_pa, element_m, opts,
        )?);
    }
    Ok(out)
}

/// Solves a group of patches (the first the most loaded, whose tangent plane `gap` is about)
/// under their summed normal force: coarse, then fine over the coarse contact.
fn solve_group(
    gap: &ProfileGap,
    members: &[&dyn HertzPatch],
    indices: &[usize],
    e_star_pa: f64,
    element_m: f64,
    opts: &PressureOptions,
) -> Result<PatchPressure, PressureError> {
    check_element(element_m)?;
    let t0 = std::time::Instant::now();
    let patch = members[0];
    let load: f64 = members.iter().map(|p| p.normal_force_n()).sum();
    let reach = 1.3
        * members
            .iter()
            .map(|p| p.hertz().approach_m)
            .fold(1e-7, f64::max);
    let (coarse, reach) = coarse_solve(gap, load, reach, e_star_pa, element_m, opts)?;
    let solution = fine_solve(gap, &coarse, load, reach, e_star_pa, element_m, opts)?;
    let (ty, _, c) = tangent(patch.point());
    let centre_y_track_m = c.y + solution.centre_m.1 * ty;
    Ok(PatchPressure {
        hertz: *patch.hertz(),
        patches: indices.to_vec(),
        hertz_p0_pa: members.iter().map(|p| p.hertz().p0_pa).fold(0.0, f64::max),
        hertz_area_m2: members
            .iter()
            .map(|p| std::f64::consts::PI * p.hertz().a_m * p.hertz().b_m)
            .sum(),
        solution,
        centre_y_track_m,
        solve_time_s: t0.elapsed().as_secs_f64(),
    })
}

/// The coarse solve on elements 3 × `element_m`, over the region where the undeformed gap is
/// below `reach` (enlarged until the contact stays off the grid's edge); returns it and the
/// reach.
fn coarse_solve(
    gap: &ProfileGap,
    load: f64,
    mut reach: f64,
    e_star_pa: f64,
    element_m: f64,
    opts: &PressureOptions,
) -> Result<(PressureSolution, f64), PressureError> {
    let hc = 3.0 * element_m;
    let coarse_opts = PressureOptions {
        tolerance: opts.tolerance.max(1e-3),
        ..*opts
    };
    for _ in 0..4 {
        let ((lo, hi), xh) = gap.extent(reach, 0.25 * element_m);
        let grid = gap.grid(xh + hc, (lo - hc, hi + hc), hc, 10.0 * reach);
        let s = solve_normal(grid, load, e_star_pa, &coarse_opts)?;
        if !s.touches_edge {
            return Ok((s, reach));
        }
        reach *= 1.8;
    }
    Err(PressureError::GridTooSmall { nx: 0, ny: 0 })
}

/// The pressure of `from` at the element centres of `grid`, bilinear between `from`'s element
/// centres, zero beyond them (the weights are separable: one per row and one per column).
fn bilinear_onto(from: &PressureSolution, grid: &GapGrid) -> Vec<f64> {
    let f = &from.grid;
    // for each position, the lower neighbour's index (may be −1 or n − 1) and the weight of
    // the upper one
    let weights = |n: usize, origin: f64, step: f64, at: &dyn Fn(usize) -> f64| {
        (0..n)
            .map(|i| {
                let u = (at(i) - origin) / step;
                let lo = u.floor();
                (lo as isize, u - lo)
            })
            .collect::<Vec<_>>()
    };
    let wx = weights(grid.nx, f.x0, f.dx, &|ix| grid.centre(ix, 0).0);
    let wy = weights(grid.ny, f.y0, f.dy, &|iy| grid.centre(0, iy).1);
    let row = |i: isize| -> Option<&[f64]> {
        (i >= 0 && (i as usize) < f.nx)
            .then(|| &from.pressure_pa[i as usize * f.ny..(i as usize + 1) * f.ny])
    };
    let at = |r: Option<&[f64]>, j: isize| -> f64 {
        match r {
            Some(r) if j >= 0 && (j as usize) < r.len() => r[j as usize],
            _ => 0.0,
        }
    };
    let mut out = Vec::with_capacity(grid.nx * grid.ny);
    for &(i, fu) in &wx {
        let (r0, r1) = (row(i), row(i + 1));
        out.extend(wy.iter().map(|&(j, fv)| {
            (1.0 - fu) * ((1.0 - fv) * at(r0, j) + fv * at(r0, j + 1))
                + fu * ((1.0 - fv) * at(r1, j) + fv * at(r1, j + 1))
        }));
    }
    out
}

/// The fine solve on elements `element_m` over the coarse contact's bounding box plus a
/// margin of one coarse element, started from the coarse pressure. Where the contact reaches
/// the grid's edge, those sides are widened (by one coarse element, then two, four) and the
/// solve started again from its last pressure.
fn fine_solve(
    gap: &ProfileGap,
    coarse: &PressureSolution,
    load: f64,
    reach: f64,
    e_star_pa: f64,
    element_m: f64,
    opts: &PressureOptions,
) -> Result<PressureSolution, PressureError> {
    let hc = 3.0 * element_m;
    // the coarse contact's bounding box, one coarse element of margin
    let g = &coarse.grid;
    let (mut x0, mut x1, mut y0, mut y1) = (
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::INFINITY,
        f64::NEG_INFINITY,
    );
    for ix in 0..g.nx {
        for iy in 0..g.ny {
            if coarse.pressure_pa[ix * g.ny + iy] > 0.0 {
                let (x, y) = g.centre(ix, iy);
                (x0, x1, y0, y1) = (x0.min(x), x1.max(x), y0.min(y), y1.max(y));
            }
        }
    }
    // laterally one fine element more: there the contact's edge lies up to a coarse element
    // beyond the last coarse centre it covers (5–15 kN, 0–3 mm on S1002/UIC60: no retry)
    let mut xh = x0.abs().max(x1.abs()) + hc;
    let (mut ylo, mut yhi) = (y0 - hc - element_m, y1 + hc + element_m);
    let mut grow = hc;
    let mut last: Option<PressureSolution> = None;
    for _ in 0..4 {
        let grid = gap.grid(xh, (ylo, yhi), element_m, 10.0 * reach);
        // start from the last fine solve, or the coarse pressure, at the elements' centres
        // (bilinear between the centres, zero beyond that grid)
        let start = bilinear_onto(last.as_ref().unwrap_or(coarse), &grid);
        let solution = solve_normal_from(grid, load, e_star_pa, opts, Some(start))?;
        if !solution.touches_edge {
            return Ok(solution);
        }
        // widen the sides the contact reaches, by more each time
        let (in_x, low, high) = touched_sides(&solution);
        if in_x {
            xh += grow;
        }
        if low {
            ylo -= grow;
        }
        if high {
            yhi += grow;
        }
        grow *= 2.0;
        last = Some(solution);
    }
    let last = last.map_or((0, 0), |s| (s.grid.nx, s.grid.ny));
    Err(PressureError::GridTooSmall {
        nx: last.0,
        ny: last.1,
    })
}

/// Which edges of its grid a solution's contact reaches: (either end in x, the low y one,
/// the high y one).
fn touched_sides(s: &PressureSolution) -> (bool, bool, bool) {
    let g = &s.grid;
    let p = |ix: usize, iy: usize| s.pressure_pa[ix * g.ny + iy] > 0.0;
    let in_x = (0..g.ny).any(|iy| p(0, iy) || p(g.nx - 1, iy));
    let low = (0..g.nx).any(|ix| p(ix, 0));
    let high = (0..g.nx).any(|ix| p(ix, g.ny - 1));
    (in_x, low, high)
}
