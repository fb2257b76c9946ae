"""The Exudyn model builder: registry, options, kinematics of the mesh element."""

import numpy as np
import pytest

import drivetrain_mbs as dm
from drivetrain_mbs.exudyn_model import BuildOptions, TransientSetup, build
from drivetrain_mbs.units import rpm


@pytest.fixture(scope="module")
def ev_model():
    return build(dm.examples.ev_two_stage())


def test_registry_names_every_part(ev_model):
    box = ev_model.box
    reg = ev_model.registry
    assert set(reg.gears) == set(box.gears) and set(reg.bearings) == set(box.bearings)
    assert set(reg.meshes) == set(box.meshes) and set(reg.shafts) == set(box.shafts)
    for bearing in box.bearings.values():
        assert reg.bearings[bearing.name].station.position == pytest.approx(bearing.position)
    assert ev_model.n_coordinates == 6 * len(reg.stations())
    for entry in reg.shafts.values():
        assert np.max(np.diff([s.position for s in entry.stations])) <= 0.025 + 1e-12


def test_mesh_vector_measures_the_flank_approach(ev_model):
    """Moving gear A along the line of action by 1 um closes the mesh by 1 um; turning it
    about its axis by theta closes it by r_b cos(beta_b) theta."""
    c = ev_model.mesh_vector("G1-G2")
    station = ev_model.registry.gears["G1"].station
    i = ev_model.coordinate_index(station)
    n = ev_model.registry.meshes["G1-G2"].line_of_action
    q = np.zeros(ev_model.n_coordinates)
    q[i:i + 3] = 1e-6 * n
    assert c @ q == pytest.approx(1e-6)
    q[:] = 0.0
    q[i + 3] = 1e-4 * ev_model.registry.shafts["input"].direction
    gear = ev_model.box.gears["G1"]
    flank = ev_model.state.meshes["G1-G2"].flank
    expected = flank * gear.base_diameter / 2 * np.cos(gear.base_helix_angle) * 1e-4
    assert c @ q == pytest.approx(expected, rel=1e-9)


def test_gyroscopic_matrix_is_skew_and_scales_with_speed(ev_model):
    g1 = ev_model.gyroscopic(100.0)
    g2 = ev_model.gyroscopic(200.0)
    assert np.allclose(g1, -g1.T) and np.allclose(g2, 2 * g1) and np.abs(g1).max() > 0


@pytest.mark.parametrize("kwargs, path", [
    (dict(max_element_length=0.0), "options.max_element_length"),
    (dict(max_element_length=25.0), "options.max_element_length"),
    (dict(shaft_elements="ancf"), "options.shaft_elements"),
    (dict(housing="elastic"), "options.housing"),
    (dict(input_boundary="clamped"), "options.input_boundary"),
    (dict(output_position=-1.0), "options.output_position"),
])
def test_bad_options_are_model_errors(kwargs, path):
    with pytest.raises(dm.ModelError) as info:
        BuildOptions(**kwargs)
    assert info.value.path == path


def test_drive_position_beyond_the_shaft():
    with pytest.raises(dm.ModelError, match="beyond"):
        build(dm.examples.ev_two_stage(), options=BuildOptions(output_position=5.0))


def test_both_shaft_element_kinds_give_the_same_statics():
    """Bearing loads of the statically indeterminate shafts (three bearings each) agree within
    1 %: measured 0.75 % at 10 and at 5 mm beam elements, so the rest is the formulations'
    difference (the geometrically exact beam keeps the nonlinear terms of the wound-up shafts)."""
    box = dm.examples.vehicle_3axis()
    timo = dm.static(box)
    beam = dm.static(box, options=BuildOptions(shaft_elements="beam3d", max_element_length=0.005))
    for name in box.bearings:
        f_t, f_b = timo.bearings[name].force, beam.bearings[name].force
        assert np.linalg.norm(f_b - f_t) < 0.01 * np.linalg.norm(f_t)
    for name in box.meshes:
        # torque equilibrium fixes the mesh force; the exact beam rotates the gear by its windup
        assert beam.meshes[name].force == pytest.approx(timo.meshes[name].force, rel=1e-4)


def test_boundaries_hold_the_right_coordinates(ev_model):
    held = ev_model.held_coordinates("dynamic")
    assert held == [ev_model.coordinate_index(ev_model.registry.drives["input"].station) + 3]
    free_both = build(dm.examples.ev_two_stage(), options=BuildOptions(input_boundary="torque"))
    assert free_both.held_coordinates("dynamic") == []
    assert len(free_both.held_coordinates("static")) == 1


def test_phases_are_set_up_through_the_public_api():
    """`set_phase` checks its phase and set-up before any work; the model's state is read
    through properties: no static solution before `solve_static`, the phase each analysis
    last set up, and in the dynamic phase the speed-held input holds its static torsion."""
    model = build(dm.examples.ev_two_stage())
    assert model.static_solution is None and model.phase is None
    with pytest.raises(dm.ModelError, match="phase"):
        model.set_phase("modal")
    with pytest.raises(dm.ModelError, match="setup"):
        model.set_phase("static", TransientSetup(ramp=1.0))
    static = model.solve_static()
    assert model.static_solution is static and model.phase == "static"
    model.linearize()
    assert model.phase == "dynamic"
    drive = model.registry.drives["input"]
    i = model.coordinate_index(drive.station) + 3
    assert model.held_coordinates("dynamic") == [i]
    assert model.mbs.GetObjectParameter(drive.constraint, "offset") == static.coordinates[i]
    model.set_phase("transient", TransientSetup(ramp=10.0, duration=0.1))
    assert model.phase == "transient"
    assert model.transient_setup.mean_speed_increase == pytest.approx(0.5, rel=1e-15)


def test_no_module_reads_or_writes_a_models_private_state():
    """Analyses, studies, the CLI and the model's own helper modules use a built model's
    public API only (issue 21): no ``model._x`` / ``built._x`` / ``model.__dict__`` and no
    ``getattr(model, "_x")`` anywhere in the package (BuiltModel's own methods use self;
    the tree before the change had 15 such places)."""
    import ast
    import pathlib

    root = pathlib.Path(dm.__file__).parent
    found = []
    for path in sorted(root.rglob("*.py")):
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, ast.Attribute):
                owner, name = node.value, node.attr
            elif (isinstance(node, ast.Call) and getattr(node.func, "id", None) == "getattr"
                  and len(node.args) >= 2 and isinstance(node.args[1], ast.Constant)):
                owner, name = node.args[0], str(node.args[1].value)
            else:
                continue
            private = name.startswith("_") and not name.startswith("__")
            if (isinstance(owner, ast.Name) and owner.id in ("model", "built")
                    and (private or name == "__dict__")):
                found.append(f"{path.relative_to(root)}:{node.lineno} {owner.id}.{name}")
    assert not found
