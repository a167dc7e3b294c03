//! The `rapier-rail` command line: argument parsing and one function per subcommand (the
//! physics they call is in the library).
//!
//! Subcommands and their JSON output are a contract (scripts rely on them): fields may be
//! added, never renamed.
//!
//! * `rapier-rail modes FILE.urdf [--contact-stiffness K] [--vertical] [--speed-kmh V
//!   [--conicity λ]] [--json]`: the linear model's modes, `{"modes":[{"frequency_hz",
//!   "damping_ratio", "label", …}]}` sorted by frequency (wheelsets on rigid rails unless a
//!   contact stiffness per wheel is given; with a speed, free laterally and in yaw on the
//!   linearised wheel–rail forces, the least damped running-gear mode labelled `hunting: …`).
//! * `rapier-rail critical-speed FILE.urdf [--conicity λ] [--linear-only] [--out DIR]
//!   [--json]`: `{"linear_critical_speed_kmh", "hunting_frequency_hz",
//!   "nonlinear_critical_speed_kmh", "method", …}` and the damping-ratio curve
//!   (`critical_speed.csv`, `critical_speed.png`).
//! * `rapier-rail statics FILE.urdf [--json]`: the static equilibrium a simulation starts from,
//!   `{"wheel_loads_n":[[left, right], …], "elements":[{"name", "deflection_m":[x,y,z],
//!   "force_n":[x,y,z]}], "bodies":[{"name", "position_m":[x,y,z], "rpy_rad":[r,p,y]}], …}`.
//! * `rapier-rail contact --load N [--shift Y] [--yaw PSI] … --json`: one wheelset on two
//!   rails, force-controlled: `{"wheels":[{"side", "patches":[{"y_track_m", "y_rail_m",
//!   "s_wheel_m", "contact_angle_rad", "rolling_radius_m", "normal_force_n", "a_m", "b_m",
//!   "p0_pa", "creepage_x", "creepage_y", "spin_1pm", "creep_force_x_n", "creep_force_y_n",
//!   …}]}]}`.
//! * `rapier-rail pressure --load N [--shift Y] [--yaw PSI] [--grid H] [--out DIR] … --json`:
//!   every patch of `contact` on elastic half-spaces, `{"wheels":[{"side", "patches":[{
//!   "normal_force_n", "area_m2", "p_max_pa", "hertz_p0_pa", "hertz_area_m2",
//!   "centre_y_track_m", "solve_time_s", …}]}]}`, and PNG pressure maps with `--out`; with
//!   `--subsurface [--yield-stress PA] [--shear-yield PA]` each patch adds
//!   `"max_von_mises_pa", "max_von_mises_depth_m", "max_orthogonal_shear_pa",
//!   "max_orthogonal_shear_depth_m", "plastic_area_m2", "first_yield_load_n", "fi_surf",
//!   "shakedown_region"` (and with `--out` a PNG of the von Mises section).
//! * `rapier-rail climb [--wheel F] [--rail F] … --load N --yaw PSI --friction MU [--speed V]
//!   --json`: one wheelset pushed sideways by a slowly growing force until its flange climbs,
//!   `{"climbed", "y_q_at_climb", "nadal_limit", "max_contact_angle_rad",
//!   "lateral_force_at_climb_n", "wheel_lift_m":[left, right], "path":[…], …}`.
//! * `rapier-rail conicity [--wheel F] [--rail F] [--gauge G] --json`: EN 15302 equivalent
//!   conicity, `{"amplitude_m":[…], "conicity":[…]}`.
//! * `rapier-rail step-study SCENARIO [--speed-kmh V] [--dt LIST] [--reference-dt S] [--out DIR]
//!   [--json]`: the time-step convergence study, `{"reference_dt_s", "runs": [{"dt_s",
//!   "real_time_factor", "errors": {"q_20hz", "y_20hz", "q_peaks5", "q_max", "y_q_max"}}],
//!   "observed_order": {"q_20hz", "y_20hz", "q_peaks5"}, …}` (see
//!   [`step_study`](crate::app::scenario::step_study)).
//! * `rapier-rail track --track FILE --load N --speed-kmh V [--foundation continuous] --json`:
//!   a constant load moving along one rail of the flexible track,
//!   `{"deflection_under_load_m", "critical_speed_m_s", "ei_n_m2", "mass_per_m_kg",
//!   "foundation_modulus_n_m2", …}` (see [`MovingLoadResult`](crate::track::moving_load::MovingLoadResult)).

mod args;
mod climb;
mod compare;
mod contact;
mod pressure;
mod progress;
mod stability;
mod statics;
mod step_study;
mod study;
mod subsurface;
mod track;
mod vehicle;

pub use crate::app::output::assessment::TangentialPatchOutput;
pub use args::{ContactArgs, PairArgs, Patches, RailArgs};
pub use climb::{climb_output, ClimbArgs, ClimbOutput};
pub use contact::{contact_output, ContactOutput, PatchOutput, WheelOutput};
pub use pressure::{
    pressure_output, pressure_output_with, PressureGrid, PressureOutput, PressurePatchOutput,
    PressureWheelOutput, WheelGrids, PRESSURE_GRID_M,
};
pub use stability::{
    critical_speed_output, speed_scan, CriticalSpeedOutput, CriticalSpeedRequest, RunningArgs,
};
pub use statics::{parse_load, statics_output, BodyOutput, ElementOutput, StaticsOutput};
pub use step_study::StepStudyRequest;
pub use track::{conicity_output, track_output};
pub use vehicle::{modes_output, Coordinates, ModesOutput, ModesRequest};

use std::path::PathBuf;

use clap::{Parser, Subcommand};

use crate::contact::quasi_static::Roll;

/// What a subcommand returns: the text to print, or the error.
pub type CliResult = Result<String, Box<dyn std::error::Error>>;

/// How a subcommand prints its result.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Format {
    /// A table for people.
    Text,
    /// JSON (the contract fields).
    Json,
}

impl Format {
    /// `--json` given or not.
    fn from_flag(json: bool) -> Self {
        if json {
            Format::Json
        } else {
            Format::Text
        }
    }
}

/// What `study` does.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum StudyAction {
    /// Runs the study (or a shard of it).
    Run,
    /// Only joins the shards' results already in the output directory (`--merge`).
    Merge,
    /// Runs the cases whose results are missing or stale (`--resume`).
    Resume,
}

/// Railway vehicle–track dynamics on rapier.
#[derive(Debug, Parser)]
#[command(name = "rapier-rail", version, about)]
pub struct Cli {
    /// What to do.
    #[command(subcommand)]
    pub command: Option<Command>,
}

impl Cli {
    /// The command line's definition with every option's value allowed to be a negative
    /// number (`--shift -0.003`, `--load -5` reaching our own range check; clap otherwise takes
    /// `-5` for an unknown flag).
    pub fn definition() -> clap::Command {
        accept_negative_numbers(<Self as clap::CommandFactory>::command())
    }

    /// Parses `argv` (`argv[0]` the program name) by [`Cli::definition`].
    pub fn try_parse_args<I, T>(argv: I) -> Result<Self, clap::Error>
    where
        I: IntoIterator<Item = T>,
        T: Into<std::ffi::OsString> + Clone,
    {
        let matches = Self::definition().try_get_matches_from(argv)?;
        <Self as clap::FromArgMatches>::from_arg_matches(&matches)
    }
}

/// `cmd` and its subcommands with every value-taking argument accepting negative numbers.
fn accept_negative_numbers(cmd: clap::Command) -> clap::Command {
    cmd.mut_args(|a| {
        if a.get_action().takes_values() {
            a.allow_negative_numbers(true)
        } else {
            a
        }
    })
    .mut_subcommands(accept_negative_numbers)
}

/// Subcommands.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Natural frequencies, damping ratios and mode labels of a vehicle's linear model.
    Modes {
        /// Vehicle URDF file.
        urdf: PathBuf,
        /// Vertical linear contact stiffness under each wheel [N/m]; without it the wheelsets
        /// run on rigid rails.
        #[arg(long, value_name = "N_PER_M")]
        contact_stiffness: Option<f64>,
        /// Damping of the contact spring [N·s/m].
        #[arg(long, value_name = "N_S_PER_M", default_value_t = 0.0)]
        contact_damping: f64,
        /// Only the vertical bounce–pitch coordinates (the model of eq. (2)–(11); others held).
        #[arg(long)]
        vertical: bool,
        /// Running at this speed [km/h] on straight track: wheelsets free laterally and in yaw
        /// on the wheel–rail forces linearised about centred running.
        #[arg(long, value_name = "KMH")]
        speed_kmh: Option<f64>,
        /// Track and contact of the linearisation (with --speed-kmh).
        #[command(flatten)]
        running: RunningArgs,
        /// Print JSON instead of a table.
        #[arg(long)]
        json: bool,
    },
    /// Hunting: the linear critical speed from the eigenvalues of the running linear model
    /// (speed scanned, bisected), the nonlinear one by simulation on straight track, and the
    /// damping ratio of the least damped modes against speed (CSV and PNG).
    CriticalSpeed {
        /// Vehicle URDF file.
        urdf: PathBuf,
        /// Track and contact of the linearisation.
        #[command(flatten)]
        running: RunningArgs,
        /// First speed of the linear scan [km/h].
        #[arg(long, value_name = "KMH", default_value_t = 10.0)]
        from_kmh: f64,
        /// Last speed of the scans [km/h].
        #[arg(long, value_name = "KMH", default_value_t = 600.0)]
        to_kmh: f64,
        /// Only the linear critical speed (no simulations).
        #[arg(long)]
        linear_only: bool,
        /// Directory of the curve and its plot.
        #[arg(long, value_name = "DIR", default_value = "out/critical_speed")]
        out: PathBuf,
        /// Print JSON instead of text.
        #[arg(long)]
        json: bool,
    },
    /// The static equilibrium a simulation starts from: wheel loads, suspension deflections
    /// and forces, body poses.
    Statics {
        /// Vehicle URDF file.
        urdf: PathBuf,
        /// An extra static force on a body's centre of mass, `BODY:FX,FY,FZ` \[N\] in the
        /// track frame (z up: a payload is negative), repeatable.
        #[arg(long, value_name = "BODY:FX,FY,FZ", allow_hyphen_values = true)]
        load: Vec<String>,
        /// Print JSON instead of a table.
        #[arg(long)]
        json: bool,
    },
    /// One wheelset on two rails under a vertical load per wheel: contact points, ellipses,
    /// pressures, creepages and creep forces of every patch.
    Contact {
        /// Wheelset, rails, load and motion.
        #[command(flatten)]
        args: ContactArgs,
        /// Print JSON (otherwise a table).
        #[arg(long)]
        json: bool,
    },
    /// The pressure distribution and contact area of every patch of `contact` on elastic
    /// half-spaces (boundary elements), against Hertz at the minima of the gap (the classic
    /// point search, whatever `--zones` says).
    Pressure {
        /// Wheelset, rails, load and motion (as `contact`).
        #[command(flatten)]
        args: ContactArgs,
        /// Element size of the potential contact area \[m\].
        #[arg(long, value_name = "H", default_value_t = pressure::PRESSURE_GRID_M)]
        grid: f64,
        /// Write a PNG map of each patch's pressure into this directory (and with
        /// `--subsurface` its von Mises section).
        #[arg(long, value_name = "DIR")]
        out: Option<PathBuf>,
        /// Also the stresses below each patch (von Mises, orthogonal shear), its plastic
        /// area on an elastic–perfectly-plastic surface, its first-yield load, Ekberg's
        /// surface fatigue index and its region of Johnson's shakedown map.
        #[arg(long)]
        subsurface: bool,
        /// Yield stress of the rail steel for `--subsurface` \[Pa\] (default R260: 480e6).
        #[arg(long, value_name = "PA")]
        yield_stress: Option<f64>,
        /// Shear yield stress k for `--subsurface` \[Pa\] (default yield stress / √3).
        #[arg(long, value_name = "PA")]
        shear_yield: Option<f64>,
        /// Also the exact tangential solution of each patch (Kalker's steady rolling with
        /// Coulomb friction on the half-space pressure): creep forces, spin moment, stick and
        /// slip areas, the largest traction; with `--out` a traction / stick–slip map.
        #[arg(long)]
        tangential: bool,
        /// Print JSON (otherwise a table).
        #[arg(long)]
        json: bool,
    },
    /// Several runs side by side: every wheel's statistics in each run with the differences to
    /// the first (`compare.csv`), and the front wheelset's forces of every run overlaid
    /// (`compare_<quantity>.png`).
    Compare {
        /// Run directories (each with `summary.json` and `wheels.csv`), the first the reference.
        #[arg(required = true, num_args = 2..)]
        runs: Vec<PathBuf>,
        /// Output directory.
        #[arg(long, value_name = "DIR", default_value = "out/compare")]
        out: PathBuf,
        /// Print JSON instead of a summary line.
        #[arg(long)]
        json: bool,
    },
    /// Writes a built-in profile (S1002, 60E1, UIC60, CONE1:20, CONE1:40) as a plain y–z file.
    Profile {
        /// Profile name.
        name: String,
        /// Output file.
        #[arg(long, value_name = "FILE")]
        out: PathBuf,
    },
    /// A constant vertical load moving along one rail of the flexible track (the track file's
    /// `[flexible]` parameters, or the defaults: 60E1 on Zhai's ballasted track): the steady
    /// deflection under it against the closed form of a beam on a Winkler foundation.
    Track {
        /// Track file (TOML).
        #[arg(long, value_name = "FILE")]
        track: PathBuf,
        /// The load \[N\].
        #[arg(long, value_name = "N")]
        load: f64,
        /// Its speed [km/h]; any speed below the critical speed.
        #[arg(long, value_name = "V", default_value_t = 0.0)]
        speed_kmh: f64,
        /// `continuous`: a Winkler foundation with the supports' stiffness smeared over the
        /// sleeper spacing; `discrete`: the supports at the sleepers (default: the file's).
        #[arg(long, value_name = "KIND")]
        foundation: Option<String>,
        /// Print JSON (otherwise a summary).
        #[arg(long)]
        json: bool,
    },
    /// Runs a scenario file: progress bar, `wheels.csv`, `summary.json` and PNG plots in the
    /// output directory.
    Simulate {
        /// Scenario file (TOML), e.g. tracks/scenarios/straight_rigid.toml.
        scenario: PathBuf,
        /// Forward speed [km/h] instead of the scenario's.
        #[arg(long, value_name = "V")]
        speed_kmh: Option<f64>,
        /// Output directory (default: out/NAME, NAME the scenario's name).
        #[arg(long, value_name = "DIR")]
        out: Option<PathBuf>,
    },
    /// The time-step convergence study of a scenario: the run at several steps against one at
    /// a much finer step (12.5 µs), the errors of the 20 Hz wheel forces, the mean of the five
    /// largest peaks of Q, the largest Q and Y/Q (worst wheel), each run's speed, and the
    /// observed order of the errors between successive steps.
    StepStudy {
        /// Scenario file (TOML).
        scenario: PathBuf,
        /// Forward speed [km/h] instead of the scenario's.
        #[arg(long, value_name = "V")]
        speed_kmh: Option<f64>,
        /// The steps in seconds, comma-separated (default: the scenario's dt, dt/2, dt/4 and 2 dt).
        #[arg(long, value_name = "LIST", value_delimiter = ',', value_parser = step_study::parse_dt)]
        dt: Vec<f64>,
        /// The reference step in seconds.
        #[arg(long, value_name = "S")]
        reference_dt: Option<f64>,
        /// Directory of the plot `step_study.png` (default: out/NAME_step_study).
        #[arg(long, value_name = "DIR")]
        out: Option<PathBuf>,
        /// Print JSON (otherwise a table, and the plot).
        #[arg(long)]
        json: bool,
    },
    /// Runs a study (default: the seed's, tracks/scenarios/seed_study.toml), its cases in
    /// parallel; `--shard I/N` runs every N-th case from the I-th, and the shards' results are
    /// joined into `study.json` by the last shard to finish or by `--merge`.
    Study {
        /// Study file (TOML).
        #[arg(long, value_name = "FILE")]
        study: Option<PathBuf>,
        /// Output directory.
        #[arg(long, value_name = "DIR", default_value = "out")]
        out: PathBuf,
        /// Run only this shard of the cases, `I/N` with 1 ≤ I ≤ N.
        #[arg(long, value_name = "I/N")]
        shard: Option<String>,
        /// Only join the shards' results already in the output directory.
        #[arg(long)]
        merge: bool,
        /// Skip the cases whose complete results are already in the output directory for the
        /// same inputs (the `input_hash` of their summary.json): a killed study, restarted
        /// with `--resume`, ends as if it had not been killed.
        #[arg(long)]
        resume: bool,
        /// Exit with an error (after writing every result) when a case derailed: a derailment
        /// is otherwise a result like any other.
        #[arg(long)]
        fail_on_derailment: bool,
    },
    /// Flange climb: one wheelset at an angle of attack, pushed sideways by a slowly growing
    /// force at its axle until the flange climbs (Y/Q against Nadal's limit).
    Climb {
        /// The load case.
        #[command(flatten)]
        args: ClimbArgs,
        /// Print JSON (otherwise a table).
        #[arg(long)]
        json: bool,
    },
    /// Equivalent conicity against amplitude (EN 15302, integration of the kinematic equation
    /// over the rolling-radius difference of rigid contact).
    Conicity {
        /// Wheelset and rails.
        #[command(flatten)]
        pair: PairArgs,
        /// Leave the wheelset's roll out of the rolling-radius difference (each wheel's contact
        /// at a level axle), the simplification the EN 15302 benchmark's Δr agree with.
        #[arg(long)]
        no_roll: bool,
        /// Print JSON (otherwise a table).
        #[arg(long)]
        json: bool,
    },
}

/// Runs the command line; returns the process exit code. Errors are printed to stderr.
pub fn run(cli: Cli) -> i32 {
    match execute(cli) {
        Ok(text) => {
            use std::io::Write;
            match writeln!(std::io::stdout().lock(), "{text}") {
                Ok(()) => 0,
                // the reader went away (`rapier-rail … | head`): nothing left to tell it
                Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => 0,
                Err(e) => {
                    eprintln!("rapier-rail: error: writing the output: {e}");
                    1
                }
            }
        }
        Err(e) => {
            eprintln!("rapier-rail: error: {e}");
            if crate::app::interrupt::requested() {
                crate::app::interrupt::EXIT_CODE
            } else {
                1
            }
        }
    }
}

/// What `rapier-rail ARGS…` prints on success (`argv[0]` the program name), or its error:
/// the command line without a process, for embedding (the Python bindings call `contact`,
/// `pressure`, `conicity` and `modes` with `--json` through it, so that their results are the
/// command line's to the bit).
pub fn output_of<I, T>(argv: I) -> CliResult
where
    I: IntoIterator<Item = T>,
    T: Into<std::ffi::OsString> + Clone,
{
    execute(Cli::try_parse_args(argv)?)
}

/// The pressure grids of `rapier-rail pressure ARGS…` (`argv` as for [`output_of`]): per
/// wheel, left first, each patch's grid.
pub fn pressure_grids_of<I, T>(
    argv: I,
) -> Result<Vec<Vec<PressureGrid>>, Box<dyn std::error::Error>>
where
    I: IntoIterator<Item = T>,
    T: Into<std::ffi::OsString> + Clone,
{
    match Cli::try_parse_args(argv)?.command {
        Some(Command::Pressure { args, grid, .. }) => pressure::pressure_grids(&args, grid),
        _ => Err("not a pressure command line".into()),
    }
}

/// Runs one parsed command line; returns what to print.
fn execute(cli: Cli) -> CliResult {
    let Some(command) = cli.command else {
        return study::study(None, &PathBuf::from("out"), None, StudyAction::Run);
    };
    match command {
        Command::Contact { args, json } => contact::contact(&args, Format::from_flag(json)),
        Command::Climb { args, json } => climb::climb(&args, Format::from_flag(json)),
        Command::Pressure {
            args,
            grid,
            out,
            subsurface,
            yield_stress,
            shear_yield,
            tangential,
            json,
        } => {
            let steel = subsurface
                .then(|| subsurface::steel_of(yield_stress, shear_yield))
                .transpose()?;
            pressure::pressure(
                &args,
                grid,
                out.as_deref(),
                steel.as_ref(),
                tangential,
                Format::from_flag(json),
            )
        }
        Command::Profile { name, out } => contact::profile(&name, &out),
        Command::Compare { runs, out, json } => {
            compare::compare(&runs, &out, Format::from_flag(json))
        }
        Command::Track {
            track,
            load,
            speed_kmh,
            foundation,
            json,
        } => track::track(
            &track,
            load,
            speed_kmh,
            foundation.as_deref(),
            Format::from_flag(json),
        ),
        Command::Conicity {
            pair,
            no_roll,
            json,
        } => {
            let roll = if no_roll {
                Roll::LeftOut
            } else {
                Roll::Included
            };
            track::conicity(&pair, roll, Format::from_flag(json))
        }
        Command::Simulate {
            scenario,
            speed_kmh,
            out,
        } => vehicle::simulate(&scenario, speed_kmh, out),
        Command::StepStudy {
            scenario,
            speed_kmh,
            dt,
            reference_dt,
            out,
            json,
        } => step_study::step_study(
            &StepStudyRequest {
                scenario: &scenario,
                speed_kmh,
                dts_s: &dt,
                reference_dt_s: reference_dt,
                out,
            },
            Format::from_flag(json),
        ),
        Command::Study {
            study,
            out,
            shard,
            merge,
            resume,
            fail_on_derailment,
        } => {
            let action = match (merge, resume) {
                (true, _) => StudyAction::Merge,
                (false, true) => StudyAction::Resume,
                (false, false) => StudyAction::Run,
            };
            let report = study::study(study.as_deref(), &out, shard.as_deref(), action)?;
            if fail_on_derailment {
                if let Err(e) = study::fail_on_derailment(&out, shard.as_deref()) {
                    // the study's report still goes to stdout, then the error
                    println!("{report}");
                    return Err(e);
                }
            }
            Ok(report)
        }
        command @ (Command::Modes { .. }
        | Command::CriticalSpeed { .. }
        | Command::Statics { .. }) => vehicle_command(command),
    }
}

/// The commands on a vehicle file: `modes`, `critical-speed`, `statics`.
fn vehicle_command(command: Command) -> CliResult {
    match command {
        Command::Statics { urdf, load, json } => {
            let loads = load
                .iter()
                .map(|l| statics::parse_load(l))
                .collect::<Result<Vec<_>, _>>()?;
            statics::statics(&urdf, &loads, Format::from_flag(json))
        }
        Command::Modes {
            urdf,
            contact_stiffness,
            contact_damping,
            vertical,
            speed_kmh,
            running,
            json,
        } => {
            let coordinates = if vertical {
                Coordinates::Vertical
            } else {
                Coordinates::All
            };
            let request = vehicle::ModesRequest {
                contact_stiffness,
                contact_damping,
                coordinates,
                speed_kmh,
                running: &running,
            };
            vehicle::modes(&urdf, &request, Format::from_flag(json))
        }
        Command::CriticalSpeed {
            urdf,
            running,
            from_kmh,
            to_kmh,
            linear_only,
            out,
            json,
        } => {
            let request = CriticalSpeedRequest {
                urdf: &urdf,
                running: &running,
                scan: stability::speed_scan(from_kmh, to_kmh)?,
                nonlinear: !linear_only,
                out: Some(out),
            };
            stability::critical_speed(&request, Format::from_flag(json))
        }
        _ => Err("not a vehicle command".into()),
    }
}
