"""rapier-rail from Python: the wheel-rail contact, the vehicle's modes and whole simulations.

Every function takes SI units, named in its parameters as on the command line, and returns
what the command line's ``--json`` prints (the same field names, the same numbers to the bit)
or NumPy arrays. Bad input raises ``ValueError`` with the command line's message (file:line);
a simulation that fails (a ``SimError``: unstable, derailed) raises ``RuntimeError``.

>>> import rapier_rail
>>> c = rapier_rail.contact(68_670.0, shift_m=0.003)
>>> c["wheels"][0]["patches"][0]["a_m"]  # doctest: +SKIP
"""

from __future__ import annotations

import json
import os
from typing import Any, Callable, Dict, List, Optional

import numpy as np

from . import _rapier_rail

__version__: str = _rapier_rail.version()

__all__ = ["contact", "pressure", "conicity", "modes", "simulate", "Simulation", "__version__"]


def _num(x: float) -> str:
    """A float as the command line reads it back exactly (Python's repr round-trips)."""
    return repr(float(x))


def _pair_args(
    wheel: str,
    rail: str,
    rail_inclination: float,
    gauge_m: float,
    flange_back_m: float,
    radius_m: float,
) -> List[str]:
    return [
        "--wheel", str(wheel), "--rail", str(rail),
        "--rail-inclination", _num(rail_inclination), "--gauge", _num(gauge_m),
        "--flange-back", _num(flange_back_m), "--radius", _num(radius_m),
    ]


def _contact_args(
    load_n: float, shift_m: float, yaw_rad: float, wheel: str, rail: str,
    rail_inclination: float, gauge_m: float, flange_back_m: float, radius_m: float,
    youngs_pa: float, poisson: float, friction: float, speed_m_s: float, zones: bool,
) -> List[str]:
    args = _pair_args(wheel, rail, rail_inclination, gauge_m, flange_back_m, radius_m) + [
        "--load", _num(load_n), "--shift", _num(shift_m), "--yaw", _num(yaw_rad),
        "--youngs", _num(youngs_pa), "--poisson", _num(poisson),
        "--friction", _num(friction), "--speed", _num(speed_m_s),
    ]
    if zones:
        args.append("--zones")
    return args


def _json(argv: List[str]) -> Any:
    return json.loads(_rapier_rail.cli_output(argv))


def contact(
    load_n: float, shift_m: float = 0.0, yaw_rad: float = 0.0, *, wheel: str = "S1002",
    rail: str = "60E1", rail_inclination: float = 40, gauge_m: float = 1.435,
    flange_back_m: float = 1.360, radius_m: float = 0.46, youngs_pa: float = 2.1e11,
    poisson: float = 0.28, friction: float = 0.3, speed_m_s: float = 30.0, zones: bool = False,
) -> Dict[str, Any]:
    """One wheelset on two rails under ``load_n`` [N] per wheel: every patch's contact point,
    ellipse (``a_m``, ``b_m``), peak pressure, creepages and creep forces — the dict of
    ``rapier-rail contact --json``. ``shift_m`` is the lateral shift (positive left), ``yaw_rad``
    the yaw angle; profiles are built-in names (S1002, 60E1, UIC60, CONE1:20, …) or files."""
    return _json(["contact"] + _contact_args(
        load_n, shift_m, yaw_rad, wheel, rail, rail_inclination, gauge_m, flange_back_m,
        radius_m, youngs_pa, poisson, friction, speed_m_s, zones) + ["--json"])


def pressure(
    load_n: float, shift_m: float = 0.0, yaw_rad: float = 0.0, *, wheel: str = "S1002",
    rail: str = "60E1", rail_inclination: float = 40, gauge_m: float = 1.435,
    flange_back_m: float = 1.360, radius_m: float = 0.46, youngs_pa: float = 2.1e11,
    poisson: float = 0.28, friction: float = 0.3, speed_m_s: float = 30.0, zones: bool = False,
    grid_m: float = 2e-4,
) -> Dict[str, Any]:
    """The pressure of every patch on elastic half-spaces (boundary elements of ``grid_m``
    [m]): the dict of ``rapier-rail pressure --json``, each patch with, in addition,
    ``pressure_pa`` (a 2-D array, ``[ix, iy]``), ``x_m`` (rolling) and ``y_m`` (lateral) its
    element centres in the patch's tangent plane [m]."""
    argv = _contact_args(
        load_n, shift_m, yaw_rad, wheel, rail, rail_inclination, gauge_m, flange_back_m,
        radius_m, youngs_pa, poisson, friction, speed_m_s, zones) + ["--grid", _num(grid_m)]
    out = _json(["pressure"] + argv + ["--json"])
    grids = _rapier_rail.pressure_grids(argv)
    for wheel_out, wheel_grids in zip(out["wheels"], grids):
        for patch, (x, y, p) in zip(wheel_out["patches"], wheel_grids):
            patch["x_m"], patch["y_m"], patch["pressure_pa"] = x, y, p
    return out


def conicity(
    *, wheel: str = "S1002", rail: str = "60E1", rail_inclination: float = 40,
    gauge_m: float = 1.435, flange_back_m: float = 1.360, radius_m: float = 0.46,
) -> Dict[str, np.ndarray]:
    """Equivalent conicity against amplitude (EN 15302): ``amplitude_m`` [m] and
    ``conicity`` as NumPy arrays (and the rest of ``rapier-rail conicity --json``)."""
    out = _json(["conicity"] + _pair_args(
        wheel, rail, rail_inclination, gauge_m, flange_back_m, radius_m) + ["--json"])
    for k in ("amplitude_m", "conicity"):
        out[k] = np.asarray(out[k], dtype=float)
    return out


def modes(urdf_path: "os.PathLike[str] | str", vertical: bool = False) -> List[Dict[str, Any]]:
    """The natural modes of a vehicle's linear model: a list of dicts (``frequency_hz``,
    ``damping_ratio``, ``label``, …), as ``rapier-rail modes --json``; ``vertical`` keeps the
    vertical coordinates only (bounce, pitch)."""
    argv = ["modes", os.fspath(urdf_path), "--json"]
    if vertical:
        argv.append("--vertical")
    return _json(argv)["modes"]


class Simulation:
    """A finished run: ``summary`` (the summary.json dict) and ``wheels`` (column name →
    column of ``wheels.csv``): numbers as float64 arrays (NaN where a wheel has no such
    patch), ``n_patches`` as an int64 array, the names, sides and patch rails as lists of
    str."""

    def __init__(self, summary: Dict[str, Any], wheels: Dict[str, Any]):
        self.summary = summary
        self.wheels = wheels

    def to_pandas(self):
        """``wheels`` as a pandas DataFrame (pandas must be installed)."""
        import pandas as pd

        return pd.DataFrame(self.wheels)

    def __repr__(self) -> str:
        s = self.summary
        return f"<Simulation {s.get('scenario')!r}: {s.get('simulated_s', 0.0):.3f} s simulated, {len(self.wheels)} columns>"


def simulate(
    scenario_path: "os.PathLike[str] | str",
    speed_kmh: Optional[float] = None,
    out_dir: "os.PathLike[str] | str | None" = None,
    progress: Optional[Callable[[float, float], None]] = None,
) -> Simulation:
    """Runs a scenario file (``speed_kmh`` overrides its speed). The GIL is released while it
    runs, so threads (``concurrent.futures``) run cases in parallel. ``progress(distance_m,
    realtime_factor)`` is called every few hundred steps. Results are written to ``out_dir``
    only if given (wheels.csv, summary.json, plots)."""
    summary, columns = _rapier_rail.simulate(
        os.fspath(scenario_path),
        None if speed_kmh is None else float(speed_kmh),
        None if out_dir is None else os.fspath(out_dir),
        progress,
    )
    return Simulation(json.loads(summary), dict(columns))
