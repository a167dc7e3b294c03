//! `docs/reference.md` against the parsers: every key each table of the scenario, track and
//! study files accepts, and every attribute of the vehicle file's rail elements, is documented
//! in its section, and every key documented there is accepted. The accepted keys are the
//! parsers' own: each is asked with an unknown key, and its error lists the keys it knows.
#![cfg(feature = "cli")]

mod common;

use std::collections::BTreeSet;

use rapier_rail::app::output::rcf::SteelSpec;
use rapier_rail::app::output::WearModel;
use rapier_rail::app::scenario::study::{
    CaseSpec, EllipseSpec, StudySpec, SweepSpec, SwitchPressureSpec,
};
use rapier_rail::app::scenario::{LoadSpec, OutputSpec, ScenarioSpec};
use rapier_rail::track::file::VerticalSpec;
use rapier_rail::track::flexible::{FlexibleTrackConfig, SectionRow};
use rapier_rail::track::irregularity::IrregularitySpec;
use rapier_rail::track::turnout::{BladeRow, TurnoutSpec};
use rapier_rail::track::{Segment, TrackFile};
use rapier_rail::vehicle::VehicleModel;

/// The backticked names of a serde "unknown field" message's list.
fn listed(message: &str) -> BTreeSet<String> {
    let list = message
        .split_once("expected")
        .map(|(_, l)| l)
        .unwrap_or_else(|| panic!("no list of keys in {message:?}"));
    let list = list.split_once("\n").map_or(list, |(l, _)| l);
    list.split('`')
        .skip(1)
        .step_by(2)
        .map(String::from)
        .collect()
}

/// The keys a serde table accepts: what it says when given an unknown one (`prefix` first, for
/// a tagged variant's `type`).
fn accepted<T: serde::de::DeserializeOwned>(prefix: &str) -> BTreeSet<String> {
    let text = format!("{prefix}zzz_probe = 1\n");
    match toml::from_str::<T>(&text) {
        Ok(_) => panic!("{prefix:?}: an unknown key was accepted"),
        Err(e) => {
            let mut keys = listed(e.message());
            if !prefix.is_empty() {
                keys.insert("type".into());
            }
            keys
        }
    }
}

/// The attributes a rail element of a URDF accepts: what the reader says of an unknown one.
fn attributes(element: &str) -> BTreeSet<String> {
    let urdf = format!(
        r#"<robot name="probe" xmlns:rail="https://rapier-rail.org/urdf/1">
  <link name="track"/>
  <rail:{element} zzz_probe="1"/>
</robot>"#
    );
    let e = match VehicleModel::from_urdf_str(&urdf, "probe.urdf") {
        Ok(_) => panic!("{element}: an unknown attribute was accepted"),
        Err(e) => e.to_string(),
    };
    let known = e
        .split_once("known: ")
        .map(|(_, k)| k)
        .unwrap_or_else(|| panic!("no list of attributes in {e:?}"));
    let known = known.split_once(')').map_or(known, |(k, _)| k);
    known
        .split(',')
        .map(|k| k.trim().to_string())
        .filter(|k| !k.is_empty())
        .collect()
}

/// The keys of the first column of the table under the heading `### {title}`.
fn documented(doc: &str, title: &str) -> BTreeSet<String> {
    let start = doc
        .find(&format!("### {title}\n"))
        .unwrap_or_else(|| panic!("docs/reference.md has no section {title:?}"));
    let section = &doc[start..];
    let end = section[4..].find("\n#").map_or(section.len(), |e| e + 4);
    section[..end]
        .lines()
        .filter(|l| l.starts_with("| `"))
        .flat_map(|l| {
            let cell = l.split('|').nth(1).unwrap_or("");
            cell.split('`')
                .skip(1)
                .step_by(2)
                .map(String::from)
                .collect::<Vec<_>>()
        })
        .collect()
}

#[test]
fn every_key_the_parsers_accept_is_documented_and_nothing_else() {
    let doc = std::fs::read_to_string(common::repo("docs/reference.md")).expect("reference");
    let sections: Vec<(&str, BTreeSet<String>)> = vec![
        ("Scenario file: top level", accepted::<ScenarioSpec>("")),
        (
            "Scenario file: `[irregularities]`",
            accepted::<IrregularitySpec>(""),
        ),
        ("Scenario file: `[output]`", accepted::<OutputSpec>("")),
        ("Scenario file: `[wear]`", accepted::<WearModel>("")),
        ("Scenario file: `[[loads]]`", accepted::<LoadSpec>("")),
        (
            "Scenario file: `[rail_steel]` and `[wheel_steel]`",
            accepted::<SteelSpec>(""),
        ),
        ("Track file: top level", accepted::<TrackFile>("")),
        (
            "Track file: `[[segment]]` with `type = \"straight\"`",
            accepted::<Segment>("type = \"straight\"\n"),
        ),
        (
            "Track file: `[[segment]]` with `type = \"curve\"`",
            accepted::<Segment>("type = \"curve\"\n"),
        ),
        (
            "Track file: `[[segment]]` with `type = \"transition\"`",
            accepted::<Segment>("type = \"transition\"\n"),
        ),
        (
            "Track file: `[vertical]` with `type = \"cosine_dip\"`",
            accepted::<VerticalSpec>("type = \"cosine_dip\"\n"),
        ),
        (
            "Track file: `[flexible]`",
            accepted::<FlexibleTrackConfig>(""),
        ),
        (
            "Track file: `[[flexible.section]]`",
            accepted::<SectionRow>(""),
        ),
        ("Track file: `[turnout]`", accepted::<TurnoutSpec>("")),
        ("Track file: `[[turnout.blade]]`", accepted::<BladeRow>("")),
        ("Study file: top level", accepted::<StudySpec>("")),
        ("Study file: `[[case]]`", accepted::<CaseSpec>("")),
        ("Study file: `[[sweep]]`", accepted::<SweepSpec>("")),
        ("Study file: `[ellipse]`", accepted::<EllipseSpec>("")),
        (
            "Study file: `[switch_pressure]`",
            accepted::<SwitchPressureSpec>(""),
        ),
        (
            "`<rail:suspension>`: one spring–damper between two bodies",
            attributes("suspension"),
        ),
        (
            "`<rail:anti_roll_bar>`: a torsion bar",
            attributes("anti_roll_bar"),
        ),
        (
            "`<rail:wheelset>`: a link that runs on the rails",
            attributes("wheelset"),
        ),
    ];
    let mut problems = Vec::new();
    for (title, keys) in &sections {
        assert!(!keys.is_empty(), "{title}: no keys found");
        let doc_keys = documented(&doc, title);
        for k in keys.difference(&doc_keys) {
            problems.push(format!("{title}: `{k}` is accepted but not documented"));
        }
        for k in doc_keys.difference(keys) {
            problems.push(format!("{title}: `{k}` is documented but not accepted"));
        }
    }
    assert!(problems.is_empty(), "{}", problems.join("\n"));
}

#[test]
fn every_wheels_csv_column_is_documented() {
    let doc = std::fs::read_to_string(common::repo("docs/reference.md")).expect("reference");
    let start = doc.find("### `wheels.csv`").expect("a wheels.csv section");
    let section = &doc[start..];
    let section = &section[..section[4..].find("\n#").map_or(section.len(), |e| e + 4)];
    let table = rapier_rail::app::output::WheelTable::new();
    for (name, _) in table.columns() {
        // the patch columns p1_… p4_ are documented once, without their prefix
        let base = match name.split_once('_') {
            Some((p, rest)) if p.len() == 2 && p.starts_with('p') => rest,
            _ => name.as_str(),
        };
        let listed = section
            .split('`')
            .skip(1)
            .step_by(2)
            .any(|group| group.split(',').any(|c| c.trim() == base));
        assert!(
            listed,
            "wheels.csv column {name} ({base}) is not documented"
        );
    }
}
