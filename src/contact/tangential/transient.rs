//! Transient creep: the creepages a patch's forces follow, relaxed over the relaxation length,
//! so that the creep forces stay right at any speed and smooth through standstill.
//!
//! Steady rolling gives the creepages `ξ = s / V` (the sliding velocity `s` of the wheel over
//! the rail at the contact point over the rolling speed `V`): a damper of coefficient
//! `G c² C / V` on the wheelset, which grows without bound as the vehicle slows and would need
//! a step below `2 m / c` of explicit integration. The material of the patch does not follow
//! the sliding at once, though: the elastic tangential displacement `u` it carries builds up
//! over the distance rolled. With `L` the relaxation length (the steady force over the
//! patch's tangential stiffness), the effective creepages the forces follow obey
//!
//! ```text
//! L dξ/dt + V ξ = s          (per direction: longitudinal, lateral, and spin with ω_n)
//! ```
//!
//! which relaxes to `s / V` within a few `L / V` (0.2 ms at 50 m/s: steady rolling, Kalker's
//! forces) and at standstill integrates the sliding into a tangential spring `k_t = G c² C / L`
//! (Cattaneo–Mindlin's initial stiffness), which an explicit step carries stably. The effective
//! creepages are bounded where the linear force they give reaches three times `μ N` (where
//! Shen–Hedrick–Elkins' saturation is complete): the patch slides and its elastic displacement
//! stops growing (a radial return mapping, smooth in time: the direction it keeps is the
//! relaxed creepages', an integral of the sliding, not the sliding's own, which flips with it
//! through zero and made an explicit step chatter).
//!
//! The relaxation length follows from Mindlin's tangential stiffness of a circular patch of
//! radius `c = √(ab)` between equal bodies, `k_t = 4 G c / (2 − ν)` (Johnson, *Contact
//! Mechanics*, 1985, eq. 7.41), against Kalker's coefficient: `c C (2 − ν) / 4`, with C the
//! mean of C₁₁ and C₂₂ (which differ by about 12 % at a/b = 1), one length for the three
//! directions — so that in steady sliding the bounded creepages keep the sliding's direction
//! and the forces are steady rolling's (a simplification: the elliptic patch's two stiffnesses
//! and the spin's own relaxation are not separated). About 1.7 c, the patch's length, as
//! transient rolling theory has it.
//!
//! The update over a step takes the coefficients as constant and the sliding as linear in time
//! through two values: its mean over the step just taken, `s̄`, and its value now, `s` (with the
//! velocities predicted to the instant of the evaluation); and solves the equation exactly for
//! that input. The mean is the bodies' velocities as rapier moved them (a symplectic-Euler
//! position step is that velocity times the step) taken through the contact's geometry at the
//! middle of the step, the mean of its last two evaluations ([`SlidingFrame`], world frame: the
//! local track frame turns along a curve). The elastic displacement at standstill then grows
//! by exactly `s̄ h`, as a spring on the positions does (an increment lagging by half a step,
//! or a trapezoid of predicted velocities, acts as negative damping on the stiff contact); in
//! steady rolling the creepages are `s / V` of the moment. Second order in the step and stable
//! for any `V h / L`.

use rapier3d_f64::math::{Rotation, Vector};

use super::{Creepages, KalkerCoefficients};

/// The sliding of the wheel over the rail at a contact point, in the contact frame: the
/// velocity of the wheel's material point relative to the rail's (x rolling, y lateral) and
/// the relative angular velocity about the contact normal.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Sliding {
    /// Longitudinal sliding velocity [m/s].
    pub longitudinal_m_s: f64,
    /// Lateral sliding velocity [m/s].
    pub lateral_m_s: f64,
    /// Relative angular velocity about the normal (spin) [rad/s].
    pub spin_rad_s: f64,
}

impl Sliding {
    /// The steady-rolling creepages at rolling speed `v_m_s` [m/s] (> 0).
    pub fn over(&self, v_m_s: f64) -> Creepages {
        Creepages {
            longitudinal: self.longitudinal_m_s / v_m_s,
            lateral: self.lateral_m_s / v_m_s,
            spin_1pm: self.spin_rad_s / v_m_s,
        }
    }
}

/// The relaxation length of a patch \[m\] from Kalker's coefficients `k` of its a/b, its
/// semi-axes `a_m`, `b_m` \[m\] and Poisson's ratio `nu` (see the module doc).
pub fn relaxation_length_m(k: &KalkerCoefficients, a_m: f64, b_m: f64, nu: f64) -> f64 {
    let c = (a_m * b_m).sqrt();
    c * (2.0 - nu) / 4.0 * 0.5 * (k.c11 + k.c22)
}

/// How a patch turns the wheelset's motion into sliding, world frame: the lever arm from the
/// wheelset's centre to the contact point, the contact frame, and the rail surface's velocity.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SlidingFrame {
    /// From the wheelset's centre to the contact point \[m\].
    pub lever_m: Vector,
    /// Rolling direction (unit).
    pub tangent_x: Vector,
    /// Lateral direction (unit).
    pub tangent_y: Vector,
    /// Normal, from the rail into the wheel (unit).
    pub normal: Vector,
    /// Velocity of the rail surface [m/s].
    pub rail_velocity_m_s: Vector,
}

impl SlidingFrame {
    /// The sliding of a wheelset moving at `linear_m_s` [m/s] and `angular_rad_s` [rad/s]
    /// (same frame as this one).
    pub fn sliding(&self, linear_m_s: Vector, angular_rad_s: Vector) -> Sliding {
        let v = linear_m_s + angular_rad_s.cross(self.lever_m) - self.rail_velocity_m_s;
        Sliding {
            longitudinal_m_s: v.dot(self.tangent_x),
            lateral_m_s: v.dot(self.tangent_y),
            spin_rad_s: angular_rad_s.dot(self.normal),
        }
    }

    /// The frame rotated by `r` (from the local track frame into the world).
    pub fn rotated(&self, r: Rotation) -> Self {
        Self {
            lever_m: r * self.lever_m,
            tangent_x: r * self.tangent_x,
            tangent_y: r * self.tangent_y,
            normal: r * self.normal,
            rail_velocity_m_s: r * self.rail_velocity_m_s,
        }
    }

    /// The mean of two slidings of the same motion through this frame and `other` (the
    /// geometry at the middle of a step from its two ends).
    pub fn mean_sliding(
        &self,
        other: &SlidingFrame,
        linear_m_s: Vector,
        angular_rad_s: Vector,
    ) -> Sliding {
        let (a, b) = (
            self.sliding(linear_m_s, angular_rad_s),
            other.sliding(linear_m_s, angular_rad_s),
        );
        Sliding {
            longitudinal_m_s: 0.5 * (a.longitudinal_m_s + b.longitudinal_m_s),
            lateral_m_s: 0.5 * (a.lateral_m_s + b.lateral_m_s),
            spin_rad_s: 0.5 * (a.spin_rad_s + b.spin_rad_s),
        }
    }
}

/// What a patch remembers from one evaluation to the next.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CreepMemory {
    /// The patch's place on the wheel profile \[m\] (how the next evaluation finds it).
    pub s_wheel_m: f64,
    /// The effective creepages its forces followed.
    pub creepages: Creepages,
    /// Its geometry then, world frame.
    pub frame: SlidingFrame,
}

/// The sliding of one step: its mean over the step just taken and its value at the end, the
/// instant of the evaluation (see the module doc).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct StepSliding {
    /// Mean over the step.
    pub mean: Sliding,
    /// At its end.
    pub now: Sliding,
}

/// One direction's relaxation over a step of `h_s` from `xi0`: the sliding linear in time with
/// mean `mean` and end value `now`, rolling speed `v` [m/s] (≥ 0), relaxation length `l` \[m\].
#[inline]
fn relax(xi0: f64, mean: f64, now: f64, v: f64, l: f64, h_s: f64) -> f64 {
    // the linear input's start value
    let (s0, s1) = (2.0 * mean - now, now);
    let x = v * h_s / l;
    // φ₁ = (1 − e^−x)/x and g = (x − 1 + e^−x)/x², the weights of the mean and the end of a
    // linear input, by their series where x is small
    let (decay, phi1, g) = if x < 1e-4 {
        (1.0 - x, 1.0 - 0.5 * x, 0.5 - x / 6.0)
    } else {
        let e = (-x).exp();
        let phi1 = -(-x).exp_m1() / x;
        (e, phi1, (1.0 - phi1) / x)
    };
    decay * xi0 + (h_s / l) * (s0 * (phi1 - g) + s1 * g)
}

/// The effective creepages after a step of `h_s` \[s\] from `memory` with the step's sliding
/// `sliding`, at rolling speed `v_m_s` [m/s], with relaxation length `length_m` (see
/// [`relaxation_length_m`]); `linear_force` gives the magnitude of the linear creep force of
/// creepages \[N\] and `limit_n` is `μ N`: beyond three times it the creepages are brought
/// back onto it (the patch slides: see [`bounded`]).
pub fn relaxed(
    memory: &CreepMemory,
    sliding: &StepSliding,
    v_m_s: f64,
    length_m: f64,
    h_s: f64,
    linear_force: impl Fn(&Creepages) -> f64,
    limit_n: f64,
) -> Creepages {
    let (v, l) = (v_m_s.abs(), length_m);
    let (m, s, now) = (&memory.creepages, &sliding.mean, &sliding.now);
    let xi = Creepages {
        longitudinal: relax(
            m.longitudinal,
            s.longitudinal_m_s,
            now.longitudinal_m_s,
            v,
            l,
            h_s,
        ),
        lateral: relax(m.lateral, s.lateral_m_s, now.lateral_m_s, v, l, h_s),
        spin_1pm: relax(m.spin_1pm, s.spin_rad_s, now.spin_rad_s, v, l, h_s),
    };
    bounded(xi, linear_force, limit_n)
}

/// Creepages scaled back onto the linear force of three times `limit_n` \[N\] where theirs
/// exceeds it (the patch in full slip), keeping their direction.
pub fn bounded(xi: Creepages, linear_force: impl Fn(&Creepages) -> f64, limit_n: f64) -> Creepages {
    let f = linear_force(&xi);
    let cap = 3.0 * limit_n;
    if !(f > cap && f.is_finite()) {
        return xi;
    }
    let r = cap / f;
    Creepages {
        longitudinal: xi.longitudinal * r,
        lateral: xi.lateral * r,
        spin_1pm: xi.spin_1pm * r,
    }
}

/// The effective creepages of a patch seen for the first time: steady rolling, `s / V`, at a
/// rolling speed `v_m_s` [m/s] at or above `floor_m_s`; below it `s V / floor²`, fading
/// continuously to none at standstill (a patch that closes on a standing wheel carries no
/// elastic displacement yet); bounded as [`bounded`].
pub fn fresh(
    now: &Sliding,
    v_m_s: f64,
    floor_m_s: f64,
    linear_force: impl Fn(&Creepages) -> f64,
    limit_n: f64,
) -> Creepages {
    let v = v_m_s.abs();
    let per = if v >= floor_m_s {
        1.0 / v
    } else {
        v / (floor_m_s * floor_m_s)
    };
    let xi = Creepages {
        longitudinal: now.longitudinal_m_s * per,
        lateral: now.lateral_m_s * per,
        spin_1pm: now.spin_rad_s * per,
    };
    bounded(xi, linear_force, limit_n)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn s(x: f64) -> Sliding {
        Sliding {
            longitudinal_m_s: x,
            lateral_m_s: -0.5 * x,
            spin_rad_s: 2.0 * x,
        }
    }

    /// A step whose sliding is constant at `x`.
    fn steady(x: f64) -> StepSliding {
        StepSliding {
            mean: s(x),
            now: s(x),
        }
    }

    fn memory(xi: Creepages) -> CreepMemory {
        CreepMemory {
            s_wheel_m: 0.0,
            creepages: xi,
            frame: SlidingFrame {
                lever_m: Vector::ZERO,
                tangent_x: Vector::X,
                tangent_y: Vector::Y,
                normal: Vector::Z,
                rail_velocity_m_s: Vector::ZERO,
            },
        }
    }

    const NO_CAP: f64 = f64::INFINITY;

    #[test]
    fn constant_sliding_relaxes_to_steady_rolling() {
        // 0.03 m/s of sliding at 30 m/s: 1e-3, reached after a few L/V
        let (v, l, h) = (30.0, 0.01, 2.5e-4);
        let mut m = memory(Creepages::default());
        for _ in 0..40 {
            m = memory(relaxed(&m, &steady(0.03), v, l, h, |_| 0.0, NO_CAP));
        }
        assert!((m.creepages.longitudinal - 1e-3).abs() < 1e-12);
        assert!((m.creepages.spin_1pm - 2e-3).abs() < 1e-12);
        // a step far longer than L / V gives s / V of the moment at once (less the lag of
        // L / V behind the sliding's rise over the step: 4.4e-4 here)
        let step = StepSliding {
            mean: s(0.01),
            now: s(0.03),
        };
        let xi = relaxed(
            &memory(Creepages::default()),
            &step,
            v,
            l,
            1.0,
            |_| 0.0,
            NO_CAP,
        );
        assert!((xi.lateral / -0.5e-3 - 1.0).abs() < 5e-4, "{}", xi.lateral);
    }

    #[test]
    fn at_standstill_the_mean_sliding_is_integrated() {
        // V = 0: L Δξ = s̄ h exactly, whatever the sliding at the end
        let (l, h) = (0.008, 1e-3);
        let step = StepSliding {
            mean: s(2e-3),
            now: s(5e-3),
        };
        let xi = relaxed(
            &memory(Creepages::default()),
            &step,
            0.0,
            l,
            h,
            |_| 0.0,
            NO_CAP,
        );
        assert!((xi.longitudinal - 2e-3 * h / l).abs() < 1e-15);
        // and nothing fresh at standstill
        assert_eq!(
            fresh(&s(1.0), 0.0, 0.1, |_| 0.0, NO_CAP),
            Creepages::default()
        );
        assert!((fresh(&s(0.3), 30.0, 0.1, |_| 0.0, NO_CAP).longitudinal - 0.01).abs() < 1e-15);
        // continuous across the floor
        let below = fresh(&s(0.3), 0.1 - 1e-12, 0.1, |_| 0.0, NO_CAP).longitudinal;
        assert!((below - 3.0).abs() < 1e-9, "{below}");
    }

    #[test]
    fn the_update_is_second_order() {
        // against the closed form of L ξ' + V ξ = s(t) for s = sin(ωt), fed the step's mean and
        // end values as the time loop does, at three V h / L
        let (l, w) = (0.01, 300.0);
        for v in [0.5, 5.0, 50.0] {
            let exact = |t: f64| {
                let lam = v / l;
                let den = lam * lam + w * w;
                ((lam * (w * t).sin() - w * (w * t).cos()) + w * (-lam * t).exp()) / (l * den)
            };
            let err = |h: f64| {
                let n = (0.05 / h).round() as usize;
                let mut m = memory(Creepages::default());
                for i in 1..=n {
                    let (t0, t1) = ((i - 1) as f64 * h, i as f64 * h);
                    let mean = ((w * t0).cos() - (w * t1).cos()) / (w * h);
                    let step = StepSliding {
                        mean: Sliding {
                            longitudinal_m_s: mean,
                            ..Default::default()
                        },
                        now: Sliding {
                            longitudinal_m_s: (w * t1).sin(),
                            ..Default::default()
                        },
                    };
                    m = memory(relaxed(&m, &step, v, l, h, |_| 0.0, NO_CAP));
                }
                (m.creepages.longitudinal - exact(n as f64 * h)).abs()
            };
            let (e1, e2) = (err(2e-4), err(1e-4));
            let order = (e1 / e2).log2();
            assert!(order > 1.9, "V {v}: order {order}: {e1} {e2}");
        }
    }

    #[test]
    fn sliding_stops_the_elastic_displacement_growing() {
        // linear force 1e8 N per unit creepage, μN = 3e3 N: capped at 9e3 N
        let f = |c: &Creepages| 1e8 * (c.longitudinal.powi(2) + c.lateral.powi(2)).sqrt();
        let xi = relaxed(
            &memory(Creepages::default()),
            &steady(1.0),
            0.0,
            0.01,
            1e-3,
            f,
            3e3,
        );
        assert!((f(&xi) - 9e3).abs() < 1e-6, "{}", f(&xi));
        assert!(xi.longitudinal > 0.0 && xi.lateral < 0.0 && xi.spin_1pm > 0.0);
        // steady sliding at speed ends along the sliding (one length for all directions)
        let mut m = memory(Creepages::default());
        for _ in 0..200 {
            m = memory(relaxed(&m, &steady(1.0), 30.0, 0.01, 2.5e-4, f, 3e3));
        }
        let c = m.creepages;
        assert!((c.lateral / c.longitudinal + 0.5).abs() < 1e-9, "{c:?}");
        assert!((c.spin_1pm / c.longitudinal - 2.0).abs() < 1e-9, "{c:?}");
    }

    #[test]
    fn the_relaxation_length_is_about_the_patch_length() {
        let k = super::super::kalker::coefficients(1.0, 0.25);
        let l = relaxation_length_m(&k, 6e-3, 6e-3, 0.25);
        assert!((l / 6e-3 - 0.5 * (k.c11 + k.c22) * 1.75 / 4.0).abs() < 1e-12);
        assert!(l > 1.5 * 6e-3 && l < 2.0 * 6e-3, "{l}");
    }
}
