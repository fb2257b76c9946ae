"""Engine orders in the frequency domain: a speed-driven input, a hand-computed torsional
model, zero sources, the CLI and the bundled vehicle study.

References
----------
- A speed boundary in a linear vibration model is an infinitely heavy drive: its torsion
  is held, and a torque acting on it does no work (the engine order was exactly 0 on the
  vehicle gearbox before). An `EngineExcitation` states that the torque entering the
  gearbox input fluctuates; with a speed-driven input the held speed is then the mean
  speed of the operating point (what the linearization is taken at), and the fluctuation
  acts on the free input torsion against the inertia of the input side and everything it
  drives: the linear model of a torque-driven input (docs/exudyn_model.md, "Engine orders
  in the forced response").
- Two-inertia torsional model (e.g. Rao, "Mechanical Vibrations", 6th ed., Sect. 5.3:
  two masses coupled by a spring; here through the base radii of a gear pair): J1 th1'' =
  T - F r1, J2 th2'' = -F r2, F = k (r1 th1 + r2 th2), so for T e^{iwt}
  F = k r1 T / J1 / (k (r1^2/J1 + r2^2/J2) - w^2). Gear blanks are annuli from the seat
  to the reference diameter (`Gear.blank_mass_properties`), J = m (r_o^2 + r_i^2) / 2;
  a solid shaft rho pi D^4 L / 32.
"""

import dataclasses
import math

import numpy as np
import pytest

import drivetrain_mbs as dm
from drivetrain_mbs.analyses.harmonic_solver import zero_sources
from drivetrain_mbs.cli import main
from drivetrain_mbs.exudyn_model import BuildOptions
from drivetrain_mbs.units import mm, rpm
from test_gearbox import single_stage

VEHICLE_SPEED = 2000 * rpm


@pytest.fixture(scope="module")
def vehicle():
    return dm.examples.vehicle_3axis()


def _engine_index(result) -> int:
    return [s.kind for s in result.sources].index("engine")


def test_speed_driven_input_carries_the_engine_order_as_a_torque_driven_one(vehicle):
    """Default options (input speed boundary) and ``input_boundary="torque"`` are the same
    physics for the harmonic problem with engine orders (module docstring): both leave the
    input torsion free with the same input inertia (input shaft, clutch hub 0.09 kg m^2,
    gear A) and apply the 6th-order torque (222 N m) at the input station; the speed is the
    operating point's in both. So every source's mesh force agrees (test: within 1e-6 of
    the largest, i.e. round-off, well inside the 1 % of issue 15), and the engine order is
    not zero: before, the held input gave it exactly 0 (dynamic factors 1.002 / 1.004;
    now 1.096 / 1.042 at 2,000 rpm)."""
    default = dm.forced_response(vehicle, speeds=[VEHICLE_SPEED])
    torque = dm.forced_response(vehicle, speeds=[VEHICLE_SPEED],
                                options=BuildOptions(input_boundary="torque"))
    assert default.linearization.model.options.input_boundary == "speed"
    assert default.linearization.released == ("input",)
    assert torque.linearization.released == ()
    j = _engine_index(default)
    assert not default.sources[j].zero and zero_sources(default) == []
    for name, force in default.mesh_force.items():
        scale = np.abs(force).max()
        np.testing.assert_allclose(force, torque.mesh_force[name], rtol=0, atol=1e-6 * scale)
        # the engine order is a sizeable dynamic force: above 3 % of the static one
        assert abs(force[0, j]) > 0.03 * default.static_force[name], name
    np.testing.assert_allclose(default.dynamic_factor["A-B"], [1.096], atol=1e-3)
    np.testing.assert_allclose(default.dynamic_factor["C-E"], [1.042], atol=1e-3)


def test_a_held_input_torsion_refuses_engine_orders(vehicle):
    """A linearization that holds the input torsion (plain `dm.linearize` with the speed
    boundary) would make every engine order vanish: `forced_response` on it refuses, naming
    options.input_boundary, like `simulate`; without engine orders it runs."""
    operating = dm.OperatingPoint(VEHICLE_SPEED, 888.0, vehicle.operating.excitation)
    held = dm.linearize(vehicle, operating)
    assert held.released == ()
    with pytest.raises(dm.ModelError, match="input torsion") as err:
        dm.forced_response(vehicle, speeds=[VEHICLE_SPEED], linearization=held)
    assert err.value.path == "options.input_boundary"
    plain = dm.linearize(vehicle, dm.OperatingPoint(VEHICLE_SPEED, 888.0))
    result = dm.forced_response(vehicle, speeds=[VEHICLE_SPEED], linearization=plain)
    assert {s.kind for s in result.sources} == {"mesh"}
    with pytest.raises(dm.ModelError, match="release"):
        dm.linearize(vehicle, release=("engine",))


def _two_inertia_force(box, k, speeds, torque):
    """Mesh force of the hand-made two-inertia model (module docstring), complex (N)."""
    rho = 7850.0  # steel (`Material.steel`)

    def blank(gear, r_i):
        r_o = gear.reference_diameter / 2
        m = rho * math.pi * (r_o ** 2 - r_i ** 2) * gear.face_width
        return 0.5 * m * (r_o ** 2 + r_i ** 2)

    def shaft(d, length):
        return rho * math.pi * d ** 4 / 32 * length

    g1, g2 = box.gears["G1"], box.gears["G2"]
    j1 = shaft(25 * mm, 100 * mm) + blank(g1, 12.5 * mm)  # seat: the 25 mm shaft
    j2 = shaft(30 * mm, 100 * mm) + blank(g2, 15 * mm)    # bore 30 mm
    r1, r2 = g1.base_diameter / 2, g2.base_diameter / 2
    return k * r1 * torque / j1 / (k * (r1 ** 2 / j1 + r2 ** 2 / j2) - speeds ** 2)


def test_engine_order_matches_a_two_inertia_model_below_the_flexible_modes():
    """The spur single stage with a 1st-order input torque of 10 N m (phase 0.3 rad), input
    speed-driven (released), output torque-driven: free-free in torsion. At 10 and 50 Hz,
    below 5 % of the first flexible mode (1,108 Hz, torque-driven model), shaft torsion and
    bending and the bearings add at most (f/f_1)^2 ~ 0.2 % to the two-inertia answer
    (module docstring, mean mesh stiffness of the model): complex mesh force within 0.1 %
    (measured 6e-6 and 1.4e-4), which checks where the torque enters, its sign and phase,
    and the inertia it drives."""
    excitation = dm.EngineExcitation(orders=[1.0], amplitudes=[10.0], phases=[0.3])
    box = dataclasses.replace(single_stage(),
                              operating=dm.OperatingPoint(1000 * rpm, 100.0, excitation))
    speeds = 2 * math.pi * np.array([10.0, 50.0])  # order 1: w = input speed
    fr = dm.forced_response(box, speeds=speeds, damping=dm.DampingSpec.none())
    modes = dm.modal(box, options=BuildOptions(input_boundary="torque"))
    flexible = modes.frequencies[modes.frequencies > 1.0]
    assert 20 * 50.0 < flexible[0]
    k = fr.linearization.model.registry.meshes["G1-G2"].stiffness
    expected = _two_inertia_force(box, k, speeds, 10.0 * np.exp(0.3j))
    got = fr.mesh_force["G1-G2"][:, _engine_index(fr)]
    np.testing.assert_allclose(got, expected, rtol=1e-3)


def test_sources_that_are_zero_at_the_operating_point_are_reported():
    """An engine order of amplitude 0 and a zero unbalance stay in the result with
    `Source.zero` set (listed by `zero_sources`) and a response that is zero on the scale of
    the others; the non-zero ones are not flagged."""
    excitation = dm.EngineExcitation(orders=[1.0, 2.0], amplitudes=[10.0, 0.0])
    box = dataclasses.replace(single_stage(),
                              operating=dm.OperatingPoint(1000 * rpm, 100.0, excitation))
    fr = dm.forced_response(box, speeds=[1000 * rpm, 2000 * rpm], unbalance={"G1": 0.0, "G2": 1e-4})
    assert zero_sources(fr) == ["input order 2", "unbalance G1"]
    assert zero_sources(fr.sources) == zero_sources(fr)
    force = fr.mesh_force["G1-G2"]
    for j, source in enumerate(fr.sources):
        size = np.abs(force[:, j]).max()
        if source.zero:
            assert size <= 1e-12 * np.abs(force).max(), source.name
        else:
            assert size > 1e-6 * np.abs(force).max(), source.name


def test_cli_forced_response_of_the_vehicle_shows_the_engine_order(vehicle, capsys):
    """`drivetrain-mbs run forced-response vehicle_3axis` (default options) lists the engine
    order among the sources with its mesh forces, those of the library's default run at
    2,000 rpm to the 4 printed digits (1,345 and 606 N): not zero."""
    assert main(["run", "forced-response", "vehicle_3axis", "--range", "2000", "2000", "1"]) == 0
    out = capsys.readouterr().out
    line = next(row for row in out.splitlines() if row.startswith("input order 6"))
    order, forces = line.split()[3], [float(v) for v in line.split()[4:]]
    assert order == "6"
    library = dm.forced_response(vehicle, speeds=[VEHICLE_SPEED])
    j = _engine_index(library)
    expected = [abs(f[0, j]) for f in library.mesh_force.values()]
    assert min(expected) > 100.0
    np.testing.assert_allclose(forces, expected, rtol=5e-4)


def test_bundled_vehicle_study_shows_the_engine_order():
    """The bundled `vehicle_3axis_response` study (advertises engine order 6), its five
    supports at 888 N m and 2,000 rpm: the engine order's mesh forces are at least 3 % of
    the static ones in every case (rigid housing: 1,345 / 606 N against 14.3 / 15.9 kN)."""
    from drivetrain_mbs.studies import load_study
    study = load_study("vehicle_3axis_response", grid={"analysis.torque": [888.0]},
                       speeds=[VEHICLE_SPEED])
    study.run()
    ds = study.results()
    assert "input order 6" in list(ds["source"].values)
    engine = np.abs(ds["mesh_force"].sel(source="input order 6")).values
    static = ds["static_force"].values
    assert engine.shape[0] == 5 and np.all(engine[..., 0] > 0.03 * static)


def test_released_input_modal_solution_equals_direct_solves(vehicle):
    """The released input adds a rigid-body torsion mode (0 Hz; the output is torque
    driven too) to the modal basis of the vehicle gearbox. Through the free-free torsion
    mode (366 Hz, engine order 6 at 3,660 rpm) the modal superposition with static
    correction equals full direct solves: engine-order mesh forces within 0.5 % (measured
    at most 0.12 %), every source within 0.1 % of the largest force."""
    speeds = np.array([2000.0, 3400.0, 3660.0, 3900.0]) * rpm
    modal = dm.forced_response(vehicle, speeds=speeds)
    direct = dm.forced_response(vehicle, speeds=speeds, method="direct")
    j = _engine_index(modal)
    for name, force in modal.mesh_force.items():
        reference = direct.mesh_force[name]
        np.testing.assert_allclose(force[:, j], reference[:, j], rtol=5e-3)
        assert np.abs(force - reference).max() <= 1e-3 * np.abs(reference).max(), name
    # the sweep crosses the torsion mode: the engine order grows tenfold there
    assert np.abs(modal.mesh_force["A-B"][2, j]) > 10 * np.abs(modal.mesh_force["A-B"][0, j])
