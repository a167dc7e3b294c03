//! Statistics of the wheels' signals, accumulated one sample at a time, and `summary.json`.

use super::{side_name, WheelSample};
use crate::contact::geometry::Side;
use crate::sim::Derailed;

/// Minimum, maximum, mean and the mean of the five largest peaks of a signal, accumulated one
/// value at a time in constant memory.
///
/// The "five largest values" of the seed are read off a force graph: the five highest peaks.
/// Here a peak is the maximum of one excursion of the signal above its running mean (the mean
/// of the samples so far): from an upward crossing of the mean to the next downward one, so
/// ripple on one peak counts once. The mean is over the five largest peaks (over all the peaks
/// when there are fewer than five, and the maximum when the signal has none).
#[derive(Clone, Debug)]
pub struct SignalStats {
    n: u64,
    sum: f64,
    min: f64,
    max: f64,
    /// The maximum of the excursion above the mean in progress.
    excursion: Option<f64>,
    peaks: Vec<f64>,
}

impl Default for SignalStats {
    fn default() -> Self {
        Self {
            n: 0,
            sum: 0.0,
            min: f64::INFINITY,
            max: f64::NEG_INFINITY,
            excursion: None,
            peaks: Vec::with_capacity(6),
        }
    }
}

/// Summary statistics of a signal (a `summary.json` contract object).
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Stats {
    /// Minimum.
    pub min: f64,
    /// Maximum.
    pub max: f64,
    /// Mean.
    pub mean: f64,
    /// Mean of the five largest peaks.
    pub mean_of_5_largest: f64,
}

impl SignalStats {
    /// Adds a value.
    pub fn push(&mut self, v: f64) {
        let mean = if self.n == 0 {
            v
        } else {
            self.sum / self.n as f64
        };
        self.n += 1;
        self.sum += v;
        self.min = self.min.min(v);
        self.max = self.max.max(v);
        if v > mean {
            self.excursion = Some(self.excursion.map_or(v, |m| m.max(v)));
        } else if let Some(peak) = self.excursion.take() {
            self.add_peak(peak);
        }
    }

    fn add_peak(&mut self, peak: f64) {
        self.peaks.push(peak);
        self.peaks.sort_by(|x, y| y.total_cmp(x));
        self.peaks.truncate(5);
    }

    /// The statistics so far (zeros when empty).
    pub fn stats(&self) -> Stats {
        if self.n == 0 {
            return Stats::default();
        }
        // an excursion still open at the end counts as a peak
        let mut peaks = self.peaks.clone();
        if let Some(p) = self.excursion {
            peaks.push(p);
            peaks.sort_by(|x, y| y.total_cmp(x));
            peaks.truncate(5);
        }
        let top = if peaks.is_empty() {
            self.max
        } else {
            peaks.iter().sum::<f64>() / peaks.len() as f64
        };
        Stats {
            min: self.min,
            max: self.max,
            mean: self.sum / self.n as f64,
            mean_of_5_largest: top,
        }
    }
}

/// Accumulated statistics of one wheel.
#[derive(Clone, Debug, Default)]
pub struct WheelStats {
    /// Normal force \[N\].
    pub normal_force: SignalStats,
    /// Q \[N\].
    pub vertical_force: SignalStats,
    /// Y \[N\].
    pub lateral_force: SignalStats,
    /// Y/Q.
    pub y_q: SignalStats,
    /// Y/Q over Nadal's limit.
    pub derailment_ratio: SignalStats,
    /// ΔQ/Q₀.
    pub delta_q_q: SignalStats,
    /// Semi-axis a of the most loaded patch \[m\].
    pub a: SignalStats,
    /// Semi-axis b of the most loaded patch \[m\].
    pub b: SignalStats,
    /// Peak pressure of the most loaded patch \[Pa\].
    pub p0: SignalStats,
    /// Wear number summed over the patches \[N\].
    pub wear_number: SignalStats,
    /// Archard wear rate summed over the patches [m³/m].
    pub archard: SignalStats,
    /// Steps with the wheel lifted (no contact).
    pub lifted_steps: u64,
    /// Lift of the wheel over its rail \[m\].
    pub wheel_lift: SignalStats,
    /// Y/Q averaged over the last 2 m run (EN 14363).
    pub y_q_2m: SlidingMean,
    /// The wheelset's angle of attack \[mrad\].
    pub angle_of_attack: SignalStats,
    /// The wheelset's track shift force ΣY \[N\].
    pub track_shift_force: SignalStats,
    /// Prud'homme's limit of ΣY \[N\].
    pub prud_homme_limit_n: f64,
    /// Rolling contact fatigue of the rail under this wheel (set its shear yield stress to
    /// record it).
    pub rcf: super::rcf::RcfStats,
    /// Rolling contact fatigue of the wheel.
    pub wheel_rcf: super::rcf::RcfStats,
}

/// The mean of a signal over the last `window_m` metres of track, and its largest value once
/// a whole window has been run (EN 14363 evaluates Y/Q as its 2 m sliding mean).
#[derive(Clone, Debug)]
pub struct SlidingMean {
    window_m: f64,
    samples: std::collections::VecDeque<(f64, f64)>,
    sum: f64,
    first_m: Option<f64>,
    max: f64,
}

impl Default for SlidingMean {
    fn default() -> Self {
        Self::new(2.0)
    }
}

impl SlidingMean {
    /// A sliding mean over `window_m` metres.
    pub fn new(window_m: f64) -> Self {
        Self {
            window_m,
            samples: Default::default(),
            sum: 0.0,
            first_m: None,
            max: f64::NEG_INFINITY,
        }
    }

    /// Adds the value `v` at station `x_m` (stations non-decreasing).
    pub fn push(&mut self, x_m: f64, v: f64) {
        let first = *self.first_m.get_or_insert(x_m);
        self.samples.push_back((x_m, v));
        self.sum += v;
        while let Some(&(x0, v0)) = self.samples.front() {
            if x_m - x0 <= self.window_m {
                break;
            }
            self.samples.pop_front();
            self.sum -= v0;
        }
        if x_m - first >= self.window_m {
            self.max = self.max.max(self.sum / self.samples.len() as f64);
        }
    }

    /// The largest mean over a whole window (None before one has been run).
    pub fn max(&self) -> Option<f64> {
        self.max.is_finite().then_some(self.max)
    }
}

impl WheelStats {
    /// Adds one sample's patches to the fatigue statistics (at the output's samples: the map
    /// lookups cost 7 % of a rigid run when made every step); returns them on the map.
    pub fn push_rcf(
        &mut self,
        s: &WheelSample<'_>,
    ) -> smallvec::SmallVec<[super::rcf::MapPoint; 4]> {
        let points: smallvec::SmallVec<[super::rcf::MapPoint; 4]> = s
            .patches
            .iter()
            .filter_map(|p| super::rcf::MapPoint::of(p.patch))
            .collect();
        self.rcf.push(&points);
        self.wheel_rcf.push(&points);
        points
    }

    /// Adds one sample.
    pub fn push(&mut self, s: &WheelSample<'_>) {
        self.normal_force.push(s.normal_force_n);
        self.vertical_force.push(s.vertical_force_n);
        self.lateral_force.push(s.lateral_force_n);
        self.y_q.push(s.y_q);
        if let Some(limit) = s.nadal_limit {
            self.derailment_ratio.push(s.y_q / limit);
        }
        self.delta_q_q.push(s.delta_q_q);
        let (a, b, p0) = s.main_patch();
        self.a.push(a);
        self.b.push(b);
        self.p0.push(p0);
        self.wear_number
            .push(s.patches.iter().map(|p| p.wear_number_n).sum());
        self.archard
            .push(s.patches.iter().map(|p| p.archard_m3_per_m).sum());
        if s.patches.is_empty() {
            self.lifted_steps += 1;
        }
        self.wheel_lift.push(s.wheel_lift_m);
        self.y_q_2m.push(s.station_m, s.y_q);
        self.angle_of_attack.push(s.angle_of_attack_mrad);
        self.track_shift_force.push(s.track_shift_force_n);
        self.prud_homme_limit_n = s.prud_homme_limit_n;
    }
}

/// One wheel's entry in `summary.json` (contract: `id`, `side`, `normal_force_n`; the other
/// fields are additions).
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct WheelSummary {
    /// Wheel id: `<wheelset link>_<side>`.
    pub id: String,
    /// `left` or `right`.
    pub side: String,
    /// Wheelset link name.
    pub wheelset: String,
    /// Normal force (sum over the wheel's patches) \[N\].
    pub normal_force_n: Stats,
    /// Vertical force Q \[N\].
    pub vertical_force_n: Stats,
    /// Lateral force Y, positive towards the track centre \[N\].
    pub lateral_force_n: Stats,
    /// Y/Q.
    pub y_q: Stats,
    /// Largest Y/Q over Nadal's limit at the same instant, over the samples with flange
    /// contact (the largest contact angle 15° or more above arctan μ); flange climb at ≥ 1.
    /// None (null) when the wheel never ran on its flange: on the tread the limit is near
    /// zero or negative and the ratio means nothing.
    pub nadal_ratio_max: Option<f64>,
    /// Wheel unloading ΔQ/Q₀.
    pub delta_q_q: Stats,
    /// Semi-axis a of the most loaded patch \[m\].
    pub a_m: Stats,
    /// Semi-axis b of the most loaded patch \[m\].
    pub b_m: Stats,
    /// Hertz peak pressure of the most loaded patch \[Pa\].
    pub p0_pa: Stats,
    /// Wear number Tγ summed over the patches \[N\].
    pub wear_number_n: Stats,
    /// Archard wear rate summed over the patches [m³ per m rolled].
    pub archard_m3_per_m: Stats,
    /// Fraction of the steps with the wheel lifted.
    pub lifted_fraction: f64,
    /// Lift of the wheel over its rail \[m\].
    #[serde(default)]
    pub wheel_lift_m: Stats,
    /// The largest 2 m sliding mean of Y/Q (EN 14363 compares it with 0.8; 0 when the run
    /// covered less than 2 m).
    #[serde(default)]
    pub y_q_2m_max: f64,
    /// The wheelset's angle of attack \[mrad\], positive towards the outer rail.
    #[serde(default)]
    pub angle_of_attack_mrad: Stats,
    /// The wheelset's track shift force ΣY \[N\], positive towards the outer rail.
    #[serde(default)]
    pub track_shift_force_n: Stats,
    /// Prud'homme's limit of ΣY, 10 kN + P/3 (P the static axle load) \[N\].
    #[serde(default)]
    pub prud_homme_limit_n: f64,
    /// Rolling contact fatigue: Ekberg's surface fatigue index and Johnson's shakedown map,
    /// the largest over the run, for the rail's steel (`[rail_steel]`, default R260).
    #[serde(default)]
    pub rcf: super::rcf::RcfSummary,
    /// The same for the wheel's steel (`[wheel_steel]`, default ER7).
    #[serde(default)]
    pub wheel_rcf: super::rcf::RcfSummary,
}

impl WheelSummary {
    /// The summary of one wheel's statistics.
    pub fn new(wheelset: &str, side: Side, s: &WheelStats) -> Self {
        let side = side_name(side);
        let n = s.normal_force.n.max(1) as f64;
        Self {
            id: format!("{wheelset}_{side}"),
            side: side.into(),
            wheelset: wheelset.into(),
            normal_force_n: s.normal_force.stats(),
            vertical_force_n: s.vertical_force.stats(),
            lateral_force_n: s.lateral_force.stats(),
            y_q: s.y_q.stats(),
            nadal_ratio_max: (s.derailment_ratio.n > 0).then(|| s.derailment_ratio.stats().max),
            delta_q_q: s.delta_q_q.stats(),
            a_m: s.a.stats(),
            b_m: s.b.stats(),
            p0_pa: s.p0.stats(),
            wear_number_n: s.wear_number.stats(),
            archard_m3_per_m: s.archard.stats(),
            lifted_fraction: s.lifted_steps as f64 / n,
            wheel_lift_m: s.wheel_lift.stats(),
            y_q_2m_max: s.y_q_2m.max().unwrap_or(0.0),
            angle_of_attack_mrad: s.angle_of_attack.stats(),
            track_shift_force_n: s.track_shift_force.stats(),
            prud_homme_limit_n: s.prud_homme_limit_n,
            rcf: s.rcf.summary(),
            wheel_rcf: s.wheel_rcf.summary(),
        }
    }
}

/// `summary.json` (contract: `realtime_factor`, `simulated_s`, `wheels`; the other fields are
/// additions).
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Summary {
    /// Scenario name.
    pub scenario: String,
    /// Simulated seconds per wall-clock second of the stepping loop (one core).
    pub realtime_factor: f64,
    /// Simulated time \[s\].
    pub simulated_s: f64,
    /// Wall-clock time of the stepping loop \[s\].
    pub wall_s: f64,
    /// Forward speed [km/h].
    pub speed_kmh: f64,
    /// Distance run by the vehicle \[m\].
    pub distance_m: f64,
    /// Time step \[s\].
    pub dt_s: f64,
    /// Number of steps.
    pub steps: u64,
    /// Rails: `rigid` or `flexible`.
    pub rails: String,
    /// Every wheel, front wheelset first, left before right.
    pub wheels: Vec<WheelSummary>,
    /// Present when a wheel derailed: the run stopped there, and everything above covers the
    /// run up to it.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub derailed: Option<Derailed>,
    /// Present when the run stopped early (a derailment or a numerical instability): the
    /// error's message, saying when and where; everything above covers the steps before it.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub stopped: Option<String>,
    /// Present when the plots could not be written (a full disk): the error; the numbers
    /// above and `wheels.csv` are complete.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub plot_error: Option<String>,
    /// The fingerprint of the run's inputs (code version, resolved scenario, the bytes of its
    /// files): `study --resume` reuses results whose fingerprint matches.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub input_hash: Option<String>,
    /// Every suspension element: its largest deflection and force over the run.
    #[serde(default)]
    pub elements: Vec<super::ElementSummary>,
    /// Every anti-roll bar: its largest twist and torque over the run.
    #[serde(default)]
    pub anti_roll_bars: Vec<super::AntiRollSummary>,
    /// The other files of the run's result set as written, with their sizes: `summary.json` is
    /// written last (an earlier one is removed when a run starts), so a directory whose files
    /// are not the ones listed here is not one run's complete results.
    #[serde(default)]
    pub files: Vec<ResultFile>,
}

/// One file of a run's result set (`summary.json` `files`).
#[derive(Clone, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub struct ResultFile {
    /// File name in the run's directory.
    pub name: String,
    /// Size \[bytes\].
    pub bytes: u64,
}

impl Summary {
    /// Whether the run stopped because it went unstable (its `stopped` message says so).
    pub fn unstable(&self) -> bool {
        self.stopped
            .as_deref()
            .is_some_and(|m| m.contains("unstable at t ="))
    }

    /// Whether every file of [`Summary::files`] is in `dir`, a regular file of the size
    /// written (false for a summary that lists none: one written before the list existed).
    pub fn files_intact(&self, dir: &std::path::Path) -> bool {
        !self.files.is_empty()
            && self.files.iter().all(|f| {
                std::fs::symlink_metadata(dir.join(&f.name))
                    .is_ok_and(|m| m.file_type().is_file() && m.len() == f.bytes)
            })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sliding_mean_over_two_metres() {
        let mut m = SlidingMean::new(2.0);
        // 1 for 3 m, then 3 for 1 m, sampled every 0.5 m: the last window (2 m back, both
        // ends in) is 1, 1, 1, 3, 3: mean 1.8
        for i in 0..=6 {
            m.push(0.5 * i as f64, 1.0);
        }
        assert!((m.max().unwrap() - 1.0).abs() < 1e-12);
        for i in 7..=8 {
            m.push(0.5 * i as f64, 3.0);
        }
        assert!((m.max().unwrap() - (1.0 + 1.0 + 1.0 + 3.0 + 3.0) / 5.0).abs() < 1e-12);
        assert!(SlidingMean::new(2.0).max().is_none());
    }

    #[test]
    fn five_largest_peaks_not_samples() {
        let mut s = SignalStats::default();
        // a rippled peak of 10 (local maxima 10 and 9.99 on it) and peaks 9, 8, 7, 6, 5
        for v in [
            0.0, 9.9, 10.0, 9.95, 9.99, 9.9, 0.0, 9.0, 0.0, 8.0, 0.0, 7.0, 0.0, 6.0, 0.0, 5.0, 0.0,
        ] {
            s.push(v);
        }
        let st = s.stats();
        assert_eq!(st.max, 10.0);
        assert!((st.mean_of_5_largest - (10.0 + 9.0 + 8.0 + 7.0 + 6.0) / 5.0).abs() < 1e-12);
        // a constant signal has no excursion: the maximum
        let mut m = SignalStats::default();
        for _ in 0..3 {
            m.push(3.0);
        }
        assert_eq!(m.stats().mean_of_5_largest, 3.0);
        // a rising signal: one excursion, open at the end
        let mut r = SignalStats::default();
        for v in [1.0, 2.0, 3.0] {
            r.push(v);
        }
        assert_eq!(r.stats().mean_of_5_largest, 3.0);
        assert_eq!(SignalStats::default().stats(), Stats::default());
    }
}
