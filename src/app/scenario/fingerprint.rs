//! The fingerprint of a run's inputs, stored in its `summary.json` (`input_hash`): the code
//! version, the resolved scenario (overrides applied) and the bytes of every file it reads
//! (vehicle, track, measured irregularities). `study --resume` reuses a case's results only
//! when the fingerprint of its complete results equals its own.

use std::path::{Path, PathBuf};

use super::{Scenario, ScenarioError, COACH_URDF};

pub(crate) use crate::fingerprint::Fnv;

impl Scenario {
    /// The fingerprint of this run's inputs (hex).
    pub fn input_hash(&self) -> Result<String, ScenarioError> {
        let mut h = Fnv::new();
        h.feed(concat!("rapier-rail ", env!("CARGO_PKG_VERSION")).as_bytes());
        h.feed(self.name.as_bytes());
        let spec = serde_json::to_string(&self.spec).map_err(|e| ScenarioError::Invalid {
            file: self.file.display().to_string(),
            line: 0,
            problem: format!("cannot fingerprint the scenario: {e}"),
            value: String::new(),
        })?;
        h.feed(spec.as_bytes());
        // the bytes the vehicle was read from (its URDF and wheel profile files, hashed as
        // they were parsed: a file changed since does not pass for the model's)
        match (&self.vehicle.source, self.vehicle.input_hash) {
            (_, Some(read)) => h.feed(&read.to_le_bytes()),
            (Some(p), None) => h.feed(&self.bytes(p)?),
            (None, None) => h.feed(COACH_URDF.as_bytes()),
        }
        for f in self.data_files() {
            // a file that does not read counts as missing here: its own reader says why
            match std::fs::read(&f) {
                Ok(bytes) => h.feed(&bytes),
                Err(_) => h.feed(b"\0unreadable\0"),
            }
        }
        Ok(format!("{:016x}", h.0))
    }

    /// The files the run reads besides the scenario and the vehicle: the track file and the
    /// measured irregularity files, resolved.
    fn data_files(&self) -> Vec<PathBuf> {
        let base = self.base_dir();
        let s = &self.spec;
        let irr = s.irregularities.as_ref();
        [
            s.track.as_ref(),
            irr.and_then(|i| i.vertical_file.as_ref()),
            irr.and_then(|i| i.lateral_file.as_ref()),
        ]
        .into_iter()
        .flatten()
        .map(|f| base.join(f))
        .collect()
    }

    /// Every file the run reads: the scenario, the vehicle file (unless built in), the track
    /// file and the measured irregularity files, resolved.
    pub fn input_files(&self) -> Vec<PathBuf> {
        let mut files = vec![self.file.clone()];
        files.extend(self.vehicle.source.clone());
        files.extend(self.data_files());
        files
    }

    /// An error if writing `outputs` (file names) into `out_dir` would replace one of the
    /// run's [`Scenario::input_files`] (`simulate … --out .` beside a measured irregularity
    /// file called `wheels.csv`).
    pub fn check_outputs_spare_inputs(
        &self,
        out_dir: &Path,
        outputs: &[&str],
    ) -> Result<(), ScenarioError> {
        let Ok(dir) = out_dir.canonicalize() else {
            return Ok(()); // not there yet: nothing in it to replace
        };
        for input in self.input_files() {
            let Ok(input) = input.canonicalize() else {
                continue;
            };
            let clash = input.parent() == Some(dir.as_path())
                && input
                    .file_name()
                    .is_some_and(|n| outputs.iter().any(|o| n == std::ffi::OsStr::new(o)));
            if clash {
                return Err(ScenarioError::Invalid {
                    file: self.file.display().to_string(),
                    line: 0,
                    problem: format!(
                        "the output directory {} holds an input of this run that an output \
                         would replace: choose another --out",
                        out_dir.display()
                    ),
                    value: input.display().to_string(),
                });
            }
        }
        Ok(())
    }

    fn bytes(&self, p: &Path) -> Result<Vec<u8>, ScenarioError> {
        std::fs::read(p).map_err(|source| ScenarioError::Io {
            file: p.display().to_string(),
            source,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_fingerprint_follows_every_input() {
        let dir = std::env::temp_dir().join(format!("rr-fp-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let irr = dir.join("v.csv");
        std::fs::write(&irr, "0,0\n10,0.001\n").unwrap();
        let text = "speed_kmh = 100.0\n[irregularities]\nvertical_file = \"v.csv\"\n";
        let f = dir.join("s.toml");
        let a = Scenario::parse(text, &f).unwrap();
        let h0 = a.input_hash().unwrap();
        assert_eq!(h0, a.input_hash().unwrap(), "deterministic");
        let faster = a.clone().with_speed_kmh(120.0).unwrap();
        assert_ne!(h0, faster.input_hash().unwrap(), "an override");
        std::fs::write(&irr, "0,0\n10,0.002\n").unwrap();
        assert_ne!(h0, a.input_hash().unwrap(), "a file's bytes");
        let _ = std::fs::remove_dir_all(&dir);
    }
}
