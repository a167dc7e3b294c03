//! Where and how a vehicle starts: station, speed, preload, colliders, guidance.

/// How the wheelsets are guided.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Guidance {
    /// Dynamic wheelsets on the wheel–rail contact (default).
    #[default]
    Contact,
    /// Wheelsets moved kinematically along the rigid rails (no contact forces).
    Prescribed,
}

/// How a vehicle's suspension starts.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Start {
    /// Preloaded so that the vehicle starts in static equilibrium (default).
    #[default]
    Preloaded,
    /// Springs at their free length: the vehicle settles under gravity.
    FreeLength,
}

/// Whether a vehicle gets rapier colliders.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Colliders {
    /// One collider per body from the URDF `<collision>` shapes (default).
    #[default]
    FromUrdf,
    /// None: the vehicle only interacts through its force elements, and a step is cheaper.
    None,
}

/// Where and how a vehicle starts.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct VehiclePlacement {
    /// Station of the vehicle's centre along the track at t = 0 \[m\].
    pub x_m: f64,
    /// Forward speed [m/s].
    pub speed_m_s: f64,
    /// How the vehicle starts (default: in static equilibrium, preloaded).
    pub start: Start,
    /// Largest displacement of a body from its nominal (moving) rest position before the run is
    /// declared unstable \[m\].
    pub instability_limit_m: f64,
    /// Largest speed of a body relative to the vehicle's nominal motion before the run is
    /// declared unstable [m/s].
    pub instability_speed_m_s: f64,
    /// Whether rapier colliders are made from the URDF `<collision>` shapes (default: yes).
    pub colliders: Colliders,
    /// How the wheelsets are guided.
    pub guidance: Guidance,
}

impl Default for VehiclePlacement {
    fn default() -> Self {
        Self {
            x_m: 0.0,
            speed_m_s: 0.0,
            start: Start::Preloaded,
            instability_limit_m: 2.0,
            instability_speed_m_s: 50.0,
            colliders: Colliders::FromUrdf,
            guidance: Guidance::Contact,
        }
    }
}

impl VehiclePlacement {
    /// Vehicle centre at distance `x_m` \[m\].
    pub fn at_m(x_m: f64) -> Self {
        Self {
            x_m,
            ..Default::default()
        }
    }
    /// Sets the forward speed [m/s].
    pub fn speed_m_s(mut self, v: f64) -> Self {
        self.speed_m_s = v;
        self
    }
    /// Sets the forward speed [km/h].
    pub fn speed_kmh(self, v: f64) -> Self {
        self.speed_m_s(v / 3.6)
    }
    /// Inserts no colliders (see [`VehiclePlacement::colliders`]).
    pub fn without_colliders(mut self) -> Self {
        self.colliders = Colliders::None;
        self
    }
    /// Moves the wheelsets kinematically along the rails instead of the contact.
    pub fn prescribed(mut self) -> Self {
        self.guidance = Guidance::Prescribed;
        self
    }
    /// Starts with unloaded springs (free length) instead of the static preload.
    pub fn without_preload(mut self) -> Self {
        self.start = Start::FreeLength;
        self
    }
}
