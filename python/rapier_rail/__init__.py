"""rapier-rail from Python: the wheel-rail contact, the vehicle's modes and whole simulations.

Every function takes SI units, named in its parameters, and returns what the command line's
``--json`` prints (the same field names, the same numbers to the bit) or NumPy arrays; the
defaults and the checks are the command line's own. Bad input raises :class:`InputError` (a
``ValueError``) naming the parameter, or the file, line and key; a run that cannot finish
raises :class:`SimulationError` (a ``RuntimeError``), a derailment :class:`Derailed`, both with
the results up to the stop in ``partial``.

>>> import rapier_rail
>>> c = rapier_rail.contact(68_670.0, shift_m=0.003)
>>> c["wheels"][0]["patches"][0]["a_m"]  # doctest: +SKIP
"""


import os as _os
from typing import Any as _Any, Callable as _Callable, Dict as _Dict, List as _List
from typing import Optional as _Optional

import numpy as _np

from . import _rapier_rail

__version__: str = _rapier_rail.version()

InputError = _rapier_rail.InputError
SimulationError = _rapier_rail.SimulationError
Derailed = _rapier_rail.Derailed

__all__ = [
    "contact", "pressure", "conicity", "climb", "profile", "modes", "statics",
    "critical_speed", "track", "simulate", "study", "sweep", "Table", "Scenario", "Vehicle",
    "Simulation",
    "InputError", "SimulationError", "Derailed", "__version__",
]


def _lists(obj: _Any) -> _Any:
    """The library's result with its fixed-size arrays (tuples) as lists, as in its JSON."""
    if isinstance(obj, dict):
        return {k: _lists(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [_lists(v) for v in obj]
    return obj


def _given(**kwargs: _Any) -> _Dict[str, _Any]:
    """The keyword arguments the caller gave (the rest take the command line's defaults)."""
    return {k: v for k, v in kwargs.items() if v is not None}


def track(
    track_path: "_os.PathLike[str] | str", load_n: float, speed_kmh: float, *,
    foundation: _Optional[str] = None,
) -> _Dict[str, _Any]:
    """A constant load ``load_n`` [N] moving at ``speed_kmh`` along one rail of the track
    file's flexible rails (``foundation``: ``"discrete"`` supports or a ``"continuous"``
    Winkler foundation; default the file's): the dict of ``rapier-rail track --json``
    (``deflection_under_load_m``, ``critical_speed_m_s``, ``ei_n_m2``, ``mass_per_m_kg``,
    ``foundation_modulus_n_m2``, the closed form's deflection, …)."""
    return _lists(_rapier_rail.track(_os.fspath(track_path), float(load_n), float(speed_kmh),
                                     **_given(foundation=foundation)))


class Table:
    """A flat table of results: ``columns`` maps each column's name to a NumPy array (float64
    for numbers, NaN where a row has no such value; bool; object arrays of str for names).
    ``to_pandas()`` gives a DataFrame (pandas must be installed)."""

    def __init__(self, columns: _Dict[str, "_np.ndarray"]):
        self.columns = columns

    def __getitem__(self, name: str) -> "_np.ndarray":
        return self.columns[name]

    def __len__(self) -> int:
        return len(next(iter(self.columns.values()))) if self.columns else 0

    def keys(self):
        """The column names, in order."""
        return self.columns.keys()

    def to_pandas(self):
        """The table as a pandas DataFrame."""
        import pandas as pd

        return pd.DataFrame(self.columns)

    def __repr__(self) -> str:
        return f"<Table: {len(self)} rows, {len(self.columns)} columns>"


def _column(values: "list[_Any]") -> "_np.ndarray":
    """A column as an array of its kind: bool, float64 (None as NaN) or str objects."""
    present = [v for v in values if v is not None]
    if present and all(isinstance(v, bool) for v in present):
        return _np.array(values, dtype=bool)
    if present and len(present) == len(values) and all(
            isinstance(v, int) and not isinstance(v, bool) for v in present):
        return _np.array(values, dtype=_np.int64)
    if all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in present):
        return _np.array([_np.nan if v is None else v for v in values], dtype=_np.float64)
    return _np.array(["" if v is None else str(v) for v in values], dtype=object)


def _table(rows: "list[_Dict[str, _Any]]") -> Table:
    """Rows (dicts with the same keys, in order) as a :class:`Table`."""
    names: "list[str]" = []
    for r in rows:
        names.extend(k for k in r if k not in names)
    return Table({n: _column([r.get(n) for r in rows]) for n in names})


def _patch_rows(case: int, inputs: _Dict[str, float], out: _Dict[str, _Any]):
    """One row per wheel and patch of a contact result: its scalar fields (a vector field as
    one column per component, ``_x``, ``_y``, ``_z``)."""
    for wheel in out["wheels"]:
        for j, patch in enumerate(wheel["patches"]):
            row: _Dict[str, _Any] = {"case": case, **inputs, "side": wheel["side"], "patch": j + 1}
            for k, v in patch.items():
                if isinstance(v, (int, float, bool, str)) or v is None:
                    row[k] = v
                elif isinstance(v, list) and len(v) == 3 and all(isinstance(x, float) for x in v):
                    for axis, x in zip("xyz", v):
                        row[f"{k}_{axis}"] = x
                elif isinstance(v, dict):
                    for sub, x in v.items():
                        if isinstance(x, (int, float, bool, str)) or x is None:
                            row[f"{k}_{sub}"] = x
            for k, v in out.items():
                if isinstance(v, (int, float)) and k not in row:
                    row[k] = v
            yield row


def _cases(one, load_n: _Any, shift_m: _Any, yaw_rad: _Any) -> _Any:
    """``one(load, shift, yaw)`` for scalars; for arrays every broadcast case as a
    :class:`Table` of its patches."""
    if all(_np.ndim(x) == 0 for x in (load_n, shift_m, yaw_rad)):
        return one(float(load_n), float(shift_m), float(yaw_rad))
    loads, shifts, yaws = (a.ravel() for a in _np.broadcast_arrays(
        _np.asarray(load_n, dtype=float), _np.asarray(shift_m, dtype=float),
        _np.asarray(yaw_rad, dtype=float)))
    rows: "list[_Dict[str, _Any]]" = []
    for i, (l, s, y) in enumerate(zip(loads, shifts, yaws)):
        inputs = {"load_n": float(l), "shift_m": float(s), "yaw_rad": float(y)}
        rows.extend(_patch_rows(i, inputs, one(float(l), float(s), float(y))))
    return _table(rows)


def contact(
    load_n: float, shift_m: float = 0.0, yaw_rad: float = 0.0, *,
    wheel: _Optional[str] = None, rail: _Optional[str] = None,
    rail_inclination: _Optional[float] = None, gauge_m: _Optional[float] = None,
    flange_back_m: _Optional[float] = None, radius_m: _Optional[float] = None,
    youngs_pa: _Optional[float] = None, poisson: _Optional[float] = None,
    friction: _Optional[float] = None, speed_m_s: _Optional[float] = None,
    pitch_velocity_rad_s: _Optional[float] = None, zones: bool = False,
) -> _Dict[str, _Any]:
    """One wheelset on two rails under ``load_n`` [N] per wheel: every patch's contact point,
    ellipse (``a_m``, ``b_m``), peak pressure, creepages and creep forces — the dict of
    ``rapier-rail contact --json``, from the library's result. ``shift_m`` is the lateral shift
    (positive left), ``yaw_rad`` the yaw angle; profiles are built-in names (S1002, 60E1, UIC60,
    CONE1:20, …) or files. What is not given takes the command line's default (S1002 on 60E1
    at 1:40, gauge 1.435 m, flange-back 1.360 m, radius 0.46 m, E = 2.1e11 Pa, ν = 0.28,
    μ = 0.3, 30 m/s). ``pitch_velocity_rad_s`` is the wheelset's rotation rate about its axle,
    positive rolling forward (default speed / radius: free rolling; another rate is traction
    or braking).

    Given arrays for ``load_n``, ``shift_m`` or ``yaw_rad`` (broadcast together, NumPy's
    rules), it solves every case and returns a :class:`Table` with one row per case, wheel and
    patch (the case's inputs, ``case``, ``side``, ``patch``, and the patch's fields)."""
    kwargs = _given(
        wheel=wheel, rail=rail, rail_inclination=rail_inclination, gauge_m=gauge_m,
        flange_back_m=flange_back_m, radius_m=radius_m, youngs_pa=youngs_pa,
        poisson=poisson, friction=friction, speed_m_s=speed_m_s,
        pitch_velocity_rad_s=pitch_velocity_rad_s)

    def one(l: float, s: float, y: float) -> _Dict[str, _Any]:
        return _lists(_rapier_rail.contact(l, s, y, zones=bool(zones), **kwargs))

    return _cases(one, load_n, shift_m, yaw_rad)


def climb(
    load_n: float, yaw_rad: float, friction: float, *,
    speed_m_s: _Optional[float] = None, max_force_n: _Optional[float] = None,
    wheel: _Optional[str] = None, rail: _Optional[str] = None,
    rail_inclination: _Optional[float] = None, gauge_m: _Optional[float] = None,
    flange_back_m: _Optional[float] = None, radius_m: _Optional[float] = None,
) -> _Dict[str, _Any]:
    """Flange climb: one wheelset under ``load_n`` [N] per wheel at an angle of attack
    ``yaw_rad`` (positive: the left flange leads), pushed sideways by a slowly growing force
    until the flange climbs, with Coulomb friction ``friction`` (FASTSIM creep). Returns the
    dict of ``rapier-rail climb --json``: ``climbed``, ``y_q_at_climb``, ``nadal_limit``,
    ``nadal_limit_at_contact``, ``max_contact_angle_rad``, ``lateral_force_at_climb_n``,
    ``wheel_lift_m``, ``tipped`` and the ``path`` of steady states. ``max_force_n`` stops the
    force growing; the rest as :func:`contact` (speed default 5 m/s)."""
    return _lists(_rapier_rail.climb(
        float(load_n), float(yaw_rad), float(friction), **_given(
            speed_m_s=speed_m_s, max_force_n=max_force_n, wheel=wheel, rail=rail,
            rail_inclination=rail_inclination, gauge_m=gauge_m, flange_back_m=flange_back_m,
            radius_m=radius_m)))


def profile(name: str, kind: _Optional[str] = None) -> _Dict[str, _Any]:
    """A wheel or rail profile as the contact uses it (its tabulated curve, 0.05 mm apart):
    a built-in name (S1002, CONE1:20, CONE1:40, 60E1, UIC60) or a profile file, checked as the
    command line checks it (``kind="wheel"`` or ``"rail"`` for a file). A wheel gives the
    arrays ``s_m`` (from the tread datum, positive towards the field side) and
    ``radius_increase_m``; a rail (uninclined, origin at its highest point) ``y_m`` (positive
    towards the field side) and ``z_m`` (up)."""
    return _rapier_rail.profile(str(name), kind)


def pressure(
    load_n: float, shift_m: float = 0.0, yaw_rad: float = 0.0, *, wheel: _Optional[str] = None,
    rail: _Optional[str] = None, rail_inclination: _Optional[float] = None,
    gauge_m: _Optional[float] = None, flange_back_m: _Optional[float] = None,
    radius_m: _Optional[float] = None, youngs_pa: _Optional[float] = None,
    poisson: _Optional[float] = None, friction: _Optional[float] = None,
    speed_m_s: _Optional[float] = None, zones: bool = False, grid_m: _Optional[float] = None,
    pitch_velocity_rad_s: _Optional[float] = None, tangential: bool = False,
) -> _Dict[str, _Any]:
    """The pressure of every patch on elastic half-spaces (boundary elements of ``grid_m``
    [m], default 0.2 mm): the dict of ``rapier-rail pressure --json``, each patch with, in
    addition, ``pressure_pa`` (a 2-D array, ``[ix, iy]``), ``x_m`` (rolling) and ``y_m``
    (lateral) its element centres in the patch's tangent plane [m]. Parameters not given take
    the command line's defaults (as :func:`contact`). ``tangential=True`` adds each patch's
    exact tangential solution (``patch["tangential"]``: creep forces, spin moment, stick and
    slip areas, largest traction, as ``pressure --tangential``). Given arrays for ``load_n``,
    ``shift_m`` or ``yaw_rad``, a :class:`Table` as :func:`contact`'s (the patches' scalar
    fields, a nested dict's as ``<name>_<field>`` columns, without the grids)."""
    kwargs = _given(
        grid_m=grid_m, wheel=wheel, rail=rail, rail_inclination=rail_inclination,
        gauge_m=gauge_m, flange_back_m=flange_back_m, radius_m=radius_m, youngs_pa=youngs_pa,
        poisson=poisson, friction=friction, speed_m_s=speed_m_s,
        pitch_velocity_rad_s=pitch_velocity_rad_s)

    def one(l: float, s: float, y: float) -> _Dict[str, _Any]:
        out, grids = _rapier_rail.pressure(
            l, s, y, zones=bool(zones), tangential=bool(tangential), **kwargs)
        out = _lists(out)
        for wheel_out, wheel_grids in zip(out["wheels"], grids):
            for patch, (x, yy, p) in zip(wheel_out["patches"], wheel_grids):
                patch["x_m"], patch["y_m"], patch["pressure_pa"] = x, yy, p
        return out

    return _cases(one, load_n, shift_m, yaw_rad)


def conicity(
    *, wheel: _Optional[str] = None, rail: _Optional[str] = None,
    rail_inclination: _Optional[float] = None, gauge_m: _Optional[float] = None,
    flange_back_m: _Optional[float] = None, radius_m: _Optional[float] = None,
    roll: bool = True,
) -> _Dict[str, _np.ndarray]:
    """Equivalent conicity against amplitude (EN 15302): ``amplitude_m`` [m] and
    ``conicity`` as NumPy arrays (and the rest of ``rapier-rail conicity --json``);
    ``roll=False`` leaves the wheelset's roll out of the rolling-radius difference. What is
    not given takes the command line's default (as :func:`contact`)."""
    out = _rapier_rail.conicity(roll=bool(roll), **_given(
        wheel=wheel, rail=rail, rail_inclination=rail_inclination, gauge_m=gauge_m,
        flange_back_m=flange_back_m, radius_m=radius_m))
    for k in ("amplitude_m", "conicity"):
        out[k] = _np.asarray(out[k], dtype=float)
    return out


def modes(
    urdf_path: "_os.PathLike[str] | str", vertical: bool = False, *,
    speed_kmh: _Optional[float] = None, conicity: _Optional[float] = None,
    contact_stiffness_n_per_m: _Optional[float] = None, contact_damping_n_s_per_m: float = 0.0,
) -> _List[_Dict[str, _Any]]:
    """The natural modes of a vehicle's linear model: a list of dicts (``frequency_hz``,
    ``damping_ratio``, ``label``, …), as ``rapier-rail modes --json``, from the library's
    result. ``vertical`` keeps the vertical coordinates only (bounce, pitch); ``speed_kmh``
    gives the running model's modes on straight track (the wheelsets free laterally and in
    yaw on the linearised wheel–rail forces; ``conicity`` instead of the profiles' equivalent
    conicity); ``contact_stiffness_n_per_m`` puts vertical contact springs under the wheels."""
    return _lists(_rapier_rail.modes(
        _os.fspath(urdf_path), vertical=bool(vertical),
        speed_kmh=None if speed_kmh is None else float(speed_kmh),
        conicity=None if conicity is None else float(conicity),
        contact_stiffness_n_per_m=None if contact_stiffness_n_per_m is None
        else float(contact_stiffness_n_per_m),
        contact_damping_n_s_per_m=float(contact_damping_n_s_per_m)))["modes"]


def statics(
    urdf_path: "_os.PathLike[str] | str",
    loads: _Optional[_Dict[str, "tuple[float, float, float]"]] = None,
) -> _Dict[str, _Any]:
    """The vehicle on level rigid track in its static equilibrium under gravity and ``loads``
    (body name → force ``(x, y, z)`` [N], track frame: x along, y left, z up): the dict of
    ``rapier-rail statics --json`` (``wheel_loads_n``, ``rail_tangential_forces_n``,
    ``elements``, ``bodies``, …)."""
    given = [(str(k), tuple(float(x) for x in v)) for k, v in (loads or {}).items()]
    return _lists(_rapier_rail.statics(_os.fspath(urdf_path), given))


def critical_speed(
    urdf_path: "_os.PathLike[str] | str", *, from_kmh: _Optional[float] = None,
    to_kmh: _Optional[float] = None, linear_only: bool = False, rail: _Optional[str] = None,
    rail_inclination: _Optional[float] = None, gauge_m: _Optional[float] = None,
    conicity: _Optional[float] = None, conicity_amplitude_m: _Optional[float] = None,
    out_dir: "_os.PathLike[str] | str | None" = None,
) -> _Dict[str, _Any]:
    """The vehicle's critical speed: the dict of ``rapier-rail critical-speed --json``
    (``linear_critical_speed_kmh``, ``hunting_frequency_hz``, ``linear_mode_label``, the
    wheel–rail ``linearisation`` of each wheelset and, unless ``linear_only``, the nonlinear
    simulations' ``nonlinear_critical_speed_kmh`` and runs). The speeds are scanned from
    ``from_kmh`` to ``to_kmh`` (default 10 to 600 km/h); ``conicity`` replaces the profiles'
    equivalent conicity (EN 15302 at ``conicity_amplitude_m``, default 3 mm). The damping
    curve and plots are written to ``out_dir`` only if given (``files`` lists them)."""
    return _lists(_rapier_rail.critical_speed(
        _os.fspath(urdf_path), linear_only=bool(linear_only), **_given(
            from_kmh=from_kmh, to_kmh=to_kmh, rail=rail, rail_inclination=rail_inclination,
            gauge_m=gauge_m, conicity=conicity, conicity_amplitude_m=conicity_amplitude_m,
            out_dir=None if out_dir is None else _os.fspath(out_dir))))


class Vehicle:
    """A vehicle file, read as the simulation reads it: ``name``, ``total_mass_kg``,
    ``bodies`` (name, mass_kg, role) and ``elements`` (each rail element's tag, name and
    attributes — stiffness in N/m, damping in N·s/m, as in the file). ``with_element(name,
    kz=…)`` gives a copy with one element's attributes changed (checked by reading it again);
    a Scenario takes a Vehicle as its ``vehicle``.

    >>> v = Vehicle.from_urdf("urdf/coach.urdf")  # doctest: +SKIP
    >>> soft = v.with_element("primary_1_left", kx=5e6, ky=5e6)  # doctest: +SKIP
    """

    def __init__(self, text: str, path: str):
        self._text = text
        self._path = _os.path.abspath(path)
        info = _rapier_rail.vehicle_info(text, self._path)
        self.name: str = info["name"]
        self.total_mass_kg: float = info["total_mass_kg"]
        self.bodies: _List[_Dict[str, _Any]] = info["bodies"]
        self.elements: _List[_Dict[str, _Any]] = info["elements"]

    @classmethod
    def from_urdf(cls, path: "_os.PathLike[str] | str") -> "Vehicle":
        """The vehicle of a URDF file."""
        p = _os.fspath(path)
        with open(p, encoding="utf-8") as f:
            return cls(f.read(), p)

    def element(self, name: str) -> _Dict[str, _Any]:
        """The rail element of that name (a wheelset's by its link)."""
        for e in self.elements:
            if e["name"] == name:
                return e
        raise InputError(f"{self._path}: no rail element named {name!r}")

    def with_element(self, name: str, **attributes: _Any) -> "Vehicle":
        """A copy with the attributes of the rail element ``name`` set (``kz=1.2e5``,
        ``stop_z=0.04``, …: replaced, or added where the element has none)."""
        changes = [(k, repr(float(v)) if isinstance(v, (int, float)) and not isinstance(v, bool)
                    else str(v)) for k, v in attributes.items()]
        return Vehicle(_rapier_rail.vehicle_edit(self._text, self._path, name, changes), self._path)

    def to_urdf(self) -> str:
        """The vehicle file's text."""
        return self._text

    def save(self, path: "_os.PathLike[str] | str") -> str:
        """Writes the vehicle file (wheel profile files made absolute, so it reads from any
        folder); returns its path."""
        text = self._text
        base = _os.path.dirname(self._path)
        for e in self.elements:
            prof = e["attributes"].get("wheel_profile") if e["tag"] == "wheelset" else None
            if isinstance(prof, str) and _os.path.exists(_os.path.join(base, prof)):
                text = _rapier_rail.vehicle_edit(
                    text, self._path, e["name"],
                    [("wheel_profile", _os.path.abspath(_os.path.join(base, prof)))])
        out = _os.fspath(path)
        with open(out, "w", encoding="utf-8") as f:
            f.write(text)
        return out

    def __repr__(self) -> str:
        return f"<Vehicle {self.name!r}: {len(self.bodies)} bodies, {len(self.elements)} rail elements, {self.total_mass_kg:.0f} kg>"


_VEHICLE_FILES: _List[str] = []


def _remove_vehicle_files() -> None:
    import shutil

    for path in _VEHICLE_FILES:
        shutil.rmtree(_os.path.dirname(path), ignore_errors=True)


def _vehicle_file(v: Vehicle) -> str:
    """A Vehicle written to a file of its own for a run (removed when the process ends)."""
    import atexit
    import tempfile

    if not _VEHICLE_FILES:
        atexit.register(_remove_vehicle_files)
    d = tempfile.mkdtemp(prefix="rapier-rail-vehicle-")
    path = v.save(_os.path.join(d, f"{v.name or 'vehicle'}.urdf"))
    _VEHICLE_FILES.append(path)
    return path


class Scenario:
    """A scenario: the keys of a scenario file (``docs/reference.md``), built in Python or
    read from a file, checked by the same parser as the file (an error names the key).
    Tables are dicts (``output={"plots": False}``), ``[[loads]]`` a list of dicts; relative
    paths are taken from the file's folder (a built scenario's: the working directory).

    >>> s = Scenario.from_file("tracks/scenarios/straight_irregular.toml")  # doctest: +SKIP
    >>> fast = s.replace(speed_kmh=220.0, friction=0.2, output={"plots": False})  # doctest: +SKIP
    >>> rr.simulate(fast)  # doctest: +SKIP
    """

    def __init__(self, *, path: "_os.PathLike[str] | str | None" = None, **keys: _Any):
        self._path = _os.path.abspath(_os.fspath(path) if path is not None
                                      else _os.path.join(_os.getcwd(), "scenario.toml"))
        self._keys = {k: v for k, v in keys.items() if v is not None}
        self._vehicle = None
        if isinstance(self._keys.get("vehicle"), Vehicle):
            self._vehicle = self._keys["vehicle"]
            self._keys["vehicle"] = _vehicle_file(self._vehicle)
        self._text = _rapier_rail.toml_dump(self._keys)
        self._name = _rapier_rail.scenario_check(self._text, self._path)

    @classmethod
    def from_file(cls, path: "_os.PathLike[str] | str") -> "Scenario":
        """The scenario of a file (its keys; paths stay relative to its folder)."""
        p = _os.fspath(path)
        with open(p, encoding="utf-8") as f:
            text = f.read()
        return cls(path=p, **_rapier_rail.toml_load(text, p))

    def replace(self, **changes: _Any) -> "Scenario":
        """A copy with keys changed (a table given as a dict changes only the keys it names; a
        key set to None goes back to its default)."""
        keys = {k: (dict(v) if isinstance(v, dict) else v) for k, v in self._keys.items()}
        for k, v in changes.items():
            if isinstance(v, dict) and isinstance(keys.get(k), dict):
                keys[k].update(v)
                keys[k] = {kk: vv for kk, vv in keys[k].items() if vv is not None}
            else:
                keys[k] = v
        return Scenario(path=self._path, **keys)

    @property
    def name(self) -> str:
        """The run's name (the file's stem unless the scenario names itself)."""
        return self._name

    @property
    def path(self) -> str:
        """The file the scenario came from, or stands for (relative paths start in its folder)."""
        return self._path

    def keys(self) -> _Dict[str, _Any]:
        """The keys given (the rest take their defaults)."""
        return {k: (dict(v) if isinstance(v, dict) else v) for k, v in self._keys.items()}

    def __getitem__(self, key: str) -> _Any:
        return self._keys[key]

    def to_toml(self) -> str:
        """The scenario as a scenario file's text."""
        return self._text

    def __repr__(self) -> str:
        return f"<Scenario {self._name!r}: {', '.join(self._keys)}>"


def _scenario_args(scenario: _Any) -> "tuple[str, _Optional[str]]":
    """A scenario file's path, or a Scenario's path and text."""
    if isinstance(scenario, Scenario):
        return scenario.path, scenario.to_toml()
    return _os.fspath(scenario), None


class Simulation:
    """A finished run: ``summary`` (the summary.json dict) and ``wheels`` (column name →
    column of ``wheels.csv``, taken from the run's memory, not read back from the file):
    numbers as float64 arrays (NaN where a wheel has no such patch), ``n_patches`` as an
    int64 array, the names, sides and patch rails as lists of str."""

    def __init__(self, summary: _Dict[str, _Any], wheels: _Dict[str, _Any]):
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
    scenario_path: "_os.PathLike[str] | str | Scenario",
    speed_kmh: _Optional[float] = None,
    out_dir: "_os.PathLike[str] | str | None" = None,
    progress: _Optional[_Callable[[float, float], None]] = None,
    friction: _Optional[float] = None,
) -> Simulation:
    """Runs a scenario file (``speed_kmh`` and ``friction`` override its speed and wheel–rail
    friction coefficient, checked as the file's). The GIL is released while it
    runs, so threads (``concurrent.futures``) run cases in parallel. ``progress(distance_m,
    realtime_factor)`` is called every few hundred steps. The results come from the run's
    memory; the files (wheels.csv, summary.json, plots) are written to ``out_dir`` only if
    given (without it the run draws no plots).

    A run that derails raises :class:`Derailed`, one that goes unstable
    :class:`SimulationError`; either carries the results up to the stop as ``partial`` (a
    :class:`Simulation`), a derailment also its fields as ``derailment`` (a dict: the wheel,
    the time, the station, the wheel lift, the largest Y/Q)."""
    path, text = _scenario_args(scenario_path)
    summary, columns, stopped = _rapier_rail.simulate(
        path,
        None if speed_kmh is None else float(speed_kmh),
        None if out_dir is None else _os.fspath(out_dir),
        progress,
        None if friction is None else float(friction),
        text,
    )
    run = Simulation(_lists(summary), dict(columns))
    if stopped is None:
        return run
    derailment = run.summary.get("derailed")
    error = Derailed(stopped) if derailment else SimulationError(stopped)
    error.partial = run
    error.derailment = derailment
    raise error


def study(
    study_path: "_os.PathLike[str] | str", out_dir: "_os.PathLike[str] | str",
    resume: bool = False,
) -> _Any:
    """Runs a study file into ``out_dir`` as ``rapier-rail study`` does (its cases in
    parallel, the GIL released; ``study.json``, ``study_summary.csv`` and one directory per case
    written there; ``resume`` keeps the cases already complete for the same inputs). Returns
    the study table, one row per case (``study_summary.csv``'s columns: the case, its speed, whether
    it derailed or stopped, and the worst wheel's figures), as a pandas DataFrame if pandas
    is installed, else a :class:`Table`; the whole ``study.json`` dict is its ``attrs["study"]``
    (DataFrame) or ``.study`` (Table)."""
    result, rows = _rapier_rail.study(_os.fspath(study_path), _os.fspath(out_dir), bool(resume))
    return _with_study(_table(_lists(rows)), _lists(result))


def _with_study(table: Table, result: _Any) -> _Any:
    try:
        import pandas  # noqa: F401
    except ImportError:
        table.study = result
        return table
    df = table.to_pandas()
    df.attrs["study"] = result
    return df


def sweep(
    scenario_path: "_os.PathLike[str] | str | Scenario", *, speed_kmh: "_Any" = None,
    friction: "_Any" = None, threads: _Optional[int] = None,
) -> _Any:
    """Runs a scenario at every combination of the given ``speed_kmh`` and ``friction``
    values (lists or arrays; one not given keeps the scenario's), ``threads`` at a time
    (default: the machine's cores; the GIL is released while each runs), and returns the study
    table: one row per case with its parameters and ``study_summary.csv``'s columns, as a pandas
    DataFrame if pandas is installed, else a :class:`Table`. A case that derails or goes
    unstable is a row (``derailed``, ``stopped``), not an error."""
    from concurrent.futures import ThreadPoolExecutor
    from itertools import product

    speeds = [None] if speed_kmh is None else [float(v) for v in _np.atleast_1d(speed_kmh)]
    mus = [None] if friction is None else [float(v) for v in _np.atleast_1d(friction)]
    cases = list(product(speeds, mus))
    path, text = _scenario_args(scenario_path)

    def run(i_case):
        i, (v, mu) = i_case
        try:
            summary = simulate(scenario_path, speed_kmh=v, friction=mu).summary
        except SimulationError as e:
            summary = e.partial.summary
        row = _lists(_rapier_rail.case_row(
            f"case_{i + 1}", i, path, summary, speed_kmh=v, friction=mu, scenario_text=text))
        return row

    workers = threads or (_os.cpu_count() or 1)
    with ThreadPoolExecutor(max_workers=workers) as ex:
        rows = list(ex.map(run, enumerate(cases)))
    return _with_study(_table(rows), None)
