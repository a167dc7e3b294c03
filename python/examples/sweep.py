"""The contact ellipse of S1002 on 60E1 1:40 (wheel radius 0.43 m, the coach's) against the
wheelset's lateral shift, for the four wheel loads of the seed study's ellipse sweep
(``tracks/scenarios/seed_study.toml``: 12, 13, 17 and 22 kN): semi-axes a (rolling) and b
(lateral) and the peak pressure of the left wheel's most loaded patch, from one array call
of ``rr.contact``. Prints a table; plots it with matplotlib when it is installed
(``python examples/sweep.py [out.png]``).
"""

import sys

import numpy as np

import rapier_rail as rr

LOADS_N = np.array([12_000.0, 13_000.0, 17_000.0, 22_000.0])
SHIFTS_M = np.arange(0.0, 0.0081, 0.0005)


def sweep():
    """One row per load, shift, wheel and patch; kept: the left wheel's most loaded patch."""
    t = rr.contact(LOADS_N[:, None], shift_m=SHIFTS_M[None, :], radius_m=0.43)
    left = t["side"] == "left"
    rows = {}
    for load in LOADS_N:
        a, b, p0 = [], [], []
        for y in SHIFTS_M:
            k = np.flatnonzero(left & (t["load_n"] == load) & (t["shift_m"] == y))
            top = k[np.argmax(t["normal_force_n"][k])]
            a.append(t["a_m"][top])
            b.append(t["b_m"][top])
            p0.append(t["p0_pa"][top])
        rows[load] = (np.array(a), np.array(b), np.array(p0))
    return rows


def main():
    rows = sweep()
    print("load [kN]  shift [mm]   a [mm]   b [mm]   p0 [MPa]")
    for load, (a, b, p0) in rows.items():
        for y, ai, bi, pi in zip(SHIFTS_M, a, b, p0):
            print(f"{load / 1e3:8.0f}  {y * 1e3:9.1f}  {ai * 1e3:7.2f}  {bi * 1e3:7.2f}  {pi / 1e6:8.0f}")
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("matplotlib is not installed: the table above is the result (pip install matplotlib for the plot)")
        return
    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(10, 4))
    for load, (a, b, p0) in rows.items():
        ax1.plot(SHIFTS_M * 1e3, a * 1e3, label=f"a, {load / 1e3:.0f} kN")
        ax1.plot(SHIFTS_M * 1e3, b * 1e3, "--", label=f"b, {load / 1e3:.0f} kN")
        ax2.plot(SHIFTS_M * 1e3, p0 / 1e6, label=f"{load / 1e3:.0f} kN")
    ax1.set(xlabel="lateral shift [mm]", ylabel="semi-axis [mm]", title="contact ellipse")
    ax2.set(xlabel="lateral shift [mm]", ylabel="p0 [MPa]", title="peak pressure")
    ax1.legend(fontsize=7)
    ax2.legend(fontsize=7)
    out = sys.argv[1] if len(sys.argv) > 1 else "contact_ellipse_sweep.png"
    fig.tight_layout()
    fig.savefig(out, dpi=120)
    print(f"plot written to {out}")


if __name__ == "__main__":
    main()
