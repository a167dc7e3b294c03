//! Free vibration of the linear model: eigenvalues, natural frequencies, damping ratios, and a
//! label for each mode from its kinetic-energy distribution.
//!
//! The first-order form `ẏ = A y`, `y = (q, q̇)`, `A = [[0, I], [−M⁻¹K, −M⁻¹C]]`, has eigenvalues
//! `λ` (with series dampers, `y = (q, q̇, z)` and their rows, see
//! [`LinearModel::series`](super::LinearModel::series)). An underdamped mode is a complex pair `λ = −ζω ± iω√(1−ζ²)`: its natural frequency is
//! `|λ|/2π` and its damping ratio `−Re λ/|λ|`. An overdamped mode is a pair of real roots
//! `−σ₁, −σ₂` (paired by label): natural frequency `√(σ₁σ₂)/2π`, damping ratio
//! `(σ₁+σ₂)/(2√(σ₁σ₂)) > 1`.
//!
//! The label names the motion holding most of the mode's kinetic energy (`M_ii |x_i|²` summed
//! over bodies of one role and one axis), e.g. `carbody bounce`, `bogie pitch, anti-phase`,
//! `carbody lateral + roll`.

use nalgebra::{Complex, DMatrix, DVector};

use super::{Axis, Coordinate, LinearModel};
use crate::vehicle::BodyRole;

/// One mode of free vibration.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct Mode {
    /// Undamped natural frequency `|λ|/2π` \[Hz\].
    pub frequency_hz: f64,
    /// Damping ratio ζ (> 1 for an overdamped pair of real roots).
    pub damping_ratio: f64,
    /// Damped frequency `Im λ / 2π` \[Hz\] (0 when overdamped).
    pub damped_frequency_hz: f64,
    /// Motion holding most of the kinetic energy.
    pub label: String,
    /// Share of kinetic energy in the labelled motion (0–1).
    pub energy_share: f64,
    /// Eigenvalue real part [1/s] (of the slower root when overdamped).
    pub eigenvalue_re: f64,
    /// Eigenvalue imaginary part [rad/s] (≥ 0).
    pub eigenvalue_im: f64,
}

struct Root {
    lambda: Complex<f64>,
    label: String,
    share: f64,
    /// Share of kinetic energy in the running gear's lateral plane (wheelsets' and bogies'
    /// lateral and yaw motion).
    gear: f64,
    /// Share of the series dampers' strokes in the eigenvector's displacement part.
    stroke_share: f64,
}

/// Label of a first-order root that is mostly the series dampers' strokes relaxing.
pub const STROKE: &str = "series damper stroke (first order)";

/// Prefix of the hunting mode's label (see [`compute`]).
pub const HUNTING: &str = "hunting";

/// Computes the modes of a linear model, sorted by natural frequency.
pub fn compute(model: &LinearModel) -> Result<Vec<Mode>, super::eigen::NoConvergence> {
    let n = model.n_free();
    if n == 0 {
        return Ok(Vec::new());
    }
    let Some(m_inv) = model.m.clone().try_inverse() else {
        return Ok(Vec::new());
    };
    let nz = model.series.len();
    let a = state_matrix(model, &m_inv);
    let eig = super::eigen::eigenvalues(&a)?;
    let scale = eig.iter().map(|l| l.norm()).fold(0.0, f64::max).max(1.0);

    let mut roots = Vec::new();
    for lambda in eig.iter() {
        if lambda.im < -1e-9 * scale {
            continue; // the conjugate carries the mode
        }
        let full = eigenvector(&a, *lambda);
        let x = full.rows(0, n).into_owned();
        let (label, share) = label(model, &x);
        // the series dampers' strokes' share of the displacement part (all in m or rad)
        let stroke = full.rows(2 * n, nz).norm_squared();
        let stroke_share = stroke / (stroke + x.norm_squared()).max(f64::MIN_POSITIVE);
        roots.push(Root {
            lambda: *lambda,
            label,
            share,
            stroke_share,
            gear: running_gear_share(model, &x),
        });
    }

    let is_real = |r: &Root| r.lambda.im.abs() <= 1e-9 * scale.max(r.lambda.norm());
    if model.is_running() {
        mark_hunting(&mut roots, &is_real);
    }
    let mut modes = Vec::new();
    let mut reals: Vec<Root> = Vec::new();
    for r in roots {
        if is_real(&r) && r.stroke_share > 0.5 {
            // a damper's stroke relaxing behind its bushes: first order, not paired
            let rate = -r.lambda.re;
            modes.push(Mode {
                frequency_hz: rate.abs() / (2.0 * std::f64::consts::PI),
                damping_ratio: 1.0,
                damped_frequency_hz: 0.0,
                label: STROKE.to_string(),
                energy_share: r.stroke_share,
                eigenvalue_re: r.lambda.re,
                eigenvalue_im: 0.0,
            });
        } else if is_real(&r) {
            reals.push(r);
        } else {
            let w = r.lambda.norm();
            modes.push(Mode {
                frequency_hz: w / (2.0 * std::f64::consts::PI),
                damping_ratio: -r.lambda.re / w,
                damped_frequency_hz: r.lambda.im / (2.0 * std::f64::consts::PI),
                label: r.label,
                energy_share: r.share,
                eigenvalue_re: r.lambda.re,
                eigenvalue_im: r.lambda.im,
            });
        }
    }
    modes.extend(overdamped(reals));
    modes.sort_by(|a, b| a.frequency_hz.total_cmp(&b.frequency_hz));
    Ok(modes)
}

/// The overdamped modes from the real roots, paired (same label first, then by magnitude): a
/// pair s₁, s₂ is ω = √(s₁ s₂), ζ = (s₁ + s₂)/(2ω); a lone root (first-order motion) reports its
/// rate as the frequency, ζ = 1.
fn overdamped(mut reals: Vec<Root>) -> Vec<Mode> {
    let mut modes = Vec::new();
    reals.sort_by(|a, b| a.lambda.re.total_cmp(&b.lambda.re).reverse());
    let mut used = vec![false; reals.len()];
    let mut pairs = Vec::new();
    for i in 0..reals.len() {
        if used[i] {
            continue;
        }
        let partner = (i + 1..reals.len())
            .find(|&j| !used[j] && reals[j].label == reals[i].label)
            .or_else(|| (i + 1..reals.len()).find(|&j| !used[j]));
        used[i] = true;
        if let Some(j) = partner {
            used[j] = true;
            pairs.push((i, Some(j)));
        } else {
            pairs.push((i, None));
        }
    }
    for (i, j) in pairs {
        let s1 = -reals[i].lambda.re;
        let (w, zeta) = match j {
            Some(j) => {
                let s2 = -reals[j].lambda.re;
                let w = (s1 * s2).abs().sqrt();
                (
                    w,
                    if w > 0.0 {
                        (s1 + s2) / (2.0 * w)
                    } else {
                        f64::INFINITY
                    },
                )
            }
            // a lone real root (first-order motion): report its rate as the frequency, ζ = 1
            None => (s1.abs(), 1.0),
        };
        modes.push(Mode {
            frequency_hz: w / (2.0 * std::f64::consts::PI),
            damping_ratio: if zeta.is_finite() { zeta } else { 1.0 },
            damped_frequency_hz: 0.0,
            label: format!("{} (overdamped)", reals[i].label),
            energy_share: reals[i].share,
            eigenvalue_re: reals[i].lambda.re,
            eigenvalue_im: 0.0,
        });
    }
    modes
}

/// The first-order state matrix `A` of `y = (q, q̇, z)` (see the module doc).
fn state_matrix(model: &LinearModel, m_inv: &DMatrix<f64>) -> DMatrix<f64> {
    let n = model.n_free();
    let nz = model.series.len();
    let mut a = DMatrix::zeros(2 * n + nz, 2 * n + nz);
    a.view_mut((0, n), (n, n))
        .copy_from(&DMatrix::<f64>::identity(n, n));
    a.view_mut((n, 0), (n, n)).copy_from(&(-(m_inv * &model.k)));
    a.view_mut((n, n), (n, n)).copy_from(&(-(m_inv * &model.c)));
    if nz > 0 {
        // the series dampers' strokes (see `LinearModel::series`)
        a.view_mut((n, 2 * n), (n, nz))
            .copy_from(&(m_inv * &model.series.g));
        a.view_mut((2 * n, 0), (nz, n))
            .copy_from(&model.series.a_zq);
        for z in 0..nz {
            a[(2 * n + z, 2 * n + z)] = -model.series.rate[z];
        }
    }
    a
}

/// Running (wheelsets free laterally and in yaw on their linearised contact): the least damped
/// oscillating mode with at least half its kinetic energy in the running gear's lateral plane
/// is the hunting (kinematic) mode; its label becomes `hunting: …`.
fn mark_hunting(roots: &mut [Root], is_real: &impl Fn(&Root) -> bool) {
    let zeta = |r: &Root| -r.lambda.re / r.lambda.norm();
    let hunting = roots
        .iter()
        .enumerate()
        .filter(|(_, r)| !is_real(r) && r.gear >= 0.5)
        .min_by(|a, b| zeta(a.1).total_cmp(&zeta(b.1)))
        .map(|(i, _)| i);
    if let Some(i) = hunting {
        roots[i].label = format!("{HUNTING}: {}", roots[i].label);
    }
}

/// Share of kinetic energy in the wheelsets' and bogies' lateral and yaw coordinates.
fn running_gear_share(model: &LinearModel, x: &DVector<Complex<f64>>) -> f64 {
    let mut total = 0.0;
    let mut gear = 0.0;
    for (i, c) in model.free.iter().enumerate() {
        let e = model.m[(i, i)] * x[i].norm_sqr();
        total += e;
        if let Coordinate::Body { body, axis } = *c {
            if matches!(model.roles[body], BodyRole::Wheelset | BodyRole::Bogie)
                && matches!(axis, Axis::Y | Axis::Yaw)
            {
                gear += e;
            }
        }
    }
    if total > 0.0 {
        gear / total
    } else {
        0.0
    }
}

/// Eigenvector by inverse iteration on `A − μ I`, μ next to λ.
fn eigenvector(a: &DMatrix<f64>, lambda: Complex<f64>) -> DVector<Complex<f64>> {
    let n = a.nrows();
    let shift = lambda + Complex::new(1.0, 1.0) * (1e-10 * lambda.norm().max(1e-6));
    let mut b = DMatrix::<Complex<f64>>::from_fn(n, n, |r, c| Complex::new(a[(r, c)], 0.0));
    for i in 0..n {
        b[(i, i)] -= shift;
    }
    let lu = b.lu();
    let mut x = DVector::<Complex<f64>>::from_fn(n, |i, _| Complex::new(1.0 + 0.1 * i as f64, 0.3));
    for _ in 0..3 {
        match lu.solve(&x) {
            Some(y) => {
                let norm = y.norm();
                if !(norm.is_finite() && norm > 0.0) {
                    break;
                }
                x = y / Complex::new(norm, 0.0);
            }
            None => break,
        }
    }
    x
}

/// Label from the displacement part of an eigenvector.
fn label(model: &LinearModel, x: &DVector<Complex<f64>>) -> (String, f64) {
    use std::collections::HashMap;
    let mut energy: Vec<f64> = (0..x.len())
        .map(|i| model.m[(i, i)] * x[i].norm_sqr())
        .collect();
    let total: f64 = energy.iter().sum();
    if total <= 0.0 || !total.is_finite() {
        return ("undetermined".to_string(), 0.0);
    }
    for e in &mut energy {
        *e /= total;
    }
    // energy per (role, axis)
    let mut groups: HashMap<(BodyRole, Axis), f64> = HashMap::new();
    for (i, c) in model.free.iter().enumerate() {
        if let Coordinate::Body { body, axis } = *c {
            *groups.entry((model.roles[body], axis)).or_default() += energy[i];
        }
    }
    let mut ranked: Vec<((BodyRole, Axis), f64)> = groups.into_iter().collect();
    ranked.sort_by(|a, b| {
        b.1.total_cmp(&a.1)
            .then((a.0 .0 as u8, a.0 .1 as u8).cmp(&(b.0 .0 as u8, b.0 .1 as u8)))
    });
    let ((role, axis), share) = ranked[0];
    // bodies of that role moving in that axis
    let members: Vec<(usize, usize, f64)> = model
        .free
        .iter()
        .enumerate()
        .filter_map(|(i, c)| match *c {
            Coordinate::Body { body, axis: a } if a == axis && model.roles[body] == role => {
                Some((i, body, energy[i]))
            }
            _ => None,
        })
        .collect();
    let mut text = if members.len() == 1 {
        format!("{} {}", role.name(), axis.motion_name())
    } else {
        let strong: Vec<&(usize, usize, f64)> =
            members.iter().filter(|m| m.2 >= 0.2 * share).collect();
        match strong.as_slice() {
            [one] => format!("{} {}", model.body_names[one.1], axis.motion_name()),
            [a, b] => {
                let phase = (x[a.0] * x[b.0].conj()).re;
                let word = if phase >= 0.0 {
                    "in phase"
                } else {
                    "anti-phase"
                };
                format!("{}s {}, {}", role.name(), axis.motion_name(), word)
            }
            _ => format!("{}s {}", role.name(), axis.motion_name()),
        }
    };
    if let Some(((role2, axis2), share2)) = ranked.get(1).copied() {
        if share2 >= 0.25 {
            if role2 == role {
                text.push_str(&format!(" + {}", axis2.motion_name()));
            } else {
                text.push_str(&format!(" + {} {}", role2.name(), axis2.motion_name()));
            }
        }
    }
    (text, share)
}
