//! URDF vehicle files with `rail:` extension elements.
//!
//! A vehicle file is plain URDF (links with `<inertial>` and `<collision>`, joints) plus elements
//! in the namespace [`RAIL_NS`] that standard URDF tools ignore, as ROS tools ignore `<gazebo>`:
//!
//! ```xml
//! <robot name="coach" xmlns:rail="https://rapier-rail.org/urdf/1">
//!   <link name="track"/>                       <!-- root without inertial: the track frame -->
//!   <link name="carbody"> <inertial> … </inertial> </link>
//!   <joint name="carbody_free" type="floating">
//!     <parent link="track"/> <child link="carbody"/> <origin xyz="0 0 1.9"/>
//!   </joint>
//!   …
//!   <rail:wheelset link="wheelset_1" nominal_rolling_radius="0.43"
//!                  flange_back_distance="1.360" wheel_profile="S1002"/>
//!   <rail:suspension name="primary_1_left" parent="bogie_front" child="wheelset_1"
//!                    xyz="1.35 0.813 -0.27" kx="2.8e7" ky="2.8e7" kz="2.8e7"
//!                    cx="1.77e4" cy="1.77e4" cz="1.77e4"/>
//! </robot>
//! ```
//!
//! Rules:
//! * The model frame is the track frame under the vehicle's centre at rest (z = 0 at the top of
//!   the rails). If the root link has no `<inertial>`, it is that frame and makes no body; every
//!   other link needs an `<inertial>` with a positive mass and a positive-definite, physically
//!   realisable inertia (principal moments obey the triangle inequality).
//! * Joints place the links at rest. `floating` joints make independent rigid bodies (the
//!   suspension connects them); `fixed` joints merge the child into its parent body. Other joint
//!   types are rejected: rail vehicles are connected by force elements, not by rapier joints.
//! * `<rail:suspension>`: `name`, `parent` and `child` links, `xyz` the attachment point in the
//!   parent link's frame \[m\], optional `rpy` turning the element axes from the parent link's axes
//!   \[rad\], stiffness `kx ky kz` [N/m] (required) and damping `cx cy cz` [N·s/m] (default 0),
//!   all ≥ 0. The two bodies' attachment points coincide at rest.
//! * `<rail:wheelset>`: `link`, `nominal_rolling_radius` \[m\], `flange_back_distance` \[m\]
//!   (required), `tread_datum_from_flange_back` \[m\] (default 0.070) and `wheel_profile` (default
//!   `S1002`; `CONE1:20`, `CONE1:40`, or a profile file, a relative path taken from the URDF's
//!   folder, checked when the vehicle is read). The wheelset's link frame is on the axle centre line, so its height at rest must be
//!   the nominal rolling radius (±1 mm).
//! * Every number must be finite. Any error names the file, the line, the element and the value.
//!
//! The structure is read with [`urdf_rs`] 0.10; line numbers and the extension elements come
//! from a second pass with [`roxmltree`], because urdf-rs reports no position for semantic errors
//! and drops unknown elements.

mod build;
mod edit;
mod elements;
mod scan;

pub use edit::{rail_elements, with_element_attributes, RailElement};

use std::collections::HashMap;
use std::path::Path;

use rapier3d_f64::math::{glamx::EulerRot, Matrix, Pose, Rotation, Vector};
use roxmltree::Node;

use super::{VehicleError, VehicleModel};

/// XML namespace of the rail extension elements.
pub const RAIL_NS: &str = "https://rapier-rail.org/urdf/1";

/// Reads a vehicle file.
pub fn read_file(path: &Path) -> Result<VehicleModel, VehicleError> {
    let file = path.display().to_string();
    let text = crate::limits::read_text(path).map_err(|source| VehicleError::Io {
        file: file.clone(),
        source,
    })?;
    let mut model = read_str(&text, &file)?;
    model.source = Some(path.to_path_buf());
    let mut hash = crate::fingerprint::Fnv::new();
    hash.feed(text.as_bytes());
    resolve_wheel_profiles(&mut model, path, &file, &mut hash)?;
    model.input_hash = Some(hash.0);
    Ok(model)
}

/// Each wheelset's `wheel_profile` that is not a built-in name, resolved against the URDF's
/// own folder (a relative path was taken from the working directory: a same-named file there
/// gave another vehicle), read once and parsed from the bytes fed to `hash` (so the model is
/// of the bytes fingerprinted) into [`VehicleModel::wheel_profiles`]: an unknown or broken
/// profile is an error of the vehicle file, with its line.
fn resolve_wheel_profiles(
    model: &mut VehicleModel,
    path: &Path,
    file: &str,
    hash: &mut crate::fingerprint::Fnv,
) -> Result<(), VehicleError> {
    let folder = path.parent().unwrap_or(Path::new(""));
    for ws in &mut model.wheelsets {
        if crate::profile::WheelProfile::is_built_in(&ws.wheel_profile) {
            continue;
        }
        let given = Path::new(&ws.wheel_profile);
        let resolved = if given.is_absolute() {
            given.to_path_buf()
        } else {
            folder.join(given)
        };
        let shown = resolved.display().to_string();
        if !model.wheel_profiles.contains_key(&shown) {
            let profile =
                read_wheel_profile(&resolved, hash).map_err(|e| VehicleError::Invalid {
                    file: file.to_string(),
                    line: ws.line,
                    element: "rail:wheelset".into(),
                    context: format!(" of link \"{}\"", model.bodies[ws.body].name),
                    value: ws.wheel_profile.clone(),
                    problem: format!(
                        "wheel_profile is neither a built-in profile (S1002, CONE1:20, CONE1:40) \
                     nor a readable profile file (looked for {shown}, beside the URDF): {e}"
                    ),
                })?;
            model
                .wheel_profiles
                .insert(shown.clone(), std::sync::Arc::new(profile));
        }
        ws.wheel_profile = shown;
    }
    Ok(())
}

/// A wheel profile file read once: its bytes fed to `hash`, then parsed.
fn read_wheel_profile(
    path: &Path,
    hash: &mut crate::fingerprint::Fnv,
) -> Result<crate::profile::WheelProfile, crate::profile::ProfileError> {
    use crate::profile::{files, ProfileError, WheelProfile};
    let shown = path.display().to_string();
    if !path.is_file() {
        return Err(ProfileError::Unknown(shown));
    }
    let text = crate::limits::read_text(path).map_err(|source| ProfileError::Io {
        file: shown.clone(),
        source,
    })?;
    hash.feed(text.as_bytes());
    let points = files::parse_points(&text, path, files::FileKind::Wheel)?;
    WheelProfile::from_points(&shown, &points)
}

/// Reads a vehicle from URDF text; `file` names it in error messages.
pub fn read_str(text: &str, file: &str) -> Result<VehicleModel, VehicleError> {
    use crate::limits::{MAX_TEXT_BYTES, MAX_XML_NODES};
    if text.len() as u64 > MAX_TEXT_BYTES {
        return Err(VehicleError::Urdf {
            file: file.to_string(),
            message: format!(
                "{} bytes, more than the {MAX_TEXT_BYTES} bytes any input may have",
                text.len()
            ),
        });
    }
    if let Some((line, message)) = lexical_limits(text) {
        return Err(VehicleError::Xml {
            file: file.to_string(),
            line,
            column: 1,
            message,
        });
    }
    let options = roxmltree::ParsingOptions {
        nodes_limit: MAX_XML_NODES,
        ..Default::default()
    };
    let doc = roxmltree::Document::parse_with_options(text, options).map_err(|e| {
        let pos = e.pos();
        VehicleError::Xml {
            file: file.to_string(),
            line: pos.row,
            column: pos.col,
            message: e.to_string(),
        }
    })?;
    let line_starts = std::iter::once(0)
        .chain(text.match_indices('\n').map(|(i, _)| i + 1))
        .collect();
    let cx = Ctx {
        file,
        doc: &doc,
        line_starts,
    };
    let index = cx.scan()?;
    let robot = urdf_rs::read_from_string(text).map_err(|e| VehicleError::Urdf {
        file: file.to_string(),
        message: e.to_string(),
    })?;
    cx.build(&index, &robot)
}

/// The line and what is wrong where elements in `text` first nest deeper than
/// [`crate::limits::MAX_XML_DEPTH`] or an element has more than
/// [`crate::limits::MAX_XML_ATTRIBUTES`] attributes (a lexical scan before any XML parser:
/// they recurse per level, and check each attribute against every earlier one of its
/// element). Comments, CDATA, processing instructions and quoted attribute values are
/// skipped.
fn lexical_limits(text: &str) -> Option<(u32, String)> {
    use crate::limits::{MAX_XML_ATTRIBUTES, MAX_XML_DEPTH};
    let line_at =
        |i: usize| (1 + text.as_bytes()[..i].iter().filter(|&&c| c == b'\n').count()) as u32;
    match first_excess(text, MAX_XML_DEPTH, MAX_XML_ATTRIBUTES)? {
        (i, Limit::Depth(depth)) => Some((
            line_at(i),
            format!("elements nested {depth} deep, more than the {MAX_XML_DEPTH} levels allowed"),
        )),
        (i, Limit::Attributes) => Some((
            line_at(i),
            format!("an element with more than {MAX_XML_ATTRIBUTES} attributes"),
        )),
    }
}

/// Which bound [`first_excess`] found passed.
enum Limit {
    /// Nesting, at this depth.
    Depth(usize),
    /// Attributes of one element.
    Attributes,
}

/// The byte offset of the first element nested deeper than `max`, or with more than
/// `max_attributes` attributes (see [`lexical_limits`]).
fn first_excess(text: &str, max: usize, max_attributes: usize) -> Option<(usize, Limit)> {
    let b = text.as_bytes();
    let (mut i, mut depth) = (0usize, 0usize);
    let skip_to = |from: usize, end: &[u8]| {
        b[from..]
            .windows(end.len())
            .position(|w| w == end)
            .map_or(b.len(), |k| from + k + end.len())
    };
    while i < b.len() {
        if b[i] != b'<' {
            i += 1;
            continue;
        }
        let rest = &b[i..];
        if rest.starts_with(b"<!--") {
            i = skip_to(i + 4, b"-->");
        } else if rest.starts_with(b"<![CDATA[") {
            i = skip_to(i + 9, b"]]>");
        } else if rest.starts_with(b"<?") {
            i = skip_to(i + 2, b"?>");
        } else if rest.starts_with(b"</") {
            depth = depth.saturating_sub(1);
            i = skip_to(i + 2, b">");
        } else {
            // a start tag (or a declaration): to its `>`, outside quotes
            let (mut j, mut quote, mut attributes) = (i + 1, None, 0usize);
            while j < b.len() {
                match (quote, b[j]) {
                    (None, b'"' | b'\'') => quote = Some(b[j]),
                    (Some(q), c) if c == q => quote = None,
                    (None, b'>') => break,
                    (None, b'=') => attributes += 1,
                    _ => {}
                }
                j += 1;
            }
            if attributes > max_attributes {
                return Some((i, Limit::Attributes));
            }
            let empty = j > i + 1 && b[j - 1] == b'/';
            if !empty && !rest.starts_with(b"<!") {
                depth += 1;
                if depth > max {
                    return Some((i, Limit::Depth(depth)));
                }
            }
            i = j + 1;
        }
    }
    None
}

/// Where things are in the file, and what urdf-rs does not keep.
struct Index<'a, 'i> {
    links: HashMap<String, LinkInfo<'a, 'i>>,
    joints: Vec<Node<'a, 'i>>,
    wheelsets: Vec<Node<'a, 'i>>,
    suspensions: Vec<Node<'a, 'i>>,
    anti_roll_bars: Vec<Node<'a, 'i>>,
    robot: Node<'a, 'i>,
}

struct LinkInfo<'a, 'i> {
    node: Node<'a, 'i>,
    inertial: Option<Node<'a, 'i>>,
}

struct Ctx<'a, 'i> {
    file: &'a str,
    doc: &'a roxmltree::Document<'i>,
    /// Byte offset of each line's start (for line numbers in O(log n): `text_pos_at` counts
    /// from the file's start, which made reading a 100 000-link chain take a quarter hour).
    line_starts: Vec<usize>,
}

fn tag(node: Node) -> String {
    let name = node.tag_name();
    match name.namespace() {
        Some(ns) if ns == RAIL_NS => format!("rail:{}", name.name()),
        _ => name.name().to_string(),
    }
}

fn is_rail(node: Node) -> bool {
    node.tag_name().namespace() == Some(RAIL_NS)
}

fn child_elem<'a, 'i>(node: Node<'a, 'i>, name: &str) -> Option<Node<'a, 'i>> {
    node.children()
        .find(|c| c.is_element() && c.tag_name().name() == name && !is_rail(*c))
}

fn quoted(kind: &str, name: &str) -> String {
    format!(" of {kind} \"{name}\"")
}

/// Rotation from URDF roll-pitch-yaw (fixed axes x, then y, then z).
pub fn rotation_from_rpy(rpy: Vector) -> Rotation {
    Rotation::from_euler(EulerRot::ZYX, rpy.z, rpy.y, rpy.x)
}

fn pose_from_urdf(p: &urdf_rs::Pose) -> Pose {
    Pose::from_parts(
        Vector::from_array(p.xyz.0),
        rotation_from_rpy(Vector::from_array(p.rpy.0)),
    )
}

impl<'a, 'i> Ctx<'a, 'i> {
    fn line(&self, node: Node) -> u32 {
        let at = node.range().start;
        self.line_starts.partition_point(|&s| s <= at) as u32
    }

    fn invalid(
        &self,
        node: Node,
        context: &str,
        value: impl std::fmt::Display,
        problem: impl Into<String>,
    ) -> VehicleError {
        VehicleError::Invalid {
            file: self.file.to_string(),
            line: self.line(node),
            element: tag(node),
            context: context.to_string(),
            value: value.to_string(),
            problem: problem.into(),
        }
    }

    fn attr<'n>(&self, node: Node<'n, 'i>, name: &str, ctx: &str) -> Result<&'n str, VehicleError>
    where
        'i: 'n,
    {
        node.attribute(name).ok_or_else(|| {
            self.invalid(
                node,
                ctx,
                "missing",
                format!("attribute `{name}` is required"),
            )
        })
    }

    fn parse_f64(
        &self,
        node: Node,
        attr: &str,
        text: &str,
        ctx: &str,
    ) -> Result<f64, VehicleError> {
        let v: f64 = text.trim().parse().map_err(|_| {
            self.invalid(
                node,
                ctx,
                text,
                format!("attribute `{attr}` is not a number"),
            )
        })?;
        if !v.is_finite() {
            return Err(self.invalid(
                node,
                ctx,
                text,
                format!("attribute `{attr}` must be finite"),
            ));
        }
        Ok(v)
    }

    fn f64_attr(&self, node: Node, attr: &str, ctx: &str) -> Result<f64, VehicleError> {
        let text = self.attr(node, attr, ctx)?;
        self.parse_f64(node, attr, text, ctx)
    }

    fn opt_f64_attr(
        &self,
        node: Node,
        attr: &str,
        ctx: &str,
        default: f64,
    ) -> Result<f64, VehicleError> {
        match node.attribute(attr) {
            Some(text) => self.parse_f64(node, attr, text, ctx),
            None => Ok(default),
        }
    }

    fn nonneg_attr(
        &self,
        node: Node,
        attr: &str,
        ctx: &str,
        default: Option<f64>,
    ) -> Result<f64, VehicleError> {
        let v = match default {
            Some(d) => self.opt_f64_attr(node, attr, ctx, d)?,
            None => self.f64_attr(node, attr, ctx)?,
        };
        if v < 0.0 {
            return Err(self.invalid(node, ctx, v, format!("`{attr}` must not be negative")));
        }
        Ok(v)
    }

    fn positive_attr(&self, node: Node, attr: &str, ctx: &str) -> Result<f64, VehicleError> {
        let v = self.f64_attr(node, attr, ctx)?;
        if v <= 0.0 {
            return Err(self.invalid(node, ctx, v, format!("`{attr}` must be positive")));
        }
        Ok(v)
    }

    fn vec3_attr(
        &self,
        node: Node,
        attr: &str,
        ctx: &str,
        default: Option<Vector>,
    ) -> Result<Vector, VehicleError> {
        let text = match (node.attribute(attr), default) {
            (Some(t), _) => t,
            (None, Some(d)) => return Ok(d),
            (None, None) => {
                return Err(self.invalid(
                    node,
                    ctx,
                    "missing",
                    format!("attribute `{attr}` is required"),
                ))
            }
        };
        let parts: Vec<&str> = text.split_whitespace().collect();
        if parts.len() != 3 {
            return Err(self.invalid(
                node,
                ctx,
                text,
                format!("attribute `{attr}` needs three numbers"),
            ));
        }
        let mut v = [0.0; 3];
        for (slot, part) in v.iter_mut().zip(&parts) {
            *slot = self.parse_f64(node, attr, part, ctx)?;
        }
        Ok(Vector::from_array(v))
    }

    /// Checks the numeric attributes of an `<origin>` child, if any.
    fn check_origin(&self, parent: Node, ctx: &str) -> Result<(), VehicleError> {
        if let Some(o) = child_elem(parent, "origin") {
            self.vec3_attr(o, "xyz", ctx, Some(Vector::ZERO))?;
            self.vec3_attr(o, "rpy", ctx, Some(Vector::ZERO))?;
        }
        Ok(())
    }
}

/// Principal moments of a symmetric 3×3 tensor, ascending.
pub fn principal_moments(t: &Matrix) -> [f64; 3] {
    let m = nalgebra::Matrix3::from_fn(|r, c| t.col(c)[r]);
    let mut e: Vec<f64> = m.symmetric_eigenvalues().iter().copied().collect();
    e.sort_by(|a, b| a.total_cmp(b));
    [e[0], e[1], e[2]]
}
