//! The switch panel of a turnout: stock rail and switch rail (blade) on the side where the
//! wheel passes from one to the other.
//!
//! Geometry, in the local frame of the route the vehicle takes (x from the switch toe): the
//! closed blade lies at the running rail's place, its top cut from the rail head to the top
//! width w(x) (measured from the gauge point towards the field side) and lowered by h(x)
//! (see [`RailProfile::blade_section`]); the stock rail it lies against bends away from the
//! route: by x²/2R on the diverging route (the straight stock rail seen from the curve), and
//! likewise on the through route (the curved stock rail seen from the straight). So on either
//! route one wheel — the right one on the diverging route of a left-hand turnout, the left one
//! on its through route — runs first on the stock rail, then on both, then on the blade; the
//! other wheel runs on its stock rail with the open blade out of reach.
//!
//! Vertically and laterally the stock rail and the closed blade are taken as one beam (they
//! bear on the same slide plates and on each other): E I(x) and m(x) are the stock rail's plus
//! the blade's from the blade table, up to where the stock rail has moved 60 mm away; beyond,
//! the switch (closure) rail alone.
//!
//! Blade sections of different widths are tabulated every 0.5 mm and blended linearly, so
//! the running surface varies continuously along the blade.

use super::alignment::{Direction, Segment};
use super::beam::{Section, SectionTable};
use crate::profile::RailProfile;

/// The route through the turnout.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Deserialize, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Route {
    /// Straight on.
    Through,
    /// Onto the turnout curve.
    #[default]
    Diverging,
}

/// One station of the switch blade (the `[[turnout.blade]]` rows of a track file).
#[derive(Clone, Copy, Debug, PartialEq, serde::Deserialize, serde::Serialize)]
#[serde(deny_unknown_fields)]
pub struct BladeRow {
    /// Distance from the switch toe \[m\].
    pub x_m: f64,
    /// Top width from the gauge point towards the field side \[m\].
    pub top_width_m: f64,
    /// How far the cut head is lowered below the rail's \[m\].
    pub lowering_m: f64,
    /// The blade's vertical bending stiffness [N·m²].
    pub ei_vertical_n_m2: f64,
    /// The blade's lateral bending stiffness [N·m²].
    pub ei_lateral_n_m2: f64,
    /// The blade's mass [kg/m].
    pub mass_kg_per_m: f64,
}

/// The `[turnout]` table of a track file.
#[derive(Clone, Debug, PartialEq, serde::Deserialize, serde::Serialize)]
#[serde(deny_unknown_fields)]
pub struct TurnoutSpec {
    /// Station of the switch toe \[m\].
    pub toe_m: f64,
    /// Radius of the diverging route \[m\].
    pub radius_m: f64,
    /// Where the diverging route turns: `left` (a left-hand turnout) or `right`.
    #[serde(default)]
    pub hand: Direction,
    /// The route taken.
    #[serde(default)]
    pub route: Route,
    /// Length of the turnout curve modelled on the diverging route \[m\].
    #[serde(default = "default_curve_length")]
    pub curve_length_m: f64,
    /// The blade, from its toe (increasing stations; beyond the last row the blade is the
    /// last row's section).
    #[serde(rename = "blade")]
    pub blade: Vec<BladeRow>,
}

fn default_curve_length() -> f64 {
    100.0
}

/// Offset of the stock rail beyond which it can no longer touch the wheel \[m\].
pub const STOCK_REACH_M: f64 = 0.06;

/// A turnout's problem: the field and what is wrong with it.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("turnout: {name} = {value} ({problem})")]
pub struct TurnoutError {
    /// The key as in the track file.
    pub name: String,
    /// Its value.
    pub value: f64,
    /// What is wrong.
    pub problem: &'static str,
}

/// The switch panel on the route taken (see the module documentation).
#[derive(Clone, Debug)]
pub struct Turnout {
    /// The specification.
    pub spec: TurnoutSpec,
    /// The rail (0 left, 1 right) on which the wheel passes from the stock rail to the blade.
    pub transfer_rail: usize,
    /// Blade sections: (top width \[m\], profile), every 0.5 mm of width.
    sections: Vec<(f64, RailProfile)>,
}

/// The switch panel at one station, on the transfer side.
#[derive(Clone, Copy, Debug)]
pub struct PanelAt<'a> {
    /// How far the stock rail lies outwards of the running rail's place \[m\] (`None` once out of
    /// reach: the blade is the running rail).
    pub stock_offset_m: Option<f64>,
    /// The blade section: two tabulated sections, the weight of the second, and the lowering.
    pub blade: (&'a RailProfile, &'a RailProfile, f64, f64),
}

impl TurnoutSpec {
    /// Checks every value of the specification.
    fn check(&self) -> Result<(), TurnoutError> {
        let err = |name: String, value: f64, problem| {
            Err(TurnoutError {
                name,
                value,
                problem,
            })
        };
        if !(self.toe_m.is_finite()) {
            return err("toe_m".into(), self.toe_m, "must be finite");
        }
        if !(self.radius_m.is_finite() && self.radius_m > 50.0) {
            return err("radius_m".into(), self.radius_m, "must be above 50 m");
        }
        if !(self.curve_length_m.is_finite() && self.curve_length_m > 0.0) {
            return err(
                "curve_length_m".into(),
                self.curve_length_m,
                "must be positive",
            );
        }
        if self.blade.is_empty() || self.blade.len() > 10_000 {
            return err(
                "blade".into(),
                self.blade.len() as f64,
                "needs 1 to 10 000 [[turnout.blade]] rows",
            );
        }
        let mut last = f64::NEG_INFINITY;
        for (i, b) in self.blade.iter().enumerate() {
            if !(b.x_m.is_finite() && b.x_m > last && b.x_m >= 0.0) {
                return err(
                    format!("blade[{i}].x_m"),
                    b.x_m,
                    "stations must be ≥ 0 and increase",
                );
            }
            last = b.x_m;
            for (name, v, ok) in [
                (
                    "top_width_m",
                    b.top_width_m,
                    b.top_width_m >= 0.0 && b.top_width_m < 0.2,
                ),
                (
                    "lowering_m",
                    b.lowering_m,
                    b.lowering_m >= 0.0 && b.lowering_m < 0.05,
                ),
                (
                    "ei_vertical_n_m2",
                    b.ei_vertical_n_m2,
                    b.ei_vertical_n_m2 > 0.0,
                ),
                (
                    "ei_lateral_n_m2",
                    b.ei_lateral_n_m2,
                    b.ei_lateral_n_m2 > 0.0,
                ),
                ("mass_kg_per_m", b.mass_kg_per_m, b.mass_kg_per_m > 0.0),
            ] {
                if !(v.is_finite() && ok) {
                    return err(format!("blade[{i}].{name}"), v, "out of range");
                }
            }
        }
        Ok(())
    }
}

/// Width step of the tabulated blade sections \[m\].
const SECTION_STEP_M: f64 = 5e-4;

impl Turnout {
    /// Checks the specification and tabulates the blade sections cut from `rail` (the rail as
    /// laid on the transfer side).
    pub fn new(spec: TurnoutSpec, rail: &RailProfile) -> Result<Self, TurnoutError> {
        spec.check()?;
        // the transfer side: the blade closed on the side away from the turn (diverging) or
        // towards it (through)
        let turns_left = spec.hand == Direction::Left;
        let transfer_rail = match (spec.route, turns_left) {
            (Route::Diverging, true) | (Route::Through, false) => 1,
            _ => 0,
        };
        let widest = spec.blade.iter().map(|b| b.top_width_m).fold(0.0, f64::max);
        let n = (widest / SECTION_STEP_M).ceil() as usize + 1;
        let sections = (0..=n)
            .map(|i| {
                let w = i as f64 * SECTION_STEP_M;
                (w, rail.blade_section(w))
            })
            .collect();
        Ok(Turnout {
            spec,
            transfer_rail,
            sections,
        })
    }

    /// The alignment of the diverging route: straight to the toe, the turnout curve (no cant),
    /// then straight on (the through route is the file's own alignment).
    pub fn diverging_segments(spec: &TurnoutSpec) -> Vec<Segment> {
        vec![
            Segment::Straight {
                length_m: spec.toe_m.max(1e-3),
            },
            Segment::Curve {
                length_m: spec.curve_length_m.max(1e-3),
                radius_m: spec.radius_m,
                direction: spec.hand,
                cant_m: 0.0,
            },
            Segment::Straight { length_m: 1e4 },
        ]
    }

    /// The blade row values at distance `d` from the toe (linear between rows, constant
    /// beyond).
    fn blade_row(&self, d: f64) -> BladeRow {
        let rows = &self.spec.blade;
        let i = rows.partition_point(|r| r.x_m <= d);
        if i == 0 {
            return rows[0];
        }
        if i >= rows.len() {
            return rows[rows.len() - 1];
        }
        let (a, b) = (rows[i - 1], rows[i]);
        let t = (d - a.x_m) / (b.x_m - a.x_m);
        let l = |p: f64, q: f64| p + t * (q - p);
        BladeRow {
            x_m: d,
            top_width_m: l(a.top_width_m, b.top_width_m),
            lowering_m: l(a.lowering_m, b.lowering_m),
            ei_vertical_n_m2: l(a.ei_vertical_n_m2, b.ei_vertical_n_m2),
            ei_lateral_n_m2: l(a.ei_lateral_n_m2, b.ei_lateral_n_m2),
            mass_kg_per_m: l(a.mass_kg_per_m, b.mass_kg_per_m),
        }
    }

    /// Outward offset of the stock rail at distance `d` ≥ 0 from the toe \[m\].
    pub fn stock_offset_m(&self, d: f64) -> f64 {
        let d = d.max(0.0);
        d * d / (2.0 * self.spec.radius_m)
    }

    /// Distance from the toe at which the stock rail is out of reach \[m\].
    pub fn stock_out_of_reach_m(&self) -> f64 {
        (2.0 * self.spec.radius_m * STOCK_REACH_M).sqrt()
    }

    /// Top width of the blade at distance `d` from the toe \[m\].
    pub fn top_width_m(&self, d: f64) -> f64 {
        self.blade_row(d).top_width_m
    }

    /// The switch panel at station `s` (None before the toe).
    pub fn at(&self, s: f64) -> Option<PanelAt<'_>> {
        let d = s - self.spec.toe_m;
        if d < 0.0 {
            return None;
        }
        let row = self.blade_row(d);
        let u = (row.top_width_m / SECTION_STEP_M).clamp(0.0, (self.sections.len() - 1) as f64);
        let i = (u as usize).min(self.sections.len().saturating_sub(2));
        let j = (i + 1).min(self.sections.len() - 1);
        let offset = self.stock_offset_m(d);
        Some(PanelAt {
            stock_offset_m: (offset < STOCK_REACH_M).then_some(offset),
            blade: (
                &self.sections[i].1,
                &self.sections[j].1,
                u - i as f64,
                row.lowering_m,
            ),
        })
    }

    /// Rail sections of the transfer side's beam (vertical, lateral): the stock rail `stock`
    /// (vertical and lateral E I, mass) alone before the toe, stock rail plus blade to where
    /// the stock rail is out of reach, then over 1 m down to the switch rail alone (the last
    /// blade row's section).
    pub fn beam_sections(
        &self,
        stock_ei_vertical: f64,
        stock_ei_lateral: f64,
        stock_mass: f64,
    ) -> (SectionTable, SectionTable) {
        let toe = self.spec.toe_m;
        let sep = self.stock_out_of_reach_m();
        let mut xs = vec![toe - 1e-3];
        let mut rows = vec![(stock_ei_vertical, stock_ei_lateral, stock_mass)];
        let mut stations: Vec<f64> = self
            .spec
            .blade
            .iter()
            .map(|b| b.x_m)
            .filter(|&x| x < sep)
            .collect();
        stations.push(sep);
        for d in stations {
            let b = self.blade_row(d);
            xs.push(toe + d);
            rows.push((
                stock_ei_vertical + b.ei_vertical_n_m2,
                stock_ei_lateral + b.ei_lateral_n_m2,
                stock_mass + b.mass_kg_per_m,
            ));
        }
        let end = self.blade_row(sep + 1.0);
        xs.push(toe + sep + 1.0);
        rows.push((end.ei_vertical_n_m2, end.ei_lateral_n_m2, end.mass_kg_per_m));
        let v = rows
            .iter()
            .map(|r| Section {
                ei_n_m2: r.0,
                mass_per_m_kg: r.2,
            })
            .collect();
        let l = rows
            .iter()
            .map(|r| Section {
                ei_n_m2: r.1,
                mass_per_m_kg: r.2,
            })
            .collect();
        (
            SectionTable {
                x_m: xs.clone(),
                sections: v,
            },
            SectionTable {
                x_m: xs,
                sections: l,
            },
        )
    }
}
