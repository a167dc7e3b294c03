//! What a beam layer answers: its displacement and slope at a station, loads added at a
//! station, its one-step compliance between two stations, its energy.

use super::{hermite, BeamLayer};

impl BeamLayer {
    /// Element and local coordinate of station x (None outside the window).
    #[inline]
    pub(super) fn locate(&self, x: f64) -> Option<(usize, f64)> {
        let h = self.element_m();
        let u = (x - self.start_m) / h;
        let elements = self.bays * self.per_bay;
        if !(u >= 0.0 && u <= elements as f64) {
            return None;
        }
        let e = (u as usize).min(elements - 1);
        Some((e, u - e as f64))
    }

    /// Global DOFs of an element.
    #[inline]
    pub fn element_dofs(&self, e: usize) -> [usize; 4] {
        let (d0, d1) = (self.node_dof(e), self.node_dof(e + 1));
        [d0, d0 + 1, d1, d1 + 1]
    }

    /// The one-step cross compliance [m/N]: how far the rail at `x_eval` moves over a step
    /// of the current length (set by [`BeamLayer::predict`]) per newton of extra force at
    /// `x_load` — from the local load responses where the window is periodic, otherwise by a
    /// solve.
    pub fn one_step_compliance_at(&self, x_eval: f64, x_load: f64) -> f64 {
        let (Some(eff), Some((ee, xe)), Some((el, xl))) =
            (&self.eff, self.locate(x_eval), self.locate(x_load))
        else {
            return 0.0;
        };
        let dt = self.dt;
        let (am, _, beta, _) = self.integrator.parameters();
        let scale = beta * dt * dt / (1.0 - am);
        let h = self.element_m();
        let (ne, _) = hermite(xe, h);
        let (nl, _) = hermite(xl, h);
        let (de, dl) = (self.element_dofs(ee), self.element_dofs(el));
        if let Some(lr) = &self.responses {
            if dl
                .iter()
                .chain(&de)
                .all(|&d| d >= lr.uniform.0 && d < lr.uniform.1)
            {
                let mut sum = 0.0;
                for l in 0..4 {
                    let (off, vals) = &lr.responses[dl[l] % lr.period];
                    let start = dl[l] as isize + off;
                    for k in 0..4 {
                        let idx = de[k] as isize - start;
                        if idx >= 0 && (idx as usize) < vals.len() {
                            sum += ne[k] * nl[l] * vals[idx as usize];
                        }
                    }
                }
                return scale * sum;
            }
        }
        if self.section_table.is_some() {
            // a varying section: the kept columns (see `columns`)
            let mut sum = 0.0;
            for l in 0..4 {
                sum += nl[l]
                    * self
                        .with_column(dl[l], |start, vals| {
                            (0..4)
                                .filter_map(|k| {
                                    let idx = de[k].checked_sub(start)?;
                                    vals.get(idx).map(|v| ne[k] * v)
                                })
                                .sum::<f64>()
                        })
                        .unwrap_or(0.0);
            }
            return scale * sum;
        }
        let mut rhs = vec![0.0; self.n];
        for k in 0..4 {
            rhs[dl[k]] += nl[k];
        }
        eff.solve(&mut rhs);
        scale * (0..4).map(|k| ne[k] * rhs[de[k]]).sum::<f64>()
    }

    /// Deflection at `x_eval` per newton at `x_load` from the bending of the load's element
    /// alone, its nodes held [m/N] (zero outside that element): the clamped–clamped beam's
    /// Green's function, a³b³/(3 EI h³) under the load. Added to the Hermite interpolation it
    /// makes the deflection under a point load exact in statics on discrete supports (the nodal
    /// values are, by Tong's theorem), so that a load running through the elements does not
    /// see them.
    pub fn element_compliance(&self, x_eval: f64, x_load: f64) -> f64 {
        let (Some((ee, xe)), Some((el, xl))) = (self.locate(x_eval), self.locate(x_load)) else {
            return 0.0;
        };
        if ee != el {
            return 0.0;
        }
        let h = self.element_m();
        let ei = self.section_at(x_load).ei_n_m2;
        // load at a from the left node, b = h − a; evaluate at x (mirror when x is right of a)
        let (a, x) = (xl * h, xe * h);
        let (a, x) = if x <= a { (a, x) } else { (h - a, h - x) };
        let b = h - a;
        b * b * x * x * (3.0 * a * h - x * (3.0 * a + b)) / (6.0 * ei * h * h * h)
    }

    /// The slope's rate of change at station x, ∂²u/∂x∂t [1/s] (zero outside the window).
    pub fn slope_rate_at(&self, x: f64) -> f64 {
        let Some((e, xi)) = self.locate(x) else {
            return 0.0;
        };
        let (_, df) = hermite(xi, self.element_m());
        let dofs = self.element_dofs(e);
        (0..4).map(|k| df[k] * self.v[dofs[k]]).sum()
    }

    /// Displacement, velocity and slope of the rail at station x (zero outside the window).
    pub fn at(&self, x: f64) -> (f64, f64, f64) {
        let Some((e, xi)) = self.locate(x) else {
            return (0.0, 0.0, 0.0);
        };
        let h = self.element_m();
        let (nf, df) = hermite(xi, h);
        let dofs = self.element_dofs(e);
        let (mut w, mut wd, mut s) = (0.0, 0.0, 0.0);
        for k in 0..4 {
            w += nf[k] * self.u[dofs[k]];
            wd += nf[k] * self.v[dofs[k]];
            s += df[k] * self.u[dofs[k]];
        }
        (w, wd, s)
    }

    /// Adds a point force \[N\] at station x (positive in the displacement's direction) to the
    /// load of the next step, through the element's shape functions.
    pub fn add_force(&mut self, x: f64, force_n: f64) {
        let Some((e, xi)) = self.locate(x) else {
            return;
        };
        let (nf, _) = hermite(xi, self.element_m());
        let dofs = self.element_dofs(e);
        for k in 0..4 {
            self.f[dofs[k]] += nf[k] * force_n;
            if !self.loaded.contains(&dofs[k]) {
                self.loaded.push(dofs[k]);
            }
        }
    }

    /// Displacement at station x at the end of the step started by [`BeamLayer::predict`]
    /// without the forces of this step \[m\] (the current displacement before `predict`).
    pub fn predicted_displacement(&self, x: f64) -> f64 {
        let Some(dt) = self.predicted else {
            return self.at(x).0;
        };
        let Some((e, xi)) = self.locate(x) else {
            return 0.0;
        };
        let (_, _, beta, _) = self.integrator.parameters();
        let (nf, _) = hermite(xi, self.element_m());
        let dofs = self.element_dofs(e);
        (0..4)
            .map(|k| {
                let d = dofs[k];
                nf[k]
                    * (self.u[d]
                        + dt * self.v[d]
                        + dt * dt * ((0.5 - beta) * self.a[d] + beta * self.a_free[d]))
            })
            .sum()
    }

    /// The displacement of every node (for plots and tests).
    pub fn node_displacements(&self) -> Vec<(f64, f64)> {
        let h = self.element_m();
        (0..=self.bays * self.per_bay)
            .map(|i| (self.start_m + i as f64 * h, self.u[self.node_dof(i)]))
            .collect()
    }

    /// Degree of freedom of the displacement at node i (for tests and receptances).
    pub fn displacement_dof(&self, node: usize) -> usize {
        self.node_dof(node)
    }

    /// Kinetic plus elastic energy of the layer \[J\] (no foundation damping counted).
    pub fn energy_j(&self) -> f64 {
        let mut ku = vec![0.0; self.n];
        let mut mv = vec![0.0; self.n];
        self.k.mul(&self.u, &mut ku);
        self.m.mul(&self.v, &mut mv);
        0.5 * (self.u.iter().zip(&ku).map(|(a, b)| a * b).sum::<f64>()
            + self.v.iter().zip(&mv).map(|(a, b)| a * b).sum::<f64>())
    }
}
