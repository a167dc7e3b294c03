//! Rolling contact fatigue in the time loop: each sample's patches on Johnson's shakedown map
//! and Ekberg's surface fatigue index ([`crate::contact::subsurface::fatigue`]), per wheel.

use crate::contact::subsurface::fatigue::{map_limits, region_within, surface_fatigue_index};
use crate::contact::subsurface::{ShakedownRegion, Steel};
use crate::contact::Patch;

/// The `[rail_steel]` and `[wheel_steel]` tables of a scenario: yield data for the fatigue
/// outputs (defaults R260 and ER7: σ_y = 480 and 520 MPa, k = σ_y/√3).
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Deserialize, serde::Serialize)]
#[serde(deny_unknown_fields)]
pub struct SteelSpec {
    /// Yield stress in tension \[Pa\] (default 480e6 for the rail, R260; 520e6 for the wheel,
    /// ER7).
    #[serde(default)]
    pub yield_stress_pa: Option<f64>,
    /// Shear yield stress k \[Pa\] (default yield_stress_pa / √3).
    #[serde(default)]
    pub shear_yield_pa: Option<f64>,
}

impl SteelSpec {
    /// The steel (`default` where no key is given), or what is wrong with it.
    pub fn steel_or(&self, default: Steel) -> Result<Steel, String> {
        let mut s = self.yield_stress_pa.map_or(default, Steel::from_yield);
        if let Some(k) = self.shear_yield_pa {
            s.shear_yield_pa = k;
        }
        s.validate()?;
        Ok(s)
    }
}

/// One patch on the map, the part that does not depend on the steel: traction coefficient
/// √(Fx² + Fy²)/N, Hertz peak pressure \[Pa\] and the map's limits at that traction.
#[derive(Clone, Copy, Debug)]
pub struct MapPoint {
    /// Traction coefficient.
    pub traction_coefficient: f64,
    /// Peak pressure \[Pa\].
    pub p0_pa: f64,
    /// The map's elastic and shakedown limits at the traction (p₀/k).
    pub limits: (f64, f64),
}

impl MapPoint {
    /// The patch's point; `None` without load.
    pub fn of(p: &Patch) -> Option<Self> {
        let (n, p0) = (p.normal_force_n, p.hertz.p0_pa);
        if !(n > 0.0 && p0 > 0.0) {
            return None;
        }
        let (fx, fy) = (p.creep.fx_n, p.creep.fy_n);
        let mu = (fx * fx + fy * fy).sqrt() / n;
        Some(Self {
            traction_coefficient: mu,
            p0_pa: p0,
            limits: map_limits(mu),
        })
    }

    /// For a steel of shear yield `k_pa`: load factor p₀/k, FI_surf and the region.
    pub fn with(&self, k_pa: f64) -> (f64, f64, ShakedownRegion) {
        let (mu, lf) = (self.traction_coefficient, self.p0_pa / k_pa);
        (
            lf,
            surface_fatigue_index(mu, self.p0_pa, k_pa),
            region_within(lf, mu, self.limits),
        )
    }
}

/// One wheel's fatigue statistics over a run.
#[derive(Clone, Debug, Default)]
pub struct RcfStats {
    /// Shear yield stress k of the steel \[Pa\] (0: not set, nothing recorded).
    pub shear_yield_pa: f64,
    /// The largest FI_surf of the wheel's patches.
    pub fi_surf_max: f64,
    /// The largest load factor p₀/k.
    pub load_factor_max: f64,
    /// The largest traction coefficient.
    pub traction_coefficient_max: f64,
    /// Samples whose worst patch lies in each region (elastic … ratchetting).
    pub region_steps: [u64; 4],
}

impl RcfStats {
    /// Adds one sample's patches on the map.
    pub fn push(&mut self, points: &[MapPoint]) {
        if self.shear_yield_pa <= 0.0 {
            return;
        }
        let (mut fi, mut lf, mut mu, mut worst) = (f64::NEG_INFINITY, 0.0f64, 0.0f64, None);
        for p in points {
            let (l, f, r) = p.with(self.shear_yield_pa);
            fi = fi.max(f);
            lf = lf.max(l);
            mu = mu.max(p.traction_coefficient);
            worst = worst.max(Some(r));
        }
        if let Some(r) = worst {
            let first = self.region_steps.iter().all(|&n| n == 0);
            self.fi_surf_max = if first { fi } else { self.fi_surf_max.max(fi) };
            self.load_factor_max = self.load_factor_max.max(lf);
            self.traction_coefficient_max = self.traction_coefficient_max.max(mu);
            self.region_steps[r as usize] += 1;
        }
    }

    /// The summary.
    pub fn summary(&self) -> RcfSummary {
        let n = self.region_steps.iter().sum::<u64>().max(1) as f64;
        let f = |i: usize| self.region_steps[i] as f64 / n;
        let worst = (0..4).rev().find(|&i| self.region_steps[i] > 0);
        let names = [
            "elastic",
            "elastic_shakedown",
            "plastic_shakedown",
            "ratchetting",
        ];
        RcfSummary {
            fi_surf_max: if worst.is_some() {
                self.fi_surf_max
            } else {
                0.0
            },
            load_factor_max: self.load_factor_max,
            traction_coefficient_max: self.traction_coefficient_max,
            worst_region: worst.map_or("", |i| names[i]).to_string(),
            region_fractions: RegionFractions {
                elastic: f(0),
                elastic_shakedown: f(1),
                plastic_shakedown: f(2),
                ratchetting: f(3),
            },
            shear_yield_pa: self.shear_yield_pa,
        }
    }
}

/// Fractions of the loaded samples whose worst patch lies in each region.
#[derive(Clone, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct RegionFractions {
    /// Below the elastic limit.
    pub elastic: f64,
    /// Elastic shakedown.
    pub elastic_shakedown: f64,
    /// Plastic shakedown.
    pub plastic_shakedown: f64,
    /// Ratchetting (FI_surf > 0).
    pub ratchetting: f64,
}

/// One wheel's fatigue entry in `summary.json` (`rcf`: the rail's steel; `wheel_rcf`: the
/// wheel's).
#[derive(Clone, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct RcfSummary {
    /// The largest surface fatigue index FI_surf (positive: surface-initiated RCF expected).
    pub fi_surf_max: f64,
    /// The largest load factor p₀/k.
    pub load_factor_max: f64,
    /// The largest traction coefficient √(Fx² + Fy²)/N.
    pub traction_coefficient_max: f64,
    /// The worst region reached: `elastic`, `elastic_shakedown`, `plastic_shakedown` or
    /// `ratchetting` (empty when never loaded).
    pub worst_region: String,
    /// How often each region was the worst.
    pub region_fractions: RegionFractions,
    /// The steel's shear yield stress k used \[Pa\].
    pub shear_yield_pa: f64,
}
