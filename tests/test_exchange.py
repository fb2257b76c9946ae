"""`drivetrain_mbs.exchange`: runs, modes, forced responses and bearing forces through
Universal Files (pyuff) and CSV, measured files read with channel maps, bad files.

References and tolerances: round trips are checked against the object written (issue
19 acceptance: a run through UFF 58 equals the run to 1e-9 relative, modes through UFF
55/15 give MAC = 1 on the diagonal, CSV keeps units). The precision of each field is
the format's: UFF 58 ASCII double data carry 12 significant digits (E20.11, so 1e-9
holds with margin), UFF 55 shapes and UFF 15 coordinates six (E13.5: MAC within 1e-8
of 1, coordinates within 1e-5 relative). Files from other tools are stood in for by a
dataset 58 written here in the layout of the UFF specification (SDRC/Siemens "Universal
Dataset Number 58", records 1-12) and datasets 15/55 written by pyuff's own
``prepare_15``/``prepare_55``, not by the library's writer.
"""

import numpy as np
import pytest

import drivetrain_mbs as dm
from drivetrain_mbs import exchange
from drivetrain_mbs.errors import ModelError
from drivetrain_mbs.units import rpm
from test_gearbox import single_stage

pyuff = pytest.importorskip("pyuff")

@pytest.fixture(scope="module")
def box():
    return single_stage()


@pytest.fixture(scope="module")
def ev():
    """The EV axle in its flexible housing and a short run of it (5 ms, its own step:
    ~1100 samples; the transmission error makes the signals vary), with the
    housing's measuring-point accelerations."""
    box = dm.examples.ev_two_stage()
    return box, dm.simulate(box, duration=0.005, housing="flexible", progress=False)


@pytest.fixture(scope="module")
def run(ev):
    return ev[1]


@pytest.fixture(scope="module")
def forced(box):
    return dm.forced_response(box, torque=60.0, speeds=np.linspace(100.0, 400.0, 7),
                              harmonics=2, stations=[("in", 0.05)])


def _relative_error(a: dict, b: dict, units: dict) -> float:
    """Largest deviation of each signal relative to that signal's own scale (its
    largest magnitude; if it is zero, the largest of all signals of the same unit)."""
    by_unit: dict = {}
    for n in a:
        by_unit[units[n]] = max(by_unit.get(units[n], 0.0), float(np.max(np.abs(a[n]))))
    out = 0.0
    for n in a:
        scale = np.max(np.abs(a[n])) or by_unit[units[n]]
        out = max(out, float(np.max(np.abs(np.asarray(b[n]) - a[n])) / scale))
    return out


def _mac(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Modal assurance criterion |a_i^H b_j|^2 / (|a_i|^2 |b_j|^2) (Allemang & Brown 1982)."""
    num = np.abs(a.conj().T @ b) ** 2
    return num / np.outer(np.sum(np.abs(a) ** 2, axis=0), np.sum(np.abs(b) ** 2, axis=0))


def test_run_through_uff58_equals_the_run(run, tmp_path):
    """Issue 19 acceptance: every signal, the time, input speed and angle and the units
    come back within 1e-9 relative."""
    exchange.write_signals_uff(tmp_path / "run.uff", run)
    back = exchange.read_signals_uff(tmp_path / "run.uff")
    assert list(back.signals) == list(run.signals)
    assert back.units == run.units
    assert _relative_error(run.signals, back.signals, run.units) < 1e-9
    dt = run.time[1] - run.time[0]
    assert np.max(np.abs(back.time - run.time)) < 1e-9 * dt
    assert np.max(np.abs(back.input_speed - run.input_speed)) < 1e-9 * np.max(run.input_speed)
    assert np.max(np.abs(back.input_angle - run.input_angle)) < 1e-9 * np.max(run.input_angle)
    assert back.info["input_speed"] == "channel"
    assert run.rms("G1-G2.force") > 1e-3 * run.mean("G1-G2.force")  # a dynamic run
    assert back.rms("G1-G2.force") == pytest.approx(run.rms("G1-G2.force"), rel=1e-9)


def test_uff58_fields_follow_the_standard(run, tmp_path):
    """The datasets carry what other programs read: function type 1, the unit on the
    ordinate label, the direction from the axis suffix, the time step in the header."""
    exchange.write_signals_uff(tmp_path / "run.uff", run)
    every = pyuff.UFF(str(tmp_path / "run.uff")).read_sets()
    assert [s["type"] for s in every[:2]] == [151, 164] and every[1]["units_code"] == 1
    sets = {s["id1"].strip(): s for s in every if s["type"] == 58}
    s = sets["B1.force.y"]
    assert (s["func_type"], s["rsp_dir"], s["ordinate_axis_units_lab"].strip()) == (1, 2, "N")
    assert s["abscissa_inc"] == pytest.approx(run.time[1] - run.time[0], rel=1e-5)
    assert sets["G1-G2.force"]["rsp_dir"] == 0
    assert sets["G1.acceleration.x"]["rsp_node"] == sets["G1.acceleration.z"]["rsp_node"]
    point = [n for n in sets if n.startswith("housing:") and n.count(".") == 1][0]
    assert sets[point]["rsp_dir"] == 0 and sets[point + ".z"]["rsp_dir"] == 3
    assert sets[point]["rsp_node"] == sets[point + ".z"]["rsp_node"]
    assert sets[point]["ordinate_spec_data_type"] == 12  # acceleration


def test_bench_channels_map_to_the_housing_points(run, tmp_path):
    """The measurement workflow: a bench file names its accelerometers its own way
    (here the run's measuring points written as another program would, E13.5); the
    channel map gives them the model's names, and they equal the model's signals at
    the file's precision (5e-6 of each signal's scale)."""
    points = [n for n in run.signals if n.startswith("housing:") and n.count(".") == 1]
    assert len(points) >= 2
    dt = float(run.time[1] - run.time[0])
    channels = [(f"ACC{k + 1:02d} normal", 100 + k, 0, "m/s^2", run.signals[n])
                for k, n in enumerate(points)]
    (tmp_path / "bench.uff").write_text(_foreign_uff58(channels, dt))
    mapping = {f"ACC{k + 1:02d} normal": n for k, n in enumerate(points)}
    bench = exchange.read_signals_uff(tmp_path / "bench.uff", channel_map=mapping,
                                      input_speed=float(run.input_speed[0]))
    assert list(bench.signals) == points
    for n in points:
        scale = np.max(np.abs(run.signals[n]))
        assert np.max(np.abs(bench.signals[n] - run.signals[n])) < 5e-6 * scale
        assert bench.rms(n) == pytest.approx(run.rms(n), rel=1e-4)
    assert np.allclose(bench.time - bench.time[0], run.time - run.time[0],
                       rtol=0, atol=1e-5 * run.time[-1])


def test_csv_round_trip_keeps_values_and_units(run, tmp_path):
    """CSV with 17 significant digits: exact; the unit row survives."""
    exchange.write_signals_csv(tmp_path / "run.csv", run)
    back = exchange.read_signals_csv(tmp_path / "run.csv")
    assert back.units == run.units
    assert np.array_equal(back.time, run.time)
    assert all(np.array_equal(back.signals[n], run.signals[n]) for n in run.signals)
    assert np.array_equal(back.input_speed, run.input_speed)
    lines = (tmp_path / "run.csv").read_text().splitlines()
    assert lines[0].startswith("# drivetrain_mbs csv schema")
    assert lines[2].split(",")[:2] == ["s", "m/s^2"]


def test_measured_csv_in_ms_with_channel_map(tmp_path):
    """A measurement's export: time in ms, two accelerometers and a tacho; mapped
    channels get the model's names, the tacho becomes the input speed and its
    integral the angle (constant speed w: angle = w t exactly by the trapezoid rule)."""
    t_ms = np.arange(0, 200) * 0.5
    w = 300.0
    acc = 3.0 * np.sin(2 * np.pi * 100.0 * t_ms * 1e-3)
    text = ("time,acc top,acc side,tacho\nms,m/s^2,m/s^2,rad/s\n"
            + "\n".join(f"{a},{b},{-b},{w}" for a, b in zip(t_ms, acc)))
    (tmp_path / "bench.csv").write_text(text)
    mapping = {"acc top": "housing:P1.acceleration", "tacho": "input.speed"}
    m = exchange.read_signals_csv(tmp_path / "bench.csv", channel_map=mapping)
    assert list(m.signals) == ["housing:P1.acceleration"]
    assert m.units == {"housing:P1.acceleration": "m/s^2"}
    assert m.time[-1] == pytest.approx(0.0995, rel=1e-12)
    assert np.allclose(m.input_angle, w * m.time, rtol=1e-12, atol=1e-12 * w * m.time[-1])
    assert m.rms("housing:P1.acceleration") == pytest.approx(3.0 / np.sqrt(2), rel=1e-2)
    unmeasured = exchange.read_signals_csv(tmp_path / "bench.csv",
                                           channel_map={"acc side": "housing:P2.acceleration"})
    assert unmeasured.info["input_speed"] == "not measured"
    with pytest.raises(ModelError, match="less than one revolution"):
        unmeasured.order_spectrum("housing:P2.acceleration")


def test_measurement_units_become_si(tmp_path):
    """A European export: semicolons, an accelerometer in g, a tacho in rpm; the
    signals come in SI (g = 9.80665 m/s^2, rpm = pi/30 rad/s); a speed in another
    unit is refused."""
    text = "time;acc;tacho\ns;g;rpm\n" + "\n".join(f"{k * 1e-3};{0.5 * (-1) ** k};3000"
                                                     for k in range(20))
    (tmp_path / "eu.csv").write_text(text)
    m = exchange.read_signals_csv(tmp_path / "eu.csv", delimiter=";",
                                  channel_map={"acc": "housing:P1.acceleration",
                                               "tacho": "input.speed"})
    assert m.units["housing:P1.acceleration"] == "m/s^2"
    assert m.max("housing:P1.acceleration") == pytest.approx(0.5 * 9.80665, rel=1e-12)
    assert np.allclose(m.input_speed, 3000 * rpm, rtol=1e-12)
    (tmp_path / "hz.csv").write_text(text.replace("rpm", "Hz"))
    with pytest.raises(ModelError) as info:
        exchange.read_signals_csv(tmp_path / "hz.csv", delimiter=";",
                                  channel_map={"tacho": "input.speed"})
    assert info.value.path == f"{tmp_path / 'hz.csv'}:units.input.speed"
    with pytest.raises(ModelError) as info:
        exchange.read_signals_csv(tmp_path / "eu.csv", delimiter="|")
    assert info.value.path == "delimiter"


def _foreign_uff58(channels: list[tuple[str, int, int, str, np.ndarray]], dt: float) -> str:
    """Datasets 58 as another program writes them: real single precision (ordinate data
    type 2), even abscissa, 6E13.5 per line, records 1-12 of the UFF 58 layout."""
    out = []
    for name, node, direction, unit, data in channels:
        out += ["    -1", "    58", f"{name:<80}", "NONE", "NONE", "NONE", "NONE",
                f"{1:5d}{0:10d}{1:5d}{0:10d} {'NONE':<10}{node:10d}{direction:4d} "
                f"{'NONE':<10}{0:10d}{0:4d}",
                f"{2:10d}{len(data):10d}{1:10d}{0.0:13.5E}{dt:13.5E}{0.0:13.5E}",
                f"{17:10d}{0:5d}{0:5d}{0:5d} {'Time':<20} {'s':<20}",
                f"{12:10d}{0:5d}{0:5d}{0:5d} {'Acceleration':<20} {unit:<20}",
                f"{0:10d}{0:5d}{0:5d}{0:5d} {'NONE':<20} {'NONE':<20}",
                f"{0:10d}{0:5d}{0:5d}{0:5d} {'NONE':<20} {'NONE':<20}"]
        out += ["".join(f"{v:13.5E}" for v in data[i:i + 6]) for i in range(0, len(data), 6)]
        out.append("    -1")
    return "\n".join(out) + "\n"


def test_foreign_uff58_by_node_and_direction(tmp_path):
    """Channels named by response node and direction (``"12:3"``) map to model signals;
    values come back at the file's precision (E13.5: 5e-6 relative)."""
    t = np.arange(240) * 2.5e-4
    a = 2.0 * np.sin(2 * np.pi * 400.0 * t)
    path = tmp_path / "bench.uff"
    path.write_text(_foreign_uff58([("Point 12 +Z", 12, 3, "m/s^2", a),
                                    ("Point 13 +Y", 13, 2, "m/s^2", -a)], 2.5e-4))
    m = exchange.read_signals_uff(path, channel_map={"12:3": "housing:P1.acceleration"},
                                  input_speed=200.0)
    assert list(m.signals) == ["housing:P1.acceleration"]
    assert m.units["housing:P1.acceleration"] == "m/s^2"
    assert np.max(np.abs(m.signals["housing:P1.acceleration"] - a)) < 5e-6 * 2.0
    assert np.allclose(m.time, t, rtol=1e-5)
    assert m.info["input_speed"] == "given" and np.all(m.input_speed == 200.0)
    everything = exchange.read_signals_uff(path)
    assert list(everything.signals) == ["Point 12 +Z", "Point 13 +Y"]


@pytest.mark.parametrize("speed", [0.0, 3000 * rpm], ids=["standstill", "spinning"])
def test_modes_through_uff55_give_mac_one(box, speed, tmp_path):
    """Issue 19 acceptance: model modes written to UFF 15/55 and read back have MAC = 1
    on the diagonal (six digits: within 1e-8), the same frequencies (exact, ID line 2) and
    the station coordinates. Spinning, the whirling modes are complex: translations only."""
    modal = dm.modal(box, dm.OperatingPoint(speed, 60.0))
    exchange.write_modes_uff(tmp_path / "modes.uff", modal)
    back = exchange.read_modes_uff(tmp_path / "modes.uff")
    ours = exchange.mode_set_of(modal)
    mac = _mac(ours.select(back.dof_labels), back.shapes)
    assert np.all(np.abs(np.diag(mac) - 1.0) < 1e-8)
    assert np.array_equal(back.frequencies, np.asarray(modal.frequencies))
    assert np.allclose(back.coordinates, ours.coordinates, rtol=1e-5, atol=1e-8)
    assert back.traces == ours.traces and back.damping is None
    per_node = 6 if speed == 0.0 else 3
    assert len(back.dof_labels) == per_node * len(ours.nodes)
    assert np.iscomplexobj(back.shapes) == (speed != 0.0)


@pytest.mark.parametrize("speed", [0.0, 3000 * rpm], ids=["standstill", "spinning"])
def test_modes_through_csv_are_exact(box, speed, tmp_path):
    """Model modes written to CSV and read back: shapes, frequencies and coordinates bit
    for bit (17 digits), complex whirling shapes included; a file without its frequency
    line is refused naming the field."""
    ours = exchange.mode_set_of(dm.modal(box, dm.OperatingPoint(speed, 60.0)))
    exchange.write_modes_csv(tmp_path / "modes.csv", ours)
    back = exchange.read_modes_csv(tmp_path / "modes.csv")
    assert back.dof_labels == tuple(ours.dof_labels)
    assert np.array_equal(back.shapes, ours.shapes)
    assert np.array_equal(back.frequencies, ours.frequencies)
    assert np.array_equal(back.coordinates, ours.coordinates) and back.damping is None
    text = (tmp_path / "modes.csv").read_text().splitlines()
    (tmp_path / "bad.csv").write_text("\n".join(text[1:]))
    with pytest.raises(ModelError, match="frequencies"):
        exchange.read_modes_csv(tmp_path / "bad.csv")


def test_mode_set_of_a_modal_result_is_the_station_motion(box):
    """The rows of the mode set are the stations' coordinates of the full shapes, in
    the housing frame (independent path: `Linearization.station_rows`)."""
    modal = dm.modal(box, dm.OperatingPoint(0.0, 60.0))
    modes = exchange.mode_set_of(modal)
    lin, model = modal.linearization, modal.linearization.model
    first = model.registry.shafts["in"].stations[2]
    rows = lin.station_rows("in", first.position) @ modal.shapes[lin.free]
    expected = np.vstack([model.frame.to_housing(rows[:3].T).T,
                          model.frame.to_housing(rows[3:].T).T])
    assert np.allclose(modes.select([f"3:{a}" for a in exchange.modes_io.AXES]), expected,
                       rtol=0, atol=1e-12 * np.abs(modal.shapes).max())
    assert np.allclose(modes.coordinates[2], model.frame.to_housing(first.point))
    assert modes.node_names[2] == f"in@{first.position * 1e3:g}"
    assert len(modes.table().splitlines()) >= modes.n_modes + 1


def test_measured_modes_from_pyuff_datasets(tmp_path):
    """An EMA result as pyuff writes it (nodes 15, normal modes 55 with 3 values per
    node and viscous damping): frequencies, damping, nodes and shapes at six digits."""
    x = np.linspace(0.0, 0.4, 5)
    shapes = np.array([np.sin((k + 1) * np.pi * (x + 0.1) / 0.6) for k in range(2)]).T
    sets = [pyuff.prepare_15(node_nums=list(range(101, 106)), x=list(x), y=[0.0] * 5,
                             z=[0.0] * 5)]
    for k, (f, zeta) in enumerate([(412.5, 0.012), (1650.25, 0.021)]):
        sets.append(pyuff.prepare_55(id1=f"mode {k + 1}", model_type=1, analysis_type=2,
                                     data_ch=2, spec_data_type=12, load_case=1, mode_n=k + 1,
                                     freq=f, modal_damp_vis=zeta, node_nums=np.arange(101, 106),
                                     r1=np.zeros(5), r2=np.zeros(5), r3=shapes[:, k]))
    pyuff.UFF(str(tmp_path / "ema.uff")).write_sets(sets, mode="overwrite")
    ema = exchange.read_modes_uff(tmp_path / "ema.uff")
    assert np.allclose(ema.frequencies, [412.5, 1650.25], rtol=1e-5)
    assert np.allclose(ema.damping, [0.012, 0.021], rtol=1e-5)
    assert list(ema.nodes) == [101, 102, 103, 104, 105]
    assert np.allclose(ema.select([f"{n}:z" for n in range(101, 106)]), shapes, atol=1e-5)
    assert np.allclose(ema.coordinates[:, 0], x, atol=1e-6)
    assert "1650.25" in ema.table() and "0.0210" in ema.table()


def test_forced_response_amplitudes_through_uff_and_csv(forced, tmp_path):
    """Complex amplitudes per speed and source, not peak-to-peak: UFF 58 (12 digits) and
    CSV (exact) give back the forced response's own arrays."""
    table = exchange.amplitudes_of(forced)
    assert np.array_equal(table.values["B3.force.y"], forced.bearing_force["B3"][..., 1])
    assert np.array_equal(table.values["G1-G2.force"], forced.mesh_force["G1-G2"])
    assert np.array_equal(table.values["probe:in@50.theta.z"],
                          forced.point_response[("in", 0.05)][..., 5])
    for write, read, name in [(exchange.write_forced_uff, exchange.read_forced_uff, "f.uff"),
                              (exchange.write_forced_csv, exchange.read_forced_csv, "f.csv")]:
        write(tmp_path / name, forced)
        back = read(tmp_path / name)
        assert back.sources == table.sources == tuple(s.name for s in forced.sources)
        assert np.allclose(back.speeds, forced.speeds, rtol=1e-12)
        assert np.array_equal(back.factors, table.factors) and back.units == table.units
        assert _relative_error(table.values, back.values, table.units) < 1e-9
    assert np.allclose(back.frequencies(), forced.excitation_frequencies(), rtol=1e-12)


def test_bearing_forces_for_a_housing_tool(box, ev, forced, tmp_path):
    """Bore centres are the bearing stations of the model (an independent path: the
    registry's station points); the run's file holds its force signals, the forced
    response's its complex bearing forces."""
    points = exchange.bearing_points(box)
    model = forced.linearization.model
    for name, bearing in box.bearings.items():
        station = model.registry.shafts[bearing.shaft].station(bearing.position)
        assert np.allclose(points[name], model.frame.to_housing(station.point), atol=1e-12)
    ev_box, run = ev
    exchange.write_bearing_forces(tmp_path / "run_b.csv", run, ev_box)
    names, units, data = exchange.signals_io.read_csv_table(tmp_path / "run_b.csv")
    assert names[1] == "B1.force.x" and units[1] == "N"
    assert len(names) == 1 + 3 * len(ev_box.bearings)
    assert np.array_equal(data[:, names.index("B7.force.z")], run.signals["B7.force.z"])
    text = (tmp_path / "run_b.csv").read_text()
    b7 = exchange.bearing_points(ev_box)["B7"]
    assert f"# bearing B7 at {b7[0]!r} {b7[1]!r} {b7[2]!r} m" in text
    exchange.write_bearing_forces(tmp_path / "fr_b.csv", forced, box)
    back = exchange.read_forced_csv(tmp_path / "fr_b.csv")
    assert set(back.values) == {f"B{i}.{k}.{a}" for i in range(1, 5)
                                for k in ("force", "moment") for a in "xyz"}
    assert np.array_equal(back.values["B2.force.x"], forced.bearing_force["B2"][..., 0])


def test_bearing_force_sign_is_the_shaft_pushing_on_the_housing(box, tmp_path):
    """The documented convention, checked by statics (Newton's laws on each shaft): the
    forces the input shaft exerts on the housing through its bearings add up to the
    force the mesh exerts on G1, i.e. for a spur pinion of pitch radius r = m z / 2 =
    20 mm driven by T = 60 N m about +z with G2 at +x, a tangential -T/r = -3000 N
    along y (against the pitch-point velocity) and a separating -T tan(20 deg)/r along
    x; the output shaft's bearings carry the opposite (0.5 %: static run, the dynamic
    part is below 1e-9 of it)."""
    with pytest.warns(dm.errors.ResolutionWarning):
        run = dm.simulate(box, dm.OperatingPoint(3000 * rpm, 60.0), duration=0.01,
                          step=2e-5, progress=False)
    exchange.write_bearing_forces(tmp_path / "b.csv", run, box)
    names, _, data = exchange.signals_io.read_csv_table(tmp_path / "b.csv")
    mean = dict(zip(names, data.mean(axis=0)))
    tangential, radial = 60.0 / 0.020, 60.0 / 0.020 * np.tan(np.radians(20.0))
    for shafts, sign in ((("B1", "B2"), 1.0), (("B3", "B4"), -1.0)):
        fx, fy = (sum(mean[f"{b}.force.{a}"] for b in shafts) for a in "xy")
        assert fy == pytest.approx(-sign * tangential, rel=5e-3)
        assert fx == pytest.approx(-sign * radial, rel=5e-3)


def test_frf_round_trip(tmp_path):
    """FRFs (function type 4) with their references and units: 12 digits."""
    f = np.linspace(0.0, 2000.0, 401)
    h = 1.0 / (1e6 - (2 * np.pi * f) ** 2 * 1.0 + 2j * 0.02 * 1e3 * 2 * np.pi * f)
    frf = exchange.FrequencyFunctions(f, {"housing:P1.acceleration": h * (2j * np.pi * f) ** 2},
                                      {"housing:P1.acceleration": "m/s^2/N"},
                                      {"housing:P1.acceleration": "B3.force.y"})
    exchange.write_frf_uff(tmp_path / "frf.uff", frf)
    back = exchange.read_frf_uff(tmp_path / "frf.uff")
    assert back.references == frf.references and back.units == frf.units
    assert _relative_error(frf.values, back.values, frf.units) < 1e-9
    assert np.max(np.abs(back.frequency - f)) < 1e-12 * f[-1]


def test_bad_files_name_the_file_and_the_field(tmp_path, run):
    """Missing, foreign and inconsistent files stop with a ModelError whose key path is
    '<file>:<field>'."""
    cases = []
    missing = tmp_path / "none.uff"
    cases.append((lambda: exchange.read_signals_uff(missing), str(missing)))
    garbage = tmp_path / "garbage.uff"
    garbage.write_text("    -1\n    58\nthis is not a dataset\n    -1\n")
    cases.append((lambda: exchange.read_signals_uff(garbage), str(garbage)))
    wrong_time = tmp_path / "wrong.csv"
    wrong_time.write_text("t,a\nmin,m\n0,1\n1,2\n")
    cases.append((lambda: exchange.read_signals_csv(wrong_time), f"{wrong_time}:units[0]"))
    short_units = tmp_path / "short.csv"
    short_units.write_text("time,a,b\ns,m\n0,1,2\n")
    cases.append((lambda: exchange.read_signals_csv(short_units), f"{short_units}:units"))
    text = tmp_path / "text.csv"
    text.write_text("time,a\ns,m\n0,one\n")
    cases.append((lambda: exchange.read_signals_csv(text), f"{text}:data"))
    exchange.write_signals_uff(tmp_path / "run.uff", run)
    cases.append((lambda: exchange.read_modes_uff(tmp_path / "run.uff"),
                  f"{tmp_path / 'run.uff'}:dataset 15"))
    cases.append((lambda: exchange.read_frf_uff(tmp_path / "run.uff"),
                  f"{tmp_path / 'run.uff'}:func_type"))
    cases.append((lambda: exchange.read_signals_uff(tmp_path / "run.uff",
                                                    channel_map={"nothing": "a"}),
                  f"{tmp_path / 'run.uff'}:channel_map"))
    for call, key in cases:
        with pytest.raises(ModelError) as info:
            call()
        assert info.value.path == key


def test_mixed_sampling_and_orphan_nodes_are_refused(tmp_path):
    """Channels sampled differently, and modes at nodes without coordinates."""
    t = np.arange(60) * 1e-3
    path = tmp_path / "mixed.uff"
    path.write_text(_foreign_uff58([("a", 1, 1, "m/s^2", np.sin(t)),
                                    ("b", 2, 1, "m/s^2", np.sin(t[:30]))], 1e-3))
    with pytest.raises(ModelError) as info:
        exchange.read_signals_uff(path)
    assert info.value.path == f"{path}:datasets[1].x"
    sets = [pyuff.prepare_15(node_nums=[1, 2], x=[0.0, 1.0], y=[0.0, 0.0], z=[0.0, 0.0]),
            pyuff.prepare_55(id1="m", model_type=1, analysis_type=2, data_ch=2,
                             spec_data_type=8, load_case=1, mode_n=1, freq=10.0,
                             node_nums=np.array([1, 7]), r1=np.ones(2), r2=np.zeros(2),
                             r3=np.zeros(2))]
    pyuff.UFF(str(tmp_path / "orphan.uff")).write_sets(sets, mode="overwrite")
    with pytest.raises(ModelError, match=r"nodes \[7\]") as info:
        exchange.read_modes_uff(tmp_path / "orphan.uff")
    assert info.value.path == f"{tmp_path / 'orphan.uff'}:datasets[1].node_nums"
    uneven = tmp_path / "uneven.uff"
    exchange.uff_files.write_sets(uneven, [exchange.uff_files.function_set(
        "a", "m/s^2", np.sin(t), t + t ** 2, func_type=1, node=1, direction=1, entity="a",
        abscissa_label="time", abscissa_unit="s")], description="uneven time")
    with pytest.raises(ModelError, match="evenly sampled") as info:
        exchange.read_signals_uff(uneven)
    assert info.value.path == f"{uneven}:datasets[2].x"  # after the 151 and 164 sets
    good = tmp_path / "good.uff"
    good.write_text(_foreign_uff58([("a", 1, 1, "m/s^2", np.sin(t))], 1e-3))
    with pytest.raises(ModelError) as info:
        exchange.read_signals_uff(good, input_speed="fast")
    assert info.value.path == "input_speed"


def test_files_in_other_units_are_refused(tmp_path):
    """Values are read as SI: a file declaring mm (dataset 164, units code 5) stops."""
    t = np.arange(12) * 1e-3
    sets = [pyuff.prepare_164(units_code=5, units_description="mm (milli newton)",
                              temp_mode=2, length=1000.0, force=1000.0, temp=1.0,
                              temp_offset=273.15)]
    pyuff.UFF(str(tmp_path / "mm.uff")).write_sets(sets, mode="overwrite")
    with open(tmp_path / "mm.uff", "a") as f:
        f.write(_foreign_uff58([("a", 1, 1, "mm/s^2", np.sin(t))], 1e-3))
    with pytest.raises(ModelError) as info:
        exchange.read_signals_uff(tmp_path / "mm.uff")
    assert info.value.path == f"{tmp_path / 'mm.uff'}:dataset 164.units_code"


def test_mode_set_checks_its_shapes():
    with pytest.raises(ModelError) as info:
        exchange.ModeSet(np.array([10.0, 20.0]), np.zeros((3, 1)), ("1:x", "1:y", "1:z"),
                         np.array([1]), np.zeros((1, 3)))
    assert info.value.path == "shapes"
    with pytest.raises(ModelError, match="DOF label"):
        exchange.write_modes_uff("unused.uff", exchange.ModeSet(
            np.array([10.0]), np.ones((1, 1)), ("1-x",), np.array([1]), np.zeros((1, 3))))
