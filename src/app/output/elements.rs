//! The force elements in a run's outputs: per element the largest deflection and force (and
//! the bump stops' share) in `summary.json`, and with `[output] elements = true` a row per
//! sample in `elements.csv` with every element's deflection, force and internal state.

use std::fs::File;
use std::io::BufWriter;
use std::path::{Path, PathBuf};

use super::wheels_csv::{close_csv, csv_err, Fields};
use super::{io_err, temporary_path, OutputError};
use crate::suspension::{AntiRollReading, SuspensionReading};
use crate::vehicle::VehicleModel;

/// One suspension element over a run (summary.json `elements`).
#[derive(Clone, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct ElementSummary {
    /// Element name.
    pub name: String,
    /// Largest |deflection| along the element's x, y, z \[m\].
    pub max_abs_deflection_m: [f64; 3],
    /// Largest |force on the parent| along x, y, z \[N\].
    pub max_abs_force_n: [f64; 3],
    /// Largest |force of the bump stops| along x, y, z \[N\] (zero: never closed).
    pub max_abs_stop_force_n: [f64; 3],
}

/// One anti-roll bar over a run (summary.json `anti_roll_bars`).
#[derive(Clone, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct AntiRollSummary {
    /// Element name.
    pub name: String,
    /// Largest |twist| \[rad\].
    pub max_abs_torsion_rad: f64,
    /// Largest |torque| \[N·m\].
    pub max_abs_torque_nm: f64,
}

fn max_abs(m: &mut [f64; 3], v: [f64; 3]) {
    for (a, b) in m.iter_mut().zip(v) {
        *a = a.max(b.abs());
    }
}

/// What a run records of its force elements.
pub struct ElementRecorder {
    /// Per suspension element.
    pub elements: Vec<ElementSummary>,
    /// Per anti-roll bar.
    pub anti_roll_bars: Vec<AntiRollSummary>,
    csv: Option<ElementsCsv>,
}

impl ElementRecorder {
    /// The recorder of `vehicle`'s elements; `csv` the path of `elements.csv` if asked for.
    pub fn new(vehicle: &VehicleModel, csv: Option<&Path>) -> Result<Self, OutputError> {
        Ok(Self {
            elements: vehicle
                .suspensions
                .iter()
                .map(|s| ElementSummary {
                    name: s.name.clone(),
                    ..Default::default()
                })
                .collect(),
            anti_roll_bars: vehicle
                .anti_roll_bars
                .iter()
                .map(|b| AntiRollSummary {
                    name: b.name.clone(),
                    ..Default::default()
                })
                .collect(),
            csv: csv.map(|p| ElementsCsv::create(p, vehicle)).transpose()?,
        })
    }

    /// Takes one step's readings into the maxima and, at a sample, into `elements.csv`.
    pub fn observe(
        &mut self,
        readings: &[SuspensionReading],
        bars: &[AntiRollReading],
        sample: Option<(f64, f64)>,
    ) -> Result<(), OutputError> {
        for (s, r) in self.elements.iter_mut().zip(readings) {
            max_abs(&mut s.max_abs_deflection_m, r.deflection_m.to_array());
            max_abs(&mut s.max_abs_force_n, r.force_on_parent_n.to_array());
            max_abs(&mut s.max_abs_stop_force_n, r.stop_force_n.to_array());
        }
        for (s, r) in self.anti_roll_bars.iter_mut().zip(bars) {
            s.max_abs_torsion_rad = s.max_abs_torsion_rad.max(r.torsion_rad.abs());
            s.max_abs_torque_nm = s.max_abs_torque_nm.max(r.torque_nm.abs());
        }
        match (&mut self.csv, sample) {
            (Some(csv), Some((t, x))) => csv.row(t, x, readings, bars),
            _ => Ok(()),
        }
    }

    /// Closes `elements.csv` (renamed into place); returns the maxima.
    pub fn finish(self) -> Result<(Vec<ElementSummary>, Vec<AntiRollSummary>), OutputError> {
        if let Some(csv) = self.csv {
            csv.finish()?;
        }
        Ok((self.elements, self.anti_roll_bars))
    }
}

/// `elements.csv`: `time_s, distance_m`, then per suspension element `<name>_dx_m, _dy_m,
/// _dz_m, _fx_n, _fy_n, _fz_n` (deflection and force on the parent, element axes), for each
/// axis with a series damper `<name>_series_f<axis>_n` (its branch force), for each axis with a
/// friction element `<name>_slip_<axis>_m` (its slip point), and per anti-roll bar
/// `<name>_torsion_rad, <name>_torque_nm`.
struct ElementsCsv {
    path: PathBuf,
    tmp: PathBuf,
    writer: csv::Writer<BufWriter<File>>,
    /// Axes with a series damper and with a friction element, per element.
    series: Vec<Vec<usize>>,
    friction: Vec<Vec<usize>>,
    num: zmij::Buffer,
    buf: String,
}

const AXES: [&str; 3] = ["x", "y", "z"];

impl ElementsCsv {
    fn create(path: &Path, vehicle: &VehicleModel) -> Result<Self, OutputError> {
        let tmp = temporary_path(path);
        let f = File::create(&tmp).map_err(io_err(&tmp))?;
        let mut writer = csv::Writer::from_writer(BufWriter::new(f));
        let mut header = vec!["time_s".to_string(), "distance_m".to_string()];
        let (mut series, mut friction) = (Vec::new(), Vec::new());
        for s in &vehicle.suspensions {
            let n = &s.name;
            header.extend(
                ["dx_m", "dy_m", "dz_m", "fx_n", "fy_n", "fz_n"].map(|c| format!("{n}_{c}")),
            );
            let sa: Vec<usize> = (0..3).filter(|&i| s.series_dampers[i].is_some()).collect();
            let fa: Vec<usize> = (0..3).filter(|&i| s.friction[i].is_some()).collect();
            header.extend(sa.iter().map(|&i| format!("{n}_series_f{}_n", AXES[i])));
            header.extend(fa.iter().map(|&i| format!("{n}_slip_{}_m", AXES[i])));
            series.push(sa);
            friction.push(fa);
        }
        for b in &vehicle.anti_roll_bars {
            header.push(format!("{}_torsion_rad", b.name));
            header.push(format!("{}_torque_nm", b.name));
        }
        writer.write_record(&header).map_err(|e| csv_err(&tmp, e))?;
        Ok(Self {
            path: path.to_path_buf(),
            tmp,
            writer,
            series,
            friction,
            num: zmij::Buffer::new(),
            buf: String::new(),
        })
    }

    fn row(
        &mut self,
        time_s: f64,
        distance_m: f64,
        readings: &[SuspensionReading],
        bars: &[AntiRollReading],
    ) -> Result<(), OutputError> {
        let tmp = self.tmp.clone();
        let e = |err| csv_err(&tmp, err);
        let mut out = Fields {
            writer: &mut self.writer,
            num: &mut self.num,
            buf: &mut self.buf,
        };
        out.value(time_s).map_err(e)?;
        out.value(distance_m).map_err(e)?;
        for (k, r) in readings.iter().enumerate() {
            for v in r
                .deflection_m
                .to_array()
                .into_iter()
                .chain(r.force_on_parent_n.to_array())
            {
                out.value(v).map_err(e)?;
            }
            for &i in &self.series[k] {
                out.value(r.series_force_n[i]).map_err(e)?;
            }
            for &i in &self.friction[k] {
                out.value(r.friction_slip_m[i]).map_err(e)?;
            }
        }
        for b in bars {
            out.value(b.torsion_rad).map_err(e)?;
            out.value(b.torque_nm).map_err(e)?;
        }
        self.writer
            .write_record(None::<&[u8]>)
            .map_err(|err| csv_err(&self.tmp, err))
    }

    fn finish(self) -> Result<(), OutputError> {
        close_csv(self.writer, &self.tmp, &self.path)
    }
}
