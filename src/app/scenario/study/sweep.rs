//! `[[sweep]]` tables: parameter lists expanded into named cases, every combination
//! (`combine = "product"`, the default) or the lists side by side (`"zip"`).
//!
//! ```toml
//! [[sweep]]
//! name = "mu_seed"                 # the cases: mu_seed_1 … mu_seed_4
//! scenario = "straight_irregular.toml"
//! friction = [0.2, 0.4]
//! irregularity_seed = [1, 2]
//! ```

use std::path::{Path, PathBuf};

use super::spec::{CaseSource, CaseSpec};
use crate::app::scenario::ScenarioError;
use crate::track::file::line_of;
use crate::track::irregularity::Spectrum;

/// How a sweep's lists combine.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Deserialize, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Combine {
    /// Every combination of the lists' values (the first list varies slowest).
    #[default]
    Product,
    /// The lists side by side: the k-th case takes every list's k-th value (equal lengths).
    Zip,
}

/// One `[[sweep]]` table: a scenario and lists of the values a case may override.
#[derive(Clone, Debug, PartialEq, serde::Deserialize, serde::Serialize)]
#[serde(deny_unknown_fields)]
pub struct SweepSpec {
    /// Name: its cases are `<name>_1`, `<name>_2`, … in expansion order.
    pub name: String,
    /// Scenario file, relative to the study file.
    pub scenario: PathBuf,
    /// How the lists combine: `product` (default) or `zip`.
    #[serde(default)]
    pub combine: Combine,
    /// Speeds [km/h].
    #[serde(default)]
    pub speed_kmh: Vec<f64>,
    /// Distances \[m\].
    #[serde(default)]
    pub distance_m: Vec<f64>,
    /// Time steps \[s\].
    #[serde(default)]
    pub dt_s: Vec<f64>,
    /// Friction coefficients.
    #[serde(default)]
    pub friction: Vec<f64>,
    /// Vehicle files, relative to the study file.
    #[serde(default)]
    pub vehicle: Vec<PathBuf>,
    /// Track files, relative to the study file.
    #[serde(default)]
    pub track: Vec<PathBuf>,
    /// Seeds of the random irregularities.
    #[serde(default)]
    pub irregularity_seed: Vec<u64>,
    /// Irregularity spectra (`ore_b176_low`, `ore_b176_high`).
    #[serde(default)]
    pub spectrum: Vec<Spectrum>,
}

/// One value a sweep sets on a case.
type Setter = Box<dyn Fn(&mut CaseSpec, usize)>;

impl SweepSpec {
    /// The lists given: (key, length, how a value sets a case).
    fn lists(&self) -> Vec<(&'static str, usize, Setter)> {
        let mut out: Vec<(&'static str, usize, Setter)> = Vec::new();
        macro_rules! list {
            ($key:literal, $field:ident) => {
                if !self.$field.is_empty() {
                    let values = self.$field.clone();
                    out.push((
                        $key,
                        values.len(),
                        Box::new(move |c: &mut CaseSpec, k: usize| {
                            c.$field = Some(values[k].clone())
                        }),
                    ));
                }
            };
        }
        list!("speed_kmh", speed_kmh);
        list!("distance_m", distance_m);
        list!("dt_s", dt_s);
        list!("friction", friction);
        list!("vehicle", vehicle);
        list!("track", track);
        list!("irregularity_seed", irregularity_seed);
        list!("spectrum", spectrum);
        out
    }
}

/// The cases of the `nth` (0-based) sweep, appended to `cases`; a sweep with no list, lists
/// of unequal lengths to zip, or more than `max` cases in all is an error naming its line.
pub(super) fn expand(
    sweep: &SweepSpec,
    nth: usize,
    cases: &mut Vec<CaseSpec>,
    max: usize,
    (path, text): (&Path, &str),
) -> Result<(), ScenarioError> {
    let invalid = |problem: String, value: String| ScenarioError::Invalid {
        file: path.display().to_string(),
        line: line_of(text, "[[sweep]]", nth),
        problem: format!("sweep `{}`: {problem}", sweep.name),
        value,
    };
    let lists = sweep.lists();
    if lists.is_empty() {
        return Err(invalid(
            "no list to sweep (speed_kmh, friction, irregularity_seed, …)".into(),
            String::new(),
        ));
    }
    let lengths: Vec<usize> = lists.iter().map(|l| l.1).collect();
    let count = match sweep.combine {
        Combine::Product => lengths
            .iter()
            .try_fold(1usize, |n, &l| n.checked_mul(l))
            .unwrap_or(usize::MAX),
        Combine::Zip if lengths.iter().all(|&l| l == lengths[0]) => lengths[0],
        Combine::Zip => {
            let shown: Vec<String> = lists.iter().map(|l| format!("{} {}", l.0, l.1)).collect();
            return Err(invalid(
                "the lists to zip must have one length".into(),
                shown.join(", "),
            ));
        }
    };
    if count.saturating_add(cases.len()) > max {
        return Err(invalid(
            format!("at most {max} cases in a study"),
            count.to_string(),
        ));
    }
    for k in 0..count {
        let mut case = CaseSpec::new(format!("{}_{}", sweep.name, k + 1), sweep.scenario.clone());
        case.source = CaseSource::Sweep(nth);
        // product: the first list varies slowest
        let mut rest = k;
        for (i, (_, len, set)) in lists.iter().enumerate() {
            let index = match sweep.combine {
                Combine::Zip => k,
                Combine::Product => {
                    let inner: usize = lengths[i + 1..].iter().product();
                    let idx = rest / inner;
                    rest %= inner;
                    idx.min(len - 1)
                }
            };
            set(&mut case, index);
        }
        cases.push(case);
    }
    Ok(())
}
