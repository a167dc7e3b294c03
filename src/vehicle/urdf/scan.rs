//! The first pass over the XML: where every element is (for line numbers), the extension
//! elements urdf-rs drops, and the checks urdf-rs does not make.

use std::collections::HashMap;

use roxmltree::Node;

use super::{child_elem, is_rail, quoted, tag, Ctx, Index, LinkInfo};
use crate::vehicle::VehicleError;

/// The attributes a `<rail:suspension>` may have.
const SUSPENSION_ATTRS: &[&str] = &[
    "name",
    "parent",
    "child",
    "xyz",
    "rpy",
    "kx",
    "ky",
    "kz",
    "cx",
    "cy",
    "cz",
    "stop_x",
    "stop_y",
    "stop_z",
    "kstop_x",
    "kstop_y",
    "kstop_z",
    "table_x",
    "table_y",
    "table_z",
    "dtable_x",
    "dtable_y",
    "dtable_z",
    "kseries_x",
    "kseries_y",
    "kseries_z",
    "friction_x",
    "friction_y",
    "friction_z",
    "mu_x",
    "mu_y",
    "mu_z",
    "normal_x",
    "normal_y",
    "normal_z",
    "kstick_x",
    "kstick_y",
    "kstick_z",
];

/// The attributes a `<rail:anti_roll_bar>` may have.
const ANTI_ROLL_ATTRS: &[&str] = &[
    "name",
    "parent",
    "child",
    "xyz",
    "rpy",
    "half_span",
    "roll_stiffness",
];

impl<'a, 'i> Ctx<'a, 'i> {
    /// First pass: structure, names, every number parses and is finite, extension elements.
    pub(super) fn scan(&self) -> Result<Index<'a, 'i>, VehicleError> {
        let robot = self.doc.root_element();
        if robot.tag_name().name() != "robot" || is_rail(robot) {
            return Err(self.invalid(robot, "", tag(robot), "the root element must be <robot>"));
        }
        let mut index = Index {
            links: HashMap::new(),
            joints: Vec::new(),
            wheelsets: Vec::new(),
            suspensions: Vec::new(),
            anti_roll_bars: Vec::new(),
            robot,
        };
        let mut joint_names: HashMap<String, u32> = HashMap::new();
        for node in robot.children().filter(|n| n.is_element()) {
            if is_rail(node) {
                self.scan_rail_element(node, &mut index)?;
                continue;
            }
            match node.tag_name().name() {
                "link" => self.scan_link(node, &mut index)?,
                "joint" => self.scan_joint(node, &mut index, &mut joint_names)?,
                _ => {}
            }
        }
        Ok(index)
    }

    /// A `rail:` extension element: its attributes checked, indexed.
    fn scan_rail_element(
        &self,
        node: Node<'a, 'i>,
        index: &mut Index<'a, 'i>,
    ) -> Result<(), VehicleError> {
        match node.tag_name().name() {
            "wheelset" => {
                self.check_attrs(
                    node,
                    &[
                        "link",
                        "nominal_rolling_radius",
                        "flange_back_distance",
                        "tread_datum_from_flange_back",
                        "wheel_profile",
                    ],
                )?;
                index.wheelsets.push(node);
            }
            "anti_roll_bar" => {
                self.check_attrs(node, ANTI_ROLL_ATTRS)?;
                index.anti_roll_bars.push(node);
            }
            "suspension" => {
                self.check_attrs(node, SUSPENSION_ATTRS)?;
                index.suspensions.push(node);
            }
            other => {
                return Err(self.invalid(
                    node,
                    "",
                    other,
                    "unknown rail extension element (known: rail:wheelset, rail:suspension)",
                ));
            }
        }
        Ok(())
    }

    /// A `<link>`: its name unique, its inertial and collision elements checked, indexed.
    fn scan_link(&self, node: Node<'a, 'i>, index: &mut Index<'a, 'i>) -> Result<(), VehicleError> {
        let name = self.attr(node, "name", "")?.to_string();
        let ctx = quoted("link", &name);
        if let Some(prev) = index.links.get(&name) {
            return Err(self.invalid(
                node,
                &ctx,
                &name,
                format!(
                    "duplicate link name (first defined on line {})",
                    self.line(prev.node)
                ),
            ));
        }
        // a <visual> or <collision> needs its <geometry> with one shape (urdf-rs reported only
        // "missing field `geometry`", without a line)
        for shape in node
            .children()
            .filter(|c| c.is_element() && !is_rail(*c))
            .filter(|c| matches!(c.tag_name().name(), "visual" | "collision"))
        {
            let what = shape.tag_name().name();
            let Some(geometry) = child_elem(shape, "geometry") else {
                return Err(self.invalid(
                    shape,
                    &ctx,
                    "missing",
                    format!("<{what}> needs a <geometry> (box, cylinder, sphere or mesh)"),
                ));
            };
            if !geometry.children().any(|c| c.is_element()) {
                return Err(self.invalid(
                    geometry,
                    &ctx,
                    "empty",
                    format!("<{what}>'s <geometry> needs a shape (box, cylinder, sphere or mesh)"),
                ));
            }
        }
        let inertial = child_elem(node, "inertial");
        if let Some(inertial) = inertial {
            self.check_origin(inertial, &ctx)?;
            let mass = child_elem(inertial, "mass").ok_or_else(|| {
                self.invalid(
                    inertial,
                    &ctx,
                    "missing",
                    "<inertial> needs a <mass value=…/>",
                )
            })?;
            self.f64_attr(mass, "value", &ctx)?;
            let inertia = child_elem(inertial, "inertia").ok_or_else(|| {
                self.invalid(
                    inertial,
                    &ctx,
                    "missing",
                    "<inertial> needs an <inertia ixx=… ixy=… ixz=… iyy=… iyz=… izz=…/>",
                )
            })?;
            for a in ["ixx", "ixy", "ixz", "iyy", "iyz", "izz"] {
                self.f64_attr(inertia, a, &ctx)?;
            }
        }
        for col in node
            .children()
            .filter(|c| c.is_element() && c.tag_name().name() == "collision")
        {
            self.check_origin(col, &ctx)?;
            self.check_geometry(col, &ctx)?;
        }
        index.links.insert(name, LinkInfo { node, inertial });
        Ok(())
    }

    /// A `<joint>`: its name unique (`names`: the line of each so far), a floating or fixed
    /// type, parent and child links, origin; indexed.
    fn scan_joint(
        &self,
        node: Node<'a, 'i>,
        index: &mut Index<'a, 'i>,
        names: &mut HashMap<String, u32>,
    ) -> Result<(), VehicleError> {
        let name = self.attr(node, "name", "")?.to_string();
        let ctx = quoted("joint", &name);
        if let Some(prev) = names.get(&name) {
            return Err(self.invalid(
                node,
                &ctx,
                &name,
                format!("duplicate joint name (first defined on line {prev})"),
            ));
        }
        names.insert(name.clone(), self.line(node));
        let ty = self.attr(node, "type", &ctx)?;
        if ty != "floating" && ty != "fixed" {
            return Err(self.invalid(node, &ctx, ty, "unsupported joint type: rail vehicles use `floating` joints (bodies joined by rail:suspension elements) or `fixed` joints (merged bodies)"));
        }
        for end in ["parent", "child"] {
            let e = child_elem(node, end).ok_or_else(|| {
                self.invalid(
                    node,
                    &ctx,
                    "missing",
                    format!("joint needs a <{end} link=…/>"),
                )
            })?;
            self.attr(e, "link", &ctx)?;
        }
        self.check_origin(node, &ctx)?;
        index.joints.push(node);
        Ok(())
    }

    fn check_attrs(&self, node: Node, known: &[&str]) -> Result<(), VehicleError> {
        for a in node.attributes() {
            if a.namespace().is_none() && !known.contains(&a.name()) {
                return Err(self.invalid(
                    node,
                    "",
                    a.name(),
                    format!("unknown attribute (known: {})", known.join(", ")),
                ));
            }
        }
        Ok(())
    }

    fn check_geometry(&self, col: Node, ctx: &str) -> Result<(), VehicleError> {
        let geom = child_elem(col, "geometry")
            .ok_or_else(|| self.invalid(col, ctx, "missing", "<collision> needs a <geometry>"))?;
        let shape = geom
            .children()
            .find(|c| c.is_element())
            .ok_or_else(|| self.invalid(geom, ctx, "missing", "<geometry> needs a shape"))?;
        match shape.tag_name().name() {
            "box" => {
                let s = self.vec3_attr(shape, "size", ctx, None)?;
                if s.min_element() <= 0.0 {
                    return Err(self.invalid(
                        shape,
                        ctx,
                        format!("{} {} {}", s.x, s.y, s.z),
                        "box sizes must be positive",
                    ));
                }
            }
            "cylinder" | "capsule" => {
                self.positive_attr(shape, "radius", ctx)?;
                self.positive_attr(shape, "length", ctx)?;
            }
            "sphere" => {
                self.positive_attr(shape, "radius", ctx)?;
            }
            other => {
                return Err(self.invalid(
                    shape,
                    ctx,
                    other,
                    "unsupported collision geometry (use box, cylinder, capsule or sphere)",
                ));
            }
        }
        Ok(())
    }
}
