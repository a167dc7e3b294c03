//! Nonlinear characteristics of a suspension axis: piecewise-linear force tables and bump
//! stops (see the [parent module](super) for how an element combines them).

/// A piecewise-linear characteristic along one axis of an element: force against deflection
/// (a progressive spring) or against deflection rate (a damper with blow-off), linear between
/// its points and along its end segments beyond them, through (0, 0): the force relative to
/// the rest geometry, the preload added as for a linear element. The linear model takes its
/// slope at zero (the mean of the two segments meeting there).
#[derive(Clone, Debug, PartialEq)]
pub struct Characteristic {
    points: Vec<(f64, f64)>,
}

impl Characteristic {
    /// A characteristic through `points` (x, force): at least two, finite, x strictly
    /// increasing, one of them (0, 0). The error says which rule failed.
    pub fn new(points: Vec<(f64, f64)>) -> Result<Self, String> {
        if points.len() < 2 {
            return Err("needs at least two points".into());
        }
        if let Some(p) = points
            .iter()
            .find(|p| !(p.0.is_finite() && p.1.is_finite()))
        {
            return Err(format!("point {}:{} is not finite", p.0, p.1));
        }
        if let Some(w) = points.windows(2).find(|w| w[1].0 <= w[0].0) {
            return Err(format!("points must increase: {} after {}", w[1].0, w[0].0));
        }
        if !points.iter().any(|p| p.0 == 0.0 && p.1 == 0.0) {
            return Err("must pass through 0:0 (the rest geometry; the preload is added)".into());
        }
        Ok(Self { points })
    }

    /// The segment index for `x`: the last segment whose start is at or below it, clamped.
    #[inline]
    fn segment(&self, x: f64) -> usize {
        let n = self.points.len();
        self.points[1..n - 1].partition_point(|p| p.0 <= x)
    }

    /// The force at `x` \[N\].
    #[inline]
    pub fn value(&self, x: f64) -> f64 {
        let i = self.segment(x);
        let ((x0, f0), (x1, f1)) = (self.points[i], self.points[i + 1]);
        f0 + (f1 - f0) * (x - x0) / (x1 - x0)
    }

    /// The slope at zero, the mean of the segments meeting there [N per unit of x].
    pub fn slope_at_zero(&self) -> f64 {
        let slope = |i: usize| {
            let ((x0, f0), (x1, f1)) = (self.points[i], self.points[i + 1]);
            (f1 - f0) / (x1 - x0)
        };
        let n = self.points.len();
        match self.points.iter().position(|p| p.0 == 0.0) {
            Some(0) => slope(0),
            Some(k) if k == n - 1 => slope(n - 2),
            Some(k) => 0.5 * (slope(k - 1) + slope(k)),
            None => slope(self.segment(0.0)),
        }
    }

    /// ∫₀ˣ f, the potential energy of a force–deflection characteristic \[J\].
    pub fn energy_j(&self, x: f64) -> f64 {
        // the integral from 0 of a piecewise-linear function: trapezoids over the nodes
        // between 0 and x, then the part segment
        let (lo, hi, sign) = if x >= 0.0 {
            (0.0, x, 1.0)
        } else {
            (x, 0.0, -1.0)
        };
        let mut nodes: Vec<f64> = vec![lo];
        nodes.extend(
            self.points
                .iter()
                .map(|p| p.0)
                .filter(|&v| v > lo && v < hi),
        );
        nodes.push(hi);
        let sum: f64 = nodes
            .windows(2)
            .map(|w| 0.5 * (self.value(w[0]) + self.value(w[1])) * (w[1] - w[0]))
            .sum();
        // ∫₀ˣ = −∫ₓ⁰ for x < 0
        sign * sum
    }
}

/// A bump stop along one axis of an element: free play either side, then a stiffness.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BumpStop {
    /// Free play either side of the rest geometry \[m\].
    pub clearance_m: f64,
    /// Stiffness once the play is taken up [N/m].
    pub stiffness_n_per_m: f64,
}

impl BumpStop {
    /// The stop's force on the parent along its axis at deflection `d_m` \[N\] (zero within
    /// the play).
    #[inline]
    pub fn force_n(&self, d_m: f64) -> f64 {
        let over = d_m.abs() - self.clearance_m;
        if over > 0.0 {
            self.stiffness_n_per_m * over * d_m.signum()
        } else {
            0.0
        }
    }

    /// The stop's potential energy at deflection `d_m` \[J\].
    #[inline]
    pub fn energy_j(&self, d_m: f64) -> f64 {
        let over = (d_m.abs() - self.clearance_m).max(0.0);
        0.5 * self.stiffness_n_per_m * over * over
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn characteristic_interpolates_extrapolates_and_derives_from_its_energy() {
        // progressive: 1e5 N/m to ±20 mm, then 4e5 N/m
        let t = Characteristic::new(vec![
            (-0.02, -2000.0),
            (0.0, 0.0),
            (0.02, 2000.0),
            (0.04, 10000.0),
        ])
        .expect("valid");
        assert!((t.value(0.01) - 1000.0).abs() < 1e-9);
        assert!((t.value(0.03) - 6000.0).abs() < 1e-9);
        // beyond the ends along the end segments
        assert!((t.value(0.05) - 14000.0).abs() < 1e-9);
        assert!((t.value(-0.03) + 3000.0).abs() < 1e-9);
        assert!((t.slope_at_zero() - 1e5).abs() < 1e-6);
        // ½ k x² up to 20 mm, then plus the trapezoid
        assert!((t.energy_j(0.02) - 0.5 * 1e5 * 0.02 * 0.02).abs() < 1e-9);
        assert!((t.energy_j(0.03) - (20.0 + 0.5 * (2000.0 + 6000.0) * 0.01)).abs() < 1e-9);
        for x in [-0.03, -0.01, 0.015, 0.025, 0.045] {
            let h = 1e-7;
            let dv = (t.energy_j(x + h) - t.energy_j(x - h)) / (2.0 * h);
            assert!(
                (dv - t.value(x)).abs() < 1e-3,
                "{x}: {dv} vs {}",
                t.value(x)
            );
        }
        for bad in [
            vec![(0.0, 0.0)],
            vec![(0.0, 0.0), (0.0, 1.0)],
            vec![(0.0, 1.0), (1.0, 2.0)],
            vec![(0.0, 0.0), (f64::NAN, 2.0)],
        ] {
            assert!(Characteristic::new(bad).is_err());
        }
    }

    #[test]
    fn bump_stop_is_free_then_stiff_either_side_and_derives_from_its_energy() {
        let s = BumpStop {
            clearance_m: 0.01,
            stiffness_n_per_m: 2e6,
        };
        assert_eq!(s.force_n(0.0), 0.0);
        assert_eq!(s.force_n(0.009), 0.0);
        assert_eq!(s.force_n(-0.0099), 0.0);
        assert!((s.force_n(0.015) - 2e6 * 0.005).abs() < 1e-9);
        assert!((s.force_n(-0.013) + 2e6 * 0.003).abs() < 1e-9);
        // f = dV/dd by central differences, across the play's edge too
        for d in [-0.02, -0.0101, 0.005, 0.0102, 0.03] {
            let h = 1e-7;
            let dv = (s.energy_j(d + h) - s.energy_j(d - h)) / (2.0 * h);
            assert!(
                (dv - s.force_n(d)).abs() < 1e-3,
                "{d}: {dv} vs {}",
                s.force_n(d)
            );
        }
    }
}
