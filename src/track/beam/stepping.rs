//! Time stepping of a beam layer (HHT-α): the free prediction of a step, one, two or four
//! layers solved together, the forced response, the window's shift, the static solve.

use super::{BeamLayer, LoadResponses, PairDiagonals, QuadLdl};

impl BeamLayer {
    /// Sets the time step and factorises the effective matrix K + 4/dt² M + 2/dt C.
    pub(super) fn prepare(&mut self, dt: f64) {
        if self.eff.is_some() && self.dt == dt {
            return;
        }
        let (am, af, beta, gamma) = self.integrator.parameters();
        let eff = self
            .m
            .combine(&self.c, (1.0 - af) * gamma * dt / (1.0 - am))
            .combine(&self.k, (1.0 - af) * beta * dt * dt / (1.0 - am));
        self.eff = eff.factor();
        self.generation += 1;
        self.dt = dt;
        // the free step's right-hand side (α_m = 0): −[K (u + c₂ v + c₃ a) + C (v + c₁ a)]
        debug_assert!(am == 0.0);
        self.free_operator = PairDiagonals::new(&self.k.scaled(-1.0), &self.c.scaled(-1.0));
        self.responses = self.load_responses();
    }

    /// The local load responses for a uniform window (None along a varying section, or when a
    /// response reaches the window's non-periodic parts).
    pub(super) fn load_responses(&self) -> Option<LoadResponses> {
        let eff = self.eff.as_ref()?;
        if self.section_table.is_some() {
            return None;
        }
        let period = 2 * self.per_bay + self.chain;
        let end_bays = (self.absorber.length_m / self.spacing_m).ceil() as usize + 1;
        if self.bays < 2 * end_bays + 2 {
            return None;
        }
        let uniform = (end_bays * period, (self.bays - end_bays) * period);
        let base = (self.bays / 2) * period;
        let mut responses = Vec::with_capacity(period);
        let mut x = vec![0.0; self.n];
        for r in 0..period {
            x.fill(0.0);
            x[base + r] = 1.0;
            eff.solve(&mut x);
            let peak = x.iter().fold(0.0f64, |m, v| m.max(v.abs()));
            let keep = |v: &f64| v.abs() > 1e-12 * peak;
            let lo = x.iter().position(keep)?;
            let hi = x.iter().rposition(keep)?;
            if lo <= uniform.0 || hi + 1 >= uniform.1 {
                return None;
            }
            responses.push((lo as isize - (base + r) as isize, x[lo..=hi].to_vec()));
        }
        Some(LoadResponses {
            period,
            responses,
            uniform,
        })
    }

    /// Adds `scale` times the response to the loads to `a_free` from the local load responses;
    /// false (and nothing added) when some load is outside the window's periodic part.
    pub(super) fn local_response(&mut self, scale: f64) -> bool {
        let Some(lr) = &self.responses else {
            return false;
        };
        let fits = self.loaded.iter().all(|&i| {
            let (off, vals) = &lr.responses[i % lr.period];
            let start = i as isize + off;
            start >= lr.uniform.0 as isize && start as usize + vals.len() <= lr.uniform.1
        });
        if !fits {
            return false;
        }
        for &i in &self.loaded {
            let fi = self.f[i] * scale;
            let (off, vals) = &lr.responses[i % lr.period];
            let start = (i as isize + off) as usize;
            for (o, v) in self.a_free[start..start + vals.len()].iter_mut().zip(vals) {
                *o += fi * v;
            }
        }
        true
    }

    /// Starts a step of length `dt` \[s\]: the motion the rail would have over it without the
    /// forces added since the last step (see [`BeamLayer::predicted_displacement`]). The step
    /// is finished by [`BeamLayer::step`], which adds the response to those forces (the step is
    /// linear, so the two parts superpose exactly).
    pub fn predict(&mut self, dt: f64) {
        self.free_rhs(dt);
        if let Some(eff) = &self.eff {
            eff.solve(&mut self.a_free);
        }
        self.predicted = Some(dt);
    }

    /// [`BeamLayer::predict`] for two rails with the same matrices (the left and right rail of
    /// a plane), solved together.
    pub fn predict_pair(&mut self, other: &mut BeamLayer, dt: f64) {
        if !self.same_model(other) {
            self.predict(dt);
            other.predict(dt);
            return;
        }
        self.free_rhs_pair(other, dt);
        if let Some(eff) = &self.eff {
            eff.solve2(&mut self.a_free, &mut other.a_free);
        }
        self.predicted = Some(dt);
        other.predicted = Some(dt);
    }

    /// [`BeamLayer::predict_pair`] for the two planes at once: `self`/`other` one pair of
    /// rails, `p`/`q` the other, all four substitutions interleaved.
    pub fn predict_quad(
        &mut self,
        other: &mut BeamLayer,
        p: &mut BeamLayer,
        q: &mut BeamLayer,
        dt: f64,
    ) {
        // the free right-hand sides: a pair of the same model in one pass over its matrices
        for (a, b) in [(&mut *self, &mut *other), (&mut *p, &mut *q)] {
            if a.same_model(b) {
                a.free_rhs_pair(b, dt);
            } else {
                a.free_rhs(dt);
                b.free_rhs(dt);
            }
        }
        // the four substitutions as the lanes of one vector
        if let (Some(e0), Some(e1), Some(e2), Some(e3)) = (&self.eff, &other.eff, &p.eff, &q.eff) {
            let key = [
                self.generation,
                other.generation,
                p.generation,
                q.generation,
            ];
            if self.quad_eff.as_ref().map(|q| q.1) != Some(key) {
                self.quad_eff = QuadLdl::new4([e0, e1, e2, e3]).map(|q| (q, key));
            }
            match &self.quad_eff {
                Some((quad, _)) => quad.solve4(
                    [
                        &mut self.a_free,
                        &mut other.a_free,
                        &mut p.a_free,
                        &mut q.a_free,
                    ],
                    &mut self.quad_scratch,
                ),
                None => {
                    e0.solve(&mut self.a_free);
                    e1.solve(&mut other.a_free);
                    e2.solve(&mut p.a_free);
                    e3.solve(&mut q.a_free);
                }
            }
        } else {
            for l in [&mut *self, &mut *other, &mut *p, &mut *q] {
                if let Some(e) = &l.eff {
                    e.solve(&mut l.a_free);
                }
            }
        }
        for l in [self, other, p, q] {
            l.predicted = Some(dt);
        }
    }

    /// The free right-hand sides of two layers of the same model in one pass.
    pub(super) fn free_rhs_pair(&mut self, other: &mut BeamLayer, dt: f64) {
        self.prepare(dt);
        other.prepare(dt);
        self.fill_operator_inputs(dt);
        other.fill_operator_inputs(dt);
        self.a_free.resize(self.n, 0.0);
        other.a_free.resize(other.n, 0.0);
        let ([z1, z2], [p1, p2]) = (&self.z, &other.z);
        self.free_operator
            .mul2([z1, z2], &mut self.a_free, [p1, p2], &mut other.a_free);
    }

    /// The free operator's inputs u + c₂ v + c₃ a and v + c₁ a (α_f-weighted displacement and
    /// velocity without the end-of-step acceleration).
    pub(super) fn fill_operator_inputs(&mut self, dt: f64) {
        let (_, af, beta, gamma) = self.integrator.parameters();
        let (c1, c2, c3) = (
            (1.0 - af) * (1.0 - gamma) * dt,
            (1.0 - af) * dt,
            (1.0 - af) * (0.5 - beta) * dt * dt,
        );
        let [z1, z2] = &mut self.z;
        z1.resize(self.n, 0.0);
        z2.resize(self.n, 0.0);
        operator_inputs_loop(z1, z2, &self.u, &self.v, &self.a, [c1, c2, c3]);
    }

    /// Whether two layers share their matrices (same window, sections, supports, integrator).
    pub(super) fn same_model(&self, other: &BeamLayer) -> bool {
        self.n == other.n
            && self.start_m == other.start_m
            && self.integrator == other.integrator
            && self.section_table.is_none()
            && other.section_table.is_none()
            && self.default_section == other.default_section
            && self.foundation == other.foundation
            && self.absorber == other.absorber
            && self.eff.is_some()
            && self.dt == other.dt
    }

    /// The right-hand side of the free step into `a_free` (factorising first if needed).
    pub(super) fn free_rhs(&mut self, dt: f64) {
        self.prepare(dt);
        self.fill_operator_inputs(dt);
        self.a_free.resize(self.n, 0.0);
        let [z1, z2] = &self.z;
        self.free_operator.mul([z1, z2], &mut self.a_free);
    }

    /// One step of length `dt` \[s\] with the forces added since the last step (then cleared),
    /// taken as the load over the step (HHT-α). Finishes a step begun by
    /// [`BeamLayer::predict`] with the same `dt`, or takes a whole one.
    pub fn step(&mut self, dt: f64) {
        if self.predicted != Some(dt) {
            self.predict(dt);
        }
        self.add_forced_response();
        self.finish(dt);
    }

    /// [`BeamLayer::step`] for two rails with the same matrices, solved together.
    pub fn step_pair(&mut self, other: &mut BeamLayer, dt: f64) {
        if self.predicted != Some(dt)
            || other.predicted != Some(dt)
            || !self.same_model(other)
            || self.responses.is_some()
        {
            self.step(dt);
            other.step(dt);
            return;
        }
        let (mut r1, mut r2) = (self.forced_rhs(), other.forced_rhs());
        if let Some(eff) = &self.eff {
            eff.solve2(&mut r1, &mut r2);
        }
        for (l, r) in [(&mut *self, r1), (&mut *other, r2)] {
            for (a, x) in l.a_free.iter_mut().zip(&r) {
                *a += x;
            }
            l.f = r;
            l.f.fill(0.0);
            l.loaded.clear();
            l.finish(dt);
        }
    }

    /// Adds the response to the forces added so far to the prediction of the step begun by
    /// [`BeamLayer::predict`] (the displacement [`BeamLayer::predicted_displacement`] then
    /// includes it) and clears them; forces added after it join the step as usual.
    pub fn absorb_loads(&mut self) {
        if self.predicted.is_some() && !self.loaded.is_empty() {
            self.add_forced_response();
        }
    }

    /// Drops the forces added since the last step.
    pub fn clear_loads(&mut self) {
        for &i in &self.loaded {
            self.f[i] = 0.0;
        }
        self.loaded.clear();
    }

    /// Adds the response to the step's forces to the free accelerations and clears the loads.
    pub(super) fn add_forced_response(&mut self) {
        let (am, _, _, _) = self.integrator.parameters();
        for dof in self.end_dofs() {
            self.f[dof] = 0.0;
        }
        let scale = 1.0 / (1.0 - am);
        // a varying section has no periodic responses: its kept columns instead of a solve
        if self.local_response(scale)
            || (self.responses.is_none()
                && self.section_table.is_some()
                && self.column_response(scale))
        {
            for &i in &self.loaded {
                self.f[i] = 0.0;
            }
        } else {
            let mut rhs = self.forced_rhs();
            if let Some(eff) = &self.eff {
                eff.solve(&mut rhs);
            }
            for (a, x) in self.a_free.iter_mut().zip(&rhs) {
                *a += x;
            }
            rhs.fill(0.0);
            self.f = rhs;
        }
        self.loaded.clear();
    }

    /// The step's forces as a right-hand side (taken out of the load buffer).
    pub(super) fn forced_rhs(&mut self) -> Vec<f64> {
        let (am, _, _, _) = self.integrator.parameters();
        let mut rhs = std::mem::take(&mut self.f);
        for dof in self.end_dofs() {
            rhs[dof] = 0.0;
        }
        let scale = 1.0 / (1.0 - am);
        for r in rhs.iter_mut() {
            *r *= scale;
        }
        rhs
    }

    /// Completes the step with the accelerations in `a_free` (now including the forces').
    pub(super) fn finish(&mut self, dt: f64) {
        self.predicted = None;
        let (_, _, beta, gamma) = self.integrator.parameters();
        let (c1, c2, c3, c4) = (
            dt * dt * (0.5 - beta),
            dt * dt * beta,
            dt * (1.0 - gamma),
            dt * gamma,
        );
        finish_loop(
            &mut self.u,
            &mut self.v,
            &mut self.a,
            &self.a_free,
            [dt, c1, c2, c3, c4],
        );
    }

    /// Static deflection under the forces added since the last step (cleared): sets u, with v =
    /// a = 0.
    pub fn solve_static(&mut self) {
        let mut rhs = std::mem::take(&mut self.f);
        for dof in self.end_dofs() {
            rhs[dof] = 0.0;
        }
        let mut k = self.k.clone();
        for dof in self.end_dofs() {
            k.isolate(dof, 1.0);
        }
        if let Some(f) = k.factor() {
            f.solve(&mut rhs);
        }
        self.u.copy_from_slice(&rhs);
        self.predicted = None;
        self.loaded.clear();
        self.v.fill(0.0);
        self.a.fill(0.0);
        rhs.fill(0.0);
        self.f = rhs;
    }

    /// Moves the window forward by `k` bays: the rail behind is dropped, the rail ahead starts at
    /// rest. Matrices are rebuilt when the section varies along the track.
    pub fn shift(&mut self, k: usize) {
        if k == 0 {
            return;
        }
        let per = 2 * self.per_bay + self.chain;
        let shift = (k * per).min(self.n);
        for arr in [&mut self.u, &mut self.v, &mut self.a] {
            arr.copy_within(shift.., 0);
            let n = arr.len();
            for x in &mut arr[n - shift..] {
                *x = 0.0;
            }
        }
        for dof in self.end_dofs() {
            self.u[dof] = 0.0;
            self.v[dof] = 0.0;
            self.a[dof] = 0.0;
        }
        self.predicted = None;
        self.start_m += k as f64 * self.spacing_m;
        if self.section_table.is_some() {
            // the kept responses clear of the ends survive (the absorbing zones and the new
            // bays, and one bay more)
            let zone = (self.absorber.length_m / self.spacing_m).ceil() as usize;
            let ends = (zone + k + 1) * per;
            self.column_cache.get_mut().window_moved(shift, ends);
            self.assemble();
        }
    }
}

/// The end of an HHT-α step on every degree of freedom: u += dt v + c₁ a + c₂ a⁺,
/// v += c₃ a + c₄ a⁺, a = a⁺ (`c = [dt, c₁, c₂, c₃, c₄]`). Indexed slices of one length, so
/// the compiler vectorises it (AVX2 picked at run time).
#[multiversion::multiversion(targets("x86_64+avx2+fma", "x86_64+sse4.1"))]
#[allow(clippy::needless_range_loop)]
fn finish_loop(u: &mut [f64], v: &mut [f64], a: &mut [f64], a_new: &[f64], c: [f64; 5]) {
    let n = u.len().min(v.len()).min(a.len()).min(a_new.len());
    let (u, v, a, a_new) = (&mut u[..n], &mut v[..n], &mut a[..n], &a_new[..n]);
    let [dt, c1, c2, c3, c4] = c;
    for i in 0..n {
        let an = a_new[i];
        u[i] += dt * v[i] + c1 * a[i] + c2 * an;
        v[i] += c3 * a[i] + c4 * an;
        a[i] = an;
    }
}

/// The free operator's inputs z₁ = u + c₂ v + c₃ a, z₂ = v + c₁ a (`c = [c₁, c₂, c₃]`),
/// vectorised like [`finish_loop`].
#[multiversion::multiversion(targets("x86_64+avx2+fma", "x86_64+sse4.1"))]
#[allow(clippy::needless_range_loop)]
fn operator_inputs_loop(
    z1: &mut [f64],
    z2: &mut [f64],
    u: &[f64],
    v: &[f64],
    a: &[f64],
    c: [f64; 3],
) {
    let n = z1
        .len()
        .min(z2.len())
        .min(u.len())
        .min(v.len())
        .min(a.len());
    let (z1, z2, u, v, a) = (&mut z1[..n], &mut z2[..n], &u[..n], &v[..n], &a[..n]);
    let [c1, c2, c3] = c;
    for i in 0..n {
        z1[i] = u[i] + c2 * v[i] + c3 * a[i];
        z2[i] = v[i] + c1 * a[i];
    }
}
