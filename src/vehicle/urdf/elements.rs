//! The `<rail:suspension>` elements: each one's ends, attachment and axes, and along each axis
//! its stiffness, damping, bump stop and characteristics.

use std::collections::HashMap;

use rapier3d_f64::math::{Pose, Rotation, Vector};

use super::{quoted, rotation_from_rpy, Ctx, Index};
use crate::suspension::{
    AntiRollBar, BumpStop, Characteristic, FrictionForce, FrictionSpec, SeriesDamper, SpringDamper,
};
use crate::vehicle::{BodyModel, VehicleError};

/// What a `<rail:suspension>` gives along its three axes.
#[derive(Default)]
struct ElementAxes {
    k: [f64; 3],
    c: [f64; 3],
    stops: [Option<BumpStop>; 3],
    tables: [Option<Characteristic>; 3],
    dtables: [Option<Characteristic>; 3],
    series: [Option<SeriesDamper>; 3],
    friction: [Option<FrictionSpec>; 3],
}

impl<'a, 'i> Ctx<'a, 'i> {
    /// A `<rail:suspension>`'s bump stop along `axis`: `stop_<axis>` (free play either side
    /// \[m\]) and `kstop_<axis>` (its stiffness [N/m]), both or neither.
    fn bump_stop(
        &self,
        node: roxmltree::Node,
        axis: &str,
        ctx: &str,
    ) -> Result<Option<BumpStop>, VehicleError> {
        let (play, stiff) = (format!("stop_{axis}"), format!("kstop_{axis}"));
        match (node.has_attribute(play.as_str()), node.has_attribute(stiff.as_str())) {
            (false, false) => Ok(None),
            (true, true) => Ok(Some(BumpStop {
                clearance_m: self.nonneg_attr(node, &play, ctx, None)?,
                stiffness_n_per_m: self.positive_attr(node, &stiff, ctx)?,
            })),
            _ => Err(self.invalid(
                node,
                ctx,
                axis,
                format!("a bump stop needs both `{play}` (its free play [m]) and `{stiff}` (its stiffness [N/m])"),
            )),
        }
    }

    /// A `<rail:suspension>`'s stiffness, damping, stops and characteristics along x, y, z.
    fn element_axes(
        &self,
        node: roxmltree::Node,
        ctx: &str,
        names: &[&str],
    ) -> Result<ElementAxes, VehicleError> {
        let mut a = ElementAxes::default();
        for (i, axis) in ["x", "y", "z"].into_iter().enumerate() {
            a.tables[i] =
                self.characteristic(node, &format!("table_{axis}"), &format!("k{axis}"), ctx)?;
            a.dtables[i] =
                self.characteristic(node, &format!("dtable_{axis}"), &format!("c{axis}"), ctx)?;
            a.k[i] = match &a.tables[i] {
                Some(t) => t.slope_at_zero(),
                None => self.nonneg_attr(node, &format!("k{axis}"), ctx, None)?,
            };
            a.c[i] = match &a.dtables[i] {
                Some(t) => t.slope_at_zero(),
                None => self.nonneg_attr(node, &format!("c{axis}"), ctx, Some(0.0))?,
            };
            a.stops[i] = self.bump_stop(node, axis, ctx)?;
            a.series[i] = self.series_damper(node, axis, &a, i, ctx)?;
            if a.series[i].is_some() {
                a.c[i] = 0.0; // the damping is the series damper's
            }
            a.friction[i] = self.friction_spec(node, axis, names, ctx)?;
        }
        Ok(a)
    }

    /// A `<rail:suspension>`'s series damper along `axis`: `kseries_<axis>` [N/m] puts the
    /// axis's linear damper `c<axis>` behind that stiffness (a damper with its end bushes).
    fn series_damper(
        &self,
        node: roxmltree::Node,
        axis: &str,
        a: &ElementAxes,
        i: usize,
        ctx: &str,
    ) -> Result<Option<SeriesDamper>, VehicleError> {
        let attr = format!("kseries_{axis}");
        if !node.has_attribute(attr.as_str()) {
            return Ok(None);
        }
        let k = self.positive_attr(node, &attr, ctx)?;
        if a.dtables[i].is_some() || a.c[i] <= 0.0 {
            return Err(self.invalid(
                node,
                ctx,
                k,
                format!("`{attr}` puts the linear damper `c{axis}` behind a stiffness: give `c{axis}` > 0 (not `dtable_{axis}`)"),
            ));
        }
        Ok(Some(SeriesDamper {
            stiffness_n_per_m: k,
            damping_n_s_per_m: a.c[i],
        }))
    }

    /// A `<rail:suspension>`'s friction element along `axis`: `friction_<axis>` \[N\], or
    /// `mu_<axis>` with `normal_<axis>="element:axis"` (μ times that element's static preload
    /// along that axis), and optionally `kstick_<axis>` [N/m].
    fn friction_spec(
        &self,
        node: roxmltree::Node,
        axis: &str,
        names: &[&str],
        ctx: &str,
    ) -> Result<Option<FrictionSpec>, VehicleError> {
        let (given, mu, normal, stick) = (
            format!("friction_{axis}"),
            format!("mu_{axis}"),
            format!("normal_{axis}"),
            format!("kstick_{axis}"),
        );
        let has = |a: &str| node.has_attribute(a);
        let force = match (has(&given), has(&mu), has(&normal)) {
            (false, false, false) => {
                if has(&stick) {
                    return Err(self.invalid(node, ctx, axis, format!("`{stick}` without a friction force: give `{given}` or `{mu}` and `{normal}`")));
                }
                return Ok(None);
            }
            (true, false, false) => {
                FrictionForce::Given(self.nonneg_attr(node, &given, ctx, None)?)
            }
            (false, true, true) => {
                let text = self.attr(node, &normal, ctx)?;
                let bad = |why: &str| self.invalid(node, ctx, text, format!("`{normal}`: {why}"));
                let (name, ax) = text
                    .split_once(':')
                    .ok_or_else(|| bad("give element:axis, e.g. primary_1_left:z"))?;
                let element = names
                    .iter()
                    .position(|n| *n == name)
                    .ok_or_else(|| bad("no rail:suspension of that name"))?;
                let axis = ["x", "y", "z"]
                    .iter()
                    .position(|a| *a == ax)
                    .ok_or_else(|| bad("the axis must be x, y or z"))?;
                FrictionForce::FromPreload {
                    mu: self.nonneg_attr(node, &mu, ctx, None)?,
                    element,
                    axis,
                }
            }
            _ => {
                return Err(self.invalid(node, ctx, axis, format!("a friction element needs `{given}` [N], or `{mu}` and `{normal}` (element:axis), not both")));
            }
        };
        let stick_stiffness_n_per_m = if has(&stick) {
            Some(self.positive_attr(node, &stick, ctx)?)
        } else {
            None
        };
        Ok(Some(FrictionSpec {
            force,
            stick_stiffness_n_per_m,
        }))
    }

    /// A `<rail:suspension>`'s characteristic `attr` ("x:f x:f …", deflection \[m\] or rate [m/s]
    /// against force \[N\]) replacing the linear coefficient `linear` (not both).
    fn characteristic(
        &self,
        node: roxmltree::Node,
        attr: &str,
        linear: &str,
        ctx: &str,
    ) -> Result<Option<Characteristic>, VehicleError> {
        let Some(text) = node.attribute(attr) else {
            return Ok(None);
        };
        if node.has_attribute(linear) {
            return Err(self.invalid(
                node,
                ctx,
                text,
                format!("give `{attr}` or `{linear}`, not both"),
            ));
        }
        let bad = |why: String| self.invalid(node, ctx, text, format!("`{attr}`: {why}"));
        let mut points = Vec::new();
        for pair in text
            .split([' ', ',', ';', '\n', '\t'])
            .filter(|p| !p.is_empty())
        {
            let (a, b) = pair
                .split_once(':')
                .ok_or_else(|| bad(format!("`{pair}` is not x:force")))?;
            let parse = |v: &str| {
                v.trim()
                    .parse::<f64>()
                    .map_err(|_| bad(format!("`{v}` is not a number")))
            };
            points.push((parse(a)?, parse(b)?));
        }
        Characteristic::new(points).map(Some).map_err(bad)
    }

    /// An element's parent and child bodies, and its `xyz` and `rpy` (in the parent link's
    /// frame) as the attachment point and axes in the parent body's frame.
    fn element_frame(
        &self,
        node: roxmltree::Node,
        ctx: &str,
        bodies: &[BodyModel],
        body_of_link: &HashMap<String, usize>,
        poses: &HashMap<&str, Pose>,
    ) -> Result<([usize; 2], Vector, Rotation), VehicleError> {
        let mut ends = [0usize; 2];
        let mut link_pose = Pose::IDENTITY;
        for (k, end) in ["parent", "child"].into_iter().enumerate() {
            let link = self.attr(node, end, ctx)?;
            let Some(&b) = body_of_link.get(link) else {
                return Err(self.invalid(node, ctx, link, format!("unknown link as {end}")));
            };
            ends[k] = b;
            if k == 0 {
                link_pose = poses[bodies[b].name.as_str()].inverse() * poses[link];
            }
        }
        if ends[0] == ends[1] {
            return Err(self.invalid(
                node,
                ctx,
                &bodies[ends[0]].name,
                "parent and child are the same rigid body",
            ));
        }
        let xyz = self.vec3_attr(node, "xyz", ctx, None)?;
        let rpy = self.vec3_attr(node, "rpy", ctx, Some(Vector::ZERO))?;
        Ok((
            ends,
            link_pose.transform_point(xyz),
            link_pose.rotation * rotation_from_rpy(rpy),
        ))
    }

    /// The `<rail:anti_roll_bar>` elements (names unique among them and the suspensions).
    pub(super) fn anti_roll_bars(
        &self,
        index: &Index<'a, 'i>,
        bodies: &[BodyModel],
        body_of_link: &HashMap<String, usize>,
        poses: &HashMap<&str, Pose>,
        suspensions: &[SpringDamper],
    ) -> Result<Vec<AntiRollBar>, VehicleError> {
        let mut bars: Vec<AntiRollBar> = Vec::new();
        for node in &index.anti_roll_bars {
            let name = self.attr(*node, "name", "")?.to_string();
            let ctx = quoted("anti_roll_bar", &name);
            if bars.iter().any(|b| b.name == name) || suspensions.iter().any(|s| s.name == name) {
                return Err(self.invalid(*node, &ctx, &name, "duplicate element name"));
            }
            let (ends, centre, axes) =
                self.element_frame(*node, &ctx, bodies, body_of_link, poses)?;
            bars.push(AntiRollBar {
                name,
                parent: ends[0],
                child: ends[1],
                centre_parent_m: centre,
                axes_parent: axes,
                half_span_m: self.positive_attr(*node, "half_span", &ctx)?,
                roll_stiffness_nm_per_rad: self.positive_attr(*node, "roll_stiffness", &ctx)?,
                line: self.line(*node),
            });
        }
        Ok(bars)
    }

    /// The `<rail:suspension>` elements.
    pub(super) fn suspensions(
        &self,
        index: &Index<'a, 'i>,
        bodies: &[BodyModel],
        body_of_link: &HashMap<String, usize>,
        poses: &HashMap<&str, Pose>,
    ) -> Result<Vec<SpringDamper>, VehicleError> {
        let mut suspensions: Vec<SpringDamper> = Vec::new();
        let names: Vec<&str> = index
            .suspensions
            .iter()
            .map(|n| n.attribute("name").unwrap_or(""))
            .collect();
        for node in &index.suspensions {
            let name = self.attr(*node, "name", "")?.to_string();
            let ctx = quoted("suspension", &name);
            if suspensions.iter().any(|s| s.name == name) {
                return Err(self.invalid(*node, &ctx, &name, "duplicate suspension name"));
            }
            let (ends, attachment, rotation) =
                self.element_frame(*node, &ctx, bodies, body_of_link, poses)?;
            let axes = self.element_axes(*node, &ctx, &names)?;
            suspensions.push(SpringDamper {
                name,
                parent: ends[0],
                child: ends[1],
                attachment_parent_m: attachment,
                axes_parent: rotation,
                stiffness_n_per_m: Vector::from_array(axes.k),
                damping_n_s_per_m: Vector::from_array(axes.c),
                bump_stops: axes.stops,
                stiffness_tables: axes.tables,
                damping_tables: axes.dtables,
                series_dampers: axes.series,
                friction: axes.friction,
                line: self.line(*node),
            });
        }
        Ok(suspensions)
    }
}
