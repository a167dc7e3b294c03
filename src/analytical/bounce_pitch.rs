//! The vertical bounce–pitch model of the paper's equations (2)–(11) (carbody, two bogies, four
//! wheelsets), derived again in closed form.
//!
//! Coordinates (seed notation, index p body, w bogie, z wheelset in the paper; here c, b, w):
//! carbody bounce `u_c` and pitch `φ_c`, bogie bounce and pitch `u_b1, φ_b1, u_b2, φ_b2`, and
//! with a contact spring the wheelset bounces `u_w1 … u_w4`. Bounce is positive up; pitch `φ` is
//! positive **nose up**, so a point at distance `x` ahead of a body's centre moves by `u + x φ`
//! (`φ = −θ_y` in the right-handed track frame). Bogie 1 leads at `+L_c`; wheelsets 1, 2 are the
//! front and rear axles of bogie 1 at `±L_w`, wheelsets 3, 4 those of bogie 2.
//!
//! `K_s, C_s` are the secondary vertical stiffness and damping **per bogie** (both sides),
//! `K_p, C_p` the primary ones **per axle**, `k_c, c_c` the contact ones per axle. With Lagrange's
//! equations from `T = ½ Σ m u̇² + ½ Σ J φ̇²`, `V = ½ Σ K Δ²`, `R = ½ Σ C Δ̇²`:
//!
//! ```text
//! (2)  M_c ü_c  + 2C_s u̇_c + 2K_s u_c − C_s(u̇_b1 + u̇_b2) − K_s(u_b1 + u_b2) = 0
//! (3)  J_c φ̈_c  + 2C_s L_c² φ̇_c + 2K_s L_c² φ_c − C_s L_c(u̇_b1 − u̇_b2) − K_s L_c(u_b1 − u_b2) = 0
//! (4)  M_b ü_b1 + (C_s + 2C_p) u̇_b1 + (K_s + 2K_p) u_b1 − C_s(u̇_c + L_c φ̇_c) − K_s(u_c + L_c φ_c)
//!               − C_p(u̇_w1 + u̇_w2) − K_p(u_w1 + u_w2) = 0
//! (5)  J_b φ̈_b1 + 2C_p L_w² φ̇_b1 + 2K_p L_w² φ_b1 − C_p L_w(u̇_w1 − u̇_w2) − K_p L_w(u_w1 − u_w2) = 0
//! (6)  M_b ü_b2 + (C_s + 2C_p) u̇_b2 + (K_s + 2K_p) u_b2 − C_s(u̇_c − L_c φ̇_c) − K_s(u_c − L_c φ_c)
//!               − C_p(u̇_w3 + u̇_w4) − K_p(u_w3 + u_w4) = 0
//! (7)  J_b φ̈_b2 + 2C_p L_w² φ̇_b2 + 2K_p L_w² φ_b2 − C_p L_w(u̇_w3 − u̇_w4) − K_p L_w(u_w3 − u_w4) = 0
//! (8)  M_w ü_w1 + C_p u̇_w1 + K_p u_w1 − C_p(u̇_b1 + L_w φ̇_b1) − K_p(u_b1 + L_w φ_b1) + P_1 = 0
//! (9)  M_w ü_w2 + C_p u̇_w2 + K_p u_w2 − C_p(u̇_b1 − L_w φ̇_b1) − K_p(u_b1 − L_w φ_b1) + P_2 = 0
//! (10) M_w ü_w3 + C_p u̇_w3 + K_p u_w3 − C_p(u̇_b2 + L_w φ̇_b2) − K_p(u_b2 + L_w φ_b2) + P_3 = 0
//! (11) M_w ü_w4 + C_p u̇_w4 + K_p u_w4 − C_p(u̇_b2 − L_w φ̇_b2) − K_p(u_b2 − L_w φ_b2) + P_4 = 0
//! ```
//!
//! with the dynamic wheel–rail force `P_i = k_c (u_wi − r_i) + c_c (u̇_wi − ṙ_i)` over the rail
//! height `r_i`. Corrections to the printed equations: in (3) the last term is `+K L_c u_b2`
//! (printed `−K_w L_c u_wz2`); in (4) the carbody term is `K_s(u_c + L_c φ_c)` (printed with
//! `u_wz2` in place of the pitch angle) and the primary terms are `K_p u_w1 + K_p u_w2` (printed
//! `K_pr u_w2` twice); in (6) the rear bogie sees `u_c − L_c φ_c` (printed `+`); in (9) and (11)
//! the rear axles see `u_b − L_w φ_b` (printed `+`), and (11) carries `P_4` (printed `P_WR3`).
//! On rigid rails (no contact spring) `u_wi = r_i` are prescribed and (8)–(11) give the wheel
//! forces.

use nalgebra::DMatrix;

use crate::vehicle::{BodyRole, VehicleModel};

/// Parameters of the seed's vertical model, taken from a vehicle description.
#[derive(Clone, Debug, PartialEq)]
pub struct BouncePitchParameters {
    /// Carbody mass \[kg\].
    pub carbody_mass_kg: f64,
    /// Carbody pitch inertia [kg·m²].
    pub carbody_pitch_inertia_kg_m2: f64,
    /// Bogie mass \[kg\].
    pub bogie_mass_kg: f64,
    /// Bogie pitch inertia [kg·m²].
    pub bogie_pitch_inertia_kg_m2: f64,
    /// Wheelset mass \[kg\].
    pub wheelset_mass_kg: f64,
    /// Secondary vertical stiffness per bogie [N/m].
    pub secondary_stiffness_n_per_m: f64,
    /// Secondary vertical damping per bogie [N·s/m].
    pub secondary_damping_n_s_per_m: f64,
    /// Primary vertical stiffness per axle [N/m].
    pub primary_stiffness_n_per_m: f64,
    /// Primary vertical damping per axle [N·s/m].
    pub primary_damping_n_s_per_m: f64,
    /// Half the bogie centre distance `L_c` \[m\].
    pub half_bogie_distance_m: f64,
    /// Half the bogie wheelbase `L_w` \[m\].
    pub half_wheelbase_m: f64,
}

/// Why a vehicle does not fit the seed's layout.
#[derive(Debug, thiserror::Error)]
#[error("vehicle `{vehicle}` does not have the seed's layout: {reason}")]
pub struct LayoutError {
    /// Vehicle name.
    pub vehicle: String,
    /// What is missing.
    pub reason: String,
}

impl BouncePitchParameters {
    /// Reads the parameters from a vehicle with one carbody, two bogies and two wheelsets per
    /// bogie, symmetric front to rear.
    pub fn from_vehicle(v: &VehicleModel) -> Result<Self, LayoutError> {
        let err = |reason: String| LayoutError {
            vehicle: v.name.clone(),
            reason,
        };
        let carbodies: Vec<usize> = v.bodies_with_role(BodyRole::Carbody).collect();
        let bogies: Vec<usize> = v.bodies_with_role(BodyRole::Bogie).collect();
        let wheelsets: Vec<usize> = v.bodies_with_role(BodyRole::Wheelset).collect();
        let [c] = carbodies[..] else {
            return Err(err(format!("{} carbodies", carbodies.len())));
        };
        if bogies.len() != 2 || wheelsets.len() != 4 {
            return Err(err(format!(
                "{} bogies and {} wheelsets",
                bogies.len(),
                wheelsets.len()
            )));
        }
        let vertical = |a: usize, b: usize| -> (f64, f64) {
            v.suspensions
                .iter()
                .filter(|s| (s.parent == a && s.child == b) || (s.parent == b && s.child == a))
                .fold((0.0, 0.0), |(k, cc), s| {
                    (k + s.stiffness_n_per_m.z, cc + s.damping_n_s_per_m.z)
                })
        };
        let xc = v.bodies[c].com_vehicle_m().x;
        let (ks, cs) = vertical(c, bogies[0]);
        let lc = (v.bodies[bogies[0]].com_vehicle_m().x - xc).abs();
        let xb = v.bodies[bogies[0]].com_vehicle_m().x;
        let axle = wheelsets
            .iter()
            .copied()
            .find(|&w| vertical(bogies[0], w).0 > 0.0)
            .ok_or_else(|| err("no primary element on the first bogie".into()))?;
        let (kp, cp) = vertical(bogies[0], axle);
        let lw = (v.bodies[axle].com_vehicle_m().x - xb).abs();
        Ok(BouncePitchParameters {
            carbody_mass_kg: v.bodies[c].mass_kg,
            carbody_pitch_inertia_kg_m2: v.bodies[c].inertia_vehicle_kg_m2().y_axis.y,
            bogie_mass_kg: v.bodies[bogies[0]].mass_kg,
            bogie_pitch_inertia_kg_m2: v.bodies[bogies[0]].inertia_vehicle_kg_m2().y_axis.y,
            wheelset_mass_kg: v.bodies[axle].mass_kg,
            secondary_stiffness_n_per_m: ks,
            secondary_damping_n_s_per_m: cs,
            primary_stiffness_n_per_m: kp,
            primary_damping_n_s_per_m: cp,
            half_bogie_distance_m: lc,
            half_wheelbase_m: lw,
        })
    }
}

/// The matrices of equations (2)–(11).
#[derive(Clone, Debug, PartialEq)]
pub struct BouncePitchMatrices {
    /// Mass matrix.
    pub m: DMatrix<f64>,
    /// Damping matrix.
    pub c: DMatrix<f64>,
    /// Stiffness matrix.
    pub k: DMatrix<f64>,
}

/// Builds M, C, K of equations (2)–(7) (rigid rails: 6 coordinates `u_c, φ_c, u_b1, φ_b1,
/// u_b2, φ_b2`) or, with a contact stiffness and damping per axle, of (2)–(11) (10 coordinates,
/// wheelset bounces last).
pub fn matrices(
    p: &BouncePitchParameters,
    contact_per_axle: Option<(f64, f64)>,
) -> BouncePitchMatrices {
    let n = if contact_per_axle.is_some() { 10 } else { 6 };
    let mut m = DMatrix::zeros(n, n);
    for (i, v) in [
        p.carbody_mass_kg,
        p.carbody_pitch_inertia_kg_m2,
        p.bogie_mass_kg,
        p.bogie_pitch_inertia_kg_m2,
        p.bogie_mass_kg,
        p.bogie_pitch_inertia_kg_m2,
    ]
    .into_iter()
    .enumerate()
    {
        m[(i, i)] = v;
    }
    if n == 10 {
        for i in 6..10 {
            m[(i, i)] = p.wheelset_mass_kg;
        }
    }
    // Each spring: Δ = Σ a_j q_j; contributes a aᵀ times its coefficient. Wheelset terms only
    // when wheelsets are coordinates.
    let build = |ks: f64, kp: f64, kc: f64| {
        let mut k = DMatrix::zeros(n, n);
        let mut add = |terms: &[(usize, f64)], coef: f64| {
            for &(i, a) in terms {
                for &(j, b) in terms {
                    if i < n && j < n {
                        k[(i, j)] += coef * a * b;
                    }
                }
            }
        };
        let (lc, lw) = (p.half_bogie_distance_m, p.half_wheelbase_m);
        // secondary: bogie 1 at +L_c, bogie 2 at −L_c: Δ = u_b − (u_c ± L_c φ_c)
        add(&[(2, 1.0), (0, -1.0), (1, -lc)], ks);
        add(&[(4, 1.0), (0, -1.0), (1, lc)], ks);
        // primary: Δ = u_w − (u_b ± L_w φ_b)
        for (w, b, s) in [(6, 2, 1.0), (7, 2, -1.0), (8, 4, 1.0), (9, 4, -1.0)] {
            if n == 10 {
                add(&[(w, 1.0), (b, -1.0), (b + 1, -s * lw)], kp);
            } else {
                add(&[(b, -1.0), (b + 1, -s * lw)], kp);
            }
            if n == 10 {
                add(&[(w, 1.0)], kc);
            }
        }
        k
    };
    let (kc, cc) = contact_per_axle.unwrap_or((0.0, 0.0));
    BouncePitchMatrices {
        m,
        k: build(
            p.secondary_stiffness_n_per_m,
            p.primary_stiffness_n_per_m,
            kc,
        ),
        c: build(
            p.secondary_damping_n_s_per_m,
            p.primary_damping_n_s_per_m,
            cc,
        ),
    }
}
