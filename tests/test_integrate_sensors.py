"""A time integration removes its sensors: a model integrated again evaluates only the
sensors of that run (each run adds 48 on the vehicle with its flexible housing; kept,
the third run of a model cost 1.1 times the first, measured with
benchmarks/housing_transient.py's model), and repeated runs give the same histories."""

import numpy as np

import drivetrain_mbs as dm
from drivetrain_mbs.exudyn_model import BuildOptions, build


def test_repeated_runs_leave_no_sensors_and_agree():
    box = dm.examples.vehicle_3axis()
    model = build(box, options=BuildOptions(housing="flexible", housing_modes=10))
    before = model.mbs.systemData.NumberOfSensors()
    runs = [model.integrate(0.002, 2e-5) for _ in range(2)]
    assert model.mbs.systemData.NumberOfSensors() == before
    for name, force in runs[0].mesh_forces.items():
        assert np.abs(runs[1].mesh_forces[name] - force).max() <= 1e-9 * np.abs(force).max()
    for point, a in runs[0].housing_points.items():
        assert np.abs(runs[1].housing_points[point] - a).max() <= 1e-9 * np.abs(a).max()
