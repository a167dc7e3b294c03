//! Vehicle description: rigid bodies, suspension elements and wheelsets, read from URDF.
//!
//! A [`VehicleModel`] is plain data in the vehicle frame at rest (the track frame under the
//! vehicle's centre: x forward, y left, z up, origin at top-of-rail level). It is produced by
//! [`VehicleModel::from_urdf_file`] (see [`urdf`] for the file format and its extension
//! elements) and consumed by the rapier builder ([`crate::sim::RailSystem::insert_vehicle`]) and
//! by the analytical model ([`crate::analytical::LinearModel`]), so both see the same vehicle.

mod error;
pub mod urdf;

pub use error::VehicleError;

use rapier3d_f64::math::{Matrix, Pose, Vector};

use crate::suspension::SpringDamper;

/// What a body is in the vehicle, found from the file's topology.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum BodyRole {
    /// The root body of the vehicle (child of the track reference link, or the root link).
    Carbody,
    /// A body that carries wheelsets and is not the carbody.
    Bogie,
    /// A body named by a `<rail:wheelset>` element.
    Wheelset,
    /// Any other body.
    Other,
}

impl BodyRole {
    /// Lower-case name used in labels and output.
    pub fn name(self) -> &'static str {
        match self {
            BodyRole::Carbody => "carbody",
            BodyRole::Bogie => "bogie",
            BodyRole::Wheelset => "wheelset",
            BodyRole::Other => "body",
        }
    }
}

/// A collision shape attached to a body, in the body's link frame.
#[derive(Clone, Debug, PartialEq)]
pub struct CollisionShape {
    /// Name of the URDF `<collision>` element, if any (wheel colliders are found by name).
    pub name: Option<String>,
    /// Pose of the shape in the link frame. For cylinders and capsules the axis is the
    /// local z axis of this pose (URDF convention).
    pub pose: Pose,
    /// The geometry.
    pub geometry: ShapeGeometry,
}

/// URDF geometries that have a rapier counterpart.
#[derive(Clone, Debug, PartialEq)]
pub enum ShapeGeometry {
    /// Box with half extents \[m\].
    Cuboid {
        /// Half extents along the shape's x, y, z \[m\].
        half_extents_m: Vector,
    },
    /// Cylinder along the shape's z axis.
    Cylinder {
        /// Radius \[m\].
        radius_m: f64,
        /// Full length \[m\].
        length_m: f64,
    },
    /// Capsule along the shape's z axis.
    Capsule {
        /// Radius \[m\].
        radius_m: f64,
        /// Length of the cylindrical part \[m\].
        length_m: f64,
    },
    /// Sphere.
    Ball {
        /// Radius \[m\].
        radius_m: f64,
    },
}

/// One rigid body of the vehicle (a URDF link, with any `fixed` children merged into it).
#[derive(Clone, Debug, PartialEq)]
pub struct BodyModel {
    /// Link name.
    pub name: String,
    /// Role in the vehicle.
    pub role: BodyRole,
    /// Pose of the link frame in the vehicle frame at rest.
    pub pose: Pose,
    /// Mass \[kg\].
    pub mass_kg: f64,
    /// Centre of mass in the link frame \[m\].
    pub com_local_m: Vector,
    /// Inertia tensor about the centre of mass, in link-frame axes [kg·m²].
    pub inertia_local_kg_m2: Matrix,
    /// Collision shapes, in the link frame.
    pub collisions: Vec<CollisionShape>,
    /// 1-based line of the `<link>` element in the source file (0 when built in code).
    pub line: u32,
}

impl BodyModel {
    /// Centre of mass in the vehicle frame at rest \[m\].
    pub fn com_vehicle_m(&self) -> Vector {
        self.pose.transform_point(self.com_local_m)
    }

    /// Inertia tensor about the centre of mass in vehicle-frame axes at rest [kg·m²].
    pub fn inertia_vehicle_kg_m2(&self) -> Matrix {
        let r = Matrix::from_quat(self.pose.rotation);
        r * self.inertia_local_kg_m2 * r.transpose()
    }
}

/// Rail data of a wheelset (`<rail:wheelset>`).
#[derive(Clone, Debug, PartialEq)]
pub struct WheelsetModel {
    /// Index of the wheelset body in [`VehicleModel::bodies`].
    pub body: usize,
    /// Nominal rolling radius at the tread datum (taping line) \[m\].
    pub nominal_rolling_radius_m: f64,
    /// Flange-back distance (inner distance between the wheel flange backs) \[m\].
    pub flange_back_distance_m: f64,
    /// Lateral distance of each tread datum from the flange back \[m\] (EN 13715: 0.070).
    pub tread_datum_from_flange_back_m: f64,
    /// Wheel profile reference: a built-in name (`S1002`) or a file path.
    pub wheel_profile: String,
    /// 1-based line of the element in the source file (0 when built in code).
    pub line: u32,
}

impl WheelsetModel {
    /// Half the lateral distance between the two tread datums (taping lines) \[m\]:
    /// 0.750 m for a 1.360 m flange-back distance.
    pub fn half_tread_datum_distance_m(&self) -> f64 {
        0.5 * self.flange_back_distance_m + self.tread_datum_from_flange_back_m
    }
}

/// A whole vehicle at rest: bodies, suspension elements and wheelsets.
#[derive(Clone, Debug, PartialEq)]
pub struct VehicleModel {
    /// The URDF robot name.
    pub name: String,
    /// The file it was read from, if any (for messages).
    pub source: Option<std::path::PathBuf>,
    /// The fingerprint of the bytes it was read from (the URDF, then each wheel profile file
    /// in wheelset order: [`crate::fingerprint::Fnv`]), if read from a file: a result is
    /// matched to the inputs as parsed, not as they are on disk later.
    pub input_hash: Option<u64>,
    /// Rigid bodies (one per URDF link with inertia, fixed children merged).
    pub bodies: Vec<BodyModel>,
    /// Suspension force elements between bodies.
    pub suspensions: Vec<SpringDamper>,
    /// Anti-roll bars between bodies.
    pub anti_roll_bars: Vec<crate::suspension::AntiRollBar>,
    /// Wheelsets, each naming one body.
    pub wheelsets: Vec<WheelsetModel>,
    /// The wheel profile files read with the vehicle, by the resolved path their wheelsets'
    /// [`WheelsetModel::wheel_profile`] names: parsed once, from the bytes fingerprinted in
    /// [`VehicleModel::input_hash`]. A wheelset's profile not found here (a built-in name, a
    /// model built or edited in code) is loaded by name when the vehicle is used.
    pub wheel_profiles:
        std::collections::BTreeMap<String, std::sync::Arc<crate::profile::WheelProfile>>,
}

impl VehicleModel {
    /// Reads a vehicle from a URDF file with `rail:` extension elements (see [`urdf`]).
    pub fn from_urdf_file(path: impl AsRef<std::path::Path>) -> Result<Self, VehicleError> {
        urdf::read_file(path.as_ref())
    }

    /// Reads a vehicle from URDF text; `file` is only used in error messages.
    pub fn from_urdf_str(text: &str, file: &str) -> Result<Self, VehicleError> {
        urdf::read_str(text, file)
    }

    /// Total mass \[kg\].
    pub fn total_mass_kg(&self) -> f64 {
        self.bodies.iter().map(|b| b.mass_kg).sum()
    }

    /// Index of the body with this name.
    pub fn body_index(&self, name: &str) -> Option<usize> {
        self.bodies.iter().position(|b| b.name == name)
    }

    /// Indices of the bodies with a given role, in file order.
    pub fn bodies_with_role(&self, role: BodyRole) -> impl Iterator<Item = usize> + '_ {
        self.bodies
            .iter()
            .enumerate()
            .filter(move |(_, b)| b.role == role)
            .map(|(i, _)| i)
    }

    /// The wheelset data of a body, if it is a wheelset.
    pub fn wheelset_of_body(&self, body: usize) -> Option<&WheelsetModel> {
        self.wheelsets.iter().find(|w| w.body == body)
    }

    /// A copy with every damping coefficient set to zero (for conservation checks).
    pub fn without_damping(&self) -> Self {
        let mut m = self.clone();
        for s in &mut m.suspensions {
            s.damping_n_s_per_m = Vector::ZERO;
        }
        m
    }

    /// Name of the source file for messages (`<memory>` when built in code).
    pub fn source_name(&self) -> String {
        self.source
            .as_ref()
            .map(|p| p.display().to_string())
            .unwrap_or_else(|| "<memory>".to_string())
    }
}
