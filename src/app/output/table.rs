//! `wheels.csv` kept in memory: the same columns in the same order, numbers as `f64` (NaN
//! where the file has an empty cell), counts as integers, names as text — for callers that
//! read a run's results without parsing the file back (the Python bindings).

use super::side_name;
use super::wheels_csv::{header, Row, PATCH_COLUMNS};

/// One column of a [`WheelTable`].
#[derive(Clone, Debug, PartialEq)]
pub enum TableColumn {
    /// Real numbers in the column's unit (its name's suffix); NaN where `wheels.csv` has an
    /// empty cell (a patch the wheel does not have, no Nadal limit off the flange).
    Numbers(Vec<f64>),
    /// Counts (`n_patches`).
    Counts(Vec<u64>),
    /// Names: `wheel`, `wheelset`, `side`, each patch's `rail` (empty where it is absent).
    Text(Vec<String>),
}

impl TableColumn {
    /// Number of rows.
    pub fn len(&self) -> usize {
        match self {
            TableColumn::Numbers(v) => v.len(),
            TableColumn::Counts(v) => v.len(),
            TableColumn::Text(v) => v.len(),
        }
    }

    /// Whether the column has no rows.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
}

/// `wheels.csv` as columns (see [`CsvWriter`](super::CsvWriter) for their meaning, units
/// and order): one row per wheel and sample, exactly the file's values.
#[derive(Clone, Debug, PartialEq)]
pub struct WheelTable {
    columns: Vec<(String, TableColumn)>,
}

impl Default for WheelTable {
    fn default() -> Self {
        Self::new()
    }
}

impl WheelTable {
    /// An empty table with `wheels.csv`'s columns.
    pub fn new() -> Self {
        let columns = header()
            .into_iter()
            .map(|name| {
                let col = if matches!(name.as_str(), "wheel" | "wheelset" | "side")
                    || name.ends_with("_rail")
                {
                    TableColumn::Text(Vec::new())
                } else if name == "n_patches" {
                    TableColumn::Counts(Vec::new())
                } else {
                    TableColumn::Numbers(Vec::new())
                };
                (name, col)
            })
            .collect();
        Self { columns }
    }

    /// The columns, in `wheels.csv`'s order.
    pub fn columns(&self) -> &[(String, TableColumn)] {
        &self.columns
    }

    /// The columns, taken.
    pub fn into_columns(self) -> Vec<(String, TableColumn)> {
        self.columns
    }

    /// The column of that name.
    pub fn column(&self, name: &str) -> Option<&TableColumn> {
        self.columns.iter().find(|(n, _)| n == name).map(|(_, c)| c)
    }

    /// Number of rows.
    pub fn rows(&self) -> usize {
        self.columns.first().map_or(0, |(_, c)| c.len())
    }

    /// Appends one row as `wheels.csv` writes it.
    pub(super) fn push(&mut self, r: &Row, id: &str, wheelset: &str) {
        let mut cols = self.columns.iter_mut().map(|(_, c)| c);
        push_number(&mut cols, r.time_s);
        push_number(&mut cols, r.distance_m);
        push_text(&mut cols, id);
        push_text(&mut cols, wheelset);
        push_text(&mut cols, side_name(r.side));
        push_number(&mut cols, r.station_m);
        if let Some(TableColumn::Counts(c)) = cols.next() {
            c.push(r.n_patches as u64);
        }
        for v in r.values {
            push_number(&mut cols, v);
        }
        for p in &r.patches {
            match p {
                Some((rail, values)) => {
                    push_text(&mut cols, rail);
                    for v in values {
                        push_number(&mut cols, *v);
                    }
                }
                None => {
                    push_text(&mut cols, "");
                    for _ in 1..PATCH_COLUMNS.len() {
                        push_number(&mut cols, f64::NAN);
                    }
                }
            }
        }
    }
}

/// Appends `v` to the next column, a number column.
fn push_number(cols: &mut dyn Iterator<Item = &mut TableColumn>, v: f64) {
    if let Some(TableColumn::Numbers(c)) = cols.next() {
        c.push(v);
    }
}

/// Appends `t` to the next column, a text column.
fn push_text(cols: &mut dyn Iterator<Item = &mut TableColumn>, t: &str) {
    if let Some(TableColumn::Text(c)) = cols.next() {
        c.push(t.to_string());
    }
}
