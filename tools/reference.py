#!/usr/bin/env python3
"""Writes docs/reference.md from the parsers' own structs: every key of the scenario, track
and study files (name, default, meaning from the field's doc comment, which states the unit),
every attribute of the vehicle file's rail elements, and every column or field of the output
files. Run from the repository's root: `python3 tools/reference.py`. `tests/reference.rs`
holds the result against the parsers (every key they accept is documented here, and nothing
documented is unknown to them).
"""

import pathlib
import re

ROOT = pathlib.Path(__file__).resolve().parents[1]


def source(path):
    return (ROOT / path).read_text()


def struct_fields(text, name, kind="struct"):
    """(key, doc, attrs, type) of each field of `pub struct NAME {…}` (or an enum variant's)."""
    m = re.search(r"pub %s %s\b[^{]*\{" % (kind, re.escape(name)), text)
    if not m:
        raise SystemExit(f"no {kind} {name}")
    i, depth = m.end(), 1
    j = i
    while depth:
        depth += {"{": 1, "}": -1}.get(text[j], 0)
        j += 1
    return fields_of(text[i:j - 1])


def variant_fields(text, enum, variant):
    m = re.search(r"pub enum %s\b[^{]*\{" % re.escape(enum), text)
    body = text[m.end():]
    v = re.search(r"\n\s*%s\s*\{" % variant, body)
    i, depth = v.end(), 1
    j = i
    while depth:
        depth += {"{": 1, "}": -1}.get(body[j], 0)
        j += 1
    return fields_of(body[i:j - 1])


def fields_of(body):
    out, doc, attrs = [], [], []
    for line in body.split("\n"):
        s = line.strip()
        if s.startswith("///"):
            doc.append(s[3:].strip())
        elif s.startswith("#["):
            attrs.append(s)
        elif re.match(r"(pub )?[a-z_0-9]+:", s):
            name, typ = s.split(":", 1)
            name = name.replace("pub ", "").strip()
            a = " ".join(attrs)
            r = re.search(r'rename = "([^"]+)"', a)
            key = r.group(1) if r else name
            if "serde(skip)" not in a:
                out.append((key, clean(" ".join(doc)), a, typ.strip().rstrip(",")))
            doc, attrs = [], []
    return out


def clean(doc):
    doc = re.sub(r"\[`([^`]+)`\]\([^)]*\)", r"`\1`", doc)
    doc = re.sub(r"\[([^\]]+)\]\((crate|super)[^)]*\)", r"\1", doc)
    doc = re.sub(r"\[`([^`]+)`\]", r"`\1`", doc)
    return doc.replace("\\[", "[").replace("\\]", "]").replace("|", "\\|")


def fn_value(text, fn):
    m = re.search(r"fn %s\(\) -> [^{]+\{\s*([^}]*?)\s*\}" % re.escape(fn), text)
    return m.group(1).strip().rstrip(";") if m else "?"


def default_impl(text, name):
    m = re.search(r"impl Default for %s \{.*?Self \{(.*?)\n\s*\}\n\s*\}" % re.escape(name), text, re.S)
    vals = {}
    if m:
        for k, v in re.findall(r"(\w+): ([^,\n]+),", m.group(1)):
            vals[k] = v.strip()
    return vals


def default_of(text, field, struct_defaults):
    key, _, attrs, typ = field
    m = re.search(r'default = "([^"]+)"', attrs)
    if m:
        return f"`{fn_value(text, m.group(1))}`"
    if struct_defaults is not None:
        name = field_name(field)
        if name in struct_defaults:
            v = struct_defaults[name]
            m = re.fullmatch(r"[A-Z]\w*::([A-Z]\w*)", v)
            return f'`"{m.group(1).lower()}"`' if m else f"`{v}`"
    if "default" in attrs or struct_defaults is not None:
        if typ.startswith("Option"):
            return "none"
        if typ.startswith("Vec"):
            return "none"
        if typ == "bool":
            return "`false`"
        if typ in ("f64", "u64", "usize"):
            return "`0`"
        return "as stated"
    return "**required**"


def field_name(field):
    return field[0]


def table(title, text, fields, struct_defaults=None, note="", tag=None):
    rows = [f"### {title}", ""]
    if note:
        rows += [note, ""]
    rows += ["| key | default | meaning |", "|---|---|---|"]
    if tag:
        rows.append(f'| `type` | **required** | `"{tag}"` |')
    for f in fields:
        rows.append(f"| `{f[0]}` | {default_of(text, f, struct_defaults)} | {f[1]} |")
    return "\n".join(rows) + "\n"


URDF = """Plain URDF plus elements in the namespace `https://rapier-rail.org/urdf/1` (declare
`xmlns:rail`); see [vehicle-files.md](vehicle-files.md) for the rules. Lengths in m, angles in
rad, stiffness in N/m, damping in N·s/m, forces in N; `xyz` in the parent link's frame.

### `<rail:suspension>`: one spring–damper between two bodies

| attribute | default | meaning |
|---|---|---|
| `name` | **required** | element name (unique) |
| `parent` | **required** | parent link: the element's axes are fixed in its frame |
| `child` | **required** | child link |
| `xyz` | **required** | the attachment point, the same on both bodies at rest [m] |
| `rpy` | `0 0 0` | the element's axes relative to the parent's [rad] |
| `kx`, `ky`, `kz` | `0` | stiffness along each axis [N/m] |
| `cx`, `cy`, `cz` | `0` | viscous damping along each axis [N·s/m] |
| `stop_x`, `stop_y`, `stop_z` | none | a bump stop's free play either side [m] |
| `kstop_x`, `kstop_y`, `kstop_z` | none | the bump stop's stiffness past its play [N/m] |
| `table_x`, `table_y`, `table_z` | none | a force–deflection table `"x:f x:f …"` [m:N] instead of `k<axis>` |
| `dtable_x`, `dtable_y`, `dtable_z` | none | a force–rate table [m/s:N] instead of `c<axis>` |
| `kseries_x`, `kseries_y`, `kseries_z` | none | a stiffness in series with `c<axis>` (a Maxwell damper) [N/m] |
| `friction_x`, `friction_y`, `friction_z` | none | a Coulomb friction force along the axis [N] |
| `mu_x`, `mu_y`, `mu_z` | none | a friction coefficient times `normal_<axis>`'s static preload |
| `normal_x`, `normal_y`, `normal_z` | none | `"element:axis"`: the element whose preload presses the friction |
| `kstick_x`, `kstick_y`, `kstick_z` | F / 0.1 mm | the friction element's stick stiffness [N/m] |

### `<rail:anti_roll_bar>`: a torsion bar

| attribute | default | meaning |
|---|---|---|
| `name` | **required** | element name |
| `parent` | **required** | the body carrying the bar |
| `child` | **required** | the body its links reach |
| `xyz` | **required** | the bar's centre on the parent [m] |
| `rpy` | `0 0 0` | the bar's axes relative to the parent's [rad] |
| `half_span` | **required** | the links' lateral distance from the centre [m] |
| `roll_stiffness` | **required** | roll stiffness [N·m/rad] |

### `<rail:wheelset>`: a link that runs on the rails

| attribute | default | meaning |
|---|---|---|
| `link` | **required** | the wheelset's link |
| `nominal_rolling_radius` | **required** | rolling radius at the tread datum [m]; the axle must sit this high above the rail |
| `flange_back_distance` | **required** | the inner distance between the flange backs [m] |
| `tread_datum_from_flange_back` | `0.070` | each tread datum's distance from its flange back [m] |
| `wheel_profile` | `S1002` | `S1002`, `CONE1:20`, `CONE1:40` or a profile file relative to the URDF's folder |
"""


def main():
    spec = source("src/app/scenario/spec.rs")
    irr = source("src/track/irregularity/mod.rs")
    wear = source("src/app/output/sample.rs")
    rcf = source("src/app/output/rcf.rs")
    trk = source("src/track/file.rs")
    ali = source("src/track/alignment.rs")
    flex = source("src/track/flexible/config.rs")
    tur = source("src/track/turnout.rs")
    study = source("src/app/scenario/study/spec.rs")
    stats = source("src/app/output/stats.rs")
    row = source("src/app/scenario/study/table.rs")
    res = source("src/app/scenario/study/results.rs")
    csv = source("src/app/output/wheels_csv.rs")

    out = ["# Reference: every key, attribute, column and field", "",
           "Written by `tools/reference.py` from the parsers' own definitions (the meaning is each",
           "field's documentation, which states its unit); `tests/reference.rs` checks that every key",
           "the parsers accept is here and that nothing here is unknown to them. Unknown keys are",
           "errors naming the file and line.", ""]

    out += ["## Scenario file", ""]
    out.append(table("Scenario file: top level", spec, struct_fields(spec, "ScenarioSpec")))
    out.append(table("Scenario file: `[irregularities]`", irr, struct_fields(irr, "IrregularitySpec")))
    out.append(table("Scenario file: `[output]`", spec, struct_fields(spec, "OutputSpec")))
    out.append(table("Scenario file: `[wear]`", wear, struct_fields(wear, "WearModel")))
    out.append(table("Scenario file: `[[loads]]`", spec, struct_fields(spec, "LoadSpec")))
    out.append(table("Scenario file: `[rail_steel]` and `[wheel_steel]`", rcf,
                     struct_fields(rcf, "SteelSpec"), {}))

    out += ["## Track file", ""]
    out.append(table("Track file: top level", trk, struct_fields(trk, "TrackFile")))
    for v in ("Straight", "Curve", "Transition"):
        out.append(table(f"Track file: `[[segment]]` with `type = \"{v.lower()}\"`", ali,
                         variant_fields(ali, "Segment", v), tag=v.lower()))
    out.append(table("Track file: `[vertical]` with `type = \"cosine_dip\"`", trk,
                     variant_fields(trk, "VerticalSpec", "CosineDip"),
                     note="`type = \"level\"` (the default) takes no other key.",
                     tag="cosine_dip"))
    out.append(table("Track file: `[flexible]`", flex, struct_fields(flex, "FlexibleTrackConfig"),
                     default_impl(flex, "FlexibleTrackConfig")))
    out.append(table("Track file: `[[flexible.section]]`", flex, struct_fields(flex, "SectionRow")))
    out.append(table("Track file: `[turnout]`", tur, struct_fields(tur, "TurnoutSpec")))
    out.append(table("Track file: `[[turnout.blade]]`", tur, struct_fields(tur, "BladeRow")))

    out += ["## Study file", ""]
    out.append(table("Study file: top level", study, struct_fields(study, "StudySpec")))
    out.append(table("Study file: `[[case]]`", study, struct_fields(study, "CaseSpec")))
    sweep = source("src/app/scenario/study/sweep.rs")
    out.append(table("Study file: `[[sweep]]`", sweep, struct_fields(sweep, "SweepSpec"),
                     note="Each list expands into cases `<name>_1`, `<name>_2`, …; the lists are "
                          "the `[[case]]` keys of the same name, relative paths to the study file."))
    out.append(table("Study file: `[ellipse]`", study, struct_fields(study, "EllipseSpec")))
    out.append(table("Study file: `[switch_pressure]`", study, struct_fields(study, "SwitchPressureSpec")))

    out += ["## Vehicle file: the rail elements", "",
            URDF]

    out += ["## Outputs", "",
            "### `wheels.csv`", "",
            clean(re.search(r"/// The `wheels.csv` writer: (.*?)\npub struct CsvWriter",
                            csv, re.S).group(1).replace("\n/// ", " ").replace("///", "")).replace("`CSV_PATCHES`", "4")
            .replace(".\n ", ". "), ""]
    for title, text, name in (("`summary.json`: top level", stats, "Summary"),
                              ("`summary.json`: `wheels[]`", stats, "WheelSummary"),
                              ("`summary.json`: the statistics of a signal", stats, "Stats"),
                              ("`study_summary.csv`", row, "CaseRow"),
                              ("`study.json`: top level", res, "StudyResult"),
                              ("`study.json`: `cases[]`", res, "CaseResult"),
                              ("`study.json`: `cases[].parameters`", res, "CaseParameters"),
                              ("`study.json`: `ellipse[]`", res, "EllipsePoint"),
                              ("`study.json`: `switch_pressure[]`", res, "SwitchPressurePoint")):
        rows = [f"### {title}", "", "| field | meaning |", "|---|---|"]
        for f in struct_fields(text, name):
            rows.append(f"| `{f[0]}` | {f[1]} |")
        out.append("\n".join(rows) + "\n")
    (ROOT / "docs/reference.md").write_text("\n".join(out).rstrip("\n") + "\n")


if __name__ == "__main__":
    main()
