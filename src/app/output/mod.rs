//! Results of a run: per-wheel samples ([`WheelSample`]), their statistics ([`WheelStats`],
//! the seed's "mean of the five largest values"), the `wheels.csv` time history, the
//! `summary.json` contract, and PNG plots ([`plot`]). Every file is written atomically (a
//! hidden temporary file in the same directory, then a rename), so an interrupted run leaves no
//! half-written result.
//!
//! ## Wear and safety quantities
//! * Wear number `Tγ = |Fx νx + Fy νy|` \[N\] per patch (energy dissipated per metre rolled).
//! * Archard wear rate per patch, volume of material removed per metre rolled
//!   `dV/dx = k N |ν| / H` [m³/m], with `|ν| = √(νx² + νy²)` the sliding distance per metre
//!   rolled (the whole patch taken as sliding: an upper bound in partial slip), the wear
//!   coefficient k (default 1e-4: Jendel's mild regime) and the hardness H of rail steel
//!   (default 3 GPa, about 300 HB), both set in a scenario's `[wear]` table.
//! * Per wheel: Q the vertical and Y the lateral force of the rails on the wheel in the track
//!   frame, Y positive towards the track centre (the flange force's direction), Y/Q, and
//!   Nadal's limit `(tan γ − μ) / (1 + μ tan γ)` at the largest contact angle γ of the wheel's
//!   patches; wheel unloading `ΔQ/Q = (Q₀ − Q)/Q₀` against the static wheel load Q₀.

pub mod plot;

use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};

use crate::contact::geometry::Side;
use crate::contact::Patch;
use crate::sim::ContactWheelset;

/// Errors writing results.
#[derive(Debug, thiserror::Error)]
pub enum OutputError {
    /// A file could not be written.
    #[error("{file}: cannot write: {source}")]
    Io {
        /// File.
        file: String,
        /// Cause.
        source: std::io::Error,
    },
    /// A plot could not be drawn.
    #[error("{file}: cannot draw the plot: {message}")]
    Plot {
        /// File.
        file: String,
        /// What the plotting library said.
        message: String,
    },
}

fn io_err(path: &Path) -> impl FnOnce(std::io::Error) -> OutputError + '_ {
    move |source| OutputError::Io {
        file: path.display().to_string(),
        source,
    }
}

/// The hidden temporary name next to `path` that an atomic write goes through.
pub fn temporary_path(path: &Path) -> PathBuf {
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    // keep the extension last: image encoders choose the format from it
    let (stem, ext) = match name.rsplit_once('.') {
        Some((s, e)) => (s.to_string(), format!(".{e}")),
        None => (name.clone(), String::new()),
    };
    path.with_file_name(format!(".{stem}.{}.tmp{ext}", std::process::id()))
}

/// Creates a directory and its parents (no error if it exists).
pub fn create_dir(dir: &Path) -> Result<(), OutputError> {
    std::fs::create_dir_all(dir).map_err(io_err(dir))
}

/// Writes `bytes` to `path` atomically (temporary file, flush, rename).
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), OutputError> {
    let tmp = temporary_path(path);
    {
        let mut f = File::create(&tmp).map_err(io_err(&tmp))?;
        f.write_all(bytes).map_err(io_err(&tmp))?;
        f.sync_all().map_err(io_err(&tmp))?;
    }
    std::fs::rename(&tmp, path).map_err(io_err(path))
}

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
        let slip = (p.creepage.longitudinal * p.creepage.longitudinal + p.creepage.lateral * p.creepage.lateral).sqrt();
        self.archard_k * p.normal_force_n.max(0.0) * slip / self.hardness_pa
    }
}

/// Which rail a patch is on.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum RailKind {
    /// The running (stock) rail.
    Stock,
    /// A turnout's switch blade.
    Blade,
}

impl RailKind {
    /// `stock` or `blade`.
    pub fn name(self) -> &'static str {
        match self {
            RailKind::Stock => "stock",
            RailKind::Blade => "blade",
        }
    }
}

/// One patch of a wheel at one instant.
#[derive(Clone, Copy, Debug)]
pub struct PatchSample {
    /// The rail it is on.
    pub rail: RailKind,
    /// The patch.
    pub patch: Patch,
    /// Wear number Tγ \[N\].
    pub wear_number_n: f64,
    /// Archard wear rate [m³/m].
    pub archard_m3_per_m: f64,
}

/// One wheel at one instant.
#[derive(Clone, Debug)]
pub struct WheelSample {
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
    /// Nadal's limit of Y/Q at the largest contact angle (infinite when lifted).
    pub nadal_limit: f64,
    /// Wheel unloading ΔQ/Q₀.
    pub delta_q_q: f64,
    /// Vertical rail deflection under the axle \[m\] (zero on rigid rails).
    pub rail_deflection_m: f64,
    /// Lateral rail deflection under the axle \[m\].
    pub rail_lateral_deflection_m: f64,
    /// Patches, stock rail first, each rail's in the order found (tread before flange).
    pub patches: smallvec::SmallVec<[PatchSample; 4]>,
}

impl WheelSample {
    /// Reads wheel `k` (0 left, 1 right) of a wheelset after a step.
    pub fn of(ws: &ContactWheelset, k: usize, friction: f64, wear: &WearModel) -> Self {
        let side = Side::BOTH[k];
        let patches: smallvec::SmallVec<[PatchSample; 4]> = ws.patches(k)
            .iter()
            .map(|p| (RailKind::Stock, p))
            .chain(ws.switch_patches(k).iter().map(|p| (RailKind::Blade, p)))
            .map(|(rail, p)| PatchSample {
                rail,
                patch: *p,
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
            f64::INFINITY
        } else {
            let t = gamma.tan();
            (t - friction) / (1.0 + friction * t)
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
}

impl WheelStats {
    /// Adds one sample.
    pub fn push(&mut self, s: &WheelSample) {
        self.normal_force.push(s.normal_force_n);
        self.vertical_force.push(s.vertical_force_n);
        self.lateral_force.push(s.lateral_force_n);
        self.y_q.push(s.y_q);
        if s.nadal_limit.is_finite() && s.nadal_limit > 0.0 {
            self.derailment_ratio.push(s.y_q / s.nadal_limit);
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
    /// Largest Y/Q over Nadal's limit at the same instant (derailment at ≥ 1).
    pub nadal_ratio_max: f64,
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
            nadal_ratio_max: s.derailment_ratio.stats().max.max(0.0),
            delta_q_q: s.delta_q_q.stats(),
            a_m: s.a.stats(),
            b_m: s.b.stats(),
            p0_pa: s.p0.stats(),
            wear_number_n: s.wear_number.stats(),
            archard_m3_per_m: s.archard.stats(),
            lifted_fraction: s.lifted_steps as f64 / n,
        }
    }
}

/// `left` or `right`.
pub fn side_name(side: Side) -> &'static str {
    match side {
        Side::Left => "left",
        Side::Right => "right",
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
}

/// Maximum number of patches per wheel written to `wheels.csv`.
pub const CSV_PATCHES: usize = 4;

/// The `wheels.csv` writer: one row per wheel and sample, the wheel's quantities and up to
/// [`CSV_PATCHES`] patches (`p1_…`, `p2_…`; empty cells where the wheel has fewer).
///
/// Columns: `time_s, distance_m, wheel, wheelset, side, station_m, n_patches, normal_force_n,
/// vertical_force_n, lateral_force_n, y_q, nadal_limit, delta_q_q, rail_deflection_m,
/// rail_lateral_deflection_m`, then for each patch `rail` (stock or blade), `normal_force_n,
/// creep_force_x_n, creep_force_y_n, spin_moment_nm, a_m, b_m, p0_pa, contact_angle_rad,
/// rolling_radius_m, y_wheel_m` (wheel profile coordinate from the tread datum), `y_rail_m`
/// (rail profile coordinate), `y_track_m` (lateral position in the track frame),
/// `creepage_x, creepage_y, spin_1pm, wear_number_n, archard_m3_per_m`. `distance_m` is
/// the distance run by the vehicle; `station_m` that of the wheel's axle.
pub struct CsvWriter {
    path: PathBuf,
    tmp: PathBuf,
    writer: csv::Writer<BufWriter<File>>,
    buf: String,
}

const PATCH_COLUMNS: [&str; 18] = [
    "rail",
    "normal_force_n",
    "creep_force_x_n",
    "creep_force_y_n",
    "spin_moment_nm",
    "a_m",
    "b_m",
    "p0_pa",
    "contact_angle_rad",
    "rolling_radius_m",
    "y_wheel_m",
    "y_rail_m",
    "y_track_m",
    "creepage_x",
    "creepage_y",
    "spin_1pm",
    "wear_number_n",
    "archard_m3_per_m",
];

impl CsvWriter {
    /// Opens the temporary file for `path` and writes the header.
    pub fn create(path: &Path) -> Result<Self, OutputError> {
        let tmp = temporary_path(path);
        let f = File::create(&tmp).map_err(io_err(&tmp))?;
        let mut writer = csv::Writer::from_writer(BufWriter::new(f));
        let mut header: Vec<String> = [
            "time_s",
            "distance_m",
            "wheel",
            "wheelset",
            "side",
            "station_m",
            "n_patches",
            "normal_force_n",
            "vertical_force_n",
            "lateral_force_n",
            "y_q",
            "nadal_limit",
            "delta_q_q",
            "rail_deflection_m",
            "rail_lateral_deflection_m",
        ]
        .iter()
        .map(|s| s.to_string())
        .collect();
        for i in 1..=CSV_PATCHES {
            header.extend(PATCH_COLUMNS.iter().map(|c| format!("p{i}_{c}")));
        }
        writer.write_record(&header).map_err(|e| csv_err(&tmp, e))?;
        Ok(Self {
            path: path.to_path_buf(),
            tmp,
            writer,
            buf: String::with_capacity(32),
        })
    }

    /// Writes one wheel's row.
    pub fn row(
        &mut self,
        time_s: f64,
        distance_m: f64,
        id: &str,
        wheelset: &str,
        side: Side,
        s: &WheelSample,
    ) -> Result<(), OutputError> {
        use std::fmt::Write as _;
        // one reused buffer, fields written straight to the CSV writer (no allocation a field)
        let tmp = self.tmp.clone();
        let (w, buf) = (&mut self.writer, &mut self.buf);
        let mut field = |text: std::fmt::Arguments<'_>| -> Result<(), OutputError> {
            buf.clear();
            let _ = buf.write_fmt(text);
            w.write_field(buf.as_bytes()).map_err(|e| csv_err(&tmp, e))
        };
        field(format_args!("{time_s:.6}"))?;
        field(format_args!("{distance_m:.6}"))?;
        field(format_args!("{id}"))?;
        field(format_args!("{wheelset}"))?;
        field(format_args!("{}", side_name(side)))?;
        field(format_args!("{:.6}", s.station_m))?;
        field(format_args!("{}", s.patches.len()))?;
        for v in [
            s.normal_force_n,
            s.vertical_force_n,
            s.lateral_force_n,
            s.y_q,
        ] {
            field(format_args!("{v:.6e}"))?;
        }
        if s.nadal_limit.is_finite() {
            field(format_args!("{:.6e}", s.nadal_limit))?;
        } else {
            field(format_args!(""))?;
        }
        for v in [
            s.delta_q_q,
            s.rail_deflection_m,
            s.rail_lateral_deflection_m,
        ] {
            field(format_args!("{v:.6e}"))?;
        }
        for i in 0..CSV_PATCHES {
            match s.patches.get(i) {
                Some(p) => {
                    let q = &p.patch;
                    field(format_args!("{}", p.rail.name()))?;
                    for v in [
                        q.normal_force_n,
                        q.creep.fx_n,
                        q.creep.fy_n,
                        q.creep.mz_nm,
                        q.hertz.a_m,
                        q.hertz.b_m,
                        q.hertz.p0_pa,
                        q.point.contact_angle_rad,
                        q.point.rolling_radius_m,
                        q.point.s_wheel_m,
                        q.point.y_rail_m,
                        q.point.y_track_m,
                        q.creepage.longitudinal,
                        q.creepage.lateral,
                        q.creepage.spin_1pm,
                        p.wear_number_n,
                        p.archard_m3_per_m,
                    ] {
                        field(format_args!("{v:.6e}"))?;
                    }
                }
                None => {
                    for _ in 0..PATCH_COLUMNS.len() {
                        field(format_args!(""))?;
                    }
                }
            }
        }
        self.writer
            .write_record(None::<&[u8]>)
            .map_err(|e| csv_err(&self.tmp, e))
    }

    /// Flushes and renames the file into place.
    pub fn finish(self) -> Result<(), OutputError> {
        let tmp = self.tmp.clone();
        let inner = self
            .writer
            .into_inner()
            .map_err(|e| csv_err(&tmp, e.into_error().into()))?;
        let f = inner
            .into_inner()
            .map_err(|e| io_err(&tmp)(e.into_error()))?;
        f.sync_all().map_err(io_err(&tmp))?;
        std::fs::rename(&tmp, &self.path).map_err(io_err(&self.path))
    }
}

fn csv_err(path: &Path, e: csv::Error) -> OutputError {
    OutputError::Io {
        file: path.display().to_string(),
        source: std::io::Error::other(e.to_string()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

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

    #[test]
    fn temporary_path_keeps_the_extension() {
        let t = temporary_path(Path::new("/x/out/normal_force.png"));
        let name = t.file_name().expect("name").to_string_lossy().into_owned();
        assert!(
            name.starts_with(".normal_force.") && name.ends_with(".tmp.png"),
            "{name}"
        );
    }
}
