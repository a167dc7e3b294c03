//! Progress of the runs: a bar with the time left on a terminal; without one (a batch job's
//! log) a plain line every few seconds (`RAPIER_RAIL_PROGRESS_S`, default 5).

use std::io::IsTerminal;
use std::sync::Mutex;
use std::time::{Duration, Instant};

use crate::app::scenario::Progress;

/// One run's progress.
pub struct RunProgress {
    bar: indicatif::ProgressBar,
    name: String,
    /// Without a terminal: when the last plain line was written.
    plain: Option<Mutex<Instant>>,
    every: Duration,
    start: Instant,
}

/// Seconds between two plain progress lines.
fn interval() -> Duration {
    let s = std::env::var("RAPIER_RAIL_PROGRESS_S")
        .ok()
        .and_then(|v| v.parse::<f64>().ok())
        .filter(|s| s.is_finite() && *s >= 0.0)
        .unwrap_or(5.0);
    Duration::from_secs_f64(s.min(3600.0))
}

impl RunProgress {
    /// The progress of run `name` over `total_m` metres (a bar added to `multi` if given).
    pub fn new(name: &str, total_m: f64, multi: Option<&indicatif::MultiProgress>) -> Self {
        let bar = indicatif::ProgressBar::new(total_m.max(1.0) as u64);
        let style = indicatif::ProgressStyle::with_template(
            "{prefix:>24} [{bar:40}] {pos:>5}/{len} m  {msg}  ({elapsed}, {eta} left)",
        )
        .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar())
        .progress_chars("=> ");
        bar.set_style(style);
        bar.set_prefix(name.to_string());
        let bar = match multi {
            Some(m) => m.add(bar),
            None => bar,
        };
        let now = Instant::now();
        Self {
            bar,
            name: name.to_string(),
            plain: (!std::io::stderr().is_terminal()).then(|| Mutex::new(now)),
            every: interval(),
            start: now,
        }
    }

    /// Reports `p`.
    pub fn update(&self, p: &Progress) {
        self.bar.set_position(p.distance_m.max(0.0) as u64);
        self.bar
            .set_message(format!("{:.1}× faster than real time", p.realtime_factor));
        let Some(last) = &self.plain else { return };
        let Ok(mut last) = last.lock() else { return };
        if last.elapsed() < self.every {
            return;
        }
        *last = Instant::now();
        let elapsed = self.start.elapsed().as_secs_f64();
        let done = p.distance_m.max(0.0);
        let left = if done > 0.0 {
            format!(
                ", about {:.0} s left",
                elapsed * (p.total_m - done).max(0.0) / done
            )
        } else {
            String::new()
        };
        eprintln!(
            "rapier-rail: {}: {:.0} of {:.0} m, {:.1}× faster than real time{left}",
            self.name, done, p.total_m, p.realtime_factor
        );
    }

    /// Removes the bar.
    pub fn finish(&self) {
        self.bar.finish_and_clear();
    }
}
