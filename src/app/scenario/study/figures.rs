//! The paper's static contact figures: the contact ellipse against lateral shift (Figs 14–17)
//! and the contact on a switch blade on elastic half-spaces (Figs 12–13).

use std::path::Path;

use super::{EllipsePoint, EllipseSpec, SwitchPressurePoint, SwitchPressureSpec};
use crate::app::output::plot::{line_chart, Series};
use crate::app::output::{side_name, write_atomic};
use crate::app::scenario::ScenarioError;
use crate::contact::quasi_static::WheelsetOnRails;
use crate::contact::{ContactMaterial, ContactModel};
use crate::profile::{RailProfile, WheelProfile};

/// The contact ellipse of the paper's Figs 14–17: S1002 on 60E1 1:40 under each load, at
/// lateral shifts −max … +max; writes `ellipse.csv` and `contact_ellipse.png` into `dir`.
pub fn ellipse_sweep(spec: &EllipseSpec, dir: &Path) -> Result<Vec<EllipsePoint>, ScenarioError> {
    crate::app::output::create_dir(dir)?;
    let pair = WheelsetOnRails::standard(0.43, ContactModel::new(ContactMaterial::default()))
        .map_err(|e| ScenarioError::Invalid {
            file: "[ellipse]".into(),
            line: 0,
            problem: format!("the wheelset does not fit the rails: {e}"),
            value: String::new(),
        })?;
    let n = (spec.shift_max_m / spec.shift_step_m).floor() as i64;
    let mut points = Vec::new();
    for &load in &spec.loads_n {
        for j in -n..=n {
            let y = j as f64 * spec.shift_step_m;
            // no equilibrium at this shift (a jump of the contact point): left out
            let Ok(c) = pair.loaded_contact(y, 0.0, load, 30.0) else {
                continue;
            };
            for (k, side) in crate::contact::geometry::Side::BOTH.into_iter().enumerate() {
                for (i, p) in c.patches[k].iter().enumerate() {
                    points.push(EllipsePoint {
                        load_n: load,
                        shift_m: y,
                        side: side_name(side).into(),
                        patch: i,
                        normal_force_n: p.normal_force_n,
                        a_m: p.hertz.a_m,
                        b_m: p.hertz.b_m,
                        p0_pa: p.hertz.p0_pa,
                        contact_angle_rad: p.point.contact_angle_rad,
                        y_track_m: p.point.y_track_m,
                    });
                }
            }
        }
    }
    let csv = ellipse_csv(&points);
    write_atomic(&dir.join("ellipse.csv"), csv.as_bytes())?;
    let lines = ellipse_lines(spec, &points);
    let series: Vec<Series<'_>> = lines
        .iter()
        .map(|(l, p)| Series {
            label: l,
            points: p,
        })
        .collect();
    line_chart(
        &dir.join("contact_ellipse.png"),
        "contact ellipse, left wheel (most loaded patch): S1002 on 60E1 1:40",
        "lateral shift of the wheelset [mm]",
        "semi-axis [mm]",
        &series,
    )?;
    Ok(points)
}

/// `ellipse.csv`: a row per point.
fn ellipse_csv(points: &[EllipsePoint]) -> String {
    let mut csv = String::from(
        "load_n,shift_m,side,patch,normal_force_n,a_m,b_m,p0_pa,contact_angle_rad,y_track_m\n",
    );
    for p in points {
        csv.push_str(&format!(
            "{},{:.6},{},{},{:.6e},{:.6e},{:.6e},{:.6e},{:.6e},{:.6e}\n",
            p.load_n,
            p.shift_m,
            p.side,
            p.patch,
            p.normal_force_n,
            p.a_m,
            p.b_m,
            p.p0_pa,
            p.contact_angle_rad,
            p.y_track_m
        ));
    }
    csv
}

/// The plot's lines: a and b of the left wheel's most loaded patch against the shift \[mm\], a
/// pair of lines per load.
fn ellipse_lines(spec: &EllipseSpec, points: &[EllipsePoint]) -> Vec<(String, Vec<(f64, f64)>)> {
    let mut lines: Vec<(String, Vec<(f64, f64)>)> = Vec::new();
    for &load in &spec.loads_n {
        let sel = |f: fn(&EllipsePoint) -> f64| -> Vec<(f64, f64)> {
            let mut out: Vec<(f64, f64)> = Vec::new();
            let mut best: Option<&EllipsePoint> = None;
            let left = points
                .iter()
                .filter(|p| p.load_n == load && p.side == "left");
            for p in left {
                match best {
                    Some(b) if b.shift_m == p.shift_m => {
                        if p.normal_force_n > b.normal_force_n {
                            best = Some(p);
                        }
                    }
                    _ => {
                        if let Some(b) = best {
                            out.push((b.shift_m * 1e3, f(b) * 1e3));
                        }
                        best = Some(p);
                    }
                }
            }
            if let Some(b) = best {
                out.push((b.shift_m * 1e3, f(b) * 1e3));
            }
            out
        };
        lines.push((format!("a, N = {:.0} kN", load / 1e3), sel(|p| p.a_m)));
        lines.push((format!("b, N = {:.0} kN", load / 1e3), sel(|p| p.b_m)));
    }
    lines
}

/// The paper's Figs 12–13: the contact of an S1002 wheel on a switch-blade section (cut from
/// 60E1 1:40 to `top_width_m`) on elastic half-spaces under each load; writes
/// `switch_pressure_<load>kN.png` into `dir`, and below the surface (R260 rail steel) the von
/// Mises section `switch_von_mises_<load>kN.png`, and the exact tangential solution's traction
/// map `switch_traction_<load>kN.png`.
pub fn switch_pressure(
    spec: &SwitchPressureSpec,
    dir: &Path,
) -> Result<Vec<SwitchPressurePoint>, ScenarioError> {
    use crate::contact::geometry::{Side, WheelsetPose};
    use crate::contact::normal::half_space::{solve_wheel, PressureOptions};
    crate::app::output::create_dir(dir)?;
    let bad = |problem: String| ScenarioError::Invalid {
        file: "[switch_pressure]".into(),
        line: 0,
        problem,
        value: String::new(),
    };
    let inc = (1.0f64 / 40.0).atan();
    let rail = RailProfile::e60e1().inclined_by(inc);
    let ws = WheelsetOnRails::asymmetric(
        [WheelProfile::s1002(), WheelProfile::s1002()],
        [0.43, 0.43],
        1.360,
        [rail.blade_section(spec.top_width_m), rail],
        1.435,
        ContactModel::new(ContactMaterial::default()),
    )
    .map_err(|e| bad(format!("the wheelset does not fit the rails: {e}")))?;
    let mut out = Vec::new();
    for &load in &spec.loads_n {
        let c = ws
            .loaded_contact(spec.shift_m, 0.0, load, 30.0)
            .map_err(|e| bad(format!("no contact at {load} N: {e}")))?;
        let pose = WheelsetPose::from_shift(spec.shift_m, c.z_m, c.roll_rad, 0.0);
        let solved = solve_wheel(
            &ws.wheel(Side::Left),
            &ws.rail(Side::Left),
            &pose,
            &c.patches[0],
            ws.model.e_star_pa(),
            spec.grid_m,
            &PressureOptions::default(),
        )
        .map_err(|e| bad(e.to_string()))?;
        let Some(s) = solved.first() else { continue };
        let name = format!("switch_pressure_{:.0}kN.png", load / 1e3);
        crate::app::output::plot::pressure_map(
            &dir.join(&name),
            &format!(
                "switch blade {:.0} mm wide, N = {:.1} kN: p max {:.0} MPa (Hertz {:.0} MPa)",
                spec.top_width_m * 1e3,
                s.solution.normal_force_n / 1e3,
                s.solution.p_max_pa / 1e6,
                s.hertz_p0_pa / 1e6
            ),
            &s.solution,
        )?;
        let sub = blade_subsurface(&ws, &c.patches[0], s, dir, load)
            .map_err(|e| bad(format!("subsurface stresses at {load} N: {e}")))?;
        let traction = format!("switch_traction_{:.0}kN.png", load / 1e3);
        let mut tangential = crate::app::output::assessment::tangential_output(
            &ws,
            &c.patches[0],
            s,
            Some(&dir.join(&traction)),
        )
        .map_err(|e| bad(format!("the exact tangential solution at {load} N: {e}")))?;
        tangential.map = Some(format!("contact_ellipse/{traction}"));
        out.push(SwitchPressurePoint {
            load_n: load,
            normal_force_n: s.solution.normal_force_n,
            area_m2: s.solution.area_m2,
            p_max_pa: s.solution.p_max_pa,
            hertz_p0_pa: s.hertz_p0_pa,
            hertz_area_m2: s.hertz_area_m2,
            map: format!("contact_ellipse/{name}"),
            subsurface: Some(sub),
            tangential: Some(tangential),
        });
    }
    Ok(out)
}

/// The blade's patch `s` (of the Hertz patches `hertz`) below the surface: R260 rail steel,
/// FASTSIM's traction on the half-space pressure; writes `switch_von_mises_<load>kN.png`.
fn blade_subsurface(
    ws: &WheelsetOnRails,
    hertz: &[crate::contact::Patch],
    s: &crate::contact::normal::half_space::PatchPressure,
    dir: &Path,
    load: f64,
) -> Result<crate::app::output::assessment::SubsurfacePatchOutput, Box<dyn std::error::Error>> {
    let p = &hertz[s.patches[0]];
    let m = ws.model.material();
    let traction = crate::contact::tangential::fastsim::on_half_space(
        &p.hertz,
        &p.creepage,
        &s.solution,
        ws.model.shear_pa(),
        m.poisson,
        m.friction,
    );
    let vm_name = format!("switch_von_mises_{:.0}kN.png", load / 1e3);
    let mut sub = crate::app::output::assessment::subsurface_output(
        s,
        &traction,
        ws.model.e_star_pa(),
        m.poisson,
        &crate::contact::subsurface::Steel::default(),
        Some(&dir.join(&vm_name)),
    )?;
    sub.von_mises_map = Some(format!("contact_ellipse/{vm_name}"));
    Ok(sub)
}
