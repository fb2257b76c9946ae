"""One argument order across the analyses: ``(box, operating)`` positional, the rest by
keyword, and one name (``stations=``) for recorded stations.

A call in the former orders (``campbell(box, speeds)``, ``forced_response(box, torque,
speeds)``, ``simulate(box, op, duration)``, ``points=``/``probes=``) is refused before any
work, never read as another argument.
"""

import numpy as np
import pytest

import drivetrain_mbs as dm
from drivetrain_mbs.units import rpm
from test_gearbox import single_stage

SPEEDS = [500 * rpm, 1500 * rpm]


@pytest.fixture(scope="module")
def box():
    return single_stage(operating=dm.OperatingPoint(1000 * rpm, 100.0))


@pytest.mark.parametrize("call", [
    lambda b: dm.campbell(b, SPEEDS),
    lambda b: dm.forced_response(b, 100.0, speeds=SPEEDS),
    lambda b: dm.modal(b, 100.0),
    lambda b: dm.static(b, [1.0, 2.0]),
    lambda b: dm.linearize(b, "rated"),
    lambda b: dm.simulate(b, 0.1),
])
def test_a_number_or_sequence_where_the_operating_point_goes_is_a_model_error(box, call):
    with pytest.raises(dm.ModelError, match="by keyword only") as err:
        call(box)
    assert err.value.path == "operating"


@pytest.mark.parametrize("call, word", [
    (lambda b: dm.forced_response(b, 100.0, SPEEDS), "positional"),
    (lambda b: dm.campbell(b, None, SPEEDS), "positional"),
    (lambda b: dm.damping_study(b, [100.0]), "positional"),
    (lambda b: dm.simulate(b, None, 0.1), "positional"),
    (lambda b: dm.static(b, None, dm.BuildOptions()), "positional"),
    (lambda b: dm.modal(b, None, dm.BuildOptions()), "positional"),
    (lambda b: dm.forced_response(b, speeds=SPEEDS, points=[("in", 0.05)]), "points"),
    (lambda b: dm.simulate(b, duration=1e-3, probes=[("in", 0.05)]), "probes"),
])
def test_former_positional_and_keyword_uses_are_type_errors(box, call, word):
    with pytest.raises(TypeError, match=word):
        call(box)


def test_the_operating_point_sets_the_torque_of_a_sweep(box):
    # The operating point's torque is the sweep's static torque, exactly as torque=.
    op = dm.OperatingPoint(1000 * rpm, 60.0)
    by_point = dm.forced_response(box, op, speeds=SPEEDS, resolve=False)
    by_torque = dm.forced_response(box, speeds=SPEEDS, torque=60.0, resolve=False)
    for mesh in box.meshes:
        np.testing.assert_array_equal(by_point.dynamic_factor[mesh],
                                      by_torque.dynamic_factor[mesh])
    assert by_point.static_force[next(iter(box.meshes))] == pytest.approx(
        by_torque.static_force[next(iter(box.meshes))], rel=1e-12)
    default = dm.forced_response(box, speeds=SPEEDS, resolve=False)
    mesh = next(iter(box.meshes))
    # the default is the gearbox's own torque (100 N m): another static force
    assert default.static_force[mesh] != pytest.approx(by_point.static_force[mesh], rel=1e-3)


def test_stations_is_the_one_name_of_recorded_stations(box):
    fr = dm.forced_response(box, speeds=SPEEDS, stations=[("in", 0.05)], resolve=False)
    assert list(fr.point_response) == [("in", 0.05)]
    with pytest.raises(dm.ModelError) as err:
        dm.simulate(box, duration=1e-3, step=1e-4, stations=[("nope", 0.05)])
    assert err.value.path == "stations[0][0]"
