//! `wheels.csv`: one row per wheel and sample, written to a hidden temporary file and renamed
//! into place when complete.

use std::fs::File;
use std::io::BufWriter;
use std::path::{Path, PathBuf};
use std::sync::mpsc;

use super::{io_err, side_name, temporary_path, OutputError, WheelSample, WheelTable};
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
/// place along the track from the axle, positive ahead). `time_s` is the instant the row's
/// forces act (the start of the step whose force pass evaluated them), `distance_m` the
/// distance the vehicle had run then; `station_m` that of the wheel's axle. Numbers are written in
/// their shortest decimal form that reads back to the same `f64` (full precision).
pub struct CsvWriter {
    path: PathBuf,
    /// Rows not yet handed to the writer thread.
    batch: Vec<Row>,
    /// The wheel ids and wheelset names seen so far (a row refers to them by index).
    names: Vec<(String, String)>,
    tx: Option<mpsc::SyncSender<Message>>,
    thread: Option<std::thread::JoinHandle<Result<(), OutputError>>>,
    /// The rows kept in memory too (see [`CsvWriter::keep_table`]).
    table: Option<WheelTable>,
}

/// Rows a batch holds before it goes to the writer thread.
const BATCH_ROWS: usize = 512;

/// What the writer thread receives.
enum Message {
    /// A new wheel: its id and wheelset name.
    Name(String, String),
    /// Rows to write.
    Rows(Vec<Row>),
}

/// One wheel's row as numbers, formatted on the writer thread.
pub(super) struct Row {
    pub(super) time_s: f64,
    pub(super) distance_m: f64,
    pub(super) name: usize,
    pub(super) side: Side,
    pub(super) station_m: f64,
    pub(super) n_patches: usize,
    /// From `normal_force_n` to `track_shift_force_n` (`nadal_limit` NaN: an empty cell).
    pub(super) values: [f64; 11],
    pub(super) patches: [Option<(&'static str, [f64; 18])>; CSV_PATCHES],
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

/// The columns of one patch (`p1_rail`, …), without their `pN_` prefix.
pub(super) const PATCH_COLUMNS: [&str; 19] = [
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

/// `wheels.csv`'s header: its column names in order.
pub(super) fn header() -> Vec<String> {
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
    header
}

impl CsvWriter {
    /// Opens the temporary file for `path` and writes the header.
    pub fn create(path: &Path) -> Result<Self, OutputError> {
        let tmp = temporary_path(path);
        let f = File::create(&tmp).map_err(io_err(&tmp))?;
        let mut writer = csv::Writer::from_writer(BufWriter::new(f));
        let header = header();
        writer.write_record(&header).map_err(|e| csv_err(&tmp, e))?;
        let (tx, rx) = mpsc::sync_channel::<Message>(4);
        let (thread_tmp, thread_path) = (tmp.clone(), path.to_path_buf());
        let thread = std::thread::Builder::new()
            .name("wheels.csv".into())
            .spawn(move || write_rows(writer, rx, &thread_tmp, &thread_path))
            .map_err(io_err(&tmp))?;
        Ok(Self {
            path: path.to_path_buf(),
            batch: Vec::with_capacity(BATCH_ROWS),
            names: Vec::new(),
            tx: Some(tx),
            thread: Some(thread),
            table: None,
        })
    }

    /// Keeps every row from now on in memory too, as [`WheelTable`] columns.
    pub fn keep_table(&mut self) {
        self.table.get_or_insert_with(WheelTable::new);
    }

    /// The rows kept in memory (see [`CsvWriter::keep_table`]), taken.
    pub fn take_table(&mut self) -> Option<WheelTable> {
        self.table.take()
    }

    /// Queues one wheel's row (formatted and written on the writer thread).
    pub fn row(
        &mut self,
        time_s: f64,
        distance_m: f64,
        id: &str,
        wheelset: &str,
        side: Side,
        s: &WheelSample<'_>,
    ) -> Result<(), OutputError> {
        let name = match self
            .names
            .iter()
            .position(|(i, w)| i == id && w == wheelset)
        {
            Some(k) => k,
            None => {
                // the rows so far first, so that the thread knows every name before its rows
                self.send_batch()?;
                self.names.push((id.to_string(), wheelset.to_string()));
                self.send(Message::Name(id.to_string(), wheelset.to_string()))?;
                self.names.len() - 1
            }
        };
        let mut patches = [None; CSV_PATCHES];
        for (slot, p) in patches.iter_mut().zip(&s.patches) {
            *slot = Some((p.rail.name(), patch_values(p)));
        }
        let row = Row {
            time_s,
            distance_m,
            name,
            side,
            station_m: s.station_m,
            n_patches: s.patches.len(),
            values: [
                s.normal_force_n,
                s.vertical_force_n,
                s.lateral_force_n,
                s.y_q,
                s.nadal_limit.unwrap_or(f64::NAN),
                s.delta_q_q,
                s.rail_deflection_m,
                s.rail_lateral_deflection_m,
                s.wheel_lift_m,
                s.angle_of_attack_mrad,
                s.track_shift_force_n,
            ],
            patches,
        };
        if let Some(t) = &mut self.table {
            t.push(&row, id, wheelset);
        }
        self.batch.push(row);
        if self.batch.len() >= BATCH_ROWS {
            self.send_batch()?;
        }
        Ok(())
    }

    fn send_batch(&mut self) -> Result<(), OutputError> {
        if self.batch.is_empty() {
            return Ok(());
        }
        let rows = std::mem::replace(&mut self.batch, Vec::with_capacity(BATCH_ROWS));
        self.send(Message::Rows(rows))
    }

    /// Sends to the writer thread; if it has stopped, its error.
    fn send(&mut self, m: Message) -> Result<(), OutputError> {
        let sent = self.tx.as_ref().is_some_and(|tx| tx.send(m).is_ok());
        if sent {
            Ok(())
        } else {
            self.tx = None;
            self.join()
        }
    }

    /// Waits for the writer thread and returns its result.
    fn join(&mut self) -> Result<(), OutputError> {
        match self.thread.take().map(|t| t.join()) {
            Some(Ok(result)) => result,
            Some(Err(_)) => Err(OutputError::Io {
                file: self.path.display().to_string(),
                source: std::io::Error::other("the writer thread panicked"),
            }),
            None => Ok(()),
        }
    }

    /// Sends what is queued and closes the channel: the writer thread finishes the file
    /// (flushed, synced to disk and renamed into place) while the caller goes on; [`finish`]
    /// waits for it.
    ///
    /// [`finish`]: CsvWriter::finish
    pub fn close(&mut self) -> Result<(), OutputError> {
        self.send_batch()?;
        self.tx = None;
        Ok(())
    }

    /// Writes what is queued, flushes and renames the file into place.
    pub fn finish(mut self) -> Result<(), OutputError> {
        self.close()?;
        self.join()
    }
}

/// The writer thread: formats and writes the rows it receives, then closes the file.
fn write_rows(
    mut writer: csv::Writer<BufWriter<File>>,
    rx: mpsc::Receiver<Message>,
    tmp: &Path,
    path: &Path,
) -> Result<(), OutputError> {
    let mut names: Vec<(String, String)> = Vec::new();
    let (mut num, mut buf) = (zmij::Buffer::new(), String::with_capacity(32));
    for message in rx {
        match message {
            Message::Name(id, ws) => names.push((id, ws)),
            Message::Rows(rows) => {
                for r in &rows {
                    let mut out = Fields {
                        writer: &mut writer,
                        num: &mut num,
                        buf: &mut buf,
                    };
                    write_row(&mut out, r, &names).map_err(|e| csv_err(tmp, e))?;
                }
            }
        }
    }
    close_csv(writer, tmp, path)
}

/// One row's fields (see [`CsvWriter`] for the columns).
fn write_row(out: &mut Fields<'_>, r: &Row, names: &[(String, String)]) -> Result<(), csv::Error> {
    let (id, wheelset) = names
        .get(r.name)
        .map_or(("", ""), |(i, w)| (i.as_str(), w.as_str()));
    out.value(r.time_s)?;
    out.value(r.distance_m)?;
    out.text(id)?;
    out.text(wheelset)?;
    out.text(side_name(r.side))?;
    out.value(r.station_m)?;
    out.count(r.n_patches)?;
    for (k, v) in r.values.iter().enumerate() {
        if k == 4 && v.is_nan() {
            out.text("")?; // no Nadal limit (no flange contact angle)
        } else {
            out.value(*v)?;
        }
    }
    for p in &r.patches {
        match p {
            Some((rail, values)) => {
                out.text(rail)?;
                for v in values {
                    out.value(*v)?;
                }
            }
            None => {
                for _ in 0..PATCH_COLUMNS.len() {
                    out.text("")?;
                }
            }
        }
    }
    out.writer.write_record(None::<&[u8]>)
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
fn patch_values(p: &super::PatchSample<'_>) -> [f64; 18] {
    let q = p.patch;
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
