"""A speed sweep, as a notebook would run it: the coach on the shipped straight track with
its measured-spectrum irregularities (``tracks/scenarios/straight_irregular.toml``, flexible
rails) at 100 to 300 km/h, all cases on the machine's cores, and the study table: the worst
wheel's vertical force Q (its largest value and the mean of its five largest peaks), Y/Q and
peak pressure against speed.

    python examples/speed_sweep.py [out.png] [--quick]

``--quick`` runs 20 m per case instead of the scenario's distance (a check that it works).
Prints the table; plots it with matplotlib when it is installed.
"""

import pathlib
import sys
import tempfile

import numpy as np

import rapier_rail as rr

REPO = pathlib.Path(__file__).resolve().parents[2]
SCENARIO = REPO / "tracks" / "scenarios" / "straight_irregular.toml"
SPEEDS_KMH = np.arange(100.0, 301.0, 50.0)


def scenario(quick: bool, tmp: pathlib.Path) -> pathlib.Path:
    """The shipped scenario, or a copy of it that runs 20 m (paths made absolute)."""
    if not quick:
        return SCENARIO
    text = SCENARIO.read_text()
    lines = []
    for line in text.splitlines():
        key = line.split("=")[0].strip()
        if key in ("vehicle", "track", "irregularity") and '"' in line:
            rel = line.split('"')[1]
            line = f'{key} = "{(SCENARIO.parent / rel).resolve()}"'
        if key in ("distance_m", "duration_s"):
            continue
        lines.append(line)
    top = [i for i, l in enumerate(lines) if l.startswith("[")]
    lines.insert(top[0] if top else len(lines), "distance_m = 20.0")
    copy = tmp / "quick.toml"
    copy.write_text("\n".join(lines) + "\n")
    return copy


def main():
    args = [a for a in sys.argv[1:] if not a.startswith("--")]
    quick = "--quick" in sys.argv
    with tempfile.TemporaryDirectory() as tmp:
        table = rr.sweep(scenario(quick, pathlib.Path(tmp)), speed_kmh=SPEEDS_KMH)
    columns = ["speed_kmh", "q_max_n", "q_peaks5_max_n", "y_q_max", "p0_max_pa", "derailed"]
    print(table[columns].to_string(index=False) if hasattr(table, "to_string")
          else {c: table[c] for c in columns})
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("matplotlib is not installed: the table above is the result")
        return
    v = np.asarray(table["speed_kmh"])
    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(10, 4))
    ax1.plot(v, np.asarray(table["q_max_n"]) / 1e3, "o-", label="largest Q")
    ax1.plot(v, np.asarray(table["q_peaks5_max_n"]) / 1e3, "s--", label="mean of 5 largest peaks")
    ax1.set(xlabel="speed [km/h]", ylabel="Q [kN]", title="vertical wheel force (worst wheel)")
    ax1.legend(fontsize=8)
    ax2.plot(v, np.asarray(table["p0_max_pa"]) / 1e6, "o-")
    ax2.set(xlabel="speed [km/h]", ylabel="p0 [MPa]", title="peak contact pressure")
    out = args[0] if args else "speed_sweep.png"
    fig.tight_layout()
    fig.savefig(out, dpi=120)
    print(f"plot written to {out}")


if __name__ == "__main__":
    main()
