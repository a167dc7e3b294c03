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

    /// This run's fingerprint now, or an error if it is not `before`, taken before the world
    /// was built: a track or irregularity file changed while the run read it would pass for
    /// the one parsed.
    pub(crate) fn inputs_unchanged_since(&self, before: &str) -> Result<String, ScenarioError> {
        #[cfg(test)]
        tests::WHILE_READ.with(|hook| hook.take().map(|f| f()));
        let after = self.input_hash()?;
        if after == before {
            return Ok(after);
        }
        Err(ScenarioError::Invalid {
            file: self.file.display().to_string(),
            line: 0,
            problem: "an input file (track, irregularities) changed while the run read it: \
                      run it again"
                .into(),
            value: format!("fingerprint {before} before, {after} after"),
        })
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

    thread_local! {
        /// Called once where a run has read its inputs and checks that they did not change:
        /// what a file changed at that moment does, deterministically.
        pub(super) static WHILE_READ: std::cell::Cell<Option<Box<dyn FnOnce()>>> =
            const { std::cell::Cell::new(None) };
    }

    #[test]
    fn a_track_file_changed_while_the_run_reads_it_stops_the_run() {
        let dir = std::env::temp_dir().join(format!("rr-race-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        let root = Path::new(env!("CARGO_MANIFEST_DIR"));
        let track = dir.join("t.toml");
        let original = std::fs::read_to_string(root.join("tracks/straight.toml")).unwrap();
        std::fs::write(&track, &original).unwrap();
        let text = "name = \"race\"\ntrack = \"t.toml\"\nrails = \"rigid\"\nstart_m = 50.0\n\
                    distance_m = 0.5\n";
        let sc = Scenario::parse(text, &dir.join("s.toml")).unwrap();
        let out = dir.join("out");
        // unchanged: the run goes through and stores the fingerprint taken before it
        let before = sc.input_hash().unwrap();
        let summary = sc.run(&out, |_| {}).unwrap();
        assert_eq!(summary.input_hash.as_deref(), Some(before.as_str()));
        // changed after the world was built from it, before the run's first step
        let edited = track.clone();
        let changed = original.clone() + "\n# edited while read\n";
        WHILE_READ.with(|h| {
            h.set(Some(Box::new(move || {
                std::fs::write(edited, changed).unwrap()
            })))
        });
        std::fs::remove_dir_all(&out).unwrap();
        let err = sc.run(&out, |_| {}).unwrap_err().to_string();
        assert!(err.contains("changed while the run read it"), "{err}");
        assert!(
            !out.join("summary.json").exists(),
            "no result of the other bytes"
        );
        let _ = std::fs::remove_dir_all(&dir);
    }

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
