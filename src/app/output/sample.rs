//! One wheel at one instant: its forces, safety quantities and patches, with the wear model.

use crate::contact::geometry::{RailKind, Side};
use crate::contact::quasi_static::climb::flange_nadal_limit;
use crate::contact::Patch;
use crate::sim::ContactWheelset;

/// Wear-model coefficients (a scenario's `[wear]` table).
#[derive(Clone, Copy, Debug, PartialEq, serde::Deserialize, serde::Serialize)]
#[serde(deny_unknown_fields)]
pub struct WearModel {
    /// Archard's dimensionless wear coefficient k (default 1e-4).
    #[serde(default = "default_k")]
    pub archard_k: f64,
    /// Hardness of the softer body H \[Pa\] (default 3e9).
    #[serde(default = "default_hardness")]
    pub hardness_pa: f64,
}

fn default_k() -> f64 {
    1e-4
}
fn default_hardness() -> f64 {
    3e9
}

impl Default for WearModel {
    fn default() -> Self {
        Self {
            archard_k: default_k(),
            hardness_pa: default_hardness(),
        }
    }
}

impl WearModel {
    /// Archard wear volume per metre rolled of a patch [m³/m].
    pub fn archard_m3_per_m(&self, p: &Patch) -> f64 {
        let slip = (p.creepage.longitudinal * p.creepage.longitudinal
            + p.creepage.lateral * p.creepage.lateral)
            .sqrt();
        self.archard_k * p.normal_force_n.max(0.0) * slip / self.hardness_pa
    }
}

/// One patch of a wheel at one instant.
#[derive(Clone, Copy, Debug)]
pub struct PatchSample<'a> {
    /// The rail it is on.
    pub rail: RailKind,
    /// The patch (borrowed from the wheelset: the sample is read every step).
    pub patch: &'a Patch,
    /// Wear number Tγ \[N\].
    pub wear_number_n: f64,
    /// Archard wear rate [m³/m].
    pub archard_m3_per_m: f64,
}

/// One wheel at one instant.
#[derive(Clone, Debug)]
pub struct WheelSample<'a> {
    /// Station of the axle \[m\].
    pub station_m: f64,
    /// Sum of the patches' normal forces \[N\].
    pub normal_force_n: f64,
    /// Q: vertical force of the rails on the wheel \[N\].
    pub vertical_force_n: f64,
    /// Y: lateral force of the rails on the wheel, positive towards the track centre \[N\].
    pub lateral_force_n: f64,
    /// Y/Q (zero when the wheel is lifted).
    pub y_q: f64,
    /// Nadal's limit of Y/Q at the largest contact angle where that is flange contact (see
    /// [`flange_nadal_limit`]); None on the tread or lifted.
    pub nadal_limit: Option<f64>,
    /// Wheel unloading ΔQ/Q₀.
    pub delta_q_q: f64,
    /// Vertical rail deflection under the axle \[m\] (zero on rigid rails).
    pub rail_deflection_m: f64,
    /// Lateral rail deflection under the axle \[m\].
    pub rail_lateral_deflection_m: f64,
    /// Lift of the wheel over its rail since the run started \[m\] (see
    /// [`ContactWheelset::wheel_lift_m`]).
    pub wheel_lift_m: f64,
    /// The wheelset's angle of attack \[mrad\] (positive towards the outer rail: see
    /// [`ContactWheelset::angle_of_attack_rad`]).
    pub angle_of_attack_mrad: f64,
    /// The wheelset's track shift force ΣY \[N\] (positive towards the outer rail).
    pub track_shift_force_n: f64,
    /// Prud'homme's limit of ΣY, 10 kN + P/3 with P the static axle load \[N\].
    pub prud_homme_limit_n: f64,
    /// Patches, stock rail first, each rail's in the order found (tread before flange).
    pub patches: smallvec::SmallVec<[PatchSample<'a>; 4]>,
}

impl<'a> WheelSample<'a> {
    /// Reads wheel `k` (0 left, 1 right) of a wheelset after a step.
    pub fn of(ws: &'a ContactWheelset, k: usize, friction: f64, wear: &WearModel) -> Self {
        let side = Side::BOTH[k];
        let patches: smallvec::SmallVec<[PatchSample<'a>; 4]> = ws
            .patches(k)
            .iter()
            .map(|p| (RailKind::Stock, p))
            .chain(ws.switch_patches(k).iter().map(|p| (RailKind::Blade, p)))
            .map(|(rail, p)| PatchSample {
                rail,
                patch: p,
                wear_number_n: p.wear_number_n(),
                archard_m3_per_m: wear.archard_m3_per_m(p),
            })
            .collect();
        let q: f64 = patches.iter().map(|p| p.patch.force_n.z).sum();
        // the rails push a flanging left wheel to the right: towards the centre is −side·y
        let y: f64 = -side.sign() * patches.iter().map(|p| p.patch.force_n.y).sum::<f64>();
        let gamma = patches
            .iter()
            .map(|p| p.patch.point.contact_angle_rad)
            .fold(f64::NEG_INFINITY, f64::max);
        let lifted = q <= 0.0 || patches.is_empty();
        let nadal = if lifted {
            None
        } else {
            flange_nadal_limit(gamma, friction)
        };
        let q0 = ws.static_wheel_load_n();
        let d = ws.rail_deflection(k);
        Self {
            station_m: ws.station_m(),
            normal_force_n: patches.iter().map(|p| p.patch.normal_force_n).sum(),
            vertical_force_n: q,
            lateral_force_n: y,
            y_q: if lifted { 0.0 } else { y / q },
            nadal_limit: nadal,
            delta_q_q: if q0 > 0.0 { (q0 - q) / q0 } else { 0.0 },
            rail_deflection_m: d.vertical_m,
            rail_lateral_deflection_m: d.lateral_m,
            wheel_lift_m: ws.wheel_lift_m(k),
            angle_of_attack_mrad: 1e3 * ws.angle_of_attack_rad(),
            track_shift_force_n: ws.track_shift_force_n(),
            prud_homme_limit_n: 1e4 + 2.0 * q0 / 3.0,
            patches,
        }
    }

    /// Semi-axes and peak pressure of the wheel's most loaded patch (zeros when lifted).
    pub fn main_patch(&self) -> (f64, f64, f64) {
        self.patches
            .iter()
            .max_by(|a, b| a.patch.normal_force_n.total_cmp(&b.patch.normal_force_n))
            .map_or((0.0, 0.0, 0.0), |p| {
                (p.patch.hertz.a_m, p.patch.hertz.b_m, p.patch.hertz.p0_pa)
            })
    }
}
