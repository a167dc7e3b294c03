//! Assembly of a beam layer's banded mass, damping and stiffness matrices for the window's
//! position: Hermite elements, the continuous or discrete foundation, the absorbing zones, the
//! clamped ends.

use super::{BandedSym, BeamLayer, Foundation, Section};

impl BeamLayer {
    pub(super) fn section_at(&self, x: f64) -> Section {
        match &self.section_table {
            Some(t) => t.at(x),
            None => self.default_section,
        }
    }

    /// Index of node i's displacement (its rotation follows).
    #[inline]
    pub(super) fn node_dof(&self, i: usize) -> usize {
        // nodes before i: 2 each; supports at nodes 0, per_bay, … strictly before or at i's bay
        let supports_before = if self.chain == 0 {
            0
        } else {
            i.div_ceil(self.per_bay)
        };
        2 * i + supports_before * self.chain
    }

    /// Index of the first chain mass of the support at bay boundary j (node j·per_bay).
    pub(super) fn support_dof(&self, j: usize) -> usize {
        self.node_dof(j * self.per_bay) + 2
    }

    /// The clamped degrees of freedom: displacement and rotation of the first and last node.
    pub(super) fn end_dofs(&self) -> [usize; 4] {
        let last = self.node_dof(self.bays * self.per_bay);
        [0, 1, last, last + 1]
    }

    /// Builds M, C, K for the current window position.
    pub(super) fn assemble(&mut self) {
        let (n, b) = (self.n, 3 + self.chain);
        let (mut m, mut c, mut k) = (
            BandedSym::zeros(n, b),
            BandedSym::zeros(n, b),
            BandedSym::zeros(n, b),
        );
        self.add_elements(&mut m, &mut c, &mut k);
        self.add_supports(&mut m, &mut c, &mut k);
        // both ends clamped (rail at rest there: the rail entering ahead joins without a kink)
        for dof in self.end_dofs() {
            k.isolate(dof, 0.0);
            c.isolate(dof, 0.0);
            m.isolate(dof, 1.0);
        }
        self.m = m;
        self.c = c;
        self.k = k;
        self.eff = None;
        self.generation += 1;
        self.predicted = None;
    }

    /// The rail's elements (and a continuous foundation, and the absorbing zones' damping).
    fn add_elements(&self, m: &mut BandedSym<f64>, c: &mut BandedSym<f64>, k: &mut BandedSym<f64>) {
        let h = self.element_m();
        let elements = self.bays * self.per_bay;
        for e in 0..elements {
            let x = self.start_m + (e as f64 + 0.5) * h;
            let s = self.section_at(x);
            let (d0, d1) = (self.node_dof(e), self.node_dof(e + 1));
            let dofs = [d0, d0 + 1, d1, d1 + 1];
            k.add_block(&dofs, &stiffness_pattern(h), s.ei_n_m2 / (h * h * h));
            m.add_block(&dofs, &mass_pattern(h), s.mass_per_m_kg * h / 420.0);
            if let Foundation::Continuous {
                modulus_n_m2,
                damping_n_s_m2,
            } = self.foundation
            {
                k.add_block(&dofs, &mass_pattern(h), modulus_n_m2 * h / 420.0);
                c.add_block(&dofs, &mass_pattern(h), damping_n_s_m2 * h / 420.0);
            }
            let absorb = self.absorber.damping_at(
                (e as f64 + 0.5) * h,
                elements as f64 * h,
                s.mass_per_m_kg,
            );
            if absorb > 0.0 {
                c.add_block(&dofs, &mass_pattern(h), absorb * h / 420.0);
            }
        }
    }

    /// The discrete supports: each sleeper's chain of spring–dampers and masses to ground.
    fn add_supports(&self, m: &mut BandedSym<f64>, c: &mut BandedSym<f64>, k: &mut BandedSym<f64>) {
        if let Foundation::Discrete(links) = &self.foundation {
            for j in 0..=self.bays {
                let top = self.node_dof(j * self.per_bay);
                let first = self.support_dof(j);
                // the chain's DOFs: rail node, then the masses; the last link goes to ground
                let mut upper = Some(top);
                for (l, link) in links.iter().enumerate() {
                    let lower = (l < self.chain).then_some(first + l);
                    for (mat, val) in [
                        (&mut *k, link.stiffness_n_per_m),
                        (&mut *c, link.damping_n_s_per_m),
                    ] {
                        if let Some(u) = upper {
                            mat.add(u, u, val);
                        }
                        if let Some(lo) = lower {
                            mat.add(lo, lo, val);
                        }
                        if let (Some(u), Some(lo)) = (upper, lower) {
                            mat.add(u, lo, -val);
                        }
                    }
                    if let Some(lo) = lower {
                        m.add(lo, lo, link.mass_kg);
                    }
                    upper = lower;
                }
            }
        }
    }
}

/// The Hermite element's stiffness pattern for element length `h` (times EI/h³).
fn stiffness_pattern(h: f64) -> [f64; 16] {
    [
        12.0,
        6.0 * h,
        -12.0,
        6.0 * h,
        6.0 * h,
        4.0 * h * h,
        -6.0 * h,
        2.0 * h * h,
        -12.0,
        -6.0 * h,
        12.0,
        -6.0 * h,
        6.0 * h,
        2.0 * h * h,
        -6.0 * h,
        4.0 * h * h,
    ]
}

/// The consistent mass pattern for element length `h` (times m h/420; also the continuous
/// foundation's).
fn mass_pattern(h: f64) -> [f64; 16] {
    [
        156.0,
        22.0 * h,
        54.0,
        -13.0 * h,
        22.0 * h,
        4.0 * h * h,
        13.0 * h,
        -3.0 * h * h,
        54.0,
        13.0 * h,
        156.0,
        -22.0 * h,
        -13.0 * h,
        -3.0 * h * h,
        -22.0 * h,
        4.0 * h * h,
    ]
}
