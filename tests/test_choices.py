"""`drivetrain_mbs.choices`: one definition of each fixed option set, used by the API
(validation), the command line and the time-integration options alike."""

import argparse
import dataclasses
from typing import Literal

import pytest

import drivetrain_mbs as dm
from drivetrain_mbs import choices
from drivetrain_mbs.cli import build_parser
from drivetrain_mbs.exudyn_model import options as build_options
from drivetrain_mbs.components.bearings.stiffness_law import BEARING_LAW_MODES
from drivetrain_mbs.gearbox import HOUSING_COUPLINGS

OPTION_FIELDS = {
    "shaft_elements": choices.ShaftElement, "housing": choices.HousingCoupling,
    "housing_series": choices.SeriesCoupling, "housing_element": choices.HousingElement,
    "input_boundary": choices.Boundary, "output_boundary": choices.Boundary,
    "mesh_model": choices.MeshModel, "bearing_laws": choices.BearingLawMode,
    "mesh_function": choices.MeshFunction, "dofs": choices.DofSet,
}


def test_values_are_the_literal_strings_in_order():
    assert choices.values(choices.HousingCoupling) == ("rigid", "series", "flexible")
    with pytest.raises(TypeError, match="not a Literal"):
        choices.values(str)
    with pytest.raises(TypeError, match="not a Literal"):
        choices.values(Literal[1, 2])


def test_the_former_copies_are_the_aliases_values():
    assert HOUSING_COUPLINGS == build_options.COUPLINGS == choices.values(choices.HousingCoupling)
    assert BEARING_LAW_MODES == choices.values(choices.BearingLawMode)


@pytest.mark.parametrize("field", OPTION_FIELDS)
def test_build_options_accept_every_value_and_name_the_field_otherwise(field):
    for value in choices.values(OPTION_FIELDS[field]):
        assert getattr(dm.BuildOptions(**{field: value}), field) == value
    with pytest.raises(dm.ModelError) as err:
        dm.BuildOptions(**{field: "bogus"})
    assert err.value.path == f"options.{field}"
    for value in choices.values(OPTION_FIELDS[field]):
        assert repr(value) in err.value.reason


def test_the_command_line_offers_the_alias_values():
    parser = build_parser()
    sub = next(a for a in parser._actions if isinstance(a, argparse._SubParsersAction))
    run = next(a for a in sub.choices["run"]._actions
               if isinstance(a, argparse._SubParsersAction)).choices["transient"]
    offered = {a.dest: tuple(a.choices) for a in run._actions if a.choices}
    assert offered["housing"] == offered["compare"] == choices.values(choices.HousingCoupling)
    assert offered["series"] == offered["compare_series"] == choices.values(
        choices.SeriesCoupling)


def test_gearbox_and_mesh_damping_take_their_values_from_the_aliases():
    box = dm.examples.ev_two_stage()
    with pytest.raises(dm.ModelError, match="'rigid', 'series', 'flexible'") as err:
        dataclasses.replace(box, housing="elastic")
    assert err.value.path == "housing"
    for model in choices.values(choices.MeshDampingModel):
        assert dm.MeshDamping(model, damping_ratio=0.05).model == model
    with pytest.raises(dm.ModelError, match="'constant', 'proportional', 'time_varying'"):
        dm.MeshDamping("viscous")
