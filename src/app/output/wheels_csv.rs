//! `wheels.csv`: one row per wheel and sample, written to a hidden temporary file and renamed
//! into place when complete.

use std::fs::File;
use std::io::BufWriter;
use std::path::{Path, PathBuf};

use super::{io_err, side_name, temporary_path, OutputError, WheelSample};
use crate::contact::geometry::Side;

/// Maximum number of patches per wheel written to `wheels.csv`.
pub const CSV_PATCHES: usize = 4;

/// The `wheels.csv` writer: one row per wheel and sample, the wheel's quantities and up to
/// [`CSV_PATCHES`] patches (`p1_…`, `p2_…`; empty cells where the wheel has fewer).
///
/// Columns: `time_s, distance_m, wheel, wheelset, side, station_m, n_patches, normal_force_n,
/// vertical_force_n, lateral_force_n, y_q, nadal_limit, delta_q_q, rail_deflection_m,
/// rail_lateral_deflection_m, wheel_lift_m, angle_of_attack_mrad, track_shift_force_n` (the
/// wheelset's, positive towards the outer rail), then for each patch `rail` (stock or blade), `normal_force_n,
/// creep_force_x_n, creep_force_y_n, spin_moment_nm, a_m, b_m, p0_pa, contact_angle_rad,
/// rolling_radius_m, y_wheel_m` (wheel profile coordinate from the tread datum), `y_rail_m`
/// (rail profile coordinate), `y_track_m` (lateral position in the track frame),
/// `creepage_x, creepage_y, spin_1pm, wear_number_n, archard_m3_per_m, x_track_m` (the point's
/// place along the track from the axle, positive ahead). `distance_m` is
/// the distance run by the vehicle; `station_m` that of the wheel's axle. Numbers are written in
/// their shortest decimal form that reads back to the same `f64` (full precision).
pub struct CsvWriter {
    path: PathBuf,
    tmp: PathBuf,
    writer: csv::Writer<BufWriter<File>>,
    buf: String,
    num: zmij::Buffer,
}

/// One row's fields going into a CSV writer.
pub(super) struct Fields<'a> {
    /// The writer.
    pub writer: &'a mut csv::Writer<BufWriter<File>>,
    /// The number formatter.
    pub num: &'a mut zmij::Buffer,
    /// A scratch buffer for integers.
    pub buf: &'a mut String,
}

impl Fields<'_> {
    /// A number in its shortest round-trip form (`NaN`, `inf` for non-finite values).
    #[inline]
    pub fn value(&mut self, v: f64) -> Result<(), csv::Error> {
        self.writer.write_field(self.num.format(v).as_bytes())
    }

    /// A text field.
    #[inline]
    pub fn text(&mut self, t: &str) -> Result<(), csv::Error> {
        self.writer.write_field(t.as_bytes())
    }

    /// A count.
    #[inline]
    pub fn count(&mut self, n: usize) -> Result<(), csv::Error> {
        use std::fmt::Write as _;
        self.buf.clear();
        let _ = write!(self.buf, "{n}");
        self.writer.write_field(self.buf.as_bytes())
    }
}

const PATCH_COLUMNS: [&str; 19] = [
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
    "x_track_m",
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
            "wheel_lift_m",
            "angle_of_attack_mrad",
            "track_shift_force_n",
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
            num: zmij::Buffer::new(),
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
        // fields written straight to the CSV writer, numbers in their shortest round-trip
        // form (zmij: full precision without exact-digit formatting, no allocation a field)
        let tmp = self.tmp.clone();
        let mut out = Fields {
            writer: &mut self.writer,
            num: &mut self.num,
            buf: &mut self.buf,
        };
        let e = |err| csv_err(&tmp, err);
        out.value(time_s).map_err(e)?;
        out.value(distance_m).map_err(e)?;
        out.text(id).map_err(e)?;
        out.text(wheelset).map_err(e)?;
        out.text(side_name(side)).map_err(e)?;
        out.value(s.station_m).map_err(e)?;
        out.count(s.patches.len()).map_err(e)?;
        for v in [
            s.normal_force_n,
            s.vertical_force_n,
            s.lateral_force_n,
            s.y_q,
        ] {
            out.value(v).map_err(e)?;
        }
        if s.nadal_limit.is_finite() {
            out.value(s.nadal_limit).map_err(e)?;
        } else {
            out.text("").map_err(e)?;
        }
        for v in [
            s.delta_q_q,
            s.rail_deflection_m,
            s.rail_lateral_deflection_m,
            s.wheel_lift_m,
            s.angle_of_attack_mrad,
            s.track_shift_force_n,
        ] {
            out.value(v).map_err(e)?;
        }
        for i in 0..CSV_PATCHES {
            match s.patches.get(i) {
                Some(p) => {
                    out.text(p.rail.name()).map_err(e)?;
                    for v in patch_values(p) {
                        out.value(v).map_err(e)?;
                    }
                }
                None => {
                    for _ in 0..PATCH_COLUMNS.len() {
                        out.text("").map_err(e)?;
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
        close_csv(self.writer, &self.tmp, &self.path)
    }
}

/// Flushes and syncs a CSV written to `tmp` and renames it to `path`.
pub(super) fn close_csv(
    writer: csv::Writer<BufWriter<File>>,
    tmp: &Path,
    path: &Path,
) -> Result<(), OutputError> {
    let inner = writer
        .into_inner()
        .map_err(|e| csv_err(tmp, e.into_error().into()))?;
    let f = inner
        .into_inner()
        .map_err(|e| io_err(tmp)(e.into_error()))?;
    f.sync_all().map_err(io_err(tmp))?;
    std::fs::rename(tmp, path).map_err(io_err(path))
}

/// A CSV error as an output error naming the file.
pub(super) fn csv_err(path: &Path, e: csv::Error) -> OutputError {
    OutputError::Io {
        file: path.display().to_string(),
        source: std::io::Error::other(e.to_string()),
    }
}

/// The numeric columns of one patch, in [`PATCH_COLUMNS`]' order after `rail`.
fn patch_values(p: &super::PatchSample) -> [f64; 18] {
    let q = &p.patch;
    [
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
        q.point.x_track_m,
    ]
}
