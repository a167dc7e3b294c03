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

mod assembly;
mod columns;
mod response;
mod stepping;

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
    /// Responses solved once per factorisation along a varying section (see
    /// [`columns::ColumnCache`]).
    column_cache: columns::SharedColumns,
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
            column_cache: Default::default(),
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
}
