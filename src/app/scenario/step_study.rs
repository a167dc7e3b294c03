//! The time-step convergence study of a scenario (`rapier-rail step-study`): the same run at
//! several time steps against one at a much finer step, measured in what an engineer reads.
//!
//! Every wheel's vertical force Q and lateral force Y (towards the track centre) are sampled
//! every millisecond at the instants the contact was evaluated (linear interpolation between
//! steps, exact where the step divides the millisecond), from the distance `record_from_m` of
//! the scenario's output on. Against the reference run, per wheel:
//!
//! * `q_20hz`, `y_20hz`: Q and Y low-passed at 20 Hz (4th-order Butterworth forward and
//!   backward, EN 14363's force evaluation), the RMS of the difference over the standard
//!   deviation of the filtered reference (the first and last 63 ms, where the filter settles
//!   from the ends, left out);
//! * `q_peaks5`: the seed's statistic, the mean of the five largest peaks of Q (as in
//!   `summary.json`, over the millisecond samples), relative error;
//! * `q_max`: the largest 20 Hz Q, relative error;
//! * `y_q_max`: the largest Y/Q of the 20 Hz forces, absolute error.
//!
//! Each error is the worst wheel's (largest magnitude; relative errors are fractions, 0.003 =
//! 0.3 %). The observed order between two steps is ln(e₁/e₂)/ln(dt₁/dt₂).

use std::time::Instant;

use super::{Scenario, ScenarioError, Started};
use crate::app::output::SignalStats;
use crate::app::signal::{low_pass_settling_samples, low_pass_zero_phase};
use crate::contact::geometry::Side;
use crate::sim::{RailWorld, SimError, VehicleHandle};

/// Interval of the force samples the errors are measured on \[s\].
pub const SAMPLE_INTERVAL_S: f64 = 1e-3;

/// Cut-off of the force low pass \[Hz\].
pub const LOW_PASS_HZ: f64 = 20.0;

/// The default reference step \[s\].
pub const REFERENCE_DT_S: f64 = 1.25e-5;

/// Every wheel's Q and Y at the millisecond samples of one run.
#[derive(Clone, Debug, Default)]
pub struct WheelSeries {
    /// Wheel ids (`<wheelset>_<side>`), in the vehicle's order.
    pub wheels: Vec<String>,
    /// Q of each wheel at each sample \[N\].
    pub q_n: Vec<Vec<f64>>,
    /// Y of each wheel at each sample, towards the track centre \[N\].
    pub y_n: Vec<Vec<f64>>,
    /// Simulated seconds per wall second of the stepping loop.
    pub real_time_factor: f64,
    /// Steps taken.
    pub steps: u64,
}

/// The errors of one run against the reference (see the module doc).
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct StepErrors {
    /// 20 Hz Q: RMS difference over the reference's standard deviation.
    pub q_20hz: f64,
    /// 20 Hz Y: the same.
    pub y_20hz: f64,
    /// Mean of the five largest peaks of Q, relative error.
    pub q_peaks5: f64,
    /// Largest 20 Hz Q, relative error.
    pub q_max: f64,
    /// Largest Y/Q of the 20 Hz forces, absolute error.
    pub y_q_max: f64,
}

/// One run of the study.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct StepRun {
    /// Time step \[s\].
    pub dt_s: f64,
    /// Simulated seconds per wall second of its stepping loop.
    pub real_time_factor: f64,
    /// Steps taken.
    pub steps: u64,
    /// Its errors against the reference.
    pub errors: StepErrors,
    /// The wheel each error is worst on (`q_20hz`, `y_20hz`, `q_peaks5`, `q_max`, `y_q_max`).
    pub worst_wheels: [String; 5],
}

/// Observed orders of the errors between successive steps (runs by growing step).
#[derive(Clone, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct ObservedOrder {
    /// Of `q_20hz`.
    pub q_20hz: Vec<f64>,
    /// Of `y_20hz`.
    pub y_20hz: Vec<f64>,
    /// Of `q_peaks5`.
    pub q_peaks5: Vec<f64>,
}

/// The study (`step-study --json`, a contract: fields may be added, never renamed).
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct StepStudy {
    /// Scenario name.
    pub scenario: String,
    /// Forward speed [km/h].
    pub speed_kmh: f64,
    /// The reference step \[s\].
    pub reference_dt_s: f64,
    /// The reference run's real-time factor.
    pub reference_real_time_factor: f64,
    /// The runs, by growing step.
    pub runs: Vec<StepRun>,
    /// Orders between successive runs (`runs[i]` and `runs[i + 1]`).
    pub observed_order: ObservedOrder,
}

impl Scenario {
    /// The scenario at time step `dt_s` \[s\] (validated as the file's `dt_s`).
    pub fn with_dt_s(mut self, dt_s: f64) -> Result<Self, ScenarioError> {
        if let Err(problem) = super::parse::check_dt(dt_s) {
            return Err(ScenarioError::Invalid {
                file: format!("{} (--dt)", self.file.display()),
                line: 0,
                problem,
                value: dt_s.to_string(),
            });
        }
        self.spec.dt_s = dt_s;
        self.check_override("--dt")?;
        Ok(self)
    }

    /// Runs the scenario without writing anything and returns every wheel's Q and Y at the
    /// millisecond samples (see the module doc).
    pub fn wheel_series(&self) -> Result<WheelSeries, ScenarioError> {
        let Started {
            mut world,
            vehicle: h,
            ..
        } = self.start()?;
        let from = self.spec.start_m + self.spec.output.record_from_m;
        record_wheel_series(&mut world, h, self.duration_s(), from).map_err(|e| self.sim_error(e))
    }

    /// The step study at steps `dts_s` against `reference_dt_s` \[s\]; `progress(dt)` is called
    /// before each run.
    pub fn step_study(
        &self,
        dts_s: &[f64],
        reference_dt_s: f64,
        mut progress: impl FnMut(f64),
    ) -> Result<StepStudy, ScenarioError> {
        let mut dts: Vec<f64> = dts_s.to_vec();
        dts.sort_by(f64::total_cmp);
        dts.dedup();
        progress(reference_dt_s);
        let reference = self.clone().with_dt_s(reference_dt_s)?.wheel_series()?;
        let mut runs = Vec::with_capacity(dts.len());
        for &dt in &dts {
            progress(dt);
            let series = self.clone().with_dt_s(dt)?.wheel_series()?;
            let (errors, worst_wheels) = errors_against(&series, &reference);
            runs.push(StepRun {
                dt_s: dt,
                real_time_factor: series.real_time_factor,
                steps: series.steps,
                errors,
                worst_wheels,
            });
        }
        let order = |f: fn(&StepErrors) -> f64| -> Vec<f64> {
            runs.windows(2)
                .map(|r| {
                    let (e0, e1) = (f(&r[0].errors).abs(), f(&r[1].errors).abs());
                    (e1 / e0).ln() / (r[1].dt_s / r[0].dt_s).ln()
                })
                .collect()
        };
        let observed_order = ObservedOrder {
            q_20hz: order(|e| e.q_20hz),
            y_20hz: order(|e| e.y_20hz),
            q_peaks5: order(|e| e.q_peaks5),
        };
        Ok(StepStudy {
            scenario: self.name.clone(),
            speed_kmh: self.spec.speed_kmh,
            reference_dt_s,
            reference_real_time_factor: reference.real_time_factor,
            runs,
            observed_order,
        })
    }
}

/// Steps `world` until `t_end_s` \[s\] and returns every wheel of vehicle `h` (names from its
/// model) at the millisecond samples once the vehicle's station has reached `from_m` \[m\].
pub fn record_wheel_series(
    world: &mut RailWorld,
    h: VehicleHandle,
    t_end_s: f64,
    from_m: f64,
) -> Result<WheelSeries, SimError> {
    let dt = world.dt_s();
    let veh = world.rail.vehicle(h).ok_or(SimError::NoSuchVehicle(h))?;
    let wheels: Vec<String> = veh
        .contact_wheelsets()
        .iter()
        .flat_map(|w| {
            let name = veh.model().bodies[w.model_body()].name.clone();
            Side::BOTH.map(|s| format!("{name}_{}", crate::app::output::side_name(s)))
        })
        .collect();
    let mut grid = Resampler::new(SAMPLE_INTERVAL_S, 2 * wheels.len());
    let mut values = vec![0.0; 2 * wheels.len()];
    let wall = Instant::now();
    world.run_until(t_end_s, |w| {
        let Some(v) = w.rail.vehicle(h) else { return };
        if v.station_m() < from_m {
            return;
        }
        forces_now(v.contact_wheelsets(), &mut values);
        // the patches of this step were evaluated at its start
        grid.push(w.time_s() - dt, &values);
    })?;
    let wall_s = wall.elapsed().as_secs_f64().max(1e-9);
    let n = wheels.len();
    let mut cols = grid.finish();
    let y_n = cols.split_off(n);
    Ok(WheelSeries {
        wheels,
        q_n: cols,
        y_n,
        real_time_factor: world.time_s() / wall_s,
        steps: (world.time_s() / dt).round() as u64,
    })
}

/// Every wheel's Q (first half of `out`) and Y towards the track centre (second half) now.
fn forces_now(ws: &[crate::sim::ContactWheelset], out: &mut [f64]) {
    let n = 2 * ws.len();
    for (i, wheelset) in ws.iter().enumerate() {
        for (k, side) in Side::BOTH.into_iter().enumerate() {
            let (mut q, mut y) = (0.0, 0.0);
            for p in wheelset.all_patches(k) {
                q += p.force_n.z;
                y -= side.sign() * p.force_n.y;
            }
            out[2 * i + k] = q;
            out[n + 2 * i + k] = y;
        }
    }
}

/// Samples signals given at irregular instants on a regular grid by linear interpolation.
struct Resampler {
    interval_s: f64,
    next: u64,
    last: Option<(f64, Vec<f64>)>,
    out: Vec<Vec<f64>>,
}

impl Resampler {
    fn new(interval_s: f64, signals: usize) -> Self {
        Self {
            interval_s,
            next: 0,
            last: None,
            out: vec![Vec::new(); signals],
        }
    }

    /// The signals' values at time `t_s` (increasing from call to call).
    fn push(&mut self, t_s: f64, values: &[f64]) {
        // a grid instant within a rounding error of t counts as reached
        let eps = 1e-9 * self.interval_s;
        if self.last.is_none() {
            self.next = ((t_s - eps) / self.interval_s).ceil().max(0.0) as u64;
        }
        loop {
            let tg = self.next as f64 * self.interval_s;
            if tg > t_s + eps {
                break;
            }
            let w = match &self.last {
                Some((t0, _)) if t_s > *t0 => ((tg - t0) / (t_s - t0)).clamp(0.0, 1.0),
                _ => 1.0,
            };
            for (j, col) in self.out.iter_mut().enumerate() {
                let v0 = self.last.as_ref().map_or(values[j], |l| l.1[j]);
                col.push(v0 + w * (values[j] - v0));
            }
            self.next += 1;
        }
        match &mut self.last {
            Some((t, v)) => {
                *t = t_s;
                v.copy_from_slice(values);
            }
            None => self.last = Some((t_s, values.to_vec())),
        }
    }

    fn finish(self) -> Vec<Vec<f64>> {
        self.out
    }
}

/// The errors of `run` against `reference` and the wheel each is worst on.
pub fn errors_against(run: &WheelSeries, reference: &WheelSeries) -> (StepErrors, [String; 5]) {
    let fs = 1.0 / SAMPLE_INTERVAL_S;
    let mut worst = [(0.0f64, 0usize); 5];
    for w in 0..run.wheels.len().min(reference.wheels.len()) {
        let n = run.q_n[w].len().min(reference.q_n[w].len());
        if n < 8 {
            continue;
        }
        // the filtered forces without the ends' settling
        let m = low_pass_settling_samples(LOW_PASS_HZ, fs).min(n / 4);
        let lp = |x: &[f64]| low_pass_zero_phase(&x[..n], LOW_PASS_HZ, fs)[m..n - m].to_vec();
        let (q, qr) = (lp(&run.q_n[w]), lp(&reference.q_n[w]));
        let (y, yr) = (lp(&run.y_n[w]), lp(&reference.y_n[w]));
        let peaks = |x: &[f64]| {
            let mut s = SignalStats::default();
            x[..n].iter().for_each(|&v| s.push(v));
            s.stats().mean_of_5_largest
        };
        let (p, pr) = (peaks(&run.q_n[w]), peaks(&reference.q_n[w]));
        let max = |x: &[f64]| x.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        let y_q = |y: &[f64], q: &[f64]| {
            y.iter()
                .zip(q)
                .filter(|(_, &q)| q > 0.0)
                .map(|(y, q)| y / q)
                .fold(f64::NEG_INFINITY, f64::max)
        };
        let yq_err = y_q(&y, &q) - y_q(&yr, &qr);
        let e = [
            rms_ratio(&q, &qr),
            rms_ratio(&y, &yr),
            p / pr - 1.0,
            max(&q) / max(&qr) - 1.0,
            if yq_err.is_finite() { yq_err } else { 0.0 },
        ];
        for (slot, v) in worst.iter_mut().zip(e) {
            if v.abs() > slot.0.abs() || slot.1 == 0 && w == 0 {
                *slot = (v, w);
            }
        }
    }
    let errors = StepErrors {
        q_20hz: worst[0].0,
        y_20hz: worst[1].0,
        q_peaks5: worst[2].0,
        q_max: worst[3].0,
        y_q_max: worst[4].0,
    };
    let name = |i: usize| run.wheels.get(worst[i].1).cloned().unwrap_or_default();
    (errors, [name(0), name(1), name(2), name(3), name(4)])
}

/// RMS of `x − r` over the standard deviation of `r` (floored at 1e-9 of its mean magnitude,
/// so that a signal without dynamics gives a finite ratio).
fn rms_ratio(x: &[f64], r: &[f64]) -> f64 {
    let n = x.len().min(r.len()).max(1) as f64;
    let mean = r.iter().sum::<f64>() / n;
    let var = r.iter().map(|v| (v - mean) * (v - mean)).sum::<f64>() / n;
    let diff = x.iter().zip(r).map(|(a, b)| (a - b) * (a - b)).sum::<f64>() / n;
    diff.sqrt() / var.sqrt().max(1e-9 * mean.abs()).max(f64::MIN_POSITIVE)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_resampler_interpolates_onto_the_grid() {
        let mut r = Resampler::new(1e-3, 1);
        // steps of 0.3 ms of a ramp v = 1000 t
        for i in 0..20 {
            let t = i as f64 * 3e-4;
            r.push(t, &[1000.0 * t]);
        }
        let out = r.finish();
        assert_eq!(out[0].len(), 6); // 0, 1, …, 5 ms (the last push at 5.7 ms)
        for (k, v) in out[0].iter().enumerate() {
            assert!((v - k as f64).abs() < 1e-9, "{k}: {v}");
        }
    }

    #[test]
    fn the_rms_ratio_is_relative_to_the_reference_spread() {
        let r: Vec<f64> = (0..100)
            .map(|i| if i % 2 == 0 { 1.0 } else { -1.0 })
            .collect();
        let x: Vec<f64> = r.iter().map(|v| v + 0.01).collect();
        assert!((rms_ratio(&x, &r) - 0.01).abs() < 1e-12);
    }
}
