//! `Scenario::run_keeping`: the run's `wheels.csv` kept in memory is the file, cell for cell
//! (numbers to the bit, NaN where the file's cell is empty), and its summary the file's.
#![cfg(feature = "cli")]

mod common;

use rapier_rail::app::output::TableColumn;
use rapier_rail::app::scenario::{RunRecord, Scenario};

#[test]
fn the_table_kept_in_memory_is_the_written_file() {
    let dir = std::env::temp_dir().join(format!("rapier-rail-table-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("temporary directory");
    // the front wheelset through the blade's load transfer (about 6.6–7 m past the toe): the
    // transfer-side wheel has one patch or two, so the p2_ columns are partly empty
    let text = format!(
        "name = \"table\"\nvehicle = {:?}\ntrack = {:?}\nroute = \"through\"\n\
         speed_kmh = 230.0\nstart_m = 88.0\ndistance_m = 12.0\ndt_s = 1e-4\n\
         [output]\nsample_interval_s = 5e-4\nplots = false\n",
        common::repo("urdf/coach.urdf").display().to_string(),
        common::repo("tracks/turnout_r1200.toml")
            .display()
            .to_string(),
    );
    let file = dir.join("table.toml");
    std::fs::write(&file, text).expect("write scenario");
    let sc = Scenario::from_file(&file).expect("scenario");
    let out = dir.join("out");
    let mut record = RunRecord::default();
    let summary = sc.run_keeping(&out, |_| {}, &mut record).expect("run");
    assert_eq!(record.summary.as_ref(), Some(&summary));
    let json: rapier_rail::app::output::Summary = serde_json::from_str(
        &std::fs::read_to_string(out.join("summary.json")).expect("summary.json"),
    )
    .expect("summary.json parses");
    assert_eq!(json.wheels, summary.wheels);

    let mut csv = csv::Reader::from_path(out.join("wheels.csv")).expect("wheels.csv");
    let header: Vec<String> = csv
        .headers()
        .expect("header")
        .iter()
        .map(String::from)
        .collect();
    let names: Vec<&str> = record
        .table
        .columns()
        .iter()
        .map(|(n, _)| n.as_str())
        .collect();
    assert_eq!(names, header);
    let rows: Vec<csv::StringRecord> = csv.records().map(|r| r.expect("row")).collect();
    assert!(rows.len() > 1000, "{} rows", rows.len());
    assert_eq!(record.table.rows(), rows.len());
    let mut partly_empty = 0;
    for (j, (name, col)) in record.table.columns().iter().enumerate() {
        let cells = rows.iter().map(|r| &r[j]);
        match col {
            TableColumn::Numbers(v) => {
                let mut empty = 0;
                for (i, (x, cell)) in v.iter().zip(cells).enumerate() {
                    if cell.is_empty() {
                        assert!(x.is_nan(), "{name} row {i}: {x} for an empty cell");
                        empty += 1;
                    } else {
                        let y: f64 = cell.parse().expect("a number");
                        assert_eq!(x.to_bits(), y.to_bits(), "{name} row {i}: {x} ≠ {cell}");
                    }
                }
                partly_empty += usize::from(empty > 0 && empty < v.len());
            }
            TableColumn::Counts(v) => {
                for (x, cell) in v.iter().zip(cells) {
                    assert_eq!(x.to_string(), cell, "{name}");
                }
            }
            TableColumn::Text(v) => {
                for (x, cell) in v.iter().zip(cells) {
                    assert_eq!(x, cell, "{name}");
                }
            }
        }
    }
    // the case that matters is there: columns with some cells empty
    assert!(partly_empty > 0);
    let _ = std::fs::remove_dir_all(&dir);
}
