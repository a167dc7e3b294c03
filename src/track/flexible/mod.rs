//! The flexible track: both rails as Euler–Bernoulli beams ([`BeamLayer`]) in vertical and
//! lateral bending on discrete supports (or a continuous foundation), over a window that moves
//! with the vehicles. It is a force element: the wheel–rail contact forces load the rails at the
//! contact points, and the rails' deflection shifts the rail profiles in the contact search.
//!
//! In the time loop the rails step with the vehicles through [`FlexibleTrack::begin_coupled_step`],
//! [`FlexibleTrack::add_contact_force`] and [`FlexibleTrack::end_coupled_step`] (see
//! `coupled`: wheel and rail meet at the same instant).
//!
//! Frames: the local track frame (x along the track, y to the left, z up). Rail displacements
//! are measured from the static equilibrium under the track's own weight: vertical positive up,
//! lateral positive to the left (+y) for both rails.
//!
//! Default parameters: 60E1 rails (EN 13674-1: I_v = 3038 cm⁴, I_l = 512.3 cm⁴, 60.21 kg/m,
//! E = 210 GPa) on Zhai's ballasted track (Zhai, Wang & Lin 2004, per rail seat: pad
//! 65 MN/m, 75 kN·s/m; half sleeper 125.5 kg; ballast 137.75 MN/m, 58.8 kN·s/m, 531.4 kg;
//! subgrade 77.5 MN/m, 31.15 kN·s/m; spacing 0.6 m). Laterally the rail seat is pad – sleeper –
//! ballast with typical values (pad 30 MN/m, 60 kN·s/m; ballast 50 MN/m, 40 kN·s/m) that are
//! assumptions, not measured data; each half sleeper moves on its own (the sleeper's rigid
//! coupling of the two rails and the rail's torsion are not modelled).

mod config;
mod coupled;

pub use config::{ConfigError, FlexibleTrackConfig, FoundationKind, SectionRow};

use super::beam::{Absorber, BeamLayer, Foundation, HhtAlpha, Section, SectionTable};
use rapier3d_f64::math::Vector;

/// The state of a rail at one station.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct RailDeflection {
    /// Vertical displacement (up) \[m\].
    pub vertical_m: f64,
    /// Lateral displacement (+y, to the left) \[m\].
    pub lateral_m: f64,
    /// Vertical velocity [m/s].
    pub vertical_velocity_m_s: f64,
    /// Lateral velocity [m/s].
    pub lateral_velocity_m_s: f64,
    /// Slope of the vertical deflection dw/dx [–].
    pub vertical_slope: f64,
    /// Slope of the lateral deflection dv/dx [–].
    pub lateral_slope: f64,
}

impl RailDeflection {
    /// Velocity of the rail surface under a point moving along it at `speed_m_s` (material
    /// velocity plus the convective part speed × slope), in the local track frame [m/s].
    pub fn surface_velocity_m_s(&self, speed_m_s: f64) -> Vector {
        Vector::new(
            0.0,
            self.lateral_velocity_m_s + speed_m_s * self.lateral_slope,
            self.vertical_velocity_m_s + speed_m_s * self.vertical_slope,
        )
    }

    /// The convective part alone, speed × slope [m/s]: how the bent rail turns the wheel's path.
    /// This is the rail velocity the contact's creepages use. The rail's own vibration velocity
    /// is left out: it would enter the creep forces as a damper of f₂₂/v ≈ 3.6e5 N·s/m
    /// (100 km/h) on the rail's few kilograms of local mass, integrated explicitly, which
    /// chatters at the Nyquist frequency of the vehicle's time step (measured: ±500 N in the
    /// wheel load at 250 µs and 100 µs); the creepage it adds is of order 1e-4 (mm/s of rail
    /// vibration over tens of m/s).
    pub fn convective_velocity_m_s(&self, speed_m_s: f64) -> Vector {
        Vector::new(
            0.0,
            speed_m_s * self.lateral_slope,
            speed_m_s * self.vertical_slope,
        )
    }
}

/// One rail: vertical and lateral beams.
#[derive(Clone, Debug)]
struct RailBeams {
    vertical: BeamLayer,
    lateral: BeamLayer,
}

/// Both rails over a window that moves with the vehicles.
#[derive(Clone, Debug)]
pub struct FlexibleTrack {
    config: FlexibleTrackConfig,
    rails: [RailBeams; 2],
    /// Time step of the step under way \[s\].
    dt_s: f64,
    /// The step the rails take at the next coupled force pass \[s\] (see [`coupled`]).
    pending_s: Option<f64>,
    /// The contact forces of the last coupled pass.
    previous: Vec<coupled::PointLoad>,
    /// Those of the pass under way.
    current: Vec<coupled::PointLoad>,
}

/// Free rail kept beyond the outermost axles at each end of the window \[m\].
pub const WINDOW_MARGIN_M: f64 = 15.0;

impl FlexibleTrack {
    /// A window of at least `config.window_m` covering stations `rear_m`…`front_m` (the
    /// vehicles' axles) with [`WINDOW_MARGIN_M`] to spare at each end, centred on them.
    pub fn new(
        config: FlexibleTrackConfig,
        rear_m: f64,
        front_m: f64,
    ) -> Result<Self, ConfigError> {
        Self::with_rail_sections(config, rear_m, front_m, [None, None])
    }

    /// [`FlexibleTrack::new`] with the sections of rail k (vertical, lateral) given by
    /// `rail_sections[k]` where present instead of the configuration's (a turnout's switch
    /// panel on one side).
    pub fn with_rail_sections(
        config: FlexibleTrackConfig,
        rear_m: f64,
        front_m: f64,
        rail_sections: [Option<(SectionTable, SectionTable)>; 2],
    ) -> Result<Self, ConfigError> {
        config.validate()?;
        let spacing = config.sleeper_spacing_m;
        let length = config
            .window_m
            .max(front_m - rear_m + 2.0 * WINDOW_MARGIN_M);
        config.check_window_budget(length)?;
        let bays = (length / spacing).ceil() as usize;
        let centre = 0.5 * (rear_m + front_m);
        // sleepers at whole multiples of the spacing
        let start = ((centre - 0.5 * bays as f64 * spacing) / spacing).floor() * spacing;
        let (fv, fl) = config.foundations();
        let (tv, tl) = config.tables();
        let m = config.rail_mass_kg_per_m;
        let layer = |per: usize, ei: f64, table: Option<SectionTable>, f: Foundation| {
            let mut l = BeamLayer::new(
                spacing,
                per,
                bays,
                start,
                Section {
                    ei_n_m2: ei,
                    mass_per_m_kg: m,
                },
                table,
                f,
            );
            l.integrator = HhtAlpha {
                rho_inf: config.rho_inf,
            };
            l.set_absorber(Absorber::default_for(bays as f64 * spacing));
            l
        };
        let rails = [0, 1].map(|k| {
            let (tv, tl) = match &rail_sections[k] {
                Some((v, l)) => (Some(v.clone()), Some(l.clone())),
                None => (tv.clone(), tl.clone()),
            };
            RailBeams {
                vertical: layer(
                    config.elements_per_bay,
                    config.ei_vertical_n_m2(),
                    tv,
                    fv.clone(),
                ),
                lateral: layer(
                    config.lateral_elements_per_bay,
                    config.ei_lateral_n_m2(),
                    tl,
                    fl.clone(),
                ),
            }
        });
        Ok(FlexibleTrack {
            config,
            rails,
            dt_s: 0.0,
            pending_s: None,
            previous: Vec::new(),
            current: Vec::new(),
        })
    }

    /// The parameters.
    pub fn config(&self) -> &FlexibleTrackConfig {
        &self.config
    }

    /// Station of the window's first sleeper \[m\].
    pub fn start_m(&self) -> f64 {
        self.rails[0].vertical.start_m
    }

    /// Station of the window's last sleeper \[m\].
    pub fn end_m(&self) -> f64 {
        self.rails[0].vertical.end_m()
    }

    /// Moves the window forward so that the axles between `rear_m` and `front_m` stay centred
    /// (to within a sleeper bay). Returns false when they no longer fit between the margins
    /// (an axle behind the window or the vehicles spread out).
    pub fn follow(&mut self, rear_m: f64, front_m: f64) -> bool {
        let spacing = self.config.sleeper_spacing_m;
        let centre = 0.5 * (rear_m + front_m);
        let mid = 0.5 * (self.start_m() + self.end_m());
        let bays = ((centre - mid) / spacing).floor();
        if bays >= 1.0 {
            for r in &mut self.rails {
                r.vertical.shift(bays as usize);
                r.lateral.shift(bays as usize);
            }
        }
        rear_m >= self.start_m() + 0.5 * WINDOW_MARGIN_M
            && front_m <= self.end_m() - 0.5 * WINDOW_MARGIN_M
    }

    /// Deflection of rail `rail` (0 left, 1 right) at station `x_m`.
    pub fn deflection(&self, rail: usize, x_m: f64) -> RailDeflection {
        let r = &self.rails[rail.min(1)];
        let (w, wd, ws) = r.vertical.at(x_m);
        let (v, vd, vs) = r.lateral.at(x_m);
        RailDeflection {
            vertical_m: w,
            lateral_m: v,
            vertical_velocity_m_s: wd,
            lateral_velocity_m_s: vd,
            vertical_slope: ws,
            lateral_slope: vs,
        }
    }

    /// Adds a force on rail `rail` at station `x_m` (local track frame: y lateral, z vertical;
    /// the longitudinal part is not carried) to the load of the next step.
    pub fn add_force(&mut self, rail: usize, x_m: f64, force_n: Vector) {
        let r = &mut self.rails[rail.min(1)];
        r.vertical.add_force(x_m, force_n.z);
        r.lateral.add_force(x_m, force_n.y);
    }

    /// Prepares a step of `dt_s`: factorises the rails' effective matrices (once per time step
    /// size) and predicts their motion over the step without forces.
    pub fn prepare(&mut self, dt_s: f64) {
        self.dt_s = dt_s;
        let [l, r] = &mut self.rails;
        l.vertical
            .predict_quad(&mut r.vertical, &mut l.lateral, &mut r.lateral, dt_s);
    }

    /// The weight 1 − α_f of the end of the step in the state at which the step's forces act
    /// (HHT-α): a force that depends on the rail's position is consistent with the
    /// integrator when taken at u_n + (1 − α_f)(u_{n+1} − u_n).
    pub fn end_weight(&self) -> f64 {
        HhtAlpha {
            rho_inf: self.config.rho_inf,
        }
        .end_weight()
    }

    /// The time step of the step begun by [`FlexibleTrack::prepare`] \[s\].
    pub fn dt_s(&self) -> f64 {
        self.dt_s
    }

    /// How far rail `rail` moves under a force at `x_load` over the coming step, seen at
    /// `x_eval`, per newton [m/N], vertical and lateral: the one-step response of the beam,
    /// weighted by 1 − α_f (the state the step's forces act at), plus the instantaneous bending
    /// of the loaded element (see [`BeamLayer::element_compliance`]).
    pub fn coupling_compliance(&self, rail: usize, x_eval: f64, x_load: f64) -> (f64, f64) {
        let r = &self.rails[rail.min(1)];
        let w = self.end_weight();
        let of = |l: &BeamLayer| {
            w * l.one_step_compliance_at(x_eval, x_load) + l.element_compliance(x_eval, x_load)
        };
        (of(&r.vertical), of(&r.lateral))
    }

    /// The instantaneous part of [`FlexibleTrack::coupling_compliance`] alone: the bending of
    /// the loaded element at `x_eval` under a unit force at `x_load` [m/N], vertical and
    /// lateral (what a static deflection under a point force adds to the beam's nodal field).
    pub fn coupling_compliance_now(&self, rail: usize, x_eval: f64, x_load: f64) -> (f64, f64) {
        let r = &self.rails[rail.min(1)];
        (
            r.vertical.element_compliance(x_eval, x_load),
            r.lateral.element_compliance(x_eval, x_load),
        )
    }

    /// Displacement of rail `rail` (y lateral, z vertical) where a point moving from `x_from`
    /// now to `x_to` at the time the coming step's forces act (1 − α_f into the step) finds
    /// it, relative to where it is at `x_from` now, without the step's forces \[m\].
    pub fn approach_motion(&self, rail: usize, x_from: f64, x_to: f64) -> Vector {
        let r = &self.rails[rail.min(1)];
        let w = self.end_weight();
        let of = |l: &BeamLayer| {
            let now = l.at(x_to).0;
            w * (l.predicted_displacement(x_to) - now) + (now - l.at(x_from).0)
        };
        Vector::new(0.0, of(&r.lateral), of(&r.vertical))
    }

    /// Advances both rails by `dt_s` under the forces added since the last step.
    pub fn step(&mut self, dt_s: f64) {
        let [l, r] = &mut self.rails;
        l.vertical.step_pair(&mut r.vertical, dt_s);
        l.lateral.step_pair(&mut r.lateral, dt_s);
    }

    /// Sets both rails to their static deflection under the forces added since the last step.
    pub fn settle(&mut self) {
        for r in &mut self.rails {
            r.vertical.solve_static();
            r.lateral.solve_static();
        }
    }

    /// The vertical beam of a rail (for tests, receptances and plots).
    pub fn vertical_layer(&self, rail: usize) -> &BeamLayer {
        &self.rails[rail.min(1)].vertical
    }

    /// The lateral beam of a rail.
    pub fn lateral_layer(&self, rail: usize) -> &BeamLayer {
        &self.rails[rail.min(1)].lateral
    }

    /// Degrees of freedom of the whole window (both rails, both planes).
    pub fn dofs(&self) -> usize {
        self.rails
            .iter()
            .map(|r| r.vertical.dofs() + r.lateral.dofs())
            .sum()
    }
}
