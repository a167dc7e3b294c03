//! The parameters of a flexible track (a track file's `[flexible]` table), their checks, and
//! what follows from them: bending stiffnesses, the foundations of the beam layers, the
//! section tables of a turnout's panel.

use crate::track::beam::{Foundation, Link, Section, SectionTable};

/// The parameters of a flexible track (the `[flexible]` table of a track file).
#[derive(Clone, Debug, PartialEq, serde::Deserialize, serde::Serialize)]
#[serde(default, deny_unknown_fields)]
pub struct FlexibleTrackConfig {
    /// `"discrete"` supports at the sleepers (default) or a `"continuous"` Winkler foundation
    /// with the supports' series stiffness and damping smeared over the sleeper spacing.
    pub foundation: FoundationKind,
    /// Sleeper spacing \[m\].
    pub sleeper_spacing_m: f64,
    /// Hermite elements per sleeper bay in vertical bending (3: the wheel load converges to
    /// 1 % of its dynamic part at 100–350 km/h; with 2 the element passing coincides with the
    /// sleeper passing's second harmonic and adds to it).
    pub elements_per_bay: usize,
    /// Hermite elements per sleeper bay in lateral bending (2: lateral deflection within 0.3 %
    /// of a 6-element mesh on straight track).
    pub lateral_elements_per_bay: usize,
    /// Length of rail modelled around the vehicles \[m\] (enlarged to cover every axle with
    /// 15 m to spare at each end).
    pub window_m: f64,
    /// Young's modulus of the rail steel \[Pa\].
    pub rail_e_pa: f64,
    /// Second moment of area for vertical bending \[m⁴\].
    pub rail_i_vertical_m4: f64,
    /// Second moment of area for lateral bending \[m⁴\].
    pub rail_i_lateral_m4: f64,
    /// Rail mass [kg/m].
    pub rail_mass_kg_per_m: f64,
    /// Railpad vertical stiffness per rail seat [N/m].
    pub pad_stiffness_n_per_m: f64,
    /// Railpad vertical damping per rail seat [N·s/m].
    pub pad_damping_n_s_per_m: f64,
    /// Sleeper mass per rail seat (half a sleeper) \[kg\].
    pub sleeper_mass_kg: f64,
    /// Ballast vertical stiffness per rail seat [N/m].
    pub ballast_stiffness_n_per_m: f64,
    /// Ballast vertical damping per rail seat [N·s/m].
    pub ballast_damping_n_s_per_m: f64,
    /// Vibrating ballast mass per rail seat \[kg\].
    pub ballast_mass_kg: f64,
    /// Subgrade stiffness per rail seat [N/m].
    pub subgrade_stiffness_n_per_m: f64,
    /// Subgrade damping per rail seat [N·s/m].
    pub subgrade_damping_n_s_per_m: f64,
    /// Railpad/fastening lateral stiffness per rail seat [N/m].
    pub pad_lateral_stiffness_n_per_m: f64,
    /// Railpad/fastening lateral damping per rail seat [N·s/m].
    pub pad_lateral_damping_n_s_per_m: f64,
    /// Ballast lateral stiffness per rail seat [N/m].
    pub ballast_lateral_stiffness_n_per_m: f64,
    /// Ballast lateral damping per rail seat [N·s/m].
    pub ballast_lateral_damping_n_s_per_m: f64,
    /// Spectral radius at infinite frequency of the HHT-α integrator (½ … 1).
    pub rho_inf: f64,
    /// Rail sections varying along the track (variable cross-section); empty: uniform.
    #[serde(rename = "section")]
    pub sections: Vec<SectionRow>,
}

/// Discrete supports or a continuous foundation.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Deserialize, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum FoundationKind {
    /// Pad – sleeper – ballast – subgrade at every sleeper.
    #[default]
    Discrete,
    /// A Winkler foundation with the smeared support stiffness.
    Continuous,
}

/// One station of a variable rail section (linear between stations, constant beyond).
#[derive(Clone, Copy, Debug, PartialEq, serde::Deserialize, serde::Serialize)]
#[serde(deny_unknown_fields)]
pub struct SectionRow {
    /// Station \[m\].
    pub x_m: f64,
    /// Vertical bending stiffness E I_v [N·m²].
    pub ei_vertical_n_m2: f64,
    /// Lateral bending stiffness E I_l [N·m²].
    pub ei_lateral_n_m2: f64,
    /// Mass [kg/m].
    pub mass_kg_per_m: f64,
}

impl Default for FlexibleTrackConfig {
    fn default() -> Self {
        FlexibleTrackConfig {
            foundation: FoundationKind::Discrete,
            sleeper_spacing_m: 0.6,
            elements_per_bay: 3,
            lateral_elements_per_bay: 2,
            window_m: 60.0,
            rail_e_pa: 2.1e11,
            rail_i_vertical_m4: 3038e-8,
            rail_i_lateral_m4: 512.3e-8,
            rail_mass_kg_per_m: 60.21,
            pad_stiffness_n_per_m: 6.5e7,
            pad_damping_n_s_per_m: 7.5e4,
            sleeper_mass_kg: 125.5,
            ballast_stiffness_n_per_m: 1.3775e8,
            ballast_damping_n_s_per_m: 5.88e4,
            ballast_mass_kg: 531.4,
            subgrade_stiffness_n_per_m: 7.75e7,
            subgrade_damping_n_s_per_m: 3.115e4,
            pad_lateral_stiffness_n_per_m: 3.0e7,
            pad_lateral_damping_n_s_per_m: 6.0e4,
            ballast_lateral_stiffness_n_per_m: 5.0e7,
            ballast_lateral_damping_n_s_per_m: 4.0e4,
            rho_inf: 0.9,
            sections: Vec::new(),
        }
    }
}

/// Memory of one beam element of the rail window, its layers and caches \[bytes\]: measured
/// 4.3 kB per vertical element (resident size of `rapier-rail track` with windows of 60 and
/// 3 000 m), rounded up.
const BYTES_PER_ELEMENT: f64 = 5_000.0;

/// A parameter out of range: its name and value.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("flexible track: {name} = {value} ({problem})")]
pub struct ConfigError {
    /// The parameter's name as in the track file.
    pub name: String,
    /// Its value.
    pub value: f64,
    /// What is wrong.
    pub problem: String,
}

/// Checks that every named value is finite and passes `ok`.
fn check(values: &[(&str, f64)], ok: fn(f64) -> bool, problem: &str) -> Result<(), ConfigError> {
    for &(name, value) in values {
        if !(value.is_finite() && ok(value)) {
            return Err(ConfigError {
                name: name.into(),
                value,
                problem: problem.into(),
            });
        }
    }
    Ok(())
}

/// Series stiffness of springs [N/m].
fn series(values: &[f64]) -> f64 {
    1.0 / values.iter().map(|k| 1.0 / k).sum::<f64>()
}

impl FlexibleTrackConfig {
    /// Checks every value.
    pub fn validate(&self) -> Result<(), ConfigError> {
        let positive = [
            ("sleeper_spacing_m", self.sleeper_spacing_m),
            ("window_m", self.window_m),
            ("rail_e_pa", self.rail_e_pa),
            ("rail_i_vertical_m4", self.rail_i_vertical_m4),
            ("rail_i_lateral_m4", self.rail_i_lateral_m4),
            ("rail_mass_kg_per_m", self.rail_mass_kg_per_m),
            ("pad_stiffness_n_per_m", self.pad_stiffness_n_per_m),
            ("sleeper_mass_kg", self.sleeper_mass_kg),
            ("ballast_stiffness_n_per_m", self.ballast_stiffness_n_per_m),
            ("ballast_mass_kg", self.ballast_mass_kg),
            (
                "subgrade_stiffness_n_per_m",
                self.subgrade_stiffness_n_per_m,
            ),
            (
                "pad_lateral_stiffness_n_per_m",
                self.pad_lateral_stiffness_n_per_m,
            ),
            (
                "ballast_lateral_stiffness_n_per_m",
                self.ballast_lateral_stiffness_n_per_m,
            ),
        ];
        check(&positive, |v| v > 0.0, "must be positive")?;
        let non_negative = [
            ("pad_damping_n_s_per_m", self.pad_damping_n_s_per_m),
            ("ballast_damping_n_s_per_m", self.ballast_damping_n_s_per_m),
            (
                "subgrade_damping_n_s_per_m",
                self.subgrade_damping_n_s_per_m,
            ),
            (
                "pad_lateral_damping_n_s_per_m",
                self.pad_lateral_damping_n_s_per_m,
            ),
            (
                "ballast_lateral_damping_n_s_per_m",
                self.ballast_lateral_damping_n_s_per_m,
            ),
        ];
        check(&non_negative, |v| v >= 0.0, "must be zero or positive")?;
        self.validate_mesh()?;
        self.validate_sections()
    }

    /// The mesh and the integrator.
    fn validate_mesh(&self) -> Result<(), ConfigError> {
        let bounded = [
            ("sleeper_spacing_m", self.sleeper_spacing_m, 0.1, 5.0),
            ("window_m", self.window_m, 1.0, 5000.0),
        ];
        for (name, value, lo, hi) in bounded {
            if !(lo..=hi).contains(&value) {
                return Err(ConfigError {
                    name: name.into(),
                    value,
                    problem: format!("must be {lo} to {hi}"),
                });
            }
        }
        if !(1..=32).contains(&self.lateral_elements_per_bay) {
            return Err(ConfigError {
                name: "lateral_elements_per_bay".into(),
                value: self.lateral_elements_per_bay as f64,
                problem: "must be 1 to 32".into(),
            });
        }
        if !(1..=32).contains(&self.elements_per_bay) {
            return Err(ConfigError {
                name: "elements_per_bay".into(),
                value: self.elements_per_bay as f64,
                problem: "must be 1 to 32".into(),
            });
        }
        self.check_window_budget(self.window_m)?;
        if !(self.rho_inf.is_finite() && (0.5..=1.0).contains(&self.rho_inf)) {
            return Err(ConfigError {
                name: "rho_inf".into(),
                value: self.rho_inf,
                problem: "must be between 0.5 and 1".into(),
            });
        }
        Ok(())
    }

    /// Checks the memory a rail window of `length_m` needs against
    /// [`crate::limits::MEMORY_BUDGET_BYTES`].
    pub fn check_window_budget(&self, length_m: f64) -> Result<(), ConfigError> {
        let elements = 2.0
            * (length_m / self.sleeper_spacing_m)
            * (self.elements_per_bay + self.lateral_elements_per_bay) as f64;
        crate::limits::check_budget(
            "the rail window",
            elements * BYTES_PER_ELEMENT,
            "window_m × elements_per_bay / sleeper_spacing_m too large",
        )
        .map_err(|problem| ConfigError {
            name: "window_m".into(),
            value: length_m,
            problem,
        })
    }

    /// The section table: stations increasing, properties positive.
    fn validate_sections(&self) -> Result<(), ConfigError> {
        let mut last = f64::NEG_INFINITY;
        for (i, s) in self.sections.iter().enumerate() {
            if !(s.x_m.is_finite() && s.x_m > last) {
                return Err(ConfigError {
                    name: format!("section[{i}].x_m"),
                    value: s.x_m,
                    problem: "stations must increase".into(),
                });
            }
            last = s.x_m;
            for (name, value) in [
                ("ei_vertical_n_m2", s.ei_vertical_n_m2),
                ("ei_lateral_n_m2", s.ei_lateral_n_m2),
                ("mass_kg_per_m", s.mass_kg_per_m),
            ] {
                if !(value.is_finite() && value > 0.0) {
                    return Err(ConfigError {
                        name: format!("section[{i}].{name}"),
                        value,
                        problem: "must be positive".into(),
                    });
                }
            }
        }
        Ok(())
    }

    /// Vertical bending stiffness of the rail [N·m²].
    pub fn ei_vertical_n_m2(&self) -> f64 {
        self.rail_e_pa * self.rail_i_vertical_m4
    }

    /// Lateral bending stiffness of the rail [N·m²].
    pub fn ei_lateral_n_m2(&self) -> f64 {
        self.rail_e_pa * self.rail_i_lateral_m4
    }

    /// Static vertical stiffness of one rail seat: pad, ballast and subgrade in series [N/m].
    pub fn seat_stiffness_n_per_m(&self) -> f64 {
        series(&[
            self.pad_stiffness_n_per_m,
            self.ballast_stiffness_n_per_m,
            self.subgrade_stiffness_n_per_m,
        ])
    }

    /// The vertical support stiffness smeared over the sleeper spacing: the Winkler modulus
    /// [N/m²] of the continuous foundation.
    pub fn foundation_modulus_n_m2(&self) -> f64 {
        self.seat_stiffness_n_per_m() / self.sleeper_spacing_m
    }

    /// Critical speed of a load on the rail on the continuous foundation with this modulus,
    /// v_cr = (4 k EI / m²)^¼ [m/s].
    pub fn critical_speed_m_s(&self) -> f64 {
        (4.0 * self.foundation_modulus_n_m2() * self.ei_vertical_n_m2()
            / self.rail_mass_kg_per_m.powi(2))
        .powf(0.25)
    }

    /// The vertical and lateral foundations these parameters describe.
    pub fn foundations(&self) -> (Foundation, Foundation) {
        let s = self.sleeper_spacing_m;
        match self.foundation {
            FoundationKind::Discrete => (
                Foundation::Discrete(vec![
                    Link {
                        stiffness_n_per_m: self.pad_stiffness_n_per_m,
                        damping_n_s_per_m: self.pad_damping_n_s_per_m,
                        mass_kg: self.sleeper_mass_kg,
                    },
                    Link {
                        stiffness_n_per_m: self.ballast_stiffness_n_per_m,
                        damping_n_s_per_m: self.ballast_damping_n_s_per_m,
                        mass_kg: self.ballast_mass_kg,
                    },
                    Link {
                        stiffness_n_per_m: self.subgrade_stiffness_n_per_m,
                        damping_n_s_per_m: self.subgrade_damping_n_s_per_m,
                        mass_kg: 0.0,
                    },
                ]),
                Foundation::Discrete(vec![
                    Link {
                        stiffness_n_per_m: self.pad_lateral_stiffness_n_per_m,
                        damping_n_s_per_m: self.pad_lateral_damping_n_s_per_m,
                        mass_kg: self.sleeper_mass_kg,
                    },
                    Link {
                        stiffness_n_per_m: self.ballast_lateral_stiffness_n_per_m,
                        damping_n_s_per_m: self.ballast_lateral_damping_n_s_per_m,
                        mass_kg: 0.0,
                    },
                ]),
            ),
            FoundationKind::Continuous => {
                // smeared: the series stiffness, and the series damping (a static-equivalent
                // simplification: the sleeper and ballast masses are left out)
                let damp = |c: &[f64]| {
                    if c.iter().all(|&v| v > 0.0) {
                        series(c)
                    } else {
                        0.0
                    }
                };
                (
                    Foundation::Continuous {
                        modulus_n_m2: self.foundation_modulus_n_m2(),
                        damping_n_s_m2: damp(&[
                            self.pad_damping_n_s_per_m,
                            self.ballast_damping_n_s_per_m,
                            self.subgrade_damping_n_s_per_m,
                        ]) / s,
                    },
                    Foundation::Continuous {
                        modulus_n_m2: series(&[
                            self.pad_lateral_stiffness_n_per_m,
                            self.ballast_lateral_stiffness_n_per_m,
                        ]) / s,
                        damping_n_s_m2: damp(&[
                            self.pad_lateral_damping_n_s_per_m,
                            self.ballast_lateral_damping_n_s_per_m,
                        ]) / s,
                    },
                )
            }
        }
    }

    pub(super) fn tables(&self) -> (Option<SectionTable>, Option<SectionTable>) {
        if self.sections.is_empty() {
            return (None, None);
        }
        let x: Vec<f64> = self.sections.iter().map(|s| s.x_m).collect();
        let v = self
            .sections
            .iter()
            .map(|s| Section {
                ei_n_m2: s.ei_vertical_n_m2,
                mass_per_m_kg: s.mass_kg_per_m,
            })
            .collect();
        let l = self
            .sections
            .iter()
            .map(|s| Section {
                ei_n_m2: s.ei_lateral_n_m2,
                mass_per_m_kg: s.mass_kg_per_m,
            })
            .collect();
        (
            Some(SectionTable {
                x_m: x.clone(),
                sections: v,
            }),
            Some(SectionTable {
                x_m: x,
                sections: l,
            }),
        )
    }
}
