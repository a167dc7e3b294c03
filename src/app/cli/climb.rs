//! `rapier-rail climb`: flange climb of one wheelset under a slowly growing lateral force.

use super::args::PairArgs;
use super::{CliResult, Format};
use crate::contact::quasi_static::climb::nadal_limit;
use crate::contact::quasi_static::{ClimbCase, ClimbState};
use crate::contact::{ContactMaterial, TangentialModel};

/// The arguments of `climb`.
#[derive(Debug, clap::Args)]
pub struct ClimbArgs {
    /// Wheelset and rails.
    #[command(flatten)]
    pub pair: PairArgs,
    /// Vertical load on each wheel (at each journal) \[N\].
    #[arg(long, value_name = "N")]
    pub load: f64,
    /// Angle of attack \[rad\]: the wheelset's yaw towards the left rail, against which the
    /// lateral force pushes it (positive: the flange leads).
    #[arg(long, value_name = "PSI", allow_negative_numbers = true)]
    pub yaw: f64,
    /// Coulomb friction coefficient of wheel and rail.
    #[arg(long, value_name = "MU")]
    pub friction: f64,
    /// Forward speed \[m/s\].
    #[arg(long, value_name = "M_PER_S", default_value_t = 5.0)]
    pub speed: f64,
    /// The lateral force stops growing here \[N\] (default: until the flange climbs).
    #[arg(long, value_name = "N")]
    pub max_force: Option<f64>,
}

/// JSON output of `climb` (contract: `climbed`, `y_q_at_climb`, `nadal_limit`,
/// `max_contact_angle_rad`, `lateral_force_at_climb_n`, `wheel_lift_m`).
#[derive(Debug, serde::Serialize)]
pub struct ClimbOutput {
    /// Whether the flange climbed below the force limit.
    pub climbed: bool,
    /// The flanging (left) wheel's Y/Q at the climb point (the largest lateral force).
    pub y_q_at_climb: f64,
    /// Nadal's limit (tan γ − μ)/(1 + μ tan γ) at the wheel's largest flange angle.
    pub nadal_limit: f64,
    /// The left wheel's largest contact angle up to the climb point \[rad\].
    pub max_contact_angle_rad: f64,
    /// The lateral force at the axle at the climb point \[N\].
    pub lateral_force_at_climb_n: f64,
    /// Lift of each wheel at the climb point, left and right \[m\].
    pub wheel_lift_m: [f64; 2],
    /// The wheel profile's largest flange angle \[rad\].
    pub max_flange_angle_rad: f64,
    /// Nadal's limit at `max_contact_angle_rad`, the largest contact angle reached (a yawed
    /// flange meets the rail at less than the profile's steepest angle).
    pub nadal_limit_at_contact: f64,
    /// The largest lateral force came where the right wheel unloaded (the wheelset tipped over
    /// it) before the flange climbed: `y_q_at_climb` is then a lower bound.
    pub tipped: bool,
    /// Lateral shift at the climb point \[m\].
    pub shift_at_climb_m: f64,
    /// The steady states of the path, by growing shift.
    pub path: Vec<ClimbState>,
}

/// `rapier-rail climb`: the climb test as a table or JSON.
pub fn climb(args: &ClimbArgs, format: Format) -> CliResult {
    let out = climb_output(args)?;
    if format == Format::Json {
        return Ok(serde_json::to_string_pretty(&out)?);
    }
    Ok(format!(
        "climbed: {}{}\nY/Q at climb {:.3} (Nadal's limit {:.3} at {:.1}°)\nlateral force at climb {:.0} N at shift {:.2} mm\nlargest contact angle {:.1}°\nwheel lift {:.2} / {:.2} mm",
        out.climbed,
        if out.tipped {
            " (the wheelset tipped over its right wheel first)"
        } else {
            ""
        },
        out.y_q_at_climb,
        out.nadal_limit,
        out.max_flange_angle_rad.to_degrees(),
        out.lateral_force_at_climb_n,
        out.shift_at_climb_m * 1e3,
        out.max_contact_angle_rad.to_degrees(),
        out.wheel_lift_m[0] * 1e3,
        out.wheel_lift_m[1] * 1e3
    ))
}

/// The climb test of `args` (checked as the command line checks them): what
/// `rapier-rail climb --json` prints, as data (the Python bindings' `climb`).
pub fn climb_output(args: &ClimbArgs) -> Result<ClimbOutput, Box<dyn std::error::Error>> {
    use crate::limits::{check_positive, check_range, MAX_FRICTION, MAX_WHEEL_LOAD_N};
    check_positive("--load", args.load, MAX_WHEEL_LOAD_N, "N")?;
    check_range("--friction", args.friction, (0.0, MAX_FRICTION), "")?;
    for (name, v, ok) in [
        ("--yaw", args.yaw, args.yaw.abs() < 0.1),
        ("--speed", args.speed, args.speed > 0.0),
        (
            "--max-force",
            args.max_force.unwrap_or(1.0),
            args.max_force.unwrap_or(1.0) > 0.0,
        ),
    ] {
        if !(v.is_finite() && ok) {
            return Err(format!("invalid {name} {v}").into());
        }
    }
    let material = ContactMaterial {
        friction: args.friction,
        ..Default::default()
    };
    let mut ws = args.pair.build(material)?;
    // FASTSIM: the flange contact spins hard (sin γ / r ≈ 2 /m), and the linear theory's
    // spin force saturated by Coulomb overstates the lateral friction there
    ws.model = ws.model.clone().with_tangential(TangentialModel::Fastsim {
        strips: 16,
        points: 16,
    });
    let case = ClimbCase {
        speed_m_s: args.speed,
        max_force_n: args.max_force.unwrap_or(f64::INFINITY),
        ..ClimbCase::new(args.load, args.yaw)
    };
    let c = ws.flange_climb(&case)?;
    let upto = c.max_contact_angle_rad();
    Ok(ClimbOutput {
        climbed: c.climbed,
        y_q_at_climb: c.peak.y_q,
        nadal_limit: c.nadal_limit,
        max_contact_angle_rad: upto,
        lateral_force_at_climb_n: c.peak.lateral_force_n,
        wheel_lift_m: c.peak.wheel_lift_m,
        max_flange_angle_rad: c.max_flange_angle_rad,
        nadal_limit_at_contact: nadal_limit(upto, args.friction),
        tipped: c.tipped,
        shift_at_climb_m: c.peak.shift_m,
        path: c.path,
    })
}
