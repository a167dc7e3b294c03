//! Linear reference models of a vehicle, derived with Lagrange's equations.
//!
//! [`LinearModel`] is the small-motion model of any [`VehicleModel`] about its rest geometry:
//! every body has six coordinates (centre-of-mass displacement x, y, z and small rotation
//! vector about x, y, z, world axes at rest), and the equations are
//!
//! ```text
//! M q̈ + C q̇ + K q = −K_u u − C_u u̇
//! ```
//!
//! with `q` the free coordinates and `u` the prescribed ones (wheelsets on rigid rails, or rail
//! heights under the wheels when a linear contact stiffness is used). They come from
//! Lagrange's equations with
//!
//! * kinetic energy `T = ½ Σ (m |Ẋ|² + θ̇ᵀ I θ̇)`,
//! * potential `V = Σ_e (½ d_eᵀ K_e d_e − F₀ₑ · d_e) − Σ_b m_b g · X_b`, where `d_e` is the
//!   element deflection in the parent's axes (see [`crate::suspension`]) and `F₀` its preload,
//! * Rayleigh dissipation `R = ½ Σ_e ḋ_eᵀ C_e ḋ_e`.
//!
//! Expanding `V` to second order about the static equilibrium gives the material stiffness
//! `Σ Jᵀ K_e J` (J: first-order map from coordinates to `d_e`) plus the geometric stiffness of
//! the preloads, `−F₀ · d₂` with `d₂` the second-order part of `d_e` (directions fixed in the
//! parent frame turn with it). Gravity adds no stiffness in centre-of-mass coordinates. The
//! preloads are found by the static solve [`LinearModel::static_preloads`].
//!
//! [`bounce_pitch`] gives the seed paper's reduced vertical model (equations (2)–(11)) re-derived in
//! closed form; [`modes`] the eigenvalues, damping ratios and labels.

mod error;
pub use error::LinearModelError;
mod assembly;
pub mod bounce_pitch;
pub mod eigen;
mod integrate;
pub mod modes;
pub mod prony;
pub mod running;
mod series;
pub mod stability;

pub use modes::Mode;
pub use running::{LinearisationOptions, Running, WheelRailLinearisation};
pub use series::SeriesStates;

use nalgebra::{DMatrix, DVector};
use rapier3d_f64::math::{Matrix, Vector};

use crate::vehicle::{BodyRole, VehicleModel};

/// One of a body's six small-motion coordinates.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Axis {
    /// Longitudinal displacement of the centre of mass \[m\].
    X,
    /// Lateral displacement \[m\].
    Y,
    /// Vertical displacement (bounce) \[m\].
    Z,
    /// Rotation about x (roll) \[rad\].
    Roll,
    /// Rotation about y (pitch; positive lowers the front, +x, end) \[rad\].
    Pitch,
    /// Rotation about z (yaw) \[rad\].
    Yaw,
}

impl Axis {
    /// All six, in coordinate order.
    pub const ALL: [Axis; 6] = [
        Axis::X,
        Axis::Y,
        Axis::Z,
        Axis::Roll,
        Axis::Pitch,
        Axis::Yaw,
    ];

    /// Offset within a body's six coordinates.
    pub fn offset(self) -> usize {
        self as usize
    }

    /// Railway name of the motion.
    pub fn motion_name(self) -> &'static str {
        match self {
            Axis::X => "longitudinal",
            Axis::Y => "lateral",
            Axis::Z => "bounce",
            Axis::Roll => "roll",
            Axis::Pitch => "pitch",
            Axis::Yaw => "yaw",
        }
    }
}

/// A coordinate of the full model.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Coordinate {
    /// A body coordinate: body index in [`VehicleModel::bodies`] and axis.
    Body {
        /// Body index.
        body: usize,
        /// Which coordinate.
        axis: Axis,
    },
    /// Height of the rail under a wheel (prescribed) \[m\]: wheelset index and side (+1 left,
    /// −1 right).
    Rail {
        /// Index in [`VehicleModel::wheelsets`].
        wheelset: usize,
        /// +1 for the left wheel, −1 for the right.
        side: i8,
    },
}

/// Options of the linear model.
#[derive(Clone, Debug, PartialEq)]
pub struct LinearModelOptions {
    /// `None`: wheelsets follow rigid rails (all their coordinates prescribed). `Some(k)`: a
    /// vertical linear contact spring of stiffness k [N/m] under each wheel, at the tread datum;
    /// wheelset bounce and roll become free, the rail heights are the inputs.
    pub contact_stiffness_n_per_m: Option<f64>,
    /// Damping of the linear contact spring [N·s/m].
    pub contact_damping_n_s_per_m: f64,
    /// Include the geometric stiffness of the preloads (default true; the rapier model has it).
    pub geometric_stiffness: bool,
    /// Gravity [m/s²], acting along −z.
    pub gravity_m_s2: f64,
    /// Axes held at zero for every body (prescribed, not free). `[X, Y, Roll, Yaw]` reduces
    /// the model to the seed's vertical bounce–pitch model.
    pub held_axes: Vec<Axis>,
    /// Bodies held entirely (all six coordinates prescribed), by index in
    /// [`VehicleModel::bodies`]: e.g. a frame moving at constant speed that a wheelset is
    /// sprung to.
    pub held_bodies: Vec<usize>,
    /// Centred running on straight track at a speed: the wheelsets' lateral and yaw
    /// coordinates become free, with the linearised wheel–rail forces of [`running`]. `None`:
    /// the rails hold the wheelsets laterally and in yaw.
    pub running: Option<Running>,
}

impl Default for LinearModelOptions {
    fn default() -> Self {
        Self {
            contact_stiffness_n_per_m: None,
            contact_damping_n_s_per_m: 0.0,
            geometric_stiffness: true,
            gravity_m_s2: crate::STANDARD_GRAVITY_M_S2,
            held_axes: Vec::new(),
            held_bodies: Vec::new(),
            running: None,
        }
    }
}

/// A linear element in the full coordinate space: `d = J q_full` (element axes).
#[derive(Clone, Debug)]
struct LinearElement {
    /// 3 × n_full.
    j: DMatrix<f64>,
    k: Vector,
    c: Vector,
    series: [Option<crate::suspension::SeriesDamper>; 3],
    friction: [Option<crate::suspension::FrictionSpec>; 3],
    /// Element axes in the world at rest (columns).
    axes: Matrix,
    parent: Option<usize>,
    child: usize,
    r_parent: Vector,
    r_child: Vector,
}

/// The linear small-motion model of a vehicle (see the module documentation).
#[derive(Clone, Debug)]
pub struct LinearModel {
    /// The vehicle name.
    pub vehicle: String,
    /// Roles of the bodies (for labels).
    pub roles: Vec<BodyRole>,
    /// Body names.
    pub body_names: Vec<String>,
    /// Free coordinates, in matrix order.
    pub free: Vec<Coordinate>,
    /// Prescribed coordinates (inputs `u`), in matrix order.
    pub inputs: Vec<Coordinate>,
    /// Mass matrix of the free coordinates.
    pub m: DMatrix<f64>,
    /// Damping matrix.
    pub c: DMatrix<f64>,
    /// Stiffness matrix (material plus geometric).
    pub k: DMatrix<f64>,
    /// Stiffness coupling to the inputs, `K_u` (free × inputs).
    pub k_u: DMatrix<f64>,
    /// Damping coupling to the inputs, `C_u`.
    pub c_u: DMatrix<f64>,
    /// Preload of each suspension element (force on the child at zero deflection, element axes)
    /// \[N\], in the order of [`VehicleModel::suspensions`].
    pub suspension_preloads_n: Vec<Vector>,
    /// Static force on each wheel (vertical, ≥ 0 in compression) \[N\], per wheelset: (left, right).
    pub static_wheel_loads_n: Vec<(f64, f64)>,
    /// The series dampers' strokes `z` as first-order states: `M q̈ + C q̇ + K q = G z + …`
    /// (`G` free × nz, the series stiffnesses' pull; `K` includes their `k_s jᵀ j`) and
    /// `ż = A_zq q + A_zu u − diag(rate) z`, `rate = k_s / c`.
    pub series: SeriesStates,
    elements: Vec<LinearElement>,
    n_suspensions: usize,
    running: bool,
    free_index: Vec<Option<usize>>,
    input_index: Vec<Option<usize>>,
}

fn skew(r: Vector) -> Matrix {
    // [r]× such that [r]× v = r × v
    Matrix::from_cols(
        Vector::new(0.0, r.z, -r.y),
        Vector::new(-r.z, 0.0, r.x),
        Vector::new(r.y, -r.x, 0.0),
    )
}

fn outer(a: Vector, b: Vector) -> Matrix {
    Matrix::from_cols(a * b.x, a * b.y, a * b.z)
}

fn add_block(m: &mut DMatrix<f64>, r0: usize, c0: usize, b: &Matrix, scale: f64) {
    for r in 0..3 {
        for c in 0..3 {
            m[(r0 + r, c0 + c)] += scale * b.col(c)[r];
        }
    }
}

impl LinearModel {
    /// Builds the model of `vehicle` about its rest geometry, with preloads from the static
    /// solve, so that the rest geometry is the static equilibrium.
    pub fn new(
        vehicle: &VehicleModel,
        options: &LinearModelOptions,
    ) -> Result<Self, LinearModelError> {
        assembly::check_options(options)?;
        let nb = vehicle.bodies.len();
        let n_rail = if options.contact_stiffness_n_per_m.is_some() {
            2 * vehicle.wheelsets.len()
        } else {
            0
        };
        let n_full = 6 * nb + n_rail;
        check_size(vehicle, n_full)?;
        let coms: Vec<Vector> = vehicle.bodies.iter().map(|b| b.com_vehicle_m()).collect();
        let part = assembly::partition(vehicle, options, n_rail, options.running.is_some());
        let mut elements = assembly::suspension_elements(vehicle, &coms, n_full);
        if let Some(kc) = options.contact_stiffness_n_per_m {
            let cc = options.contact_damping_n_s_per_m;
            elements.extend(assembly::contact_elements(vehicle, &coms, n_full, kc, cc));
        }
        let assembly::FullMatrices {
            k: mut k_full,
            c: mut c_full,
            m: m_full,
            g: g_full,
        } = assembly::full_matrices(vehicle, &elements, options.gravity_m_s2, n_full);

        // the static equilibrium with the rails holding the wheelsets (as at rest)
        let held = assembly::partition(vehicle, options, n_rail, false);
        let free_of = |p: &assembly::Partition| -> Vec<usize> {
            (0..n_full).filter(|&i| p.free_index[i].is_some()).collect()
        };
        let fs = free_of(&held);
        let preloads = static_preloads_of(vehicle, &held.free, &elements, &k_full, &g_full, &fs)?;

        let series_axes = add_dynamic_terms(
            (&mut k_full, &mut c_full),
            vehicle,
            options,
            &elements,
            &preloads,
            &coms,
        )?;
        let fi = free_of(&part);
        let pi: Vec<usize> = (0..n_full)
            .filter(|&i| part.input_index[i].is_some())
            .collect();
        let series = series::states(&series_axes, &fi, &pi);
        let assembly::Partition {
            free,
            inputs,
            free_index,
            input_index,
        } = part;

        let n_susp = vehicle.suspensions.len();
        let static_wheel_loads_n = static_wheel_loads(
            vehicle,
            &elements[..n_susp],
            &preloads[..n_susp],
            options.gravity_m_s2,
        );
        Ok(LinearModel {
            vehicle: vehicle.name.clone(),
            roles: vehicle.bodies.iter().map(|b| b.role).collect(),
            body_names: vehicle.bodies.iter().map(|b| b.name.clone()).collect(),
            m: pick(&m_full, &fi, &fi),
            c: pick(&c_full, &fi, &fi),
            k: pick(&k_full, &fi, &fi),
            k_u: pick(&k_full, &fi, &pi),
            c_u: pick(&c_full, &fi, &pi),
            free,
            inputs,
            suspension_preloads_n: preloads[..n_susp].to_vec(),
            static_wheel_loads_n,
            series,
            elements,
            n_suspensions: n_susp,
            running: options.running.is_some(),
            free_index,
            input_index,
        })
    }

    /// Preloads of the suspension elements (force on the child at zero deflection, element
    /// axes) \[N\] that make the rest geometry the static equilibrium under gravity.
    pub fn static_preloads(
        vehicle: &VehicleModel,
        gravity_m_s2: f64,
    ) -> Result<Vec<Vector>, LinearModelError> {
        let opts = LinearModelOptions {
            gravity_m_s2,
            geometric_stiffness: false,
            ..Default::default()
        };
        Ok(LinearModel::new(vehicle, &opts)?.suspension_preloads_n)
    }

    /// Whether the model runs (wheelsets free laterally and in yaw on their linearised
    /// contact, see [`running`]).
    pub fn is_running(&self) -> bool {
        self.running
    }

    /// Number of free coordinates.
    pub fn n_free(&self) -> usize {
        self.free.len()
    }

    /// Index of a coordinate among the free ones.
    pub fn free_position(&self, c: Coordinate) -> Option<usize> {
        self.full_index(c).and_then(|i| self.free_index[i])
    }

    /// Index of a coordinate among the inputs.
    pub fn input_position(&self, c: Coordinate) -> Option<usize> {
        self.full_index(c).and_then(|i| self.input_index[i])
    }

    fn full_index(&self, c: Coordinate) -> Option<usize> {
        let nb = self.roles.len();
        match c {
            Coordinate::Body { body, axis } if body < nb => Some(6 * body + axis.offset()),
            Coordinate::Rail { wheelset, side } => {
                let i = 6 * nb + 2 * wheelset + usize::from(side < 0);
                (i < self.free_index.len()).then_some(i)
            }
            _ => None,
        }
    }

    fn to_full(&self, q: &DVector<f64>, u: &DVector<f64>) -> DVector<f64> {
        let mut x = DVector::zeros(self.free_index.len());
        for i in 0..x.len() {
            if let Some(k) = self.free_index[i] {
                x[i] = q[k];
            } else if let Some(k) = self.input_index[i] {
                x[i] = u[k];
            }
        }
        x
    }

    /// Dynamic force of each suspension element on its parent (element axes, preload excluded)
    /// \[N\]: `K_e d + C_e ḋ` for the state (q, q̇) and inputs (u, u̇).
    pub fn suspension_forces(
        &self,
        q: &DVector<f64>,
        qd: &DVector<f64>,
        u: &DVector<f64>,
        ud: &DVector<f64>,
    ) -> Vec<Vector> {
        let x = self.to_full(q, u);
        let xd = self.to_full(qd, ud);
        self.elements[..self.n_suspensions]
            .iter()
            .map(|e| {
                let d = &e.j * &x;
                let dd = &e.j * &xd;
                e.k * Vector::new(d[0], d[1], d[2]) + e.c * Vector::new(dd[0], dd[1], dd[2])
            })
            .collect()
    }

    /// Eigenvalues, damping ratios and labels of the free vibration (see [`modes`]); an error
    /// only if the eigenvalue iteration does not converge (see [`eigen`]).
    pub fn modes(&self) -> Result<Vec<Mode>, LinearModelError> {
        modes::compute(self).map_err(|source| LinearModelError::Eigen {
            vehicle: self.vehicle.clone(),
            source,
        })
    }
}

/// What the static solve leaves out, added to the full matrices after it: the preloads'
/// geometric stiffness, the running wheel–rail terms, the series dampers' stiffness (returning
/// their axes), the anti-roll bars and the friction elements (stuck), none of which carries
/// static load.
fn add_dynamic_terms(
    (k_full, c_full): (&mut DMatrix<f64>, &mut DMatrix<f64>),
    vehicle: &VehicleModel,
    options: &LinearModelOptions,
    elements: &[LinearElement],
    preloads: &[Vector],
    coms: &[Vector],
) -> Result<Vec<assembly::SeriesAxis>, LinearModelError> {
    if options.geometric_stiffness {
        assembly::add_geometric_stiffness(k_full, elements, preloads);
    }
    if let Some(running) = &options.running {
        check_running(running)?;
        assembly::add_running_terms(k_full, c_full, vehicle, running);
    }
    let series_axes = assembly::series_axes(k_full, elements);
    assembly::add_anti_roll_stiffness(k_full, vehicle, coms);
    assembly::add_friction_stiffness(k_full, elements, preloads);
    Ok(series_axes)
}

/// Checks the running speed and linearisations.
fn check_running(running: &Running) -> Result<(), LinearModelError> {
    let v = running.speed_m_s;
    if !(v.is_finite() && v > 0.0) {
        return Err(LinearModelError::InvalidOption {
            option: "running speed [m/s]".into(),
            value: v,
        });
    }
    for lin in &running.wheelsets {
        lin.check()
            .map_err(|(what, value)| LinearModelError::InvalidOption {
                option: format!("wheel–rail linearisation: {what}"),
                value,
            })?;
    }
    Ok(())
}

/// Describes a coordinate for messages and labels.
pub fn describe(c: &Coordinate, vehicle: &VehicleModel) -> String {
    match *c {
        Coordinate::Body { body, axis } => {
            format!("{} {}", vehicle.bodies[body].name, axis.motion_name())
        }
        Coordinate::Rail { wheelset, side } => format!(
            "rail under {} {}",
            vehicle.bodies[vehicle.wheelsets[wheelset].body].name,
            if side > 0 { "left" } else { "right" }
        ),
    }
}

/// Static vertical wheel loads when wheelsets are held by the rails: each wheelset's weight
/// plus what its suspension elements carry, shared between the wheels by moments about the
/// wheelset's centre line.
fn static_wheel_loads(
    vehicle: &VehicleModel,
    elements: &[LinearElement],
    preloads: &[Vector],
    g: f64,
) -> Vec<(f64, f64)> {
    vehicle
        .wheelsets
        .iter()
        .map(|ws| {
            let b = ws.body;
            // force on the wheelset from all elements (world): child gets F0, parent gets −F0
            let mut f = Vector::new(0.0, 0.0, -vehicle.bodies[b].mass_kg * g);
            let mut moment_x = 0.0;
            for (e, f0) in elements.iter().zip(preloads) {
                let fw = e.axes * *f0;
                let (sign, r) = if e.child == b {
                    (1.0, e.r_child)
                } else if e.parent == Some(b) {
                    (-1.0, e.r_parent)
                } else {
                    continue;
                };
                f += fw * sign;
                moment_x += (r.cross(fw * sign)).x;
            }
            let h = ws.half_tread_datum_distance_m();
            // rail forces R_l at +h and R_r at −h balance: R_l + R_r = −f_z, h (R_l − R_r) = −M_x
            let total = -f.z;
            let diff = -moment_x / h;
            (0.5 * (total + diff), 0.5 * (total - diff))
        })
        .collect()
}

/// The rows `rows` and columns `cols` of `m`.
fn pick(m: &DMatrix<f64>, rows: &[usize], cols: &[usize]) -> DMatrix<f64> {
    DMatrix::from_fn(rows.len(), cols.len(), |r, c| m[(rows[r], cols[c])])
}

/// The static solve `K_ff u = g_f` (inputs at zero) over the free coordinates `fi` (full-space
/// indices; `free` their coordinates, for the message when K_ff is singular), and each
/// element's preload: the force on the child at zero deflection, `−K d_static` (element axes).
fn static_preloads_of(
    vehicle: &VehicleModel,
    free: &[Coordinate],
    elements: &[LinearElement],
    k_full: &DMatrix<f64>,
    g_full: &DVector<f64>,
    fi: &[usize],
) -> Result<Vec<Vector>, LinearModelError> {
    let n_full = k_full.nrows();
    let k_ff = pick(k_full, fi, fi);
    let g_f = DVector::from_iterator(fi.len(), fi.iter().map(|&i| g_full[i]));
    let singular = |model: &DMatrix<f64>| -> LinearModelError {
        let diag = (0..model.nrows())
            .min_by(|&a, &b| model[(a, a)].abs().total_cmp(&model[(b, b)].abs()))
            .unwrap_or(0);
        let coordinate = describe(&free[diag], vehicle);
        let mut hint = String::new();
        // a body that should stand on the rails but has no <rail:wheelset>
        if let Coordinate::Body { body, .. } = free[diag] {
            // a leaf of the suspension tree (a child of its elements, parent of none), as a
            // wheelset is
            let child = vehicle.suspensions.iter().any(|e| e.child == body);
            let parent = vehicle.suspensions.iter().any(|e| e.parent == body);
            let on_rails = vehicle.wheelsets.iter().any(|w| w.body == body);
            if child && !parent && !on_rails {
                let name = &vehicle.bodies[body].name;
                hint = format!(
                    "; if `{name}` is a wheelset, it needs its <rail:wheelset link=\"{name}\"> \
                     to stand on the rails"
                );
            }
        }
        LinearModelError::Singular {
            vehicle: vehicle.name.clone(),
            coordinate,
            hint,
        }
    };
    let chol = k_ff.clone().cholesky().ok_or_else(|| singular(&k_ff))?;
    let u_static_f = chol.solve(&g_f);
    let mut u_static = DVector::zeros(n_full);
    for (k, &i) in fi.iter().enumerate() {
        u_static[i] = u_static_f[k];
    }
    Ok(elements
        .iter()
        .map(|e| {
            let d = &e.j * &u_static;
            -(e.k * Vector::new(d[0], d[1], d[2]))
        })
        .collect())
}

/// A linear model of `n_full` coordinates within [`crate::limits::MAX_LINEAR_COORDINATES`].
fn check_size(vehicle: &VehicleModel, n_full: usize) -> Result<(), LinearModelError> {
    let limit = crate::limits::MAX_LINEAR_COORDINATES;
    if n_full > limit {
        // the state matrix of the eigenvalue problem: (2 n)² numbers
        let bytes = (2.0 * n_full as f64).powi(2) * 8.0;
        return Err(LinearModelError::TooLarge {
            vehicle: vehicle.name.clone(),
            bodies: vehicle.bodies.len(),
            coordinates: n_full,
            limit,
            memory: if bytes < 1e9 {
                format!("{:.0} MB for its state matrix", bytes / 1e6)
            } else {
                format!("{:.1} GB for its state matrix", bytes / 1e9)
            },
        });
    }
    Ok(())
}
