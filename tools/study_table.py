#!/usr/bin/env python3
"""Prints docs/study.md's results table from a run of the default study:

    cargo run --release && python3 tools/study_table.py out/study.json

Per case: the front wheelset's left and right normal force (mean / mean of the five largest
peaks) [kN], and the largest ΔQ/Q, Y/Q and p₀ [MPa] over all eight wheels.
"""

import json
import sys

LABELS = {
    "a_straight_irregular_100kmh": "a, 100 km/h",
    "a_straight_irregular_180kmh": "a, 180 km/h",
    "a_straight_irregular_220kmh": "a, 220 km/h",
    "b_turnout_through_230kmh": "b, through, 230 km/h",
    "b_turnout_through_350kmh": "b, through, 350 km/h",
    "b_turnout_diverging_100kmh": "b, diverging, 100 km/h",
    "c_wheelset_15mps": "c, 15 m/s",
    "c_wheelset_20mps": "c, 20 m/s",
}


def main():
    study = json.load(open(sys.argv[1] if len(sys.argv) > 1 else "out/study.json"))
    print("| case | left wheel [kN] | right wheel [kN] | largest ΔQ/Q | largest Y/Q | largest p₀ [MPa] |")
    print("|---|---|---|---|---|---|")
    for case in study["cases"]:
        wheels = case["summary"]["wheels"]
        front = wheels[0]["wheelset"]
        side = {w["side"]: w["normal_force_n"] for w in wheels if w["wheelset"] == front}
        cell = lambda s: f"{s['mean'] / 1e3:.1f} / {s['mean_of_5_largest'] / 1e3:.1f}"
        dq = max(w["delta_q_q"]["max"] for w in wheels)
        yq = max(w["y_q"]["max"] for w in wheels)
        p0 = max(w["p0_pa"]["max"] for w in wheels)
        label = LABELS.get(case["name"], case["name"])
        print(f"| {label} | {cell(side['left'])} | {cell(side['right'])} | {dq:.2f} | {yq:.2f} | {p0 / 1e6:.0f} |")


if __name__ == "__main__":
    main()
