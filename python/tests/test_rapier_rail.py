"""The Python API against the command line (the same JSON, to the bit where the code path is
the same), its errors, a whole simulation and two of them in parallel threads."""

import json
import os
import threading
import pathlib
import subprocess
import time
from concurrent.futures import ThreadPoolExecutor

import numpy as np
import pytest

import rapier_rail as rr

REPO = pathlib.Path(__file__).resolve().parents[2]
BIN = pathlib.Path(os.environ.get("RAPIER_RAIL_BIN", REPO / "target" / "release" / "rapier-rail"))
needs_bin = pytest.mark.skipif(not BIN.exists(), reason=f"{BIN} not built (cargo build --release)")


def cli(*args):
    out = subprocess.run([str(BIN), *args], check=True, capture_output=True, text=True)
    return json.loads(out.stdout)


def untimed(pressure_json):
    for w in pressure_json["wheels"]:
        for p in w["patches"]:
            p.pop("solve_time_s", None)
            if "tangential" in p:
                p["tangential"].pop("tangential_solve_time_s", None)
            for k in ("pressure_pa", "x_m", "y_m"):
                p.pop(k, None)
    return pressure_json


def test_version():
    assert rr.__version__.count(".") == 2


@needs_bin
def test_contact_equals_the_command_line_to_the_bit():
    py = rr.contact(68_670.0, shift_m=0.004, yaw_rad=0.002, friction=0.35)
    sh = cli("contact", "--load", "68670.0", "--shift", "0.004", "--yaw", "0.002",
             "--friction", "0.35", "--json")
    assert py == sh
    zones = rr.contact(12_000.0, shift_m=0.003, zones=True)
    assert zones == cli("contact", "--load", "12000", "--shift", "0.003", "--zones", "--json")


@needs_bin
def test_pressure_equals_the_command_line_and_carries_its_grid():
    py = rr.pressure(12_000.0, shift_m=0.003, grid_m=2.5e-4)
    patch = py["wheels"][0]["patches"][0]
    p, x, y = patch["pressure_pa"], patch["x_m"], patch["y_m"]
    assert p.shape == (x.size, y.size)
    assert p.max() == patch["p_max_pa"]
    # the load is the pressure's integral over the elements
    area = (x[1] - x[0]) * (y[1] - y[0])
    assert abs(p.sum() * area / patch["normal_force_n"] - 1.0) < 1e-9
    sh = cli("pressure", "--load", "12000", "--shift", "0.003", "--grid", "0.00025", "--json")
    assert untimed(py) == untimed(sh)


@needs_bin
def test_pressure_tangential_and_the_pitch_velocity_equal_the_command_line():
    py = rr.pressure(10_000.0, grid_m=4e-4, tangential=True, pitch_velocity_rad_s=65.3)
    sh = cli("pressure", "--load", "10000", "--grid", "0.0004", "--tangential",
             "--pitch-velocity", "65.3", "--json")
    assert untimed(py) == untimed(sh)
    t = py["wheels"][0]["patches"][0]["tangential"]
    # faster than free rolling (30 m/s / 0.46 m = 65.2 rad/s): the rail drives the wheel
    assert t["creep_force_x_n"] > 0.0
    # a Table flattens the nested solution into columns
    table = rr.pressure(np.array([8e3, 1e4]), grid_m=4e-4, tangential=True)
    assert "tangential_creep_force_x_n" in table.columns
    assert table["tangential_stick_area_m2"].dtype == np.float64
    with pytest.raises(rr.InputError, match="pitch_velocity_rad_s"):
        rr.contact(1e4, pitch_velocity_rad_s=5e3)


@needs_bin
def test_climb_equals_the_command_line_and_names_its_parameters():
    py = rr.climb(60_000.0, 0.005, 0.3)
    sh = cli("climb", "--load", "60000", "--yaw", "0.005", "--friction", "0.3", "--json")
    assert py == sh
    assert py["climbed"] and isinstance(py["y_q_at_climb"], float)
    # Nadal's limit at the contact angle reached bounds the climb (Y/Q just at or below it)
    assert py["y_q_at_climb"] <= py["nadal_limit_at_contact"] * 1.05
    # a negative yaw (the flange trailing) is a value, not an option
    trailing = rr.climb(60_000.0, -0.005, 0.3, max_force_n=2e4)
    assert trailing == cli("climb", "--load", "60000", "--yaw=-0.005", "--friction", "0.3",
                           "--max-force", "20000", "--json")
    with pytest.raises(rr.InputError, match="friction"):
        rr.climb(60_000.0, 0.005, 5.0)
    with pytest.raises(rr.InputError, match="max_force_n"):
        rr.climb(60_000.0, 0.005, 0.3, max_force_n=-1.0)


@needs_bin
def test_profiles_are_the_command_lines_tables(tmp_path):
    for name, keys in [("S1002", ("s_m", "radius_increase_m")), ("60E1", ("y_m", "z_m"))]:
        p = rr.profile(name)
        x, z = p[keys[0]], p[keys[1]]
        assert isinstance(x, np.ndarray) and x.shape == z.shape and x.size > 1000
        assert np.all(np.diff(x) > 0)
        # the command line's file of the same profile: the same points (its mm to 4 decimals)
        f = tmp_path / f"{name}.csv"
        subprocess.run([str(BIN), "profile", name, "--out", str(f)], check=True)
        rows = [l.split(",") for l in f.read_text().splitlines()
                if l and not l.startswith("#") and l[0] in "-0123456789"]
        assert len(rows) > 100
        pts = np.array([[float(a), float(b)] for a, b, *_ in rows]) * 1e-3
        assert np.allclose(np.interp(pts[:, 0], x, z), pts[:, 1], atol=2e-6)
        # a file of it reads back as the same profile
        again = rr.profile(str(f), kind=p["kind"])
        assert np.allclose(np.interp(x, again[keys[0]], again[keys[1]]), z, atol=2e-6)
    # the rail's top is its origin; the wheel's tread datum is F = 0
    assert rr.profile("60E1")["z_m"].max() == pytest.approx(0.0, abs=1e-12)
    s = rr.profile("S1002")
    assert np.interp(0.0, s["s_m"], s["radius_increase_m"]) == pytest.approx(0.0, abs=1e-6)
    with pytest.raises(rr.InputError, match="kind"):
        rr.profile(str(tmp_path / "S1002.csv"))
    with pytest.raises(rr.InputError, match="upside down"):
        flipped = tmp_path / "flipped.csv"
        flipped.write_text("".join(f"{y * 1e3}, {-z * 1e3}\n" for y, z in
                                   zip(rr.profile("60E1")["y_m"][::20], rr.profile("60E1")["z_m"][::20])))
        rr.profile(str(flipped), kind="rail")


@needs_bin
def test_conicity_and_modes_equal_the_command_line():
    c = rr.conicity(wheel="CONE1:20", rail_inclination=0)
    sh = cli("conicity", "--wheel", "CONE1:20", "--rail-inclination", "0", "--json")
    assert isinstance(c["conicity"], np.ndarray)
    assert c["amplitude_m"].tolist() == sh["amplitude_m"]
    assert c["conicity"].tolist() == sh["conicity"]
    urdf = REPO / "urdf" / "coach.urdf"
    assert rr.modes(urdf) == cli("modes", str(urdf), "--json")["modes"]
    vertical = rr.modes(urdf, vertical=True)
    assert vertical == cli("modes", str(urdf), "--vertical", "--json")["modes"]
    assert {"frequency_hz", "damping_ratio", "label"} <= set(vertical[0])


def test_a_bad_urdf_raises_value_error_naming_the_line(tmp_path):
    text = (REPO / "urdf" / "coach.urdf").read_text()
    lines = text.splitlines()
    i = next(k for k, l in enumerate(lines) if '<mass value="42400"/>' in l)
    lines[i] = lines[i].replace("42400", "-5")
    bad = tmp_path / "bad.urdf"
    bad.write_text("\n".join(lines))
    with pytest.raises(ValueError) as e:
        rr.modes(bad)
    assert f"bad.urdf:{i + 1}" in str(e.value) and "-5" in str(e.value)


def scenario(tmp_path, body, name="s"):
    text = (
        f'name = "{name}"\nvehicle = "{REPO / "urdf" / "coach.urdf"}"\n'
        f'track = "{REPO / "tracks" / "straight.toml"}"\nrails = "rigid"\nstart_m = 50.0\n{body}'
    )
    p = tmp_path / f"{name}.toml"
    p.write_text(text)
    return p


def test_simulate_the_rigid_straight_run_gives_the_static_loads(tmp_path):
    calls = []
    out = tmp_path / "out"
    s = rr.simulate(REPO / "tracks" / "scenarios" / "straight_rigid.toml", speed_kmh=160.0,
                    out_dir=out, progress=lambda d, rt: calls.append((d, rt)))
    assert s.summary["speed_kmh"] == 160.0
    for w in s.summary["wheels"]:
        assert abs(w["normal_force_n"]["mean"] / 68_670.0 - 1.0) < 2e-3
    n = s.wheels["normal_force_n"]
    assert isinstance(n, np.ndarray) and n.size == len(s.wheels["wheel"])
    assert abs(n.mean() / 68_670.0 - 1.0) < 2e-3
    assert calls and calls[-1][0] > 0.0
    # the files are the ones written
    assert json.loads((out / "summary.json").read_text())["wheels"] == s.summary["wheels"]
    try:
        import pandas  # noqa: F401
    except ImportError:
        return
    assert len(s.to_pandas()) == n.size


@needs_bin
def test_simulate_equals_the_command_line_run(tmp_path):
    f = scenario(tmp_path, "speed_kmh = 180.0\ndistance_m = 60.0\n[output]\nplots = false\n")
    py = rr.simulate(f)
    subprocess.run([str(BIN), "simulate", str(f), "--out", str(tmp_path / "cli")], check=True,
                   capture_output=True)
    sh = json.loads((tmp_path / "cli" / "summary.json").read_text())
    for k in ("realtime_factor", "wall_s"):
        py.summary.pop(k)
        sh.pop(k)
    assert py.summary == sh
    with open(tmp_path / "cli" / "wheels.csv") as fh:
        header = fh.readline().strip().split(",")
        first = fh.readline().strip().split(",")
    assert list(py.wheels) == header
    assert py.wheels["normal_force_n"][0] == float(first[header.index("normal_force_n")])


def test_a_failing_simulation_raises_runtime_error_and_writes_nothing_unasked(tmp_path):
    f = scenario(tmp_path, "speed_kmh = 100.0\ndistance_m = 20.0\ndt_s = 2e-3\n")
    with pytest.raises(RuntimeError) as e:
        rr.simulate(f)
    assert "too long" in str(e.value)
    with pytest.raises(ValueError):
        rr.simulate(f, speed_kmh=1e6)


def test_simulate_releases_the_gil(tmp_path):
    # Deterministic: while a simulation runs in a thread, this thread keeps
    # running Python. Were the GIL held for the whole call, the main loop
    # would stall from the simulation's start to its end.
    f = scenario(tmp_path, "speed_kmh = 200.0\ndistance_m = 150.0\n[output]\nplots = false\n")
    rr.simulate(f)  # warm: the first run builds the tables the others share
    with ThreadPoolExecutor(1) as ex:
        t0 = time.perf_counter()
        job = ex.submit(rr.simulate, f)
        stamps = [t0]
        while not job.done():
            stamps.append(time.perf_counter())
        job.result()
    run = time.perf_counter() - t0
    gap = max(b - a for a, b in zip(stamps, stamps[1:]))
    print(f"run {run:.2f} s, longest stall of the main thread {gap * 1e3:.1f} ms")
    assert gap < 0.25 * run, f"main thread stalled {gap:.2f} s of a {run:.2f} s run"


def test_two_simulations_run_concurrently_in_threads(tmp_path):
    # Two runs in two threads at once give the results of one, and overlap in time (each
    # starts before the other ends; that the GIL is released while they run is
    # test_simulate_releases_the_gil's). No wall-clock ratio: a busy machine spoils those.
    f = scenario(tmp_path, "speed_kmh = 200.0\ndistance_m = 100.0\n[output]\nplots = false\n")
    one = rr.simulate(f)
    start = threading.Barrier(2)

    def run(_):
        start.wait()
        t0 = time.perf_counter()
        result = rr.simulate(f)
        return t0, time.perf_counter(), result

    with ThreadPoolExecutor(2) as ex:
        (a0, a1, ra), (b0, b1, rb) = ex.map(run, range(2))
    assert max(a0, b0) < min(a1, b1), "the two runs did not overlap"
    for r in (ra, rb):
        assert r.summary["wheels"] == one.summary["wheels"]


def test_every_numeric_column_has_a_numeric_dtype_and_equals_read_csv(tmp_path):
    # Through the switch panel the transfer-side wheel has one patch or two, so the p2_…
    # columns have empty cells: they must still be float64 with NaN there, not strings.
    pd = pytest.importorskip("pandas")
    out = tmp_path / "out"
    s = rr.simulate(REPO / "tracks" / "scenarios" / "turnout_through.toml", out_dir=out)
    df = s.to_pandas()
    ref = pd.read_csv(out / "wheels.csv")
    assert list(df.columns) == list(ref.columns)
    text = {"wheel", "wheelset", "side"} | {c for c in ref.columns if c.endswith("_rail")}
    assert df["n_patches"].dtype == np.int64
    partly_empty = 0
    for c in ref.columns:
        if c in text:
            assert all(isinstance(v, str) for v in s.wheels[c]), c
            continue
        assert df[c].dtype in (np.float64, np.int64), f"{c}: {df[c].dtype}"
        a, b = df[c].to_numpy(dtype=float), ref[c].to_numpy(dtype=float)
        assert np.array_equal(np.isnan(a), np.isnan(b)), c
        assert np.array_equal(a[~np.isnan(a)], b[~np.isnan(b)]), c
        partly_empty += bool(np.isnan(a).any() and not np.isnan(a).all())
    # the case the fix is for is present: columns with some cells empty
    assert partly_empty > 0
    assert df["p2_normal_force_n"].max() == ref["p2_normal_force_n"].max()
    assert np.isfinite(df["p2_normal_force_n"].mean())


def test_public_names_are_the_api():
    public = {n for n in dir(rr) if not n.startswith("_")}
    assert public == set(rr.__all__) - {"__version__"}, public ^ set(rr.__all__)
    for name in rr.__all__:
        assert getattr(rr, name) is not None


def test_input_errors_name_the_python_parameter_without_usage_text():
    with pytest.raises(rr.InputError) as e:
        rr.contact(-5.0)
    message = str(e.value)
    assert "load_n -5" in message and "Usage" not in message and "--load" not in message
    assert isinstance(e.value, ValueError)
    with pytest.raises(rr.InputError) as e:
        rr.contact(6e4, radius_m=1e-6)
    assert "radius_m" in str(e.value)
    with pytest.raises(rr.InputError) as e:
        rr.conicity(gauge_m=1.6)
    assert "no contact" in str(e.value)


@needs_bin
def test_contact_defaults_are_the_command_lines():
    # nothing given on either side: the same defaults, the same numbers
    assert rr.contact(50_000.0) == cli("contact", "--load", "50000", "--json")
    assert rr.contact(50_000.0, friction=0.2, zones=True) == cli(
        "contact", "--load", "50000", "--friction", "0.2", "--zones", "--json")


def test_a_derailment_raises_derailed_with_the_results_up_to_it():
    f = REPO / "tracks" / "scenarios" / "flange_climb.toml"
    with pytest.raises(rr.Derailed) as e:
        rr.simulate(f)
    err = e.value
    assert isinstance(err, rr.SimulationError) and isinstance(err, RuntimeError)
    assert "derailment" in str(err)
    d = err.derailment
    assert d["wheelset"] == "wheelset_1" and 1.0 < d["time_s"] < 4.0
    run = err.partial
    t = run.wheels["time_s"]
    assert t.dtype == np.float64 and len(t) > 100
    # recorded up to the derailment, not beyond
    assert t.max() <= d["time_s"] + 1e-9
    assert run.summary["simulated_s"] == pytest.approx(d["time_s"], abs=0.01)


def test_python_m_rapier_rail_version():
    import sys
    out = subprocess.run([sys.executable, "-m", "rapier_rail", "--version"],
                         capture_output=True, text=True, check=True)
    assert out.stdout.strip() == f"rapier_rail {rr.__version__}"


@needs_bin
def test_modes_at_a_speed_and_statics_equal_the_command_line():
    coach = str(REPO / "urdf" / "coach.urdf")
    assert rr.modes(coach, speed_kmh=120.0) == cli("modes", coach, "--speed-kmh", "120", "--json")["modes"]
    assert rr.modes(coach, speed_kmh=120.0, conicity=0.2) == cli(
        "modes", coach, "--speed-kmh", "120", "--conicity", "0.2", "--json")["modes"]
    s = rr.statics(coach, {"carbody": (0.0, 20_000.0, -1e5)})
    assert s == cli("statics", coach, "--load", "carbody:0,20000,-1e5", "--json")
    assert sum(f[1] for f in s["rail_tangential_forces_n"]) == pytest.approx(20_000.0, rel=1e-3)
    with pytest.raises(rr.InputError) as e:
        rr.modes(coach, speed_kmh=120.0, conicity=5.0)
    assert "conicity 5" in str(e.value) and "--" not in str(e.value)
    with pytest.raises(rr.InputError) as e:
        rr.statics(coach, {"nobody": (0.0, 0.0, 1.0)})
    assert "nobody" in str(e.value)


@needs_bin
def test_critical_speed_equals_the_command_line_and_writes_only_when_asked(tmp_path):
    coach = str(REPO / "urdf" / "coach.urdf")
    py = rr.critical_speed(coach, linear_only=True, conicity=0.2)
    sh = cli("critical-speed", coach, "--linear-only", "--conicity", "0.2",
             "--out", str(tmp_path / "cli"), "--json")
    assert py["files"] == [] and sh["files"]
    py.pop("files")
    sh.pop("files")
    assert py == sh
    assert 100.0 < py["linear_critical_speed_kmh"] < 600.0
    out = tmp_path / "py"
    kept = rr.critical_speed(coach, linear_only=True, conicity=0.2, out_dir=out)
    assert kept["files"] and all((out / f).exists() or __import__("os").path.exists(f)
                                 for f in kept["files"])
    with pytest.raises(rr.InputError) as e:
        rr.critical_speed(coach, linear_only=True, from_kmh=300.0, to_kmh=200.0)
    assert "to_kmh 200" in str(e.value) and "--" not in str(e.value)
    with pytest.raises(rr.InputError) as e:
        rr.critical_speed(coach, linear_only=True, conicity=5.0)
    assert "conicity 5" in str(e.value)


def test_an_array_sweep_of_contact_equals_the_loop_of_scalar_calls():
    shifts = np.array([0.0, 0.004, 0.007])
    t = rr.contact(60_000.0, shift_m=shifts, yaw_rad=0.002)
    assert isinstance(t, rr.Table)
    assert t["normal_force_n"].dtype == np.float64 and t["case"].dtype == np.int64
    rows = 0
    for i, s in enumerate(shifts):
        one = rr.contact(60_000.0, shift_m=float(s), yaw_rad=0.002)
        for w in one["wheels"]:
            for j, p in enumerate(w["patches"]):
                k = np.flatnonzero((t["case"] == i) & (t["side"] == w["side"]) & (t["patch"] == j + 1))
                assert len(k) == 1
                for name in ("normal_force_n", "a_m", "p0_pa", "creep_force_y_n"):
                    assert t[name][k[0]] == p[name], name
                assert t["shift_m"][k[0]] == s and t["load_n"][k[0]] == 60_000.0
                rows += 1
    assert len(t) == rows
    # loads and shifts broadcast together (NumPy's rules)
    grid = rr.contact(np.array([[4e4], [8e4]]), shift_m=np.array([0.0, 0.003]))
    assert sorted(set(zip(grid["load_n"], grid["shift_m"]))) == [
        (4e4, 0.0), (4e4, 0.003), (8e4, 0.0), (8e4, 0.003)]
    pd = pytest.importorskip("pandas")
    assert isinstance(t.to_pandas(), pd.DataFrame) and len(t.to_pandas()) == rows


def test_a_sweep_over_speed_and_friction_is_the_study_table_of_its_runs(tmp_path):
    pd = pytest.importorskip("pandas")
    f = scenario(tmp_path, "speed_kmh = 120.0\ndistance_m = 8.0\n[output]\nplots = false\n")
    table = rr.sweep(f, speed_kmh=[80.0, 160.0], friction=[0.1, 0.4], threads=2)
    assert isinstance(table, pd.DataFrame) and len(table) == 4
    assert sorted(zip(table["speed_kmh"], table["friction"])) == [
        (80.0, 0.1), (80.0, 0.4), (160.0, 0.1), (160.0, 0.4)]
    assert table["q_max_n"].dtype == np.float64 and not table["derailed"].any()
    # each row is its run's: the same case run alone gives the same worst Q
    one = rr.simulate(f, speed_kmh=160.0, friction=0.4)
    q = max(w["vertical_force_n"]["max"] for w in one.summary["wheels"])
    row = table[(table["speed_kmh"] == 160.0) & (table["friction"] == 0.4)]
    assert row["q_max_n"].iloc[0] == q
    # the friction override changes the run
    low = rr.simulate(f, speed_kmh=160.0, friction=0.1)
    assert low.summary["wheels"] != one.summary["wheels"]
    with pytest.raises(rr.InputError) as e:
        rr.simulate(f, friction=3.0)
    assert "friction" in str(e.value)


def test_study_runs_a_study_file_and_returns_its_table(tmp_path):
    pd = pytest.importorskip("pandas")
    f = scenario(tmp_path, "speed_kmh = 120.0\ndistance_m = 5.0\n[output]\nplots = false\n")
    st = tmp_path / "study.toml"
    st.write_text(f'name = "py"\n[[case]]\nname = "slow"\nscenario = "{f.name}"\nspeed_kmh = 60.0\n'
                  f'[[case]]\nname = "fast"\nscenario = "{f.name}"\n')
    out = tmp_path / "out"
    df = rr.study(st, out)
    assert list(df["case"]) == ["slow", "fast"] and list(df["speed_kmh"]) == [60.0, 120.0]
    ref = pd.read_csv(out / "study_summary.csv")
    assert list(df.columns) == list(ref.columns)
    assert np.array_equal(df["q_max_n"].to_numpy(), ref["q_max_n"].to_numpy())
    assert df.attrs["study"]["study"] == "py" and len(df.attrs["study"]["cases"]) == 2


@pytest.mark.parametrize("example,args", [("sweep.py", []), ("speed_sweep.py", ["--quick"])])
def test_the_examples_run(tmp_path, example, args):
    import sys
    script = REPO / "python" / "examples" / example
    out = subprocess.run([sys.executable, str(script), str(tmp_path / "plot.png"), *args],
                         capture_output=True, text=True, timeout=600)
    assert out.returncode == 0, out.stderr
    assert "p0" in out.stdout


def test_a_scenario_built_and_replaced_in_python_runs_as_its_file(tmp_path):
    f = scenario(tmp_path, "speed_kmh = 120.0\ndistance_m = 6.0\n[output]\nplots = false\n")
    s = rr.Scenario.from_file(f)
    assert s["speed_kmh"] == 120.0 and s.name == f.stem
    # the same run from the object as from the file
    assert rr.simulate(s).summary["wheels"] == rr.simulate(f).summary["wheels"]
    # replace changes the run; a table given as a dict changes only its keys
    faster = s.replace(speed_kmh=160.0, friction=0.2, output={"sample_interval_s": 2e-3})
    assert faster["output"] == {"plots": False, "sample_interval_s": 2e-3}
    run = rr.simulate(faster)
    assert run.summary["speed_kmh"] == 160.0
    assert run.summary["wheels"] != rr.simulate(s.replace(speed_kmh=160.0)).summary["wheels"]
    assert s["speed_kmh"] == 120.0  # the original is unchanged
    # checked by the scenario parser: the error names the key
    with pytest.raises(rr.InputError) as e:
        s.replace(friction=3.0)
    assert "friction" in str(e.value)
    with pytest.raises(rr.InputError) as e:
        s.replace(frictoin=0.2)
    assert "frictoin" in str(e.value)
    # built from keys alone (paths from the working directory), and swept
    built = rr.Scenario(vehicle=str(REPO / "urdf" / "coach.urdf"), rails="rigid",
                        speed_kmh=100.0, start_m=50.0, distance_m=4.0, output={"plots": False})
    assert "speed_kmh = 100.0" in built.to_toml()
    table = rr.sweep(built, friction=[0.2, 0.4])
    assert list(table["friction"]) == [0.2, 0.4]


def test_a_vehicle_is_read_varied_and_run_from_python(tmp_path):
    coach = rr.Vehicle.from_urdf(REPO / "urdf" / "coach.urdf")
    assert coach.total_mass_kg == pytest.approx(56_000.0)
    assert {b["role"] for b in coach.bodies} == {"carbody", "bogie", "wheelset"}
    assert coach.element("secondary_front_left")["attributes"]["kz"] == 1.48e5
    soft = coach.with_element("secondary_front_left", kz=7.4e4).with_element(
        "secondary_front_right", kz=7.4e4)
    assert soft.element("secondary_front_left")["attributes"]["kz"] == 7.4e4
    assert coach.element("secondary_front_left")["attributes"]["kz"] == 1.48e5  # unchanged
    # the static deflection of the softened springs doubles: statics of the saved file
    path = soft.save(tmp_path / "soft.urdf")
    s0 = rr.statics(str(REPO / "urdf" / "coach.urdf"))
    s1 = rr.statics(path)
    dz = lambda s: next(e for e in s["elements"] if e["name"] == "secondary_front_left")["deflection_m"][2]
    assert dz(s1) == pytest.approx(2.0 * dz(s0), rel=1e-6)
    # a Scenario takes the Vehicle; the run carries the same weight
    f = scenario(tmp_path, "speed_kmh = 100.0\ndistance_m = 4.0\n[output]\nplots = false\n")
    run = rr.simulate(rr.Scenario.from_file(f).replace(vehicle=soft))
    total = sum(w["normal_force_n"]["mean"] for w in run.summary["wheels"])
    assert total == pytest.approx(56_000.0 * 9.81, rel=2e-3)
    with pytest.raises(rr.InputError) as e:
        coach.with_element("secondary_front_left", kz=-1.0)
    assert "kz" in str(e.value)
    with pytest.raises(rr.InputError):
        coach.with_element("no_such_element", kz=1.0)


@needs_bin
def test_track_equals_the_command_line():
    t = str(REPO / "tracks" / "straight.toml")
    py = rr.track(t, 80_000.0, 200.0, foundation="continuous")
    sh = cli("track", "--track", t, "--load", "80000", "--speed-kmh", "200",
             "--foundation", "continuous", "--json")
    assert py == sh
    with pytest.raises(rr.InputError) as e:
        rr.track(t, 80_000.0, 200.0, foundation="springy")
    assert "foundation springy" in str(e.value) and "--" not in str(e.value)
