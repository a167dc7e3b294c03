//! What a study writes: `study.json` (and each shard's file).

use crate::app::output::Summary;

/// One case's result in `study.json`.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct CaseResult {
    /// Case name.
    pub name: String,
    /// Index in the study's case list.
    pub index: usize,
    /// Scenario file.
    pub scenario: String,
    /// Speed [km/h].
    pub speed_kmh: f64,
    /// The case's other parameters, as run (overrides applied).
    #[serde(default)]
    pub parameters: CaseParameters,
    /// The run's `summary.json`.
    pub summary: Summary,
}

/// The parameters a case may vary besides its speed, as the case ran them.
#[derive(Clone, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct CaseParameters {
    /// Wheel–rail friction coefficient.
    pub friction: f64,
    /// Time step \[s\].
    pub dt_s: f64,
    /// Distance run \[m\].
    pub distance_m: f64,
    /// Vehicle file (empty: the built-in coach).
    pub vehicle: String,
    /// Track file (empty: rigid straight track).
    pub track: String,
    /// Irregularity spectrum (empty: none, or measured files only).
    pub spectrum: String,
    /// Seed of the random irregularities (none without them).
    pub irregularity_seed: Option<u64>,
}

impl CaseParameters {
    /// A scenario's parameters.
    pub fn of(s: &crate::app::scenario::Scenario) -> Self {
        let irr = s.spec.irregularities.as_ref();
        let name = |p: &Option<std::path::PathBuf>| {
            p.as_ref()
                .map_or_else(String::new, |p| p.display().to_string())
        };
        Self {
            friction: s.spec.friction,
            dt_s: s.spec.dt_s,
            distance_m: s.distance_m(),
            vehicle: name(&s.spec.vehicle),
            track: name(&s.spec.track),
            spectrum: irr.and_then(|i| i.spectrum).map_or_else(String::new, |sp| {
                serde_json::to_value(sp)
                    .ok()
                    .and_then(|v| v.as_str().map(String::from))
                    .unwrap_or_default()
            }),
            irregularity_seed: irr.filter(|i| i.spectrum.is_some()).map(|i| i.seed),
        }
    }
}

/// One switch-blade contact of the study.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct SwitchPressurePoint {
    /// Vertical load \[N\].
    pub load_n: f64,
    /// Normal force \[N\].
    pub normal_force_n: f64,
    /// Contact area on half-spaces \[m²\].
    pub area_m2: f64,
    /// Largest pressure \[Pa\].
    pub p_max_pa: f64,
    /// Hertz peak pressure \[Pa\].
    pub hertz_p0_pa: f64,
    /// Hertz ellipse area \[m²\].
    pub hertz_area_m2: f64,
    /// The pressure map (relative to the output directory).
    pub map: String,
    /// Below the surface (R260 rail steel): stresses, plasticity, fatigue, the von Mises
    /// section's PNG.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub subsurface: Option<crate::app::output::assessment::SubsurfacePatchOutput>,
    /// The exact tangential solution of the blade's patch (Kalker's steady rolling with its
    /// creepages at 30 m/s, free rolling), its traction map's PNG.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub tangential: Option<crate::app::output::assessment::TangentialPatchOutput>,
}

/// One point of the ellipse sweep.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct EllipsePoint {
    /// Vertical load per wheel \[N\].
    pub load_n: f64,
    /// Lateral shift of the wheelset \[m\].
    pub shift_m: f64,
    /// `left` or `right`.
    pub side: String,
    /// Patch number on that wheel (0: the first found).
    pub patch: usize,
    /// Normal force \[N\].
    pub normal_force_n: f64,
    /// Semi-axis in the rolling direction \[m\].
    pub a_m: f64,
    /// Lateral semi-axis \[m\].
    pub b_m: f64,
    /// Hertz peak pressure \[Pa\].
    pub p0_pa: f64,
    /// Contact angle \[rad\].
    pub contact_angle_rad: f64,
    /// Lateral position of the contact in the track frame \[m\].
    pub y_track_m: f64,
}

/// `study.json` (and each shard's file).
#[derive(Clone, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct StudyResult {
    /// Study name.
    pub study: String,
    /// Number of cases in the study (the ellipse sweep included).
    pub total_cases: usize,
    /// `I/N` for a shard's file, absent for the whole study.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub shard: Option<String>,
    /// Fingerprint of the study file's contents (its cases and sweeps as parsed): shards
    /// joined must have been run from the same study.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub study_hash: Option<String>,
    /// Wall time \[s\] (of the shard, or the sum of the shards' when joined).
    pub wall_s: f64,
    /// Case results in study order.
    pub cases: Vec<CaseResult>,
    /// The ellipse sweep (empty if not in this shard or not in the study).
    #[serde(default)]
    pub ellipse: Vec<EllipsePoint>,
    /// The switch-blade contacts on half-spaces (with the ellipse sweep's job).
    #[serde(default)]
    pub switch_pressure: Vec<SwitchPressurePoint>,
}
