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
        check_positive("--load", a.load, MAX_WHEEL_LOAD_N, "N")?;
        check_range("--friction", a.friction, (0.0, MAX_FRICTION), "")?;
        check_range("--youngs", a.youngs, YOUNGS_MODULUS_PA, "Pa")?;
        for (name, v, ok) in [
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
            ws.loaded_contact(a.shift, a.yaw, a.load, a.speed).map_err(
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
}

impl PairArgs {
    /// Checks the values and builds the pair.
    pub fn build(
        &self,
        material: ContactMaterial,
    ) -> Result<WheelsetOnRails, Box<dyn std::error::Error>> {
        crate::limits::check_range("--radius", self.radius, crate::limits::WHEEL_RADIUS_M, "m")?;
        let wheel = WheelProfile::load(&self.wheel)?;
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
            [wheel.clone(), wheel],
            [self.radius, self.radius],
            self.flange_back,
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
