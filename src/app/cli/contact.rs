//! `rapier-rail contact` and `rapier-rail profile`: one wheelset's loaded contact, and the
//! built-in profiles written out.

use std::path::Path;

use super::args::{ContactArgs, Patches};
use super::{CliResult, Format};
use crate::contact::Side;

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
    /// Longitudinal position of the contact point from the axle's station, positive ahead
    /// \[m\] (a yawed wheel's flange contact leads or trails its axle).
    pub x_track_m: f64,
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

/// `rapier-rail contact`: the loaded contact of one wheelset, as a table or JSON.
pub fn contact(args: &ContactArgs, format: Format) -> CliResult {
    let out = contact_output(args)?;
    if format == Format::Json {
        return Ok(serde_json::to_string_pretty(&out)?);
    }
    Ok(contact_table(&out))
}

/// The loaded contact of one wheelset (what `contact --json` prints, and the Python
/// binding's result), the values checked as on the command line.
pub fn contact_output(args: &ContactArgs) -> Result<ContactOutput, Box<dyn std::error::Error>> {
    let (_, c) = args.solve(Patches::AsAsked)?;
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
                    creepage_x: p.creepage.longitudinal,
                    creepage_y: p.creepage.lateral,
                    spin_1pm: p.creepage.spin_1pm,
                    creep_force_x_n: p.creep.fx_n,
                    creep_force_y_n: p.creep.fy_n,
                    spin_moment_nm: p.creep.mz_nm,
                    approach_m: p.hertz.approach_m,
                    force_track_n: p.force_n.to_array(),
                    x_track_m: p.point.x_track_m,
                })
                .collect(),
        })
        .collect();
    Ok(ContactOutput {
        wheels,
        axle_height_m: c.z_m,
        roll_rad: c.roll_rad,
    })
}

/// The table `contact` prints without `--json`.
fn contact_table(out: &ContactOutput) -> String {
    let mut t = format!(
        "axle height {:.6} m, roll {:.3e} rad\n{:>6} {:>9} {:>9} {:>8} {:>10} {:>7} {:>7} {:>8}\n",
        out.axle_height_m,
        out.roll_rad,
        "side",
        "y [mm]",
        "s [mm]",
        "γ [deg]",
        "N [N]",
        "a [mm]",
        "b [mm]",
        "p0 [MPa]"
    );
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
    t.trim_end().to_string()
}

/// `rapier-rail profile NAME --out FILE`: a built-in profile as a plain y–z file.
pub fn profile(name: &str, out: &Path) -> CliResult {
    use crate::profile::{files::write_plain, FileKind, RailProfile, WheelProfile};
    let up = name.to_ascii_uppercase();
    let io = |e: std::io::Error| format!("{}: cannot write: {e}", out.display());
    if up == "60E1" || up == "UIC60" {
        let r = RailProfile::load(name)?;
        write_plain(out, FileKind::Rail, &r.name, &r.curve, 1).map_err(io)?;
    } else {
        let w = WheelProfile::load(name)?;
        write_plain(out, FileKind::Wheel, &w.name, &w.curve, 1).map_err(io)?;
    }
    Ok(format!("wrote {}", out.display()))
}
