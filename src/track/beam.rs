//! One rail as an Euler–Bernoulli beam on supports, in one bending plane, integrated by the
//! HHT-α method (unconditionally stable, second order, slight dissipation of the mesh
//! frequencies) with its effective matrix factorised once per window position.
//!
//! **Discretisation.** A window of `bays` sleeper bays, `per_bay` Hermite cubic elements each
//! (element length h = spacing / per_bay). Each node has a displacement and a rotation. Element
//! matrices (E I, m per metre at the element's mid-point):
//! `K = EI/h³ [[12, 6h, −12, 6h], [6h, 4h², −6h, 2h²], …]`, consistent mass
//! `M = m h/420 [[156, 22h, 54, −13h], …]`, and for a continuous (Winkler) foundation of modulus
//! k [N/m²] a foundation stiffness `k h/420 [[156, …]]` (same pattern as the mass) with damping
//! likewise.
//!
//! **Discrete supports** at every `per_bay`-th node (the sleepers): a chain of masses between
//! the rail node and the ground, each link a spring–damper (vertically pad – sleeper – ballast –
//! ballast mass – subgrade; laterally pad – sleeper – ballast). Their degrees of freedom follow
//! their node's, so the matrices stay banded (half-bandwidth 3 + chain length).
//!
//! **Moving window.** The window moves along the track by whole bays: the state is shifted,
//! the bay left behind is dropped and the bay entering ahead starts at rest (undisturbed rail).
//! Displacements are measured from the static equilibrium under the track's own weight.
//!
//! **Boundary treatment** (each part found necessary by the moving-load tests in
//! `tests/beam.rs`): both ends of the window are clamped, so the rail entering ahead joins the
//! window without a kink (with free ends the shifts pump energy into the end and a load at
//! 0.7 v_cr diverges within a second); absorbing zones ([`Absorber`]) at both ends damp the waves
//! that would otherwise reflect off the clamps (without them the deflection under the load is
//! 12 % off at 0.7 v_cr); and the HHT-α integrator with ρ∞ = 0.9 removes the undamped
//! mesh frequencies that the trapezoidal rule keeps. A 60 m window then agrees with a 150 m
//! fixed track to 1e-13 m at 350 km/h.

use super::banded::{BandedLdl, BandedSym, PairDiagonals, QuadLdl};

/// Properties of the rail at one station.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Section {
    /// Bending stiffness in this plane [N·m²].
    pub ei_n_m2: f64,
    /// Mass per metre [kg/m].
    pub mass_per_m_kg: f64,
}

/// One link of a support chain: spring and damper, then the mass it carries (0 for the ground).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Link {
    /// Stiffness [N/m].
    pub stiffness_n_per_m: f64,
    /// Damping [N·s/m].
    pub damping_n_s_per_m: f64,
    /// Mass below the link \[kg\] (the last link goes to the ground and has none).
    pub mass_kg: f64,
}

/// What holds the rail up in this plane.
#[derive(Clone, Debug, PartialEq)]
pub enum Foundation {
    /// Discrete supports at the sleepers: links from the rail downwards; every link but the last
    /// ends on a mass, the last on the ground.
    Discrete(Vec<Link>),
    /// A continuous Winkler foundation: modulus [N/m²] and damping [N·s/m²].
    Continuous {
        /// Stiffness per metre of rail [N/m²].
        modulus_n_m2: f64,
        /// Damping per metre of rail [N·s/m²].
        damping_n_s_m2: f64,
    },
}

/// A rail in one plane over a moving window.
#[derive(Clone, Debug)]
pub struct BeamLayer {
    /// Sleeper spacing \[m\].
    pub spacing_m: f64,
    /// Elements per bay.
    pub per_bay: usize,
    /// Bays in the window.
    pub bays: usize,
    /// Station of the window's first node \[m\].
    pub start_m: f64,
    foundation: Foundation,
    chain: usize,
    n: usize,
    m: BandedSym<f64>,
    c: BandedSym<f64>,
    k: BandedSym<f64>,
    /// The free step's right-hand side as one fused operator (set by `prepare`): K and C.
    free_operator: PairDiagonals,
    /// Scratch for the operator's inputs.
    z: [Vec<f64>; 2],
    eff: Option<BandedLdl<f64>>,
    /// The four layers' `eff` of [`BeamLayer::predict_quad`] as one four-lane factorisation,
    /// with the four factorisation generations it was built from.
    quad_eff: Option<(QuadLdl, [u64; 4])>,
    /// Counts this layer's factorisations (to tell when `quad_eff` is stale).
    generation: u64,
    /// Scratch of the four-lane substitutions.
    quad_scratch: Vec<[f64; 4]>,
    dt: f64,
    /// Displacements, velocities, accelerations of every degree of freedom.
    u: Vec<f64>,
    v: Vec<f64>,
    a: Vec<f64>,
    f: Vec<f64>,
    section_table: Option<SectionTable>,
    default_section: Section,
    /// Time integrator.
    pub integrator: HhtAlpha,
    /// Accelerations of the step begun by `predict` without this step's forces.
    a_free: Vec<f64>,
    /// Local responses to unit loads (see [`LoadResponses`]), for a uniform window.
    responses: Option<LoadResponses>,
    /// The degrees of freedom loaded since the last step.
    loaded: Vec<usize>,
    /// The time step of a step begun by `predict`.
    predicted: Option<f64>,
    absorber: Absorber,
}

/// Absorbing zones at both ends of the window: extra viscous damping to ground, growing with
/// the square of the distance into the zone, so that waves leaving the window are not reflected
/// back by its free ends (the ends move with the load and would pump energy into the reflected
/// waves).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Absorber {
    /// Length of each zone \[m\].
    pub length_m: f64,
    /// Damping at the very end as a circular frequency [rad/s]: c = 2 ω m per metre there.
    pub omega_rad_s: f64,
}

impl Absorber {
    /// The default: zones of 10 % of the window (at most 6 m) with ω = 600 rad/s at the ends.
    pub fn default_for(window_m: f64) -> Absorber {
        Absorber {
            length_m: (0.1 * window_m).min(6.0),
            omega_rad_s: 600.0,
        }
    }

    /// Damping per metre [N·s/m²] at distance `s` from the window start, window length `l`.
    fn damping_at(&self, s: f64, l: f64, mass_per_m: f64) -> f64 {
        if self.length_m <= 0.0 {
            return 0.0;
        }
        let depth = (self.length_m - s.min(l - s)).max(0.0) / self.length_m;
        2.0 * self.omega_rad_s * mass_per_m * depth * depth
    }
}

/// The time integrator: the HHT-α method of Hilber, Hughes and Taylor (1977) — the
/// generalized-α family with α_m = 0 — second-order accurate and unconditionally stable, with
/// its high-frequency dissipation set by the spectral radius at infinite frequency ρ∞ ∈ [½, 1]:
/// ρ∞ = 1 is the energy-conserving average-acceleration (trapezoidal) rule, smaller values damp
/// the mesh frequencies while leaving the low ones almost untouched (the damping grows with
/// the third power of ω·dt). With α_m = 0 the mass drops out of the step's right-hand side,
/// which saves a third of the work of every step.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HhtAlpha {
    /// Spectral radius at infinite frequency, ½ ≤ ρ∞ ≤ 1.
    pub rho_inf: f64,
}

impl HhtAlpha {
    /// The energy-conserving trapezoidal rule (ρ∞ = 1).
    pub const TRAPEZOIDAL: HhtAlpha = HhtAlpha { rho_inf: 1.0 };

    /// 1 − α_f: the weight of the end of the step in the state the forces of a step act at
    /// (u_{n+1−α_f} = (1 − α_f) u_{n+1} + α_f u_n).
    pub fn end_weight(&self) -> f64 {
        1.0 - self.parameters().1
    }

    /// (α_m, α_f, β, γ) with α_m = 0, α_f = (1 − ρ∞)/(1 + ρ∞), γ = ½ + α_f,
    /// β = (1 + α_f)²/4.
    fn parameters(&self) -> (f64, f64, f64, f64) {
        let r = self.rho_inf.clamp(0.5, 1.0);
        let af = (1.0 - r) / (1.0 + r);
        (0.0, af, 0.25 * (1.0 + af) * (1.0 + af), 0.5 + af)
    }
}

/// The response of one step (S⁻¹ e_d, S the effective matrix) to a unit load on each degree of
/// freedom d of one bay in the middle of the window, cut where it falls below 1e-12 of its
/// peak. Over one step the rail answers a load only locally (within a few multiples of
/// (β dt² EI/m)^¼, a few tenths of a metre), and the window is periodic bay by bay away from its
/// ends, so the response to the contact forces is a sum of these shifted vectors: much cheaper
/// than a solve, and equal to it to the cut.
#[derive(Clone, Debug, Default)]
struct LoadResponses {
    /// Degrees of freedom per bay.
    period: usize,
    /// For each DOF of the bay: offset of the first kept entry relative to it, and the entries.
    responses: Vec<(isize, Vec<f64>)>,
    /// The DOF range where the window is periodic (away from the absorbing zones and ends).
    uniform: (usize, usize),
}

/// Section properties varying along the track: linear between stations.
#[derive(Clone, Debug, PartialEq)]
pub struct SectionTable {
    /// Stations \[m\], increasing.
    pub x_m: Vec<f64>,
    /// Sections at those stations.
    pub sections: Vec<Section>,
}

impl SectionTable {
    /// The section at station x (constant beyond the ends).
    pub fn at(&self, x: f64) -> Section {
        let n = self.x_m.len();
        if n == 0 {
            return Section {
                ei_n_m2: 0.0,
                mass_per_m_kg: 0.0,
            };
        }
        if x <= self.x_m[0] {
            return self.sections[0];
        }
        if x >= self.x_m[n - 1] {
            return self.sections[n - 1];
        }
        let i = self.x_m.partition_point(|&v| v <= x) - 1;
        let t = (x - self.x_m[i]) / (self.x_m[i + 1] - self.x_m[i]);
        let (p, q) = (self.sections[i], self.sections[i + 1]);
        Section {
            ei_n_m2: p.ei_n_m2 + t * (q.ei_n_m2 - p.ei_n_m2),
            mass_per_m_kg: p.mass_per_m_kg + t * (q.mass_per_m_kg - p.mass_per_m_kg),
        }
    }
}

/// Hermite shape functions and their derivatives at local coordinate ξ ∈ [0, 1] of an element
/// of length h: N = [N1, h N2, N3, h N4] for (w₀, θ₀, w₁, θ₁).
#[inline]
pub fn hermite(xi: f64, h: f64) -> ([f64; 4], [f64; 4]) {
    let (x2, x3) = (xi * xi, xi * xi * xi);
    let n = [
        1.0 - 3.0 * x2 + 2.0 * x3,
        h * (xi - 2.0 * x2 + x3),
        3.0 * x2 - 2.0 * x3,
        h * (x3 - x2),
    ];
    let d = [
        (-6.0 * xi + 6.0 * x2) / h,
        1.0 - 4.0 * xi + 3.0 * x2,
        (6.0 * xi - 6.0 * x2) / h,
        3.0 * x2 - 2.0 * xi,
    ];
    (n, d)
}

impl BeamLayer {
    /// A window of `bays` bays starting at station `start_m`, rail section `section` everywhere
    /// (or from `table` where given), on `foundation`.
    pub fn new(
        spacing_m: f64,
        per_bay: usize,
        bays: usize,
        start_m: f64,
        section: Section,
        table: Option<SectionTable>,
        foundation: Foundation,
    ) -> Self {
        let chain = match &foundation {
            Foundation::Discrete(links) => links.len().saturating_sub(1),
            Foundation::Continuous { .. } => 0,
        };
        let nodes = bays * per_bay + 1;
        let n = 2 * nodes + (bays + 1) * chain;
        let b = 3 + chain;
        let mut layer = BeamLayer {
            spacing_m,
            per_bay,
            bays,
            start_m,
            foundation,
            chain,
            n,
            m: BandedSym::zeros(n, b),
            c: BandedSym::zeros(n, b),
            k: BandedSym::zeros(n, b),
            free_operator: Default::default(),
            z: [vec![0.0; n], vec![0.0; n]],
            eff: None,
            quad_eff: None,
            generation: 0,
            quad_scratch: Vec::new(),
            dt: 0.0,
            u: vec![0.0; n],
            v: vec![0.0; n],
            a: vec![0.0; n],
            f: vec![0.0; n],
            section_table: table,
            default_section: section,
            integrator: HhtAlpha { rho_inf: 0.9 },
            a_free: vec![0.0; n],
            responses: None,
            loaded: Vec::new(),
            predicted: None,
            absorber: Absorber::default_for(bays as f64 * spacing_m),
        };
        layer.assemble();
        layer
    }

    /// Sets the absorbing end zones (none by default) and rebuilds the matrices.
    pub fn set_absorber(&mut self, absorber: Absorber) {
        self.absorber = absorber;
        self.assemble();
    }

    /// Element length \[m\].
    pub fn element_m(&self) -> f64 {
        self.spacing_m / self.per_bay as f64
    }

    /// Station of the window's last node \[m\].
    pub fn end_m(&self) -> f64 {
        self.start_m + self.bays as f64 * self.spacing_m
    }

    /// Number of degrees of freedom.
    pub fn dofs(&self) -> usize {
        self.n
    }

    /// Index of node i's displacement (its rotation follows).
    #[inline]
    fn node_dof(&self, i: usize) -> usize {
        // nodes before i: 2 each; supports at nodes 0, per_bay, … strictly before or at i's bay
        let supports_before = if self.chain == 0 {
            0
        } else {
            i.div_ceil(self.per_bay)
        };
        2 * i + supports_before * self.chain
    }

    /// Index of the first chain mass of the support at bay boundary j (node j·per_bay).
    fn support_dof(&self, j: usize) -> usize {
        self.node_dof(j * self.per_bay) + 2
    }

    fn section_at(&self, x: f64) -> Section {
        match &self.section_table {
            Some(t) => t.at(x),
            None => self.default_section,
        }
    }

    /// Builds M, C, K for the current window position.
    fn assemble(&mut self) {
        let (n, b) = (self.n, 3 + self.chain);
        let (mut m, mut c, mut k) = (
            BandedSym::zeros(n, b),
            BandedSym::zeros(n, b),
            BandedSym::zeros(n, b),
        );
        let h = self.element_m();
        let elements = self.bays * self.per_bay;
        let kpat = |h: f64| {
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
        };
        let mpat = |h: f64| {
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
        };
        for e in 0..elements {
            let x = self.start_m + (e as f64 + 0.5) * h;
            let s = self.section_at(x);
            let (d0, d1) = (self.node_dof(e), self.node_dof(e + 1));
            let dofs = [d0, d0 + 1, d1, d1 + 1];
            k.add_block(&dofs, &kpat(h), s.ei_n_m2 / (h * h * h));
            m.add_block(&dofs, &mpat(h), s.mass_per_m_kg * h / 420.0);
            if let Foundation::Continuous {
                modulus_n_m2,
                damping_n_s_m2,
            } = self.foundation
            {
                k.add_block(&dofs, &mpat(h), modulus_n_m2 * h / 420.0);
                c.add_block(&dofs, &mpat(h), damping_n_s_m2 * h / 420.0);
            }
            let absorb = self.absorber.damping_at(
                (e as f64 + 0.5) * h,
                elements as f64 * h,
                s.mass_per_m_kg,
            );
            if absorb > 0.0 {
                c.add_block(&dofs, &mpat(h), absorb * h / 420.0);
            }
        }
        if let Foundation::Discrete(links) = &self.foundation {
            for j in 0..=self.bays {
                let top = self.node_dof(j * self.per_bay);
                let first = self.support_dof(j);
                // the chain's DOFs: rail node, then the masses; the last link goes to ground
                let mut upper = Some(top);
                for (l, link) in links.iter().enumerate() {
                    let lower = (l < self.chain).then_some(first + l);
                    for (mat, val) in [
                        (&mut k, link.stiffness_n_per_m),
                        (&mut c, link.damping_n_s_per_m),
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

    /// The clamped degrees of freedom: displacement and rotation of the first and last node.
    fn end_dofs(&self) -> [usize; 4] {
        let last = self.node_dof(self.bays * self.per_bay);
        [0, 1, last, last + 1]
    }

    /// Sets the time step and factorises the effective matrix K + 4/dt² M + 2/dt C.
    fn prepare(&mut self, dt: f64) {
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
    fn load_responses(&self) -> Option<LoadResponses> {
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
    fn local_response(&mut self, scale: f64) -> bool {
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
    /// The stiffness matrix (for static solves and receptances).
    pub fn stiffness(&self) -> &BandedSym<f64> {
        &self.k
    }
    /// The mass matrix.
    pub fn mass(&self) -> &BandedSym<f64> {
        &self.m
    }
    /// The damping matrix.
    pub fn damping(&self) -> &BandedSym<f64> {
        &self.c
    }

    /// Element and local coordinate of station x (None outside the window).
    #[inline]
    fn locate(&self, x: f64) -> Option<(usize, f64)> {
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
    fn free_rhs_pair(&mut self, other: &mut BeamLayer, dt: f64) {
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
    fn fill_operator_inputs(&mut self, dt: f64) {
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
    fn same_model(&self, other: &BeamLayer) -> bool {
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
    fn free_rhs(&mut self, dt: f64) {
        self.prepare(dt);
        self.fill_operator_inputs(dt);
        self.a_free.resize(self.n, 0.0);
        let [z1, z2] = &self.z;
        self.free_operator.mul([z1, z2], &mut self.a_free);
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

    /// Adds the response to the step's forces to the free accelerations and clears the loads.
    fn add_forced_response(&mut self) {
        let (am, _, _, _) = self.integrator.parameters();
        for dof in self.end_dofs() {
            self.f[dof] = 0.0;
        }
        if self.local_response(1.0 / (1.0 - am)) {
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
    fn forced_rhs(&mut self) -> Vec<f64> {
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
    fn finish(&mut self, dt: f64) {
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
            self.assemble();
        }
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
