"""`drivetrain_mbs.signal_names`: the one grammar of time-domain signal names.

Reference: the grammar of `TimeResponse` (docs/time_domain.md); component names carry
no dots (`check_name`), so the kind follows from the grammar alone.
"""

import numpy as np
import pytest

import drivetrain_mbs as dm
from drivetrain_mbs.cli.transient_command import _headline_signals
from drivetrain_mbs.signal_names import SignalName, of_kind, parse_signal

NAMES = {
    "G1.acceleration.x": ("gear", "G1", "acceleration", "x"),
    "G1.bending_acceleration": ("gear", "G1", "bending_acceleration", None),
    "G1.speed_fluctuation": ("gear", "G1", "speed_fluctuation", None),
    "G1-G2.force": ("mesh", "G1-G2", "force", None),
    "B-1.force.x": ("bearing", "B-1", "force", "x"),
    "B-1.force.radial": ("bearing", "B-1", "force", "radial"),
    "B-1.force.axial": ("bearing", "B-1", "force", "axial"),
    "probe:S1@12.5.u.y": ("probe", "S1@12.5", "u", "y"),
    "housing:P-1.acceleration": ("housing", "P-1", "acceleration", None),
    "housing:P-1.acceleration.z": ("housing", "P-1", "acceleration", "z"),
    "mount:F-1.force.z": ("mount", "F-1", "force", "z"),
}


@pytest.mark.parametrize("text", NAMES)
def test_parse_and_format_round_trip(text):
    name = SignalName.parse(text)
    assert (name.kind, name.component, name.quantity, name.axis) == NAMES[text]
    assert str(name) == text
    assert SignalName(*NAMES[text]) == name


def test_a_bearing_named_with_a_dash_is_no_mesh():
    # The former CLI rule (ends in ".force" and has a "-") would take a bearing
    # "B-1" for a mesh as soon as one of its signals ended in ".force".
    names = ["B-1.force.radial", "B-1.force.x", "mount:F-1.force.x", "G1-G2.force"]
    assert of_kind(names, "mesh") == ["G1-G2.force"]
    assert of_kind(names, "bearing", "force", "radial") == ["B-1.force.radial"]
    assert of_kind(names, "bearing") == ["B-1.force.radial", "B-1.force.x"]


def test_cli_headline_signals_follow_the_grammar():
    n = 8
    signals = {text: np.linspace(0.0, 1.0, n)
               for text in [*NAMES, "B-1.force.y", "B-1.force.z"]}
    run = dm.TimeResponse(np.linspace(0.0, 1e-3, n), signals, dict.fromkeys(signals, "-"),
                          np.full(n, 100.0), np.linspace(0.0, 0.1, n))
    assert _headline_signals(run) == ["G1.bending_acceleration", "G1.speed_fluctuation",
                                      "G1-G2.force", "B-1.force.radial",
                                      "housing:P-1.acceleration"]
    assert run["B-1"].force.shape == (n, 3)
    assert sorted(vars(run["B-1"])) == ["force", "force.axial", "force.radial"]


@pytest.mark.parametrize("text", ["G1", "G1.force.x.y", "G1.torque", "B1.force.q",
                                  "probe:S1@3.force.x", "other:P1.acceleration", ".force"])
def test_names_outside_the_grammar_are_refused(text):
    assert parse_signal(text) is None
    with pytest.raises(dm.ModelError, match="not a signal name"):
        SignalName.parse(text)


def test_bad_parts_name_the_field():
    with pytest.raises(dm.ModelError, match="signal.axis"):
        SignalName("bearing", "B1", "force", "q")
    with pytest.raises(dm.ModelError, match="signal.quantity"):
        SignalName("mesh", "G1-G2", "u")
    with pytest.raises(dm.ModelError, match="signal.kind"):
        SignalName("shaft", "S1", "u", "x")
