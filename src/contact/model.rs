//! The contact model: material, search settings and the normal and tangential laws, joined
//! into the forces of a patch.

use rapier3d_f64::math::Vector;

use super::geometry::{ContactPoint, PatchModel, SearchOptions};
use super::normal::{ConformalContact, HertzGeometry};
use super::patch::StepMotion;
use super::patch::{Patch, RailMotion, WheelsetMotion};
use super::tangential::transient::{self, CreepMemory, SlidingFrame, StepSliding};
use super::tangential::{CreepForces, Creepages, KalkerCoefficients, KalkerTable, TangentialModel};

/// The default rolling-speed floor of the creepages [m/s] (see
/// [`ContactModel::min_rolling_speed_m_s`]).
pub const MIN_ROLLING_SPEED_M_S: f64 = 0.1;

/// Material and friction data of the contact.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ContactMaterial {
    /// Young's modulus of wheel and rail steel \[Pa\].
    pub youngs_pa: f64,
    /// Poisson's ratio.
    pub poisson: f64,
    /// Coulomb friction coefficient.
    pub friction: f64,
    /// Hunt–Crossley normal damping α [s/m]: `N = K δ^{3/2} (1 + α δ̇)`, never negative.
    /// 0 (default) is purely elastic. The ellipse always follows the elastic part.
    pub normal_damping_s_per_m: f64,
}

impl Default for ContactMaterial {
    fn default() -> Self {
        Self {
            youngs_pa: 2.1e11,
            poisson: 0.28,
            friction: 0.3,
            normal_damping_s_per_m: 0.0,
        }
    }
}

impl ContactMaterial {
    /// Contact modulus `E* = E / (2(1 − ν²))` \[Pa\].
    pub fn e_star_pa(&self) -> f64 {
        HertzGeometry::e_star(self.youngs_pa, self.poisson)
    }
    /// Shear modulus `G = E / (2(1 + ν))` \[Pa\].
    pub fn shear_pa(&self) -> f64 {
        self.youngs_pa / (2.0 * (1.0 + self.poisson))
    }
}

/// Normal and tangential contact model: material, search settings, the creep-force model and
/// the half-space laws for conformal points. Its settings are fixed at construction and changed
/// only through the `with_*` methods, which re-derive what depends on them (Kalker's table for
/// Poisson's ratio, E*, G).
#[derive(Clone, Debug)]
pub struct ContactModel {
    conformal: Option<ConformalContact>,
    material: ContactMaterial,
    tangential: TangentialModel,
    search: SearchOptions,
    min_rolling_speed_m_s: f64,
    kalker: KalkerTable,
    e_star: f64,
    shear: f64,
}

impl ContactModel {
    /// A model for the given material: point patches ([`SearchOptions::default`]), Kalker's
    /// theory saturated by Shen–Hedrick–Elkins, Hertz everywhere, a 0.1 m/s rolling-speed floor
    /// ([`MIN_ROLLING_SPEED_M_S`]).
    pub fn new(material: ContactMaterial) -> Self {
        Self {
            material,
            tangential: TangentialModel::default(),
            conformal: None,
            search: SearchOptions::default(),
            min_rolling_speed_m_s: MIN_ROLLING_SPEED_M_S,
            kalker: KalkerTable::new(material.poisson),
            e_star: material.e_star_pa(),
            shear: material.shear_pa(),
        }
    }

    /// The same model with another material (Kalker's table, E* and G derived anew).
    pub fn with_material(self, material: ContactMaterial) -> Self {
        Self {
            kalker: KalkerTable::new(material.poisson),
            e_star: material.e_star_pa(),
            shear: material.shear_pa(),
            material,
            ..self
        }
    }

    /// The same model with another friction coefficient.
    pub fn with_friction(self, friction: f64) -> Self {
        let material = ContactMaterial {
            friction,
            ..self.material
        };
        self.with_material(material)
    }

    /// The same model with another creep-force model.
    pub fn with_tangential(self, tangential: TangentialModel) -> Self {
        Self { tangential, ..self }
    }

    /// The same model with other search settings.
    pub fn with_search(self, search: SearchOptions) -> Self {
        Self { search, ..self }
    }

    /// The same model with points or zones as patches (see [`SearchOptions::patches`]).
    pub fn with_patches(self, patches: PatchModel) -> Self {
        let search = SearchOptions {
            patches,
            ..self.search
        };
        self.with_search(search)
    }

    /// The same model with half-space laws for conformal points (`None`: Hertz everywhere).
    pub fn with_conformal(self, conformal: Option<ConformalContact>) -> Self {
        Self { conformal, ..self }
    }

    /// The same model with another rolling-speed floor [m/s] (see
    /// [`ContactModel::min_rolling_speed_m_s`]).
    pub fn with_min_rolling_speed_m_s(self, min_rolling_speed_m_s: f64) -> Self {
        Self {
            min_rolling_speed_m_s,
            ..self
        }
    }

    /// Material and friction.
    pub fn material(&self) -> &ContactMaterial {
        &self.material
    }

    /// The creep-force model.
    pub fn tangential(&self) -> TangentialModel {
        self.tangential
    }

    /// Search settings.
    pub fn search(&self) -> &SearchOptions {
        &self.search
    }

    /// Half-space laws for conformal points (`None`, the default: Hertz everywhere).
    pub fn conformal(&self) -> Option<ConformalContact> {
        self.conformal
    }

    /// Rolling speeds below this are replaced by it in the creepages' denominators [m/s]
    /// (default [`MIN_ROLLING_SPEED_M_S`], 0.1 m/s, 0.36 km/h: below any speed a run is studied
    /// at). Above it the creepages are the sliding velocity over the rolling speed. In the time
    /// loop the creep forces follow the creepages relaxed over the patch's relaxation length
    /// ([`transient`]), which stays stable and smooth down to standstill; there the floor only
    /// shapes a patch's first evaluation and the reported creepages.
    pub fn min_rolling_speed_m_s(&self) -> f64 {
        self.min_rolling_speed_m_s
    }

    /// Contact modulus E* \[Pa\].
    pub fn e_star_pa(&self) -> f64 {
        self.e_star
    }

    /// Shear modulus G \[Pa\].
    pub fn shear_pa(&self) -> f64 {
        self.shear
    }

    /// Whether a point is conformal under [`ContactModel::conformal`].
    pub fn is_conformal(&self, p: &ContactPoint) -> bool {
        self.conformal.is_some_and(|c| c.is_conformal(p))
    }

    /// Hertz geometry of a contact point.
    pub fn hertz_geometry(&self, p: &ContactPoint) -> HertzGeometry {
        HertzGeometry {
            a_curv: p.a_curv,
            b_curv: p.b_curv,
            e_star_pa: self.e_star,
        }
    }

    /// Normal force, ellipse, creepages and creep forces at a contact point of a wheelset with
    /// centre `centre_m` moving as `motion`; `rolling_speed_m_s` is the speed the creepages are
    /// referred to (the wheelset's forward speed).
    pub fn patch(
        &self,
        point: &ContactPoint,
        centre_m: Vector,
        motion: &WheelsetMotion,
        rolling_speed_m_s: f64,
    ) -> Patch {
        self.patch_on_moving_rail(
            point,
            centre_m,
            motion,
            rolling_speed_m_s,
            &RailMotion::default(),
        )
    }

    /// [`ContactModel::patch`] on a flexible rail moving as `rail`: creepages and the approach
    /// rate are taken relative to the rail surface, and the normal approach may be given (the
    /// implicit one of [`implicit_approaches`](super::normal::implicit_approaches)). The creep
    /// forces are those of steady rolling.
    pub fn patch_on_moving_rail(
        &self,
        point: &ContactPoint,
        centre_m: Vector,
        motion: &WheelsetMotion,
        rolling_speed_m_s: f64,
        rail: &RailMotion,
    ) -> Patch {
        self.patch_with_creep(
            point,
            centre_m,
            motion,
            rolling_speed_m_s,
            rail,
            Creep::Steady,
        )
        .0
    }

    /// [`ContactModel::patch_on_moving_rail`] with transient creep (see [`transient`]): the
    /// creep forces follow the creepages relaxed from the patch's `memory` of its last
    /// evaluation over the `dt_s` \[s\] since (None: a patch seen for the first time), with
    /// the wheelset moving as `motion` now and as `step` says over that step. Returns
    /// the patch (its `creepage` the steady ones of the moment, its forces the relaxed ones)
    /// and its memory for the next evaluation.
    #[allow(clippy::too_many_arguments)]
    pub fn patch_relaxed(
        &self,
        point: &ContactPoint,
        centre_m: Vector,
        motion: &WheelsetMotion,
        step: &StepMotion,
        rolling_speed_m_s: f64,
        rail: &RailMotion,
        memory: Option<&CreepMemory>,
        dt_s: f64,
    ) -> (Patch, CreepMemory) {
        let creep = match memory {
            Some(m) => Creep::Relaxed(m, step, dt_s),
            None => Creep::Fresh(step),
        };
        self.patch_with_creep(point, centre_m, motion, rolling_speed_m_s, rail, creep)
    }

    /// The patch and its creep memory, its creep forces as `creep` says.
    fn patch_with_creep(
        &self,
        point: &ContactPoint,
        centre_m: Vector,
        motion: &WheelsetMotion,
        rolling_speed_m_s: f64,
        rail: &RailMotion,
        creep: Creep<'_>,
    ) -> (Patch, CreepMemory) {
        let n = point.normal;
        let tx0 = Vector::X - n * n.x;
        let tx = tx0.normalize_or(Vector::X);
        let ty = n.cross(tx);
        let q = point.rail_point_m;
        let v_wheel = motion.velocity_m_s + motion.angular_velocity_rad_s.cross(q - centre_m)
            - rail.velocity_m_s;
        let v_ref = rolling_speed_m_s.abs().max(self.min_rolling_speed_m_s);
        let delta = rail.approach_m.unwrap_or(-point.gap_m);
        let hertz = match rail.hertz {
            Some(h) if h.approach_m > 0.0 => h.at_approach(delta),
            _ => self.hertz_geometry(point).at_approach(delta),
        };
        let approach_rate = -v_wheel.dot(n);
        // a zone's blended patches carry their share (see ContactPoint::weight)
        let w = point.weight;
        let normal = if hertz.normal_force_n > 0.0 {
            (hertz.normal_force_n * (1.0 + self.material.normal_damping_s_per_m * approach_rate))
                .max(0.0)
        } else {
            0.0
        };
        let frame = SlidingFrame {
            lever_m: q - centre_m,
            tangent_x: tx,
            tangent_y: ty,
            normal: n,
            rail_velocity_m_s: rail.velocity_m_s,
        };
        let sliding = frame.sliding(motion.velocity_m_s, motion.angular_velocity_rad_s);
        let creepage = sliding.over(v_ref);
        let k = self.kalker.at_ln(hertz.ln_a_over_b);
        let (a, b) = (hertz.a_m, hertz.b_m);
        let world = match creep {
            Creep::Fresh(s) | Creep::Relaxed(_, s, _) => Some(frame.rotated(s.local_to_world)),
            Creep::Steady => None,
        };
        let effective = self.effective_creepages(
            &k,
            (a, b),
            normal,
            &sliding,
            rolling_speed_m_s,
            &creep,
            world,
        );
        let creep = if normal > 0.0 {
            let c = self.tangential.creep_forces(
                &k,
                self.shear,
                a,
                b,
                &effective,
                self.material.friction,
                normal,
            );
            CreepForces {
                fx_n: w * c.fx_n,
                fy_n: w * c.fy_n,
                mz_nm: w * c.mz_nm,
                ..c
            }
        } else {
            CreepForces {
                saturation: 1.0,
                ..Default::default()
            }
        };
        let normal = w * normal;
        let patch = Patch {
            point: *point,
            hertz,
            normal_force_n: normal,
            creepage,
            creep,
            tangent_x: tx,
            tangent_y: ty,
            force_n: n * normal + tx * creep.fx_n + ty * creep.fy_n,
            moment_nm: n * creep.mz_nm,
        };
        let memory = CreepMemory {
            s_wheel_m: point.s_wheel_m,
            creepages: effective,
            frame: world.unwrap_or(frame),
        };
        (patch, memory)
    }

    /// The creepages the creep forces follow: the steady ones, `sliding` over the rolling
    /// speed `v_m_s` [m/s] (with its floor), or the transient creep's (see [`transient`]) for an
    /// ellipse of semi-axes `ab` \[m\] under `normal` \[N\], its frame in the world `world`.
    #[allow(clippy::too_many_arguments)]
    fn effective_creepages(
        &self,
        k: &KalkerCoefficients,
        (a, b): (f64, f64),
        normal: f64,
        sliding: &transient::Sliding,
        v_m_s: f64,
        creep: &Creep<'_>,
        world: Option<SlidingFrame>,
    ) -> Creepages {
        let linear = |c: &Creepages| linear_creep_force_n(k, self.shear, a, b, c);
        let limit = self.material.friction * normal;
        let floor = self.min_rolling_speed_m_s;
        match (creep, world) {
            (Creep::Relaxed(m, step, dt), Some(w)) if normal > 0.0 => {
                let length = transient::relaxation_length_m(k, a, b, self.material.poisson);
                let mean = step.mean_world;
                let s = StepSliding {
                    mean: w.mean_sliding(&m.frame, mean.velocity_m_s, mean.angular_velocity_rad_s),
                    now: *sliding,
                };
                transient::relaxed(m, &s, v_m_s, length, *dt, linear, limit)
            }
            (Creep::Relaxed(..), _) => Creepages::default(),
            (Creep::Fresh(_), _) => transient::fresh(sliding, v_m_s, floor, linear, limit),
            (Creep::Steady, _) => sliding.over(v_m_s.abs().max(floor)),
        }
    }
}

/// Where a patch's creep forces come from.
#[derive(Clone, Copy)]
enum Creep<'a> {
    /// Steady rolling at the moment's creepages.
    Steady,
    /// Transient creep, the patch seen for the first time.
    Fresh(&'a StepMotion),
    /// Transient creep from the patch's memory, a step of the given length \[s\] ago, the
    /// wheelset's motion over it.
    Relaxed(&'a CreepMemory, &'a StepMotion, f64),
}

/// The magnitude of Kalker's linear creep force `|(Fx, Fy)|` \[N\] of creepages `c` on an
/// ellipse of semi-axes `a`, `b` \[m\] with coefficients `k` and shear modulus `g` \[Pa\].
fn linear_creep_force_n(k: &KalkerCoefficients, g: f64, a: f64, b: f64, c: &Creepages) -> f64 {
    let c2 = a * b;
    let fx = g * c2 * k.c11 * c.longitudinal;
    let fy = g * c2 * (k.c22 * c.lateral + c2.sqrt() * k.c23 * c.spin_1pm);
    (fx * fx + fy * fy).sqrt()
}

impl Default for ContactModel {
    fn default() -> Self {
        Self::new(ContactMaterial::default())
    }
}
