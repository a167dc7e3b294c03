//! Assembly of the linear model: the coordinates (free or prescribed), the elements'
//! Jacobians, the full mass, damping and stiffness matrices, and the geometric stiffness of the
//! preloads.

use nalgebra::{DMatrix, DVector};
use rapier3d_f64::math::{Matrix, Vector};

use super::{
    add_block, outer, skew, Axis, Coordinate, LinearElement, LinearModelError, LinearModelOptions,
};
use crate::vehicle::{BodyRole, VehicleModel};

/// Checks the options' contact stiffness and damping.
pub(super) fn check_options(options: &LinearModelOptions) -> Result<(), LinearModelError> {
    if let Some(k) = options.contact_stiffness_n_per_m {
        if !(k.is_finite() && k > 0.0) {
            return Err(LinearModelError::InvalidOption {
                option: "contact stiffness [N/m]".into(),
                value: k,
            });
        }
    }
    let c_contact = options.contact_damping_n_s_per_m;
    if !(c_contact.is_finite() && c_contact >= 0.0) {
        return Err(LinearModelError::InvalidOption {
            option: "contact damping [N·s/m]".into(),
            value: c_contact,
        });
    }
    Ok(())
}

/// Which coordinates of the full space (bodies' six each, then the rails' vertical inputs, two
/// per wheelset) are free and which prescribed inputs.
pub(super) struct Partition {
    /// The free coordinates.
    pub free: Vec<Coordinate>,
    /// The prescribed ones.
    pub inputs: Vec<Coordinate>,
    /// Index among the free coordinates of each full coordinate.
    pub free_index: Vec<Option<usize>>,
    /// Index among the inputs of each full coordinate.
    pub input_index: Vec<Option<usize>>,
}

/// The coordinates: a wheelset is free only in bounce and roll on a contact spring and, when
/// `running` (centred running at a speed), laterally and in yaw; held axes and held bodies are
/// inputs, the rails always are.
pub(super) fn partition(
    vehicle: &VehicleModel,
    options: &LinearModelOptions,
    n_rail: usize,
    running: bool,
) -> Partition {
    let nb = vehicle.bodies.len();
    let n_full = 6 * nb + n_rail;
    let with_contact = options.contact_stiffness_n_per_m.is_some();
    let mut full: Vec<Coordinate> = Vec::with_capacity(n_full);
    for b in 0..nb {
        for axis in Axis::ALL {
            full.push(Coordinate::Body { body: b, axis });
        }
    }
    for w in 0..n_rail / 2 {
        full.push(Coordinate::Rail {
            wheelset: w,
            side: 1,
        });
        full.push(Coordinate::Rail {
            wheelset: w,
            side: -1,
        });
    }
    let is_free = |c: &Coordinate| match *c {
        Coordinate::Rail { .. } => false,
        Coordinate::Body { axis, .. } if options.held_axes.contains(&axis) => false,
        Coordinate::Body { body, .. } if options.held_bodies.contains(&body) => false,
        Coordinate::Body { body, axis } => {
            if vehicle.bodies[body].role != BodyRole::Wheelset {
                true
            } else {
                (with_contact && matches!(axis, Axis::Z | Axis::Roll))
                    || (running && matches!(axis, Axis::Y | Axis::Yaw))
            }
        }
    };
    let mut free = Vec::new();
    let mut inputs = Vec::new();
    let mut free_index = vec![None; n_full];
    let mut input_index = vec![None; n_full];
    for (i, c) in full.iter().enumerate() {
        if is_free(c) {
            free_index[i] = Some(free.len());
            free.push(*c);
        } else {
            input_index[i] = Some(inputs.len());
            inputs.push(*c);
        }
    }
    Partition {
        free,
        inputs,
        free_index,
        input_index,
    }
}

/// The suspension elements: Jacobians of their deflections (element axes) in the full space.
pub(super) fn suspension_elements(
    vehicle: &VehicleModel,
    coms: &[Vector],
    n_full: usize,
) -> Vec<LinearElement> {
    let mut elements = Vec::new();
    for s in &vehicle.suspensions {
        let pb = &vehicle.bodies[s.parent];
        let a = pb.pose.transform_point(s.attachment_parent_m);
        let axes = Matrix::from_quat(pb.pose.rotation * s.axes_parent);
        let (r_p, r_c) = (a - coms[s.parent], a - coms[s.child]);
        let j = point_jacobian(axes, r_p, r_c, (s.parent, s.child), n_full);
        elements.push(LinearElement {
            j,
            k: s.stiffness_n_per_m,
            c: s.damping_n_s_per_m,
            series: s.series_dampers,
            friction: s.friction,
            axes,
            parent: Some(s.parent),
            child: s.child,
            r_parent: r_p,
            r_child: r_c,
        });
    }
    elements
}

/// Jacobian (3 × n_full) of an element's deflection `d = Eᵀ (δX_c + θ_c × r_c − δX_p −
/// θ_p × r_p)` (axes `E` in the world at rest, `r_p`, `r_c` the attachment point from the
/// parent's and the child's centres of mass) over the bodies' coordinates.
fn point_jacobian(
    axes: Matrix,
    r_p: Vector,
    r_c: Vector,
    (parent, child): (usize, usize),
    n_full: usize,
) -> DMatrix<f64> {
    let mut j = DMatrix::zeros(3, n_full);
    // θ × r = −[r]× θ
    let et = axes.transpose();
    let (jc_t, jc_r) = (et, et * skew(r_c) * -1.0);
    let (jp_t, jp_r) = (et * -1.0, et * skew(r_p));
    for (b, bt, br) in [(child, jc_t, jc_r), (parent, jp_t, jp_r)] {
        for r in 0..3 {
            for c in 0..3 {
                j[(r, 6 * b + c)] += bt.col(c)[r];
                j[(r, 6 * b + 3 + c)] += br.col(c)[r];
            }
        }
    }
    j
}

/// Adds the anti-roll bars' stiffness `k_φ θᵀθ`, `θ = (d_l,z − d_r,z) / (2b)`, to `k_full`
/// (no preload: a bar is mounted free of torsion at the static equilibrium).
pub(super) fn add_anti_roll_stiffness(
    k_full: &mut DMatrix<f64>,
    vehicle: &VehicleModel,
    coms: &[Vector],
) {
    let n_full = k_full.nrows();
    for bar in &vehicle.anti_roll_bars {
        let pb = &vehicle.bodies[bar.parent];
        let axes = Matrix::from_quat(pb.pose.rotation * bar.axes_parent);
        let [l, r] = bar.link_points_parent_m().map(|p| {
            let a = pb.pose.transform_point(p);
            let (r_p, r_c) = (a - coms[bar.parent], a - coms[bar.child]);
            point_jacobian(axes, r_p, r_c, (bar.parent, bar.child), n_full)
        });
        let theta = (l.rows(2, 1) - r.rows(2, 1)) / (2.0 * bar.half_span_m);
        *k_full += theta.transpose() * &theta * bar.roll_stiffness_nm_per_rad;
    }
}

/// Vertical contact springs `kc` \[N/m\] (damping `cc` [N·s/m]) under each wheel's tread datum,
/// to the rail inputs.
pub(super) fn contact_elements(
    vehicle: &VehicleModel,
    coms: &[Vector],
    n_full: usize,
    kc: f64,
    cc: f64,
) -> Vec<LinearElement> {
    let nb = vehicle.bodies.len();
    let mut elements = Vec::new();
    for (w, ws) in vehicle.wheelsets.iter().enumerate() {
        let b = ws.body;
        let body = &vehicle.bodies[b];
        for (s, side) in [(0usize, 1.0), (1, -1.0)] {
            // wheel point on the axle line, under the tread datum; vertical spring to the rail
            let p = body.pose.transform_point(Vector::new(
                0.0,
                side * ws.half_tread_datum_distance_m(),
                0.0,
            ));
            let r_c = p - coms[b];
            let mut j = DMatrix::zeros(3, n_full);
            let rot = skew(r_c) * -1.0;
            j[(2, 6 * b + 2)] = 1.0;
            for c in 0..3 {
                j[(2, 6 * b + 3 + c)] = rot.col(c)[2];
            }
            j[(2, 6 * nb + 2 * w + s)] = -1.0;
            elements.push(LinearElement {
                j,
                k: Vector::new(0.0, 0.0, kc),
                c: Vector::new(0.0, 0.0, cc),
                series: [None; 3],
                friction: [None; 3],
                axes: Matrix::IDENTITY,
                parent: None,
                child: b,
                r_parent: Vector::ZERO,
                r_child: r_c,
            });
        }
    }
    elements
}

/// The full-space matrices.
pub(super) struct FullMatrices {
    /// Stiffness.
    pub k: DMatrix<f64>,
    /// Damping.
    pub c: DMatrix<f64>,
    /// Mass.
    pub m: DMatrix<f64>,
    /// Gravity forces.
    pub g: DVector<f64>,
}

/// Material stiffness and damping of the elements, mass and gravity of the bodies, full space.
pub(super) fn full_matrices(
    vehicle: &VehicleModel,
    elements: &[LinearElement],
    gravity_m_s2: f64,
    n_full: usize,
) -> FullMatrices {
    let mut k_full = DMatrix::zeros(n_full, n_full);
    let mut c_full = DMatrix::zeros(n_full, n_full);
    for e in elements {
        // Jᵀ diag(k) J over the few coordinates the element touches (its two bodies': the
        // dense products over every coordinate made assembly grow with the cube of the model)
        let cols: Vec<usize> = (0..n_full)
            .filter(|&c| e.j.column(c).iter().any(|&v| v != 0.0))
            .collect();
        for &a in &cols {
            for &b in &cols {
                let (mut kab, mut cab) = (0.0, 0.0);
                for r in 0..3 {
                    let jj = e.j[(r, a)] * e.j[(r, b)];
                    kab += e.k[r] * jj;
                    cab += e.c[r] * jj;
                }
                k_full[(a, b)] += kab;
                c_full[(a, b)] += cab;
            }
        }
    }
    let mut m_full = DMatrix::zeros(n_full, n_full);
    let mut g_full = DVector::zeros(n_full);
    for (b, body) in vehicle.bodies.iter().enumerate() {
        for i in 0..3 {
            m_full[(6 * b + i, 6 * b + i)] = body.mass_kg;
        }
        add_block(
            &mut m_full,
            6 * b + 3,
            6 * b + 3,
            &body.inertia_vehicle_kg_m2(),
            1.0,
        );
        g_full[6 * b + 2] = -body.mass_kg * gravity_m_s2;
    }
    FullMatrices {
        k: k_full,
        c: c_full,
        m: m_full,
        g: g_full,
    }
}

/// Adds the geometric stiffness of the elements' preloads (element axes) to `k_full`.
pub(super) fn add_geometric_stiffness(
    k_full: &mut DMatrix<f64>,
    elements: &[LinearElement],
    preloads: &[Vector],
) {
    for (e, f0_local) in elements.iter().zip(preloads) {
        let f0 = e.axes * *f0_local;
        let sym = |a: Vector, b: Vector| (outer(a, b) + outer(b, a)) * 0.5;
        let c = e.child;
        let kcc = Matrix::IDENTITY * f0.dot(e.r_child) - sym(f0, e.r_child);
        add_block(k_full, 6 * c + 3, 6 * c + 3, &kcc, 1.0);
        if let Some(p) = e.parent {
            let kpp = Matrix::IDENTITY * f0.dot(e.r_parent) - sym(f0, e.r_parent);
            add_block(k_full, 6 * p + 3, 6 * p + 3, &kpp, 1.0);
            let bm = skew(f0) * -1.0; // θ_pᵀ B Δx
            add_block(k_full, 6 * p + 3, 6 * c, &bm, 1.0);
            add_block(k_full, 6 * c, 6 * p + 3, &bm.transpose(), 1.0);
            add_block(k_full, 6 * p + 3, 6 * p, &bm, -1.0);
            add_block(k_full, 6 * p, 6 * p + 3, &bm.transpose(), -1.0);
            let kpc = outer(e.r_child, f0) - Matrix::IDENTITY * f0.dot(e.r_child);
            add_block(k_full, 6 * p + 3, 6 * c + 3, &kpc, 1.0);
            add_block(k_full, 6 * c + 3, 6 * p + 3, &kpc.transpose(), 1.0);
        }
    }
}

/// Adds the linearised wheel–rail forces of centred running (see [`super::running`]) to the
/// full stiffness and damping matrices, at each wheelset's lateral and yaw coordinates.
pub(super) fn add_running_terms(
    k_full: &mut DMatrix<f64>,
    c_full: &mut DMatrix<f64>,
    vehicle: &VehicleModel,
    running: &super::Running,
) {
    for (w, ws) in vehicle.wheelsets.iter().enumerate() {
        let Some(lin) = running.of(w) else { continue };
        let (k, c) = lin.terms(running.speed_m_s);
        let idx = [
            6 * ws.body + Axis::Y.offset(),
            6 * ws.body + Axis::Yaw.offset(),
        ];
        for r in 0..2 {
            for col in 0..2 {
                k_full[(idx[r], idx[col])] += k[r][col];
                c_full[(idx[r], idx[col])] += c[r][col];
            }
        }
    }
}

/// One series damper's stroke as a first-order state: its element axis's Jacobian row (full
/// space), series stiffness and damping.
pub(super) struct SeriesAxis {
    /// Row of the element's Jacobian (1 × n_full).
    pub j: DMatrix<f64>,
    /// Series stiffness [N/m].
    pub k: f64,
    /// Damping [N·s/m].
    pub c: f64,
}

/// The series dampers of the elements, and their stiffness `k_s jᵀ j` added to `k_full`:
/// with the stroke `u` as a state, the branch force is `k_s (j x − u)` and `c u̇` equals it.
pub(super) fn series_axes(
    k_full: &mut DMatrix<f64>,
    elements: &[LinearElement],
) -> Vec<SeriesAxis> {
    let mut out = Vec::new();
    for e in elements {
        for (i, s) in e.series.iter().enumerate() {
            if let Some(s) = s {
                let j = e.j.rows(i, 1).into_owned();
                *k_full += j.transpose() * &j * s.stiffness_n_per_m;
                out.push(SeriesAxis {
                    j,
                    k: s.stiffness_n_per_m,
                    c: s.damping_n_s_per_m,
                });
            }
        }
    }
    out
}

/// Adds the friction elements' stick stiffness `k_t jᵀ j` to `k_full`: the linear model takes
/// them stuck (their small-amplitude limit), their forces resolved from the static `preloads`.
pub(super) fn add_friction_stiffness(
    k_full: &mut DMatrix<f64>,
    elements: &[LinearElement],
    preloads: &[Vector],
) {
    for e in elements {
        for (i, spec) in e.friction.iter().enumerate() {
            if let Some(spec) = spec {
                let k = spec
                    .resolve(|el, axis| preloads[el][axis])
                    .stick_stiffness_n_per_m;
                let j = e.j.rows(i, 1);
                *k_full += j.transpose() * j * k;
            }
        }
    }
}
