//! The arguments `contact`, `pressure` and `conicity` share: the wheelset, its rails and the
//! load case.

use crate::contact::quasi_static::{LoadedContact, WheelsetOnRails};
use crate::contact::{ConformalContact, ContactMaterial, ContactModel, PatchModel};
use crate::profile::{RailProfile, WheelProfile};

/// Which patches a command's contact solve uses.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Patches {
    /// As `--zones` says.
    AsAsked,
    /// The classic point search whatever `--zones` says (`pressure` compares with its Hertz
    /// patches).
    Points,
}

/// The load case of `contact` and `pressure`.
#[derive(Debug, clap::Args)]
pub struct ContactArgs {
    /// Wheelset and rails.
    #[command(flatten)]
    pub pair: PairArgs,
    /// Vertical load on each wheel \[N\] (the wheelset's height and roll are solved so that
    /// both wheels carry it); with `--vehicle` and without it, the vehicle's static wheel load
    /// on that wheelset (the mean of its two wheels').
    #[arg(long, value_name = "N", required_unless_present = "vehicle")]
    pub load: Option<f64>,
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
    /// Forward speed [m/s]; the wheelset rolls at speed / radius unless `--pitch-velocity`.
    #[arg(long, value_name = "M_PER_S", default_value_t = 30.0)]
    pub speed: f64,
    /// The wheelset's rotation rate about its axle [rad/s], positive rolling forward (default
    /// speed / radius: free rolling at the nominal radius); another rate is traction or
    /// braking, as rig tests and benchmarks prescribe it.
    #[arg(long, value_name = "RAD_S", allow_negative_numbers = true)]
    pub pitch_velocity: Option<f64>,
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
    /// Checks the values, builds the pair and solves the loaded contact with the patches
    /// `patches` asks for.
    pub fn solve(
        &self,
        patches: Patches,
    ) -> Result<(WheelsetOnRails, LoadedContact), Box<dyn std::error::Error>> {
        let a = self;
        use crate::limits::{
            check_positive, check_range, MAX_FRICTION, MAX_WHEEL_LOAD_N, YOUNGS_MODULUS_PA,
        };
        let from_vehicle = a.pair.vehicle_wheelset()?;
        let load = match (a.load, &from_vehicle) {
            (Some(l), _) => l,
            (None, Some(v)) => v.static_wheel_load_n,
            (None, None) => return Err("give --load N (or --vehicle FILE.urdf)".into()),
        };
        check_positive("--load", load, MAX_WHEEL_LOAD_N, "N")?;
        check_range("--friction", a.friction, (0.0, MAX_FRICTION), "")?;
        check_range("--youngs", a.youngs, YOUNGS_MODULUS_PA, "Pa")?;
        for (name, v, ok) in [
            ("--poisson", a.poisson, (0.0..0.5).contains(&a.poisson)),
            ("--speed", a.speed, true),
            ("--shift", a.shift, a.shift.abs() < 0.05),
            ("--yaw", a.yaw, a.yaw.abs() < 0.1),
            (
                "--pitch-velocity",
                a.pitch_velocity.unwrap_or(0.0),
                a.pitch_velocity.unwrap_or(0.0).abs() <= MAX_PITCH_VELOCITY_RAD_S,
            ),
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
        let mut ws = a
            .pair
            .build_with(material, from_vehicle.as_ref())?
            .with_pitch_velocity(a.pitch_velocity);
        let zones = a.zones && patches == Patches::AsAsked;
        ws.model = ws
            .model
            .clone()
            .with_conformal(a.conformal.then(ConformalContact::default))
            .with_patches(if zones {
                PatchModel::Zones
            } else {
                PatchModel::Points
            });
        let c =
            ws.loaded_contact(a.shift, a.yaw, load, a.speed).map_err(
                |e| -> Box<dyn std::error::Error> {
                    match e {
                        // at the flange the points' minima jump: a zone's patch moves smoothly
                        crate::contact::quasi_static::EquilibriumError::NoConvergence {
                            ..
                        } if !zones => format!(
                            "{e}; try --zones (one patch per interpenetration zone, as the time \
                             simulation takes it, continuous where the points' minima jump)"
                        )
                        .into(),
                        e => e.into(),
                    }
                },
            )?;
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
    /// The rails and the gauge.
    #[command(flatten)]
    pub rails: RailArgs,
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
    /// Take the wheels of this vehicle file's wheelset `--wheelset`: its wheel profile,
    /// nominal rolling radius and flange-back distance (instead of `--wheel`, `--radius` and
    /// `--flange-back`) and, for `contact` and `pressure` without `--load`, its static wheel
    /// load.
    #[arg(long, value_name = "FILE.urdf")]
    pub vehicle: Option<std::path::PathBuf>,
    /// Which wheelset of `--vehicle`, 1-based in the file's order.
    #[arg(long, value_name = "I", default_value_t = 1)]
    pub wheelset: usize,
}

/// The largest `--pitch-velocity` \[rad/s\]: a 0.3 m wheel at 400 km/h turns at 370 rad/s.
pub const MAX_PITCH_VELOCITY_RAD_S: f64 = 1000.0;

/// A vehicle's wheelset as `--vehicle` takes it.
#[derive(Clone, Debug)]
pub struct VehicleWheelset {
    /// Wheel profile (a built-in name or a file path).
    pub wheel_profile: String,
    /// Nominal rolling radius \[m\].
    pub radius_m: f64,
    /// Flange-back distance \[m\].
    pub flange_back_m: f64,
    /// Static wheel load, the mean of the wheelset's two wheels' \[N\].
    pub static_wheel_load_n: f64,
    /// The profile as read with the vehicle file (None for a built-in name).
    pub profile: Option<std::sync::Arc<WheelProfile>>,
}

impl PairArgs {
    /// The wheelset of `--vehicle` (None without it).
    pub fn vehicle_wheelset(&self) -> Result<Option<VehicleWheelset>, Box<dyn std::error::Error>> {
        let Some(file) = &self.vehicle else {
            return Ok(None);
        };
        let vehicle = crate::vehicle::VehicleModel::from_urdf_file(file)?;
        let n = vehicle.wheelsets.len();
        let i = self.wheelset;
        let Some(ws) = i.checked_sub(1).and_then(|k| vehicle.wheelsets.get(k)) else {
            return Err(format!(
                "invalid --wheelset {i}: {} has {n} wheelsets (1 … {n})",
                file.display()
            )
            .into());
        };
        let model = crate::analytical::LinearModel::new(
            &vehicle,
            &crate::analytical::LinearModelOptions::default(),
        )?;
        let (l, r) = model.static_wheel_loads_n[i - 1];
        Ok(Some(VehicleWheelset {
            wheel_profile: ws.wheel_profile.clone(),
            radius_m: ws.nominal_rolling_radius_m,
            flange_back_m: ws.flange_back_distance_m,
            static_wheel_load_n: 0.5 * (l + r),
            profile: vehicle.wheel_profiles.get(&ws.wheel_profile).cloned(),
        }))
    }

    /// Checks the values and builds the pair.
    pub fn build(
        &self,
        material: ContactMaterial,
    ) -> Result<WheelsetOnRails, Box<dyn std::error::Error>> {
        self.build_with(material, self.vehicle_wheelset()?.as_ref())
    }

    /// [`PairArgs::build`] with `--vehicle`'s wheelset already read.
    fn build_with(
        &self,
        material: ContactMaterial,
        from_vehicle: Option<&VehicleWheelset>,
    ) -> Result<WheelsetOnRails, Box<dyn std::error::Error>> {
        let (wheel_name, radius, flange_back) = match from_vehicle {
            Some(v) => (v.wheel_profile.as_str(), v.radius_m, v.flange_back_m),
            None => (self.wheel.as_str(), self.radius, self.flange_back),
        };
        crate::limits::check_range("--radius", radius, crate::limits::WHEEL_RADIUS_M, "m")?;
        let wheel = match from_vehicle.and_then(|v| v.profile.clone()) {
            Some(p) => p,
            None => std::sync::Arc::new(WheelProfile::load(wheel_name)?),
        };
        let rail = self.rails.laid()?;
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
            [(*wheel).clone(), (*wheel).clone()],
            [radius, radius],
            flange_back,
            [left, rail],
            self.rails.gauge,
            ContactModel::new(material),
        )?)
    }
}

/// The rails of `contact`, `conicity`, `climb`, `modes --speed-kmh` and `critical-speed`.
#[derive(Debug, clap::Args)]
pub struct RailArgs {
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
}

impl RailArgs {
    /// The rail profile laid at its inclination; a bad inclination or gauge names its option.
    pub fn laid(&self) -> Result<RailProfile, Box<dyn std::error::Error>> {
        let inclination = self.rail_inclination;
        crate::limits::check_rail_inclination("--rail-inclination", inclination)?;
        if !(self.gauge.is_finite() && self.gauge > 0.0) {
            return Err(format!("invalid --gauge {}", self.gauge).into());
        }
        let angle = if inclination > 0.0 {
            (1.0 / inclination).atan()
        } else {
            0.0
        };
        Ok(RailProfile::load(&self.rail)?.inclined_by(angle))
    }
}
