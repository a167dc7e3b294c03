//! The output's hot path: formatting the numbers of `wheels.csv` rows. The former exact
//! 7-digit exponential formatting (`{:.6e}`, core's grisu/dragon exact mode) against the
//! shortest round-trip form (zmij) the writer uses now, on the same 96 values of a row, in
//! one process.

use std::fmt::Write as _;

use criterion::{black_box, criterion_group, criterion_main, Criterion};

fn values() -> Vec<f64> {
    // magnitudes of a wheels.csv row: forces, lengths, creepages, pressures, tiny rates
    (0..96)
        .map(|i| {
            let m = [
                68669.21919117036,
                0.0109754788,
                -2.1135e-9,
                1.8676e9,
                0.00600349,
                412.255,
            ];
            m[i % m.len()] * (1.0 + 1e-3 * i as f64)
        })
        .collect()
}

fn formatting(c: &mut Criterion) {
    let v = values();
    let mut g = c.benchmark_group("csv_row_96_numbers");
    g.bench_function("exact_exponential_std", |b| {
        let mut s = String::with_capacity(2048);
        b.iter(|| {
            s.clear();
            for x in black_box(&v) {
                let _ = write!(s, "{x:.6e},");
            }
            s.len()
        })
    });
    g.bench_function("shortest_round_trip_zmij", |b| {
        let mut s = String::with_capacity(2048);
        let mut buf = zmij::Buffer::new();
        b.iter(|| {
            s.clear();
            for x in black_box(&v) {
                s.push_str(buf.format(*x));
                s.push(',');
            }
            s.len()
        })
    });
    g.finish();
}

criterion_group!(benches, formatting);
criterion_main!(benches);
