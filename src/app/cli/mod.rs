//! The `rapier-rail` command line.
//!
//! Subcommands and their JSON output are a contract (scripts rely on them): fields may be
//! added, never renamed.
//!
//! * `rapier-rail modes FILE.urdf [--contact-stiffness K] [--vertical] [--json]`: the linear
//!   model's modes, `{"modes":[{"frequency_hz", "damping_ratio", "label", …}]}` sorted by
//!   frequency (wheelsets on rigid rails unless a contact stiffness per wheel is given).
//! * `rapier-rail contact --load N [--shift Y] [--yaw PSI] … --json`: one wheelset on two
//!   rails, force-controlled: `{"wheels":[{"side", "patches":[{"y_track_m", "y_rail_m",
//!   "s_wheel_m", "contact_angle_rad", "rolling_radius_m", "normal_force_n", "a_m", "b_m",
//!   "p0_pa", "creepage_x", "creepage_y", "spin_1pm", "creep_force_x_n", "creep_force_y_n",
//!   …}]}]}`.
//! * `rapier-rail pressure --load N [--shift Y] [--yaw PSI] [--grid H] [--out DIR] … --json`:
//!   every patch of `contact` on elastic half-spaces, `{"wheels":[{"side", "patches":[{
//!   "normal_force_n", "area_m2", "p_max_pa", "hertz_p0_pa", "hertz_area_m2",
//!   "centre_y_track_m", "solve_time_s", …}]}]}`, and PNG pressure maps with `--out`.
//! * `rapier-rail conicity [--wheel F] [--rail F] [--gauge G] --json`: EN 15302 equivalent
//!   conicity, `{"amplitude_m":[…], "conicity":[…]}`.
//! * `rapier-rail track --track FILE --load N --speed-kmh V [--foundation continuous] --json`:
//!   a constant load moving along one rail of the flexible track,
//!   `{"deflection_under_load_m", "critical_speed_m_s", "ei_n_m2", "mass_per_m_kg",
//!   "foundation_modulus_n_m2", …}` (see [`MovingLoadResult`](crate::track::moving_load::MovingLoadResult)).

use std::path::PathBuf;

use clap::{Parser, Subcommand};

use crate::analytical::{Axis, LinearModel, LinearModelOptions, Mode};
use crate::contact::conicity::RadiusDifference;
use crate::contact::geometry::Side;
use crate::contact::solve::WheelsetOnRails;
use crate::contact::{ContactMaterial, ContactModel, RailProfile, WheelProfile};
use crate::track::flexible::FoundationKind;
use crate::track::moving_load::moving_load;
use crate::vehicle::VehicleModel;

/// Railway vehicle–track dynamics on rapier.
#[derive(Debug, Parser)]
#[command(name = "rapier-rail", version, about)]
pub struct Cli {
    /// What to do.
    #[command(subcommand)]
    pub command: Option<Command>,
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
        /// Only the vertical bounce–pitch coordinates (the seed's model; others held).
        #[arg(long)]
        vertical: bool,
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
        #[arg(long, value_name = "H", default_value_t = 0.2e-3)]
        grid: f64,
        /// Write a PNG map of each patch's pressure into this directory.
        #[arg(long, value_name = "DIR")]
        out: Option<PathBuf>,
        /// Print JSON (otherwise a table).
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

/// The load case of `contact` and `pressure`.
#[derive(Debug, clap::Args)]
pub struct ContactArgs {
    /// Wheelset and rails.
    #[command(flatten)]
    pub pair: PairArgs,
    /// Vertical load on each wheel \[N\] (the wheelset's height and roll are solved so that
    /// both wheels carry it).
    #[arg(long, value_name = "N")]
    pub load: f64,
    /// Lateral shift of the wheelset \[m\], positive to the left.
    #[arg(
        long,
        value_name = "M",
        default_value_t = 0.0,
        allow_negative_numbers = true
    )]
    pub shift: f64,
    /// Yaw angle of the wheelset \[rad\], positive turning left.
    #[arg(
        long,
        value_name = "RAD",
        default_value_t = 0.0,
        allow_negative_numbers = true
    )]
    pub yaw: f64,
    /// Forward speed [m/s]; the wheelset rolls at speed / radius.
    #[arg(long, value_name = "M_PER_S", default_value_t = 30.0)]
    pub speed: f64,
    /// Coulomb friction coefficient.
    #[arg(long, value_name = "MU", default_value_t = 0.3)]
    pub friction: f64,
    /// Young's modulus of wheel and rail \[Pa\].
    #[arg(long, value_name = "PA", default_value_t = 2.1e11)]
    pub youngs: f64,
    /// Poisson's ratio.
    #[arg(long, value_name = "NU", default_value_t = 0.28)]
    pub poisson: f64,
    /// Conformal points (lateral curvature below half the rolling one, e.g. a flange root on a
    /// gauge corner) take their force law from the half-space solution instead of Hertz.
    #[arg(long)]
    pub conformal: bool,
    /// One equivalent patch per interpenetration zone (as the time simulation does) instead of
    /// one Hertz point per minimum of the gap (the classic search of the benchmarks).
    #[arg(long)]
    pub zones: bool,
}

impl ContactArgs {
    /// Checks the values, builds the pair and solves the loaded contact; `point_contact` forces
    /// the classic point search whatever `--zones` says.
    fn solve(
        &self,
        point_contact: bool,
    ) -> Result<(WheelsetOnRails, crate::contact::solve::LoadedContact), Box<dyn std::error::Error>>
    {
        let a = self;
        for (name, v, ok) in [
            ("--load", a.load, a.load > 0.0),
            ("--friction", a.friction, a.friction >= 0.0),
            ("--youngs", a.youngs, a.youngs > 0.0),
            ("--poisson", a.poisson, (0.0..0.5).contains(&a.poisson)),
            ("--speed", a.speed, true),
            ("--shift", a.shift, a.shift.abs() < 0.05),
            ("--yaw", a.yaw, a.yaw.abs() < 0.1),
        ] {
            if !(v.is_finite() && ok) {
                return Err(format!("invalid {name} {v}").into());
            }
        }
        let material = ContactMaterial {
            youngs_pa: a.youngs,
            poisson: a.poisson,
            friction: a.friction,
            ..Default::default()
        };
        let mut ws = a.pair.build(material)?;
        if a.conformal {
            ws.model.conformal = Some(crate::contact::ConformalContact::default());
        }
        ws.model.search.zone_patches = a.zones && !point_contact;
        let c = ws.loaded_contact(a.shift, a.yaw, a.load, a.speed)?;
        Ok((ws, c))
    }
}

/// The wheelset and rails of `contact` and `conicity`.
#[derive(Debug, clap::Args)]
pub struct PairArgs {
    /// Wheel profile: S1002 (default), CONE1:20, CONE1:40, or a file (plain y–z CSV: s from the
    /// tread datum positive towards the field side, F radius increase; or SIMPACK .prw).
    #[arg(long, value_name = "F", default_value = "S1002")]
    pub wheel: String,
    /// Rail profile, given uninclined: 60E1 (default), UIC60, or a file (plain y–z CSV: y
    /// towards the field side, z up; or SIMPACK .prr).
    #[arg(long, value_name = "F", default_value = "60E1")]
    pub rail: String,
    /// Rail inclination, the n of 1:n (0: the profile is used as given, e.g. already inclined).
    #[arg(long, value_name = "N", default_value_t = 40.0)]
    pub rail_inclination: f64,
    /// Track gauge, measured 14 mm below the rail tops \[m\].
    #[arg(long, value_name = "M", default_value_t = 1.435)]
    pub gauge: f64,
    /// Flange-back distance of the wheelset \[m\]; the tread datums lie 70 mm outside the flange
    /// backs (±0.750 m for 1.360 m).
    #[arg(long, value_name = "M", default_value_t = 1.360)]
    pub flange_back: f64,
    /// Wheel radius at the tread datum \[m\].
    #[arg(long, value_name = "M", default_value_t = 0.46)]
    pub radius: f64,
    /// Replace the left rail by a switch blade cut from it: the head kept from the gauge side
    /// to this top width beyond the gauge point, its edge rounded (\[m\], e.g. 0.024).
    #[arg(long, value_name = "M")]
    pub blade_width: Option<f64>,
}

impl PairArgs {
    fn build(
        &self,
        material: ContactMaterial,
    ) -> Result<WheelsetOnRails, Box<dyn std::error::Error>> {
        if !(self.rail_inclination.is_finite() && self.rail_inclination >= 0.0) {
            return Err(format!(
                "invalid --rail-inclination {}: give the n of 1:n, or 0",
                self.rail_inclination
            )
            .into());
        }
        let wheel = WheelProfile::load(&self.wheel)?;
        let inc = if self.rail_inclination > 0.0 {
            (1.0 / self.rail_inclination).atan()
        } else {
            0.0
        };
        let rail = RailProfile::load(&self.rail)?.inclined_by(inc);
        let left = match self.blade_width {
            None => rail.clone(),
            Some(w) if w.is_finite() && w > 0.002 && w < 0.08 => rail.blade_section(w),
            Some(w) => {
                return Err(format!(
                    "invalid --blade-width {w}: give the top width in metres, 0.002 … 0.08"
                )
                .into())
            }
        };
        Ok(WheelsetOnRails::asymmetric(
            [wheel.clone(), wheel],
            [self.radius, self.radius],
            self.flange_back,
            [left, rail],
            self.gauge,
            ContactModel::new(material),
        )?)
    }
}

/// JSON of one patch (contract fields first).
#[derive(Debug, serde::Serialize)]
pub struct PatchOutput {
    /// Lateral position of the contact point from the track centre line, positive left \[m\].
    pub y_track_m: f64,
    /// The same point in the rail profile's own coordinates: lateral from the highest point of
    /// the inclined head, positive towards the field side \[m\].
    pub y_rail_m: f64,
    /// Position on the wheel profile from the tread datum, positive towards the field side \[m\].
    pub s_wheel_m: f64,
    /// Contact angle \[rad\], positive when the normal leans towards the track centre.
    pub contact_angle_rad: f64,
    /// Rolling radius \[m\].
    pub rolling_radius_m: f64,
    /// Normal force \[N\].
    pub normal_force_n: f64,
    /// Semi-axis in the rolling direction \[m\].
    pub a_m: f64,
    /// Lateral semi-axis \[m\].
    pub b_m: f64,
    /// Peak pressure \[Pa\].
    pub p0_pa: f64,
    /// Longitudinal creepage.
    pub creepage_x: f64,
    /// Lateral creepage.
    pub creepage_y: f64,
    /// Spin creepage [1/m].
    pub spin_1pm: f64,
    /// Longitudinal creep force on the wheel \[N\].
    pub creep_force_x_n: f64,
    /// Lateral creep force on the wheel (contact frame) \[N\].
    pub creep_force_y_n: f64,
    /// Spin moment on the wheel [N·m].
    pub spin_moment_nm: f64,
    /// Approach (penetration) along the normal \[m\].
    pub approach_m: f64,
    /// Total force on the wheel in the track frame (x, y, z) \[N\].
    pub force_track_n: [f64; 3],
}

/// JSON of one wheel.
#[derive(Debug, serde::Serialize)]
pub struct WheelOutput {
    /// `left` or `right`.
    pub side: Side,
    /// Its patches.
    pub patches: Vec<PatchOutput>,
}

/// JSON output of `contact` (contract).
#[derive(Debug, serde::Serialize)]
pub struct ContactOutput {
    /// Both wheels, left first.
    pub wheels: Vec<WheelOutput>,
    /// Axle centre height over the rail top level \[m\].
    pub axle_height_m: f64,
    /// Roll angle of the wheelset \[rad\].
    pub roll_rad: f64,
}

/// JSON output of `conicity` (contract).
#[derive(Debug, serde::Serialize)]
pub struct ConicityOutput {
    /// Amplitudes \[m\].
    pub amplitude_m: Vec<f64>,
    /// Equivalent conicity tan γe at each amplitude.
    pub conicity: Vec<f64>,
    /// Lateral shifts of the rolling-radius difference \[m\] (positive left).
    pub y_m: Vec<f64>,
    /// Rolling-radius difference r_left − r_right \[m\].
    pub dr_m: Vec<f64>,
}

/// JSON output of `modes` (contract).
#[derive(Debug, serde::Serialize)]
pub struct ModesOutput {
    /// Modes sorted by natural frequency.
    pub modes: Vec<Mode>,
}

/// Runs the command line; returns the process exit code. Errors are printed to stderr.
pub fn run(cli: Cli) -> i32 {
    match execute(cli) {
        Ok(text) => {
            println!("{text}");
            0
        }
        Err(e) => {
            eprintln!("rapier-rail: error: {e}");
            1
        }
    }
}

/// Rolling-radius difference of a pair over ±10 mm (0.1 mm steps), as far as rigid contact is
/// found, and the equivalent conicity from 0.5 to 8 mm amplitude.
pub fn conicity(pair: &WheelsetOnRails) -> ConicityOutput {
    conicity_with(pair, false)
}

/// [`conicity`], with the wheelset's roll left out of Δr when `no_roll`.
pub fn conicity_with(pair: &WheelsetOnRails, no_roll: bool) -> ConicityOutput {
    let mut y_m = Vec::new();
    let mut dr_m = Vec::new();
    for k in -100..=100 {
        let y = k as f64 * 1e-4;
        let d = if no_roll {
            pair.rolling_radius_difference_without_roll(y)
        } else {
            pair.rolling_radius_difference(y)
        };
        if let Ok(d) = d {
            y_m.push(y);
            dr_m.push(d);
        }
    }
    let f = RadiusDifference {
        y_m: y_m.clone(),
        dr_m: dr_m.clone(),
    };
    let (mut amplitude_m, mut cone) = (Vec::new(), Vec::new());
    for k in 5..=80 {
        let a = k as f64 * 1e-4;
        if let Some(c) = f.equivalent_conicity(a) {
            amplitude_m.push(a);
            cone.push(c);
        }
    }
    ConicityOutput {
        amplitude_m,
        conicity: cone,
        y_m,
        dr_m,
    }
}

/// `rapier-rail simulate`: runs the scenario with a progress bar and reports where the
/// results are.
fn simulate(
    file: &std::path::Path,
    speed_kmh: Option<f64>,
    out: Option<PathBuf>,
) -> Result<String, Box<dyn std::error::Error>> {
    let mut scenario = crate::scenario::Scenario::from_file(file)?;
    if let Some(v) = speed_kmh {
        scenario = scenario.with_speed_kmh(v)?;
    }
    let out = out.unwrap_or_else(|| PathBuf::from("out").join(&scenario.name));
    let bar = progress_bar(&scenario.name, scenario.distance_m());
    let summary = scenario.run(&out, |p| {
        bar.set_position(p.distance_m.max(0.0) as u64);
        bar.set_message(format!("{:.1}× real time", p.realtime_factor));
    })?;
    bar.finish_and_clear();
    Ok(format!(
        "{}: {:.1} m in {:.2} s simulated, {:.1}× real time; results in {}",
        scenario.name,
        summary.distance_m,
        summary.simulated_s,
        summary.realtime_factor,
        out.display()
    ))
}

/// A progress bar over the distance \[m\] (hidden when stderr is not a terminal).
pub fn progress_bar(name: &str, total_m: f64) -> indicatif::ProgressBar {
    let bar = indicatif::ProgressBar::new(total_m.max(1.0) as u64);
    let style = indicatif::ProgressStyle::with_template(
        "{prefix:>24} [{bar:40}] {pos:>5}/{len} m  {msg}  ({elapsed})",
    )
    .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar())
    .progress_chars("=> ");
    bar.set_style(style);
    bar.set_prefix(name.to_string());
    bar
}

/// One patch of `rapier-rail pressure --json` (contract: `normal_force_n`, `area_m2`,
/// `p_max_pa`, `hertz_p0_pa`, `hertz_area_m2`, `centre_y_track_m`, `solve_time_s`).
#[derive(Debug, serde::Serialize)]
pub struct PressurePatchOutput {
    /// Normal force of the patch \[N\].
    pub normal_force_n: f64,
    /// Contact area on half-spaces \[m²\].
    pub area_m2: f64,
    /// Largest pressure on half-spaces \[Pa\].
    pub p_max_pa: f64,
    /// Hertz peak pressure (the largest of the merged patches'; classic point Hertz, with the
    /// curvatures at the minimum of the gap) \[Pa\].
    pub hertz_p0_pa: f64,
    /// Hertz ellipse area π a b (summed over the merged patches) \[m²\].
    pub hertz_area_m2: f64,
    /// Lateral position of the centre of pressure, track frame \[m\].
    pub centre_y_track_m: f64,
    /// Wall time of this patch's solve \[s\].
    pub solve_time_s: f64,
    /// Hertz semi-axes a, b \[m\].
    pub hertz_a_m: f64,
    /// Hertz semi-axis b \[m\].
    pub hertz_b_m: f64,
    /// Approach on half-spaces \[m\].
    pub approach_m: f64,
    /// Hertz approach \[m\].
    pub hertz_approach_m: f64,
    /// Contact angle \[rad\].
    pub contact_angle_rad: f64,
    /// Lateral position of the contact point (Hertz), track frame \[m\].
    pub y_track_m: f64,
    /// Indices of the contact search's patches (as `contact` lists them) that this solution
    /// covers: Hertz patches in one connected contact are one patch on half-spaces.
    pub search_patches: Vec<usize>,
    /// Grid elements (rolling × lateral).
    pub elements: [usize; 2],
    /// Element size \[m\].
    pub element_m: f64,
    /// Conjugate-gradient iterations.
    pub iterations: usize,
    /// Creep forces by FASTSIM on the half-space pressure (the patch's creepages, Kalker's
    /// flexibilities of its Hertz ellipse), and Kalker–Shen–Hedrick–Elkins for comparison \[N\].
    pub fastsim_creep_force_x_n: f64,
    /// Lateral FASTSIM creep force \[N\].
    pub fastsim_creep_force_y_n: f64,
    /// Fraction of the contact area that sticks (FASTSIM).
    pub stick_fraction: f64,
    /// Longitudinal creep force of the Hertz patch (linear Kalker, SHE saturation) \[N\].
    pub creep_force_x_n: f64,
    /// Lateral creep force of the Hertz patch \[N\].
    pub creep_force_y_n: f64,
    /// The PNG map written (with `--out`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub map: Option<String>,
}

/// One wheel of `rapier-rail pressure --json`.
#[derive(Debug, serde::Serialize)]
pub struct PressureWheelOutput {
    /// `left` or `right`.
    pub side: &'static str,
    /// Its patches.
    pub patches: Vec<PressurePatchOutput>,
}

/// `rapier-rail pressure --json`.
#[derive(Debug, serde::Serialize)]
pub struct PressureOutput {
    /// Both wheels.
    pub wheels: Vec<PressureWheelOutput>,
}

fn pressure(
    args: &ContactArgs,
    grid: f64,
    out: Option<&std::path::Path>,
    json: bool,
) -> Result<String, Box<dyn std::error::Error>> {
    use crate::contact::pressure::{solve_wheel, PressureOptions};
    use crate::contact::WheelsetPose;
    if !(grid.is_finite() && (2e-5..=2e-3).contains(&grid)) {
        return Err(
            format!("invalid --grid {grid}: give the element size in metres, 2e-5 … 2e-3").into(),
        );
    }
    // the Hertz patches the half-space solution is compared with are the classic ones: one
    // point per minimum of the gap, with the curvatures there
    let (ws, c) = args.solve(true)?;
    let pose = WheelsetPose::from_shift(args.shift, c.z_m, c.roll_rad, args.yaw);
    let e_star = ws.model.material.e_star_pa();
    if let Some(d) = out {
        std::fs::create_dir_all(d).map_err(|e| format!("{}: cannot create: {e}", d.display()))?;
    }
    let mut wheels = Vec::new();
    for (k, side) in Side::BOTH.into_iter().enumerate() {
        let name = crate::output::side_name(side);
        let mut patches = Vec::new();
        let solved = solve_wheel(
            &ws.wheel(side),
            &ws.rail(side),
            &pose,
            &c.patches[k],
            e_star,
            grid,
            &PressureOptions::default(),
        )?;
        for (i, s) in solved.iter().enumerate() {
            let p = &c.patches[k][s.patches[0]];
            let kc = crate::contact::kalker::coefficients(p.hertz.a_m / p.hertz.b_m, args.poisson);
            let flex = crate::contact::fastsim::Flexibility::kalker(
                &kc,
                ws.model.material.shear_pa(),
                p.hertz.a_m,
                p.hertz.b_m,
            );
            let traction = crate::contact::fastsim::on_grid(
                &s.solution.grid,
                &s.solution.pressure_pa,
                &flex,
                &crate::contact::fastsim::Creepages {
                    nu_x: p.creepage_x,
                    nu_y: p.creepage_y,
                    phi: p.spin_1pm,
                },
                args.friction,
            );
            let map = match out {
                Some(d) => {
                    let f = d.join(format!("pressure_{name}_{}.png", i + 1));
                    crate::output::plot::pressure_map(
                        &f,
                        &format!(
                            "{name} wheel, patch {}: N = {:.1} kN, p max {:.0} MPa (Hertz {:.0} MPa)",
                            i + 1,
                            s.solution.normal_force_n / 1e3,
                            s.solution.p_max_pa / 1e6,
                            s.hertz_p0_pa / 1e6
                        ),
                        &s.solution,
                    )?;
                    Some(f.display().to_string())
                }
                None => None,
            };
            patches.push(PressurePatchOutput {
                normal_force_n: s.solution.normal_force_n,
                area_m2: s.solution.area_m2,
                p_max_pa: s.solution.p_max_pa,
                hertz_p0_pa: s.hertz_p0_pa,
                hertz_area_m2: s.hertz_area_m2,
                centre_y_track_m: s.centre_y_track_m,
                solve_time_s: s.solve_time_s,
                hertz_a_m: p.hertz.a_m,
                hertz_b_m: p.hertz.b_m,
                approach_m: s.solution.approach_m,
                hertz_approach_m: p.hertz.approach_m,
                contact_angle_rad: p.point.contact_angle_rad,
                y_track_m: p.point.y_track_m,
                search_patches: s.patches.clone(),
                elements: [s.solution.grid.nx, s.solution.grid.ny],
                element_m: grid,
                iterations: s.solution.iterations,
                fastsim_creep_force_x_n: traction.forces.fx_n,
                fastsim_creep_force_y_n: traction.forces.fy_n,
                stick_fraction: traction.stick_fraction,
                creep_force_x_n: s.patches.iter().map(|&j| c.patches[k][j].creep.fx_n).sum(),
                creep_force_y_n: s.patches.iter().map(|&j| c.patches[k][j].creep.fy_n).sum(),
                map,
            });
        }
        wheels.push(PressureWheelOutput {
            side: name,
            patches,
        });
    }
    let o = PressureOutput { wheels };
    if json {
        return Ok(serde_json::to_string_pretty(&o)?);
    }
    let mut t = format!(
        "{:>6} {:>9} {:>10} {:>10} {:>10} {:>10} {:>10} {:>9}\n",
        "side",
        "y [mm]",
        "N [N]",
        "p max [MPa]",
        "Hertz [MPa]",
        "area [mm²]",
        "Hertz [mm²]",
        "time [ms]"
    );
    for w in &o.wheels {
        for p in &w.patches {
            t.push_str(&format!(
                "{:>6} {:>9.2} {:>10.0} {:>10.0} {:>10.0} {:>10.2} {:>10.2} {:>9.2}\n",
                w.side,
                p.centre_y_track_m * 1e3,
                p.normal_force_n,
                p.p_max_pa / 1e6,
                p.hertz_p0_pa / 1e6,
                p.area_m2 * 1e6,
                p.hertz_area_m2 * 1e6,
                p.solve_time_s * 1e3
            ));
        }
    }
    Ok(t.trim_end().to_string())
}

fn execute(cli: Cli) -> Result<String, Box<dyn std::error::Error>> {
    match cli.command {
        Some(Command::Contact { args, json }) => {
            let (_, c) = args.solve(false)?;
            let wheels = Side::BOTH
                .iter()
                .zip(&c.patches)
                .map(|(&side, ps)| WheelOutput {
                    side,
                    patches: ps
                        .iter()
                        .map(|p| PatchOutput {
                            y_track_m: p.point.y_track_m,
                            y_rail_m: p.point.y_rail_m,
                            s_wheel_m: p.point.s_wheel_m,
                            contact_angle_rad: p.point.contact_angle_rad,
                            rolling_radius_m: p.point.rolling_radius_m,
                            normal_force_n: p.normal_force_n,
                            a_m: p.hertz.a_m,
                            b_m: p.hertz.b_m,
                            p0_pa: p.hertz.p0_pa,
                            creepage_x: p.creepage_x,
                            creepage_y: p.creepage_y,
                            spin_1pm: p.spin_1pm,
                            creep_force_x_n: p.creep.fx_n,
                            creep_force_y_n: p.creep.fy_n,
                            spin_moment_nm: p.creep.mz_nm,
                            approach_m: p.hertz.approach_m,
                            force_track_n: p.force_n.to_array(),
                        })
                        .collect(),
                })
                .collect();
            let out = ContactOutput {
                wheels,
                axle_height_m: c.z_m,
                roll_rad: c.roll_rad,
            };
            if json {
                return Ok(serde_json::to_string_pretty(&out)?);
            }
            let mut t = format!("axle height {:.6} m, roll {:.3e} rad\n{:>6} {:>9} {:>9} {:>8} {:>10} {:>7} {:>7} {:>8}\n", out.axle_height_m, out.roll_rad, "side", "y [mm]", "s [mm]", "γ [deg]", "N [N]", "a [mm]", "b [mm]", "p0 [MPa]");
            for w in &out.wheels {
                for p in &w.patches {
                    t.push_str(&format!(
                        "{:>6} {:>9.2} {:>9.2} {:>8.2} {:>10.0} {:>7.2} {:>7.2} {:>8.0}\n",
                        format!("{:?}", w.side).to_lowercase(),
                        p.y_track_m * 1e3,
                        p.s_wheel_m * 1e3,
                        p.contact_angle_rad.to_degrees(),
                        p.normal_force_n,
                        p.a_m * 1e3,
                        p.b_m * 1e3,
                        p.p0_pa * 1e-6
                    ));
                }
            }
            Ok(t.trim_end().to_string())
        }
        Some(Command::Pressure {
            args,
            grid,
            out,
            json,
        }) => pressure(&args, grid, out.as_deref(), json),
        Some(Command::Profile { name, out }) => {
            use crate::contact::profile::{write_plain, FileKind};
            let up = name.to_ascii_uppercase();
            let io = |e: std::io::Error| format!("{}: cannot write: {e}", out.display());
            if up == "60E1" || up == "UIC60" {
                let r = RailProfile::load(&name)?;
                write_plain(&out, FileKind::Rail, &r.name, &r.curve, 1).map_err(io)?;
            } else {
                let w = WheelProfile::load(&name)?;
                write_plain(&out, FileKind::Wheel, &w.name, &w.curve, 1).map_err(io)?;
            }
            Ok(format!("wrote {}", out.display()))
        }
        Some(Command::Track {
            track,
            load,
            speed_kmh,
            foundation,
            json,
        }) => {
            let t = crate::track::TrackFile::read(&track)?;
            let mut config = t.flexible.unwrap_or_default();
            match foundation.as_deref() {
                None => {}
                Some("continuous") => config.foundation = FoundationKind::Continuous,
                Some("discrete") => config.foundation = FoundationKind::Discrete,
                Some(other) => {
                    return Err(format!(
                        "--foundation {other}: expected `continuous` or `discrete`"
                    )
                    .into())
                }
            }
            if !speed_kmh.is_finite() {
                return Err(format!("--speed-kmh {speed_kmh}: not a number").into());
            }
            let r = moving_load(&config, load, speed_kmh / 3.6)
                .map_err(|e| format!("{}: {e}", track.display()))?;
            if json {
                return Ok(serde_json::to_string_pretty(&r)?);
            }
            Ok(format!(
                "{} foundation, EI = {:.4e} N·m², m = {:.2} kg/m, k = {:.4e} N/m², v_cr = {:.1} m/s\n\
                 load {:.0} N at {:.2} m/s: deflection under the load {:.4} mm (range {:.4}…{:.4} mm); \
                 undamped Winkler closed form {:.4} mm",
                r.foundation, r.ei_n_m2, r.mass_per_m_kg, r.foundation_modulus_n_m2, r.critical_speed_m_s,
                r.load_n, r.speed_m_s, r.deflection_under_load_m * 1e3, r.deflection_range_m[0] * 1e3,
                r.deflection_range_m[1] * 1e3, r.closed_form_deflection_m * 1e3
            ))
        }
        Some(Command::Conicity {
            pair,
            no_roll,
            json,
        }) => {
            let ws = pair.build(ContactMaterial::default())?;
            let out = conicity_with(&ws, no_roll);
            if json {
                return Ok(serde_json::to_string_pretty(&out)?);
            }
            let mut t = format!("{:>8} {:>8}\n", "ŷ [mm]", "tan γe");
            for (a, c) in out.amplitude_m.iter().zip(&out.conicity) {
                t.push_str(&format!("{:>8.1} {:>8.4}\n", a * 1e3, c));
            }
            Ok(t.trim_end().to_string())
        }
        None => crate::scenario::study::run_cli(None, &PathBuf::from("out"), None, false),
        Some(Command::Simulate {
            scenario,
            speed_kmh,
            out,
        }) => simulate(&scenario, speed_kmh, out),
        Some(Command::Study {
            study,
            out,
            shard,
            merge,
        }) => crate::scenario::study::run_cli(study.as_deref(), &out, shard.as_deref(), merge),
        Some(Command::Modes {
            urdf,
            contact_stiffness,
            contact_damping,
            vertical,
            json,
        }) => {
            let vehicle = VehicleModel::from_urdf_file(&urdf)?;
            let options = LinearModelOptions {
                contact_stiffness_n_per_m: contact_stiffness,
                contact_damping_n_s_per_m: contact_damping,
                held_axes: if vertical {
                    vec![Axis::X, Axis::Y, Axis::Roll, Axis::Yaw]
                } else {
                    Vec::new()
                },
                ..Default::default()
            };
            let model = LinearModel::new(&vehicle, &options)?;
            let modes = model.modes();
            if json {
                Ok(serde_json::to_string_pretty(&ModesOutput { modes })?)
            } else {
                let mut out = format!("{:>10} {:>8}  {}\n", "f [Hz]", "zeta", "mode");
                for m in &modes {
                    out.push_str(&format!(
                        "{:>10.4} {:>8.4}  {}\n",
                        m.frequency_hz, m.damping_ratio, m.label
                    ));
                }
                Ok(out.trim_end().to_string())
            }
        }
    }
}
