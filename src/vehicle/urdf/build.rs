//! The second pass: the vehicle model built from urdf-rs's robot and the first pass's index —
//! kinematic tree, bodies, wheelsets, suspension elements and roles.

use std::collections::HashMap;

use rapier3d_f64::math::{Matrix, Pose, Vector};
use roxmltree::Node;

use super::{child_elem, pose_from_urdf, principal_moments, quoted, Ctx, Index};
use crate::suspension::SpringDamper;

use crate::vehicle::{
    BodyModel, BodyRole, CollisionShape, ShapeGeometry, VehicleError, VehicleModel, WheelsetModel,
};

/// Each link's parent joint and its XML node.
type Parents<'r, 'a, 'i> = HashMap<&'r str, (&'r urdf_rs::Joint, Node<'a, 'i>)>;

/// The kinematic tree of the links.
struct Tree<'r, 'a, 'i> {
    parent_of: Parents<'r, 'a, 'i>,
    root: &'r urdf_rs::Link,
    /// Every link's pose at rest, vehicle frame.
    poses: HashMap<&'r str, Pose>,
    /// The root link has no inertia: it is the track frame and makes no body.
    root_is_reference: bool,
    /// The link whose body owns each link (see [`Tree::owner`]), found once for all.
    owners: HashMap<&'r str, &'r str>,
}

impl<'r> Tree<'r, '_, '_> {
    /// Whether a link is merged into its parent's body by a fixed joint.
    fn is_merged(&self, name: &str) -> bool {
        self.parent_of.get(name).is_some_and(|(j, _)| {
            j.joint_type == urdf_rs::JointType::Fixed
                && !(self.root_is_reference && j.parent.link == self.root.name)
        })
    }

    /// The link whose body owns a link (after following fixed joints up).
    fn owner(&self, name: &str) -> String {
        self.owners.get(name).copied().unwrap_or(name).to_string()
    }

    /// Every link's owner: up the fixed joints to the first link whose owner is known or that
    /// is not merged, every link on the way noted (following the chain from every link made a
    /// long chain of fixed joints quadratic: 3.9 s for 10 000 links). The joints hold no
    /// cycle: [`Ctx::poses`] has refused one.
    fn find_owners(&mut self, robot: &'r urdf_rs::Robot) {
        let mut owners: HashMap<&'r str, &'r str> = HashMap::new();
        for link in &robot.links {
            let mut path = Vec::new();
            let mut cur = link.name.as_str();
            while !owners.contains_key(cur) && self.is_merged(cur) {
                path.push(cur);
                cur = self.parent_of[cur].0.parent.link.as_str();
            }
            let owner = owners.get(cur).copied().unwrap_or(cur);
            for l in path {
                owners.insert(l, owner);
            }
        }
        self.owners = owners;
    }
}

impl<'a, 'i> Ctx<'a, 'i> {
    /// The vehicle model from the parsed robot: kinematic tree, bodies (links merged by fixed
    /// joints), wheelsets, suspension elements, roles.
    pub(super) fn build(
        &self,
        index: &Index<'a, 'i>,
        robot: &urdf_rs::Robot,
    ) -> Result<VehicleModel, VehicleError> {
        let tree = self.tree(index, robot)?;
        let (mut bodies, body_of_link) = self.bodies(index, robot, &tree)?;
        let wheelsets = self.wheelsets(index, robot, &bodies, &body_of_link)?;
        let suspensions = self.suspensions(index, &bodies, &body_of_link, &tree.poses)?;
        let anti_roll_bars =
            self.anti_roll_bars(index, &bodies, &body_of_link, &tree.poses, &suspensions)?;
        assign_roles(&mut bodies, &wheelsets, &suspensions, &tree, &body_of_link);
        Ok(VehicleModel {
            name: robot.name.clone(),
            source: None,
            input_hash: None,
            bodies,
            suspensions,
            anti_roll_bars,
            wheelsets,
            wheel_profiles: Default::default(),
        })
    }

    /// The kinematic tree: each link's parent joint, the root link and every link's pose at
    /// rest (vehicle frame), with the root's role.
    fn tree<'r>(
        &self,
        index: &Index<'a, 'i>,
        robot: &'r urdf_rs::Robot,
    ) -> Result<Tree<'r, 'a, 'i>, VehicleError> {
        let parent_of = self.parents(index, robot)?;
        let root = self.root(index, robot, &parent_of)?;
        let poses = self.poses(robot, &parent_of)?;
        let root_is_reference = index.links[root.name.as_str()].inertial.is_none();
        let mut tree = Tree {
            parent_of,
            root,
            poses,
            root_is_reference,
            owners: HashMap::new(),
        };
        tree.find_owners(robot);
        Ok(tree)
    }

    /// Each link's parent joint (and its node), checking links, self-joints and double parents.
    fn parents<'r>(
        &self,
        index: &Index<'a, 'i>,
        robot: &'r urdf_rs::Robot,
    ) -> Result<Parents<'r, 'a, 'i>, VehicleError> {
        let mut parent_of: Parents = HashMap::new();
        for (joint, node) in robot.joints.iter().zip(&index.joints) {
            let ctx = quoted("joint", &joint.name);
            for (end, link) in [("parent", &joint.parent.link), ("child", &joint.child.link)] {
                if !index.links.contains_key(link.as_str()) {
                    let e = child_elem(*node, end).unwrap_or(*node);
                    return Err(self.invalid(
                        e,
                        &ctx,
                        link,
                        format!("unknown link as joint {end}"),
                    ));
                }
            }
            if joint.parent.link == joint.child.link {
                return Err(self.invalid(
                    *node,
                    &ctx,
                    &joint.child.link,
                    "a joint cannot join a link to itself",
                ));
            }
            if let Some((other, _)) = parent_of.get(joint.child.link.as_str()) {
                return Err(self.invalid(
                    *node,
                    &ctx,
                    &joint.child.link,
                    format!("link already has a parent joint `{}`", other.name),
                ));
            }
            parent_of.insert(joint.child.link.as_str(), (joint, *node));
        }
        Ok(parent_of)
    }

    /// The one link without a parent joint.
    fn root<'r>(
        &self,
        index: &Index<'a, 'i>,
        robot: &'r urdf_rs::Robot,
        parent_of: &Parents<'r, 'a, 'i>,
    ) -> Result<&'r urdf_rs::Link, VehicleError> {
        let roots: Vec<&urdf_rs::Link> = robot
            .links
            .iter()
            .filter(|l| !parent_of.contains_key(l.name.as_str()))
            .collect();
        match roots.as_slice() {
            [r] => Ok(*r),
            [] => Err(self.invalid(
                index.robot,
                "",
                "none",
                "the links form a cycle: no root link",
            )),
            [_, second, ..] => {
                let node = index.links[second.name.as_str()].node;
                Err(self.invalid(
                    node,
                    &quoted("link", &second.name),
                    &second.name,
                    "a second root link: every link but one needs a parent joint",
                ))
            }
        }
    }

    /// Poses at rest (vehicle frame), walking up to the root; detects cycles.
    fn poses<'r>(
        &self,
        robot: &'r urdf_rs::Robot,
        parent_of: &Parents<'r, 'a, 'i>,
    ) -> Result<HashMap<&'r str, Pose>, VehicleError> {
        let mut poses: HashMap<&str, Pose> = HashMap::new();
        for link in &robot.links {
            // up to the first link whose pose is known (or the root), then down again, each
            // pose kept: every joint is composed once (a walk to the root for every link made
            // a long chain quadratic)
            let mut chain = Vec::new();
            let mut cur = link.name.as_str();
            while !poses.contains_key(cur) {
                let Some((joint, node)) = parent_of.get(cur) else {
                    break;
                };
                if chain.len() > robot.links.len() {
                    return Err(self.invalid(
                        *node,
                        &quoted("joint", &joint.name),
                        cur,
                        "the joints form a cycle",
                    ));
                }
                chain.push((cur, *joint));
                cur = joint.parent.link.as_str();
            }
            let mut pose = poses.get(cur).copied().unwrap_or(Pose::IDENTITY);
            if chain.is_empty() {
                poses.insert(cur, pose);
            }
            for (name, j) in chain.into_iter().rev() {
                pose *= pose_from_urdf(&j.origin);
                poses.insert(name, pose);
            }
        }
        Ok(poses)
    }

    /// One body per link not merged into its parent by a fixed joint, with the inertia and
    /// shapes of every link it owns; and the body owning each link.
    fn bodies(
        &self,
        index: &Index<'a, 'i>,
        robot: &urdf_rs::Robot,
        tree: &Tree<'_, 'a, 'i>,
    ) -> Result<(Vec<BodyModel>, HashMap<String, usize>), VehicleError> {
        let (root, root_is_reference, poses) = (tree.root, tree.root_is_reference, &tree.poses);

        let mut bodies: Vec<BodyModel> = Vec::new();
        let mut body_of_link: HashMap<String, usize> = HashMap::new();
        for link in &robot.links {
            if root_is_reference && link.name == root.name {
                continue;
            }
            if tree.is_merged(&link.name) {
                continue;
            }
            let info = &index.links[link.name.as_str()];
            let pose = poses[link.name.as_str()];
            body_of_link.insert(link.name.clone(), bodies.len());
            bodies.push(BodyModel {
                name: link.name.clone(),
                role: BodyRole::Other,
                pose,
                mass_kg: 0.0,
                com_local_m: Vector::ZERO,
                inertia_local_kg_m2: Matrix::ZERO,
                collisions: Vec::new(),
                line: self.line(info.node),
            });
        }
        for link in &robot.links {
            if root_is_reference && link.name == root.name {
                continue;
            }
            let owner = tree.owner(&link.name);
            let b = body_of_link[&owner];
            body_of_link.insert(link.name.clone(), b);
            let link_in_body = poses[owner.as_str()].inverse() * poses[link.name.as_str()];
            self.add_link(index, link, link_in_body, &mut bodies[b])?;
        }
        if bodies.is_empty() {
            return Err(self.invalid(
                index.robot,
                "",
                "none",
                "the vehicle has no body with inertia",
            ));
        }
        Ok((bodies, body_of_link))
    }

    /// Adds a link's inertia (checked) and collision shapes to the body that owns it;
    /// `link_in_body` is the link's frame in the body's.
    fn add_link(
        &self,
        index: &Index<'a, 'i>,
        link: &urdf_rs::Link,
        link_in_body: Pose,
        body: &mut BodyModel,
    ) -> Result<(), VehicleError> {
        let info = &index.links[link.name.as_str()];
        let ctx = quoted("link", &link.name);
        let Some(inertial_node) = info.inertial else {
            return Err(self.invalid(info.node, &ctx, "missing", "link has no <inertial>: only the root link (the track reference frame) may have none"));
        };
        let mass = link.inertial.mass.value;
        let mass_node = child_elem(inertial_node, "mass").unwrap_or(inertial_node);
        if mass <= 0.0 {
            return Err(self.invalid(mass_node, &ctx, mass, "mass must be positive"));
        }
        let inertia_node = child_elem(inertial_node, "inertia").unwrap_or(inertial_node);
        let i = &link.inertial.inertia;
        let tensor = Matrix::from_cols_array(&[
            i.ixx, i.ixy, i.ixz, i.ixy, i.iyy, i.iyz, i.ixz, i.iyz, i.izz,
        ]);
        self.check_inertia(inertia_node, &ctx, &tensor)?;
        let inertial_pose = link_in_body * pose_from_urdf(&link.inertial.origin);
        let r = Matrix::from_quat(inertial_pose.rotation);
        add_mass(
            body,
            mass,
            inertial_pose.translation,
            r * tensor * r.transpose(),
        );
        for urdf_col in &link.collision {
            let geometry = match &urdf_col.geometry {
                urdf_rs::Geometry::Box { size } => ShapeGeometry::Cuboid {
                    half_extents_m: Vector::from_array(size.0) * 0.5,
                },
                urdf_rs::Geometry::Cylinder { radius, length } => ShapeGeometry::Cylinder {
                    radius_m: *radius,
                    length_m: *length,
                },
                urdf_rs::Geometry::Capsule { radius, length } => ShapeGeometry::Capsule {
                    radius_m: *radius,
                    length_m: *length,
                },
                urdf_rs::Geometry::Sphere { radius } => ShapeGeometry::Ball { radius_m: *radius },
                urdf_rs::Geometry::Mesh { .. } => continue, // rejected in scan()
            };
            body.collisions.push(CollisionShape {
                name: urdf_col.name.clone(),
                pose: link_in_body * pose_from_urdf(&urdf_col.origin),
                geometry,
            });
        }
        Ok(())
    }

    /// The `<rail:wheelset>` elements.
    fn wheelsets(
        &self,
        index: &Index<'a, 'i>,
        robot: &urdf_rs::Robot,
        bodies: &[BodyModel],
        body_of_link: &HashMap<String, usize>,
    ) -> Result<Vec<WheelsetModel>, VehicleError> {
        let mut wheelsets = Vec::new();
        for node in &index.wheelsets {
            let link = self.attr(*node, "link", "")?;
            let ctx = quoted("wheelset", link);
            let Some(&body) = body_of_link.get(link) else {
                return Err(self.invalid(*node, &ctx, link, "unknown link"));
            };
            if bodies[body].name != link {
                return Err(self.invalid(
                    *node,
                    &ctx,
                    link,
                    format!(
                        "a wheelset must be its own body, but this link is fixed to `{}`",
                        bodies[body].name
                    ),
                ));
            }
            if wheelsets.iter().any(|w: &WheelsetModel| w.body == body) {
                return Err(self.invalid(
                    *node,
                    &ctx,
                    link,
                    "this link already has a rail:wheelset element",
                ));
            }
            let radius = self.positive_attr(*node, "nominal_rolling_radius", &ctx)?;
            let flange_back = self.positive_attr(*node, "flange_back_distance", &ctx)?;
            let datum =
                self.nonneg_attr(*node, "tread_datum_from_flange_back", &ctx, Some(0.070))?;
            let z = bodies[body].pose.translation.z;
            if (z - radius).abs() > 1e-3 {
                return Err(self.invalid(*node, &ctx, radius, format!("the wheelset axle is {z:.4} m above the rail top at rest: it must equal the nominal rolling radius (±1 mm)")));
            }
            wheelsets.push(WheelsetModel {
                body,
                nominal_rolling_radius_m: radius,
                flange_back_distance_m: flange_back,
                tread_datum_from_flange_back_m: datum,
                wheel_profile: node
                    .attribute("wheel_profile")
                    .unwrap_or("S1002")
                    .to_string(),
                line: self.line(*node),
            });
        }
        if wheelsets.is_empty() {
            // `rail:` elements bound to another namespace are not ours: say which
            let elsewhere = index
                .robot
                .descendants()
                .filter(|n| n.is_element() && n.tag_name().name() == "wheelset")
                .find_map(|n| n.tag_name().namespace().filter(|ns| *ns != super::RAIL_NS));
            let problem = match elsewhere {
                Some(ns) => format!(
                    "the vehicle has no <rail:wheelset> element in rapier-rail's namespace: its \
                     wheelsets are in xmlns {ns}; declare xmlns:rail=\"{}\"",
                    super::RAIL_NS
                ),
                None => "the vehicle has no <rail:wheelset> element: nothing to run on".into(),
            };
            return Err(self.invalid(index.robot, &quoted("robot", &robot.name), "none", problem));
        }
        Ok(wheelsets)
    }

    fn check_inertia(&self, node: Node, ctx: &str, t: &Matrix) -> Result<(), VehicleError> {
        let show = crate::limits::show;
        let value = format!(
            "ixx={} ixy={} ixz={} iyy={} iyz={} izz={}",
            show(t.x_axis.x),
            show(t.y_axis.x),
            show(t.z_axis.x),
            show(t.y_axis.y),
            show(t.z_axis.y),
            show(t.z_axis.z)
        );
        let eig = principal_moments(t);
        if eig.iter().any(|&e| e <= 0.0) {
            return Err(self.invalid(node, ctx, value, format!("inertia tensor is not positive definite (principal moments {:.6e}, {:.6e}, {:.6e} kg·m²)", eig[0], eig[1], eig[2])));
        }
        let tol = 1e-9 * eig[2];
        if eig[0] + eig[1] < eig[2] - tol {
            return Err(self.invalid(node, ctx, value, format!("inertia is not physically realisable: principal moments {:.6e} + {:.6e} < {:.6e} (triangle inequality)", eig[0], eig[1], eig[2])));
        }
        Ok(())
    }
}

/// Roles: wheelsets as declared, the top bodies (children of the root) carbodies, bodies
/// carrying a wheelset (by suspension or joint) bogies.
fn assign_roles(
    bodies: &mut [BodyModel],
    wheelsets: &[WheelsetModel],
    suspensions: &[SpringDamper],
    tree: &Tree,
    body_of_link: &HashMap<String, usize>,
) {
    let (parent_of, root, root_is_reference) = (&tree.parent_of, tree.root, tree.root_is_reference);
    for w in wheelsets {
        bodies[w.body].role = BodyRole::Wheelset;
    }
    for body in bodies.iter_mut() {
        if body.role == BodyRole::Wheelset {
            continue;
        }
        let parent_link = parent_of
            .get(body.name.as_str())
            .map(|(j, _)| j.parent.link.as_str());
        let is_top = match parent_link {
            None => true,
            Some(p) => root_is_reference && p == root.name,
        };
        if is_top {
            body.role = BodyRole::Carbody;
        }
    }
    let carries_wheelset: Vec<bool> = (0..bodies.len())
        .map(|b| {
            let by_suspension = suspensions.iter().any(|s| {
                (s.parent == b && bodies[s.child].role == BodyRole::Wheelset)
                    || (s.child == b && bodies[s.parent].role == BodyRole::Wheelset)
            });
            let by_joint = wheelsets.iter().any(|w| {
                parent_of
                    .get(bodies[w.body].name.as_str())
                    .is_some_and(|(j, _)| body_of_link.get(j.parent.link.as_str()) == Some(&b))
            });
            by_suspension || by_joint
        })
        .collect();
    for (b, body) in bodies.iter_mut().enumerate() {
        if body.role == BodyRole::Other && carries_wheelset[b] {
            body.role = BodyRole::Bogie;
        }
    }
}

/// Adds a point mass distribution (mass, centre, inertia about its centre, body axes) to a body.
fn add_mass(body: &mut BodyModel, mass: f64, com: Vector, inertia: Matrix) {
    let m0 = body.mass_kg;
    let c0 = body.com_local_m;
    let total = m0 + mass;
    let c = (c0 * m0 + com * mass) / total;
    let shift = |m: f64, r: Vector| -> Matrix {
        // parallel axis: m (|r|² I − r rᵀ)
        let rr = Matrix::from_cols(r * r.x, r * r.y, r * r.z);
        (Matrix::IDENTITY * r.length_squared() - rr) * m
    };
    body.inertia_local_kg_m2 =
        body.inertia_local_kg_m2 + shift(m0, c0 - c) + inertia + shift(mass, com - c);
    body.mass_kg = total;
    body.com_local_m = c;
}
