//! Running a scenario: the world built from the spec, every wheel recorded every step (the
//! statistics) and every sample (`wheels.csv` rows, plot points), then `summary.json` and the
//! plots written.

use std::path::Path;
use std::time::Instant;

use super::results::{remove_earlier_results, written_files, OUTPUT_FILES};
use super::{Progress, RailsChoice, Scenario, ScenarioError, Tangential};
use crate::app::output::{
    write_atomic, CsvWriter, ElementRecorder, OutputError, Summary, WearModel, WheelSample,
    WheelStats, WheelSummary, WheelTable,
};
use crate::contact::geometry::Side;
use crate::contact::{ConformalContact, ContactModel, PatchModel, TangentialModel};
use crate::sim::{BodyLoad, RailSystem, RailWorld, SimError, VehicleHandle, VehiclePlacement};
use crate::track::flexible::FlexibleTrackConfig;
use crate::track::irregularity::{Irregularity, IrregularityError};
use crate::track::{Level, Track, TrackFile};
use rapier3d_f64::math::Vector;

use crate::contact::subsurface::Steel;

/// Why a run ended before its end.
enum Stop {
    /// Derailed or unstable.
    Sim(SimError),
    /// A signal asked the process to stop (see [`crate::app::interrupt`]).
    Interrupted,
}

/// What a run wrote, kept in memory (see [`Scenario::run_keeping`]).
#[derive(Clone, Debug, Default)]
pub struct RunRecord {
    /// `wheels.csv`'s rows.
    pub table: WheelTable,
    /// `summary.json` (None when the run failed before it was written).
    pub summary: Option<Summary>,
}

/// A scenario's world at its start (see [`Scenario::start`]).
pub struct Started {
    /// The world, the vehicle inserted.
    pub world: RailWorld,
    /// The vehicle.
    pub vehicle: VehicleHandle,
    /// `rigid` or `flexible`.
    pub rails: &'static str,
}

/// Plot points of one wheel: distance \[m\], normal force \[N\], a, b \[m\], p₀ \[Pa\].
pub(super) type PlotRow = [f64; 5];

/// What a run records as it goes.
struct Recorder {
    /// Index of each contact wheelset, front first.
    order: Vec<usize>,
    /// Their names.
    names: Vec<String>,
    stats: Vec<[WheelStats; 2]>,
    csv: CsvWriter,
    /// The force elements' maxima and `elements.csv`.
    elements: ElementRecorder,
    /// Steps between two samples.
    every: u64,
    plot_wheelset: usize,
    plot: [Vec<PlotRow>; 2],
    /// Track shift force ΣY of each wheelset at the samples: (distance \[m\], ΣY \[N\]).
    shift: Vec<Vec<(f64, f64)>>,
    /// Every wheel's patches on the shakedown map at the samples: (μ_t, p₀/k).
    rcf_points: Vec<(f64, f64)>,
    /// Prud'homme's limit of the front wheelset \[N\].
    prud_homme_n: f64,
    step: u64,
    /// The first error writing the CSV.
    result: Result<(), ScenarioError>,
    start_m: f64,
    total_m: f64,
    friction: f64,
    wear: WearModel,
    record_from_m: f64,
    /// The fingerprint of the inputs, taken before the run.
    input_hash: String,
    /// Distance run at the start of the step under way, where its forces were evaluated \[m\].
    eval_distance_m: f64,
}

impl Recorder {
    /// Records the state after one step (statistics every step, CSV rows and plot points every
    /// sample), reporting progress every 400 steps.
    fn observe(
        &mut self,
        w: &RailWorld,
        h: VehicleHandle,
        wall: &Instant,
        progress: &mut impl FnMut(Progress),
    ) {
        self.step += 1;
        if self.result.is_err() {
            return;
        }
        let Some(v) = w.rail.vehicle(h) else { return };
        // the forces of this step were evaluated at its start: its time and place label the
        // samples (the vehicle's station after the step is the next one's)
        let dist = std::mem::replace(&mut self.eval_distance_m, v.station_m() - self.start_m);
        let t_eval = w.time_s() - w.dt_s();
        if self.step % 400 == 0 {
            let el = wall.elapsed().as_secs_f64().max(1e-9);
            progress(Progress {
                distance_m: dist,
                total_m: self.total_m,
                realtime_factor: w.time_s() / el,
            });
        }
        if dist < self.record_from_m {
            return;
        }
        let sample = self.step % self.every == 0;
        if let Err(e) = self.elements.observe(
            v.readings(),
            v.anti_roll_readings(),
            sample.then_some((t_eval, dist)),
        ) {
            self.result = Err(e.into());
        }
        for (j, &i) in self.order.iter().enumerate() {
            let ws = &v.contact_wheelsets()[i];
            for (k, side) in Side::BOTH.into_iter().enumerate() {
                let ws_sample = WheelSample::of(ws, k, self.friction, &self.wear);
                self.stats[j][k].push(&ws_sample);
                if !sample {
                    continue;
                }
                if k == 0 {
                    self.shift[j].push((dist, ws_sample.track_shift_force_n));
                    self.prud_homme_n = ws_sample.prud_homme_limit_n;
                }
                let on_map = self.stats[j][k].push_rcf(&ws_sample);
                let k_pa = self.stats[j][k].rcf.shear_yield_pa;
                self.rcf_points.extend(
                    on_map
                        .iter()
                        .map(|m| (m.traction_coefficient, m.p0_pa / k_pa)),
                );
                if j == self.plot_wheelset {
                    let (a, b, p0) = ws_sample.main_patch();
                    self.plot[k].push([dist, ws_sample.normal_force_n, a, b, p0]);
                }
                let names = &self.names;
                let id = format!("{}_{}", names[j], crate::app::output::side_name(side));
                if let Err(e) = self.csv.row(t_eval, dist, &id, &names[j], side, &ws_sample) {
                    self.result = Err(e.into());
                }
            }
        }
    }

    /// Per-wheel statistics, front wheelset first, left wheel first.
    fn wheel_summaries(&self) -> Vec<WheelSummary> {
        (0..self.order.len())
            .flat_map(|j| {
                Side::BOTH.into_iter().enumerate().map(move |(k, side)| {
                    WheelSummary::new(&self.names[j], side, &self.stats[j][k])
                })
            })
            .collect()
    }
}

impl Scenario {
    /// Builds the track: the track file (route and rails as the scenario says) with the
    /// irregularities over the stations the vehicle covers.
    pub fn build_track(&self) -> Result<Track, ScenarioError> {
        let s = &self.spec;
        let scen = self.file.display().to_string();
        let mut track = match &s.track {
            Some(t) => TrackFile::read_route(self.base_dir().join(t), s.route).map_err(|e| {
                ScenarioError::Track {
                    scenario: scen.clone(),
                    source: Box::new(e),
                }
            })?,
            None => Track::straight(Level),
        };
        match s.rails {
            RailsChoice::TrackFile => {}
            RailsChoice::Rigid => track.flexible = None,
            RailsChoice::Flexible => {
                if track.flexible.is_none() {
                    track.flexible = Some(FlexibleTrackConfig::default());
                }
            }
        }
        let end = s.start_m + self.distance_m();
        if end > track.alignment.length_m() - 40.0 {
            let (file, line) = self.key_lines.blame(
                &self.file,
                &["distance_m", "duration_s", "start_m", "track"],
            );
            return Err(ScenarioError::Invalid {
                file,
                line,
                problem: format!(
                    "the run ends at {end:.1} m, beyond the track (length {:.1} m, less 40 m for the vehicle and the rail window)",
                    track.alignment.length_m()
                ),
                value: format!("start_m + distance = {end}"),
            });
        }
        if let Some(irr) = &s.irregularities {
            // from the front axle's start: every wheel starts on the design geometry
            let front = self
                .vehicle
                .wheelsets
                .iter()
                .map(|w| self.vehicle.bodies[w.body].pose.translation.x)
                .fold(0.0f64, f64::max);
            let from = s.start_m + front;
            let to = end + front + 20.0;
            let built = Irregularity::build(irr, from, to, self.base_dir())
                .map_err(|source| self.irregularity_error(source))?;
            track = track.with_irregularity(built);
        }
        Ok(track)
    }

    /// An irregularity error: a parameter's at the line of its key.
    fn irregularity_error(&self, source: IrregularityError) -> ScenarioError {
        let scenario = self.file.display().to_string();
        let (key, value) = match &source {
            IrregularityError::Invalid { what, value } => {
                (what.split_whitespace().next(), format!("{value:?}"))
            }
            IrregularityError::Budget(_) => (Some("wavelength_min_m"), "see above".into()),
            _ => (None, String::new()),
        };
        match key {
            Some(k) => ScenarioError::Invalid {
                file: scenario,
                line: self.key_lines.line(&[k, "[irregularities]"]),
                problem: source.to_string(),
                value,
            },
            None => ScenarioError::Irregularity { scenario, source },
        }
    }

    /// Runs the scenario and writes its results into `out_dir` (created if needed):
    /// `wheels.csv`, `summary.json` and, unless switched off, the plots `normal_force.png`,
    /// `contact_ellipse.png` and `peak_pressure.png`. `progress` is called every 400 steps.
    pub fn run(
        &self,
        out_dir: &Path,
        progress: impl FnMut(Progress),
    ) -> Result<Summary, ScenarioError> {
        self.run_recorded(out_dir, progress, None)
    }

    /// [`Scenario::run`], keeping what it writes in memory too: `record` is filled with
    /// `wheels.csv`'s rows and the summary whatever the run's end — up to a derailment, an
    /// instability or an interrupt, when the run returns its error; left empty when it failed
    /// before its first step.
    pub fn run_keeping(
        &self,
        out_dir: &Path,
        progress: impl FnMut(Progress),
        record: &mut RunRecord,
    ) -> Result<Summary, ScenarioError> {
        *record = RunRecord::default();
        self.run_recorded(out_dir, progress, Some(record))
    }

    fn run_recorded(
        &self,
        out_dir: &Path,
        mut progress: impl FnMut(Progress),
        keep: Option<&mut RunRecord>,
    ) -> Result<Summary, ScenarioError> {
        // (a study's case not begun when a signal came is left as it is: no results lost)
        if crate::app::interrupt::requested() {
            return Err(ScenarioError::Interrupted {
                scenario: self.name.clone(),
                time_s: 0.0,
                distance_m: 0.0,
            });
        }
        self.check_outputs_spare_inputs(out_dir, &OUTPUT_FILES)?;
        // the input files' fingerprint before they are read and after (the recorder's): equal,
        // the run's results are of the bytes it stores (a file changed while the track and
        // irregularities were read would pass for the one parsed)
        let before = self.input_hash()?;
        crate::app::output::create_dir(out_dir)?;
        // the shakedown map's table (tens of milliseconds, once a process) while the world is
        // built: the recorder waits for it
        std::thread::spawn(crate::contact::subsurface::fatigue::prepare_map);
        let Started {
            mut world,
            vehicle: h,
            rails,
        } = self.start()?;
        let after = self.inputs_unchanged_since(&before)?;
        // the summary marks a complete result set: an earlier run's goes first, then its other
        // files, so this run's never sit beside another's (one killed half-way leaves no
        // summary)
        remove_earlier_results(out_dir)?;
        let mut rec = self.recorder(&world, h, out_dir, after)?;
        if keep.is_some() {
            rec.csv.keep_table();
        }
        let wall = Instant::now();
        let (end, dt) = (self.duration_s(), world.dt_s());
        let mut interrupted = false;
        let ran = loop {
            if world.time_s() + 0.5 * dt >= end {
                break Ok(());
            }
            if crate::app::interrupt::requested() {
                interrupted = true;
                break Ok(());
            }
            if let Err(e) = world.step() {
                break Err(e);
            }
            rec.observe(&world, h, &wall, &mut progress);
        };
        // a derailment, an instability or an interrupt ends the run: what was recorded up to
        // it (every step before the one that failed) is written, flagged
        let stop = match ran {
            Ok(()) if interrupted => Some(Stop::Interrupted),
            Ok(()) => None,
            Err(e @ (SimError::Derailed(_) | SimError::Unstable { .. })) => Some(Stop::Sim(e)),
            Err(e) => return Err(self.sim_error(e)),
        };
        std::mem::replace(&mut rec.result, Ok(()))?;
        let wall_s = wall.elapsed().as_secs_f64();
        let (t, x) = (world.time_s(), rec.eval_distance_m);
        let summary = self.write_results(out_dir, rec, (t, wall_s), rails, &stop, keep)?;
        match stop {
            Some(Stop::Sim(e)) => Err(self.sim_error(e)),
            Some(Stop::Interrupted) => Err(ScenarioError::Interrupted {
                scenario: self.name.clone(),
                time_s: t,
                distance_m: x,
            }),
            None => Ok(summary),
        }
    }

    /// Writes `wheels.csv` (closing it), `summary.json` and the plots of a run that ended at
    /// `simulated_s` (derailed or not).
    fn write_results(
        &self,
        out_dir: &Path,
        rec: Recorder,
        (simulated_s, wall_s): (f64, f64),
        rails: &str,
        stop: &Option<Stop>,
        mut keep: Option<&mut RunRecord>,
    ) -> Result<Summary, ScenarioError> {
        let s = &self.spec;
        let wheels = rec.wheel_summaries();
        let Recorder {
            mut csv,
            elements,
            plot,
            step,
            names,
            plot_wheelset,
            shift,
            prud_homme_n,
            rcf_points,
            input_hash,
            ..
        } = rec;
        // the CSV's writer thread finishes the file (its sync to disk) while the plots are drawn
        csv.close()?;
        if let (Some(k), Some(table)) = (keep.as_deref_mut(), csv.take_table()) {
            k.table = table;
        }
        let (element_maxima, bar_maxima) = elements.finish()?;
        let mut summary = Summary {
            scenario: self.name.clone(),
            realtime_factor: simulated_s / wall_s.max(1e-9),
            simulated_s,
            wall_s,
            speed_kmh: s.speed_kmh,
            distance_m: self.distance_m(),
            dt_s: s.dt_s,
            steps: step,
            rails: rails.into(),
            wheels,
            derailed: match stop {
                Some(Stop::Sim(SimError::Derailed(d))) => Some((**d).clone()),
                _ => None,
            },
            stopped: stop.as_ref().map(|e| match e {
                Stop::Sim(e) => e.to_string(),
                Stop::Interrupted => {
                    format!("interrupted by a signal at t = {simulated_s:.4} s")
                }
            }),
            plot_error: None,
            input_hash: Some(input_hash),
            elements: element_maxima,
            anti_roll_bars: bar_maxima,
            files: Vec::new(),
        };
        let plotted = if s.output.plots {
            let wheelset = &names[plot_wheelset];
            self.draw_plots(
                out_dir,
                (wheelset, &plot),
                (&names, &shift, prud_homme_n),
                &rcf_points,
            )
        } else {
            Ok(())
        };
        // the CSV in place whatever became of the plots, and the summary too: a plot that
        // could not be written (a full disk) does not lose the run's numbers
        csv.finish()?;
        if let Err(e) = &plotted {
            summary.plot_error = Some(e.to_string());
        }
        summary.files = written_files(out_dir);
        let json = serde_json::to_string_pretty(&summary).map_err(|e| OutputError::Io {
            file: out_dir.join("summary.json").display().to_string(),
            source: std::io::Error::other(e),
        })?;
        write_atomic(&out_dir.join("summary.json"), json.as_bytes())?;
        if let Some(k) = keep {
            k.summary = Some(summary.clone());
        }
        plotted?;
        Ok(summary)
    }

    /// The scenario's world with its vehicle placed at the start and its loads attached: what a
    /// run steps.
    pub fn start(&self) -> Result<Started, ScenarioError> {
        let s = &self.spec;
        let track = self.build_track()?;
        let rails = if track.flexible.is_some() {
            "flexible"
        } else {
            "rigid"
        };
        let mut world = self.world(track)?;
        let h = world
            .add_vehicle(
                &self.vehicle,
                VehiclePlacement::at_m(s.start_m)
                    .speed_m_s(s.speed_kmh / 3.6)
                    .without_colliders(),
            )
            .map_err(|e| self.sim_error(e))?;
        self.check_on_track(&world, h)?;
        for l in &s.loads {
            let load = BodyLoad {
                force_n: Vector::new(l.force_n[0], l.force_n[1], l.force_n[2]),
                from_s: l.from_s,
                ramp_s: l.ramp_s,
                until_s: l.until_s.unwrap_or(f64::INFINITY),
            };
            world
                .rail
                .add_load(h, &l.body, load)
                .map_err(|e| self.sim_error(e))?;
        }
        Ok(Started {
            world,
            vehicle: h,
            rails,
        })
    }

    /// Every wheelset on the track at the start: `start_m` leaves the whole vehicle within
    /// the track (behind its beginning the alignment is extrapolated: `start_m = -1e6` ran to
    /// exit 0 on no track at all; the run's end is checked with the track's length).
    fn check_on_track(&self, world: &RailWorld, h: VehicleHandle) -> Result<(), ScenarioError> {
        let Some(v) = world.rail.vehicle(h) else {
            return Ok(());
        };
        let rear = v
            .contact_wheelsets()
            .iter()
            .map(|w| w.station_m())
            .fold(f64::INFINITY, f64::min);
        if rear >= 0.0 {
            return Ok(());
        }
        Err(ScenarioError::Invalid {
            file: self.file.display().to_string(),
            line: self.key_lines.line(&["start_m"]),
            problem: format!(
                "the rear wheelset would start {} m before the track's beginning: start_m must \
                 leave the whole vehicle on the track (0 … {} m)",
                crate::limits::show(-rear),
                crate::limits::show(world.rail.track().alignment.length_m())
            ),
            value: crate::limits::show(self.spec.start_m),
        })
    }

    pub(crate) fn sim_error(&self, e: SimError) -> ScenarioError {
        ScenarioError::Sim {
            scenario: self.name.clone(),
            source: Box::new(e),
        }
    }

    /// The world on `track` with the scenario's contact model and time step.
    fn world(&self, track: Track) -> Result<RailWorld, ScenarioError> {
        let s = &self.spec;
        let tangential = match s.tangential {
            Tangential::KalkerShe => TangentialModel::ShenHedrickElkins,
            Tangential::Fastsim => TangentialModel::Fastsim {
                strips: s.fastsim_points,
                points: s.fastsim_points,
            },
        };
        let patches = if s.zone_patches {
            PatchModel::Zones
        } else {
            PatchModel::Points
        };
        let contact = ContactModel::default()
            .with_friction(s.friction)
            .with_conformal(s.conformal_contact.then(ConformalContact::default))
            .with_patches(patches)
            .with_tangential(tangential);
        // the second core pays on rigid rails, called from a thread of rayon's pool (the
        // command line's); see RailSystemBuilder::parallel_contact
        let parallel = track.flexible.is_none() && rayon::current_thread_index().is_some();
        let system = RailSystem::builder(track)
            .contact(contact)
            .parallel_contact(parallel)
            .build();
        RailWorld::from_system(system, s.dt_s).map_err(|e| self.sim_error(e))
    }

    /// The vehicle's contact wheelsets front first: (index among them, model body).
    fn front_first(
        &self,
        world: &RailWorld,
        h: VehicleHandle,
    ) -> Result<Vec<(usize, usize)>, ScenarioError> {
        let veh = world
            .rail
            .vehicle(h)
            .ok_or_else(|| self.sim_error(SimError::NoSuchVehicle(h)))?;
        let ws = veh.contact_wheelsets();
        let mut order: Vec<usize> = (0..ws.len()).collect();
        order.sort_by(|&a, &b| ws[b].station_m().total_cmp(&ws[a].station_m()));
        Ok(order.into_iter().map(|i| (i, ws[i].model_body())).collect())
    }

    /// The recorder of a run: wheel ids front wheelset first, the CSV opened.
    fn recorder(
        &self,
        world: &RailWorld,
        h: VehicleHandle,
        out_dir: &Path,
        input_hash: String,
    ) -> Result<Recorder, ScenarioError> {
        let s = &self.spec;
        let front_first = self.front_first(world, h)?;
        let names: Vec<String> = front_first
            .iter()
            .map(|&(_, b)| self.vehicle.bodies[b].name.clone())
            .collect();
        // (checked with the scenario: a position in range, a link of the vehicle)
        let plot_wheelset = match &s.output.plot_wheelset {
            super::WheelsetChoice::Position(i) => i.saturating_sub(1),
            super::WheelsetChoice::Link(n) => names.iter().position(|x| x == n).unwrap_or(0),
        };
        Ok(Recorder {
            order: front_first.iter().map(|&(i, _)| i).collect(),
            stats: {
                // the shakedown map's table, before the loop's clock starts
                crate::contact::subsurface::fatigue::prepare_map();
                let mut w = WheelStats::default();
                // validated with the scenario
                let k = |spec: &crate::app::output::rcf::SteelSpec, d| {
                    spec.steel_or(d).map_or(0.0, |t| t.shear_yield_pa)
                };
                w.rcf.shear_yield_pa = k(&s.rail_steel, Steel::r260());
                w.wheel_rcf.shear_yield_pa = k(&s.wheel_steel, Steel::er7());
                vec![[w.clone(), w]; names.len()]
            },
            names,
            csv: CsvWriter::create(&out_dir.join("wheels.csv"))?,
            elements: ElementRecorder::new(
                &self.vehicle,
                s.output
                    .elements
                    .then(|| out_dir.join("elements.csv"))
                    .as_deref(),
            )?,
            every: ((s.output.sample_interval_s / s.dt_s).round() as u64).max(1),
            plot_wheelset,
            plot: [Vec::new(), Vec::new()],
            shift: vec![Vec::new(); front_first.len()],
            rcf_points: Vec::new(),
            prud_homme_n: 0.0,
            step: 0,
            result: Ok(()),
            start_m: s.start_m,
            total_m: self.distance_m(),
            friction: s.friction,
            wear: s.wear,
            record_from_m: s.output.record_from_m,
            input_hash,
            eval_distance_m: world
                .rail
                .vehicle(h)
                .map_or(0.0, |v| v.station_m() - s.start_m),
        })
    }
}
