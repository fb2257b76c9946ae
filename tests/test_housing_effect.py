"""Sensitivity of the housing effect (issue 18): `dm.housing_effect` and its study map.

References: the signal definitions of `drivetrain_mbs.analyses.run_signals` (what
`simulate` records) and the steady state of a linear model, x(t) = x_0 + Re(sum_s
a_s e^{i w_s t}): with one source the RMS about the mean is |a|/sqrt(2), and the
radial force's maximum is the largest |F_0 + Re(F e^{iwt})| over one period (both
computed here directly from `dm.forced_response`, independently of the
analysis's sampled synthesis).
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from threadpoolctl import threadpool_limits

import drivetrain_mbs as dm
from drivetrain_mbs.errors import ModelError
from drivetrain_mbs.studies.housing_effect_report import VARIABLES, housing_effect_map
from drivetrain_mbs.units import rpm

SPEED = 2000.0 * rpm


@pytest.fixture(scope="module")
def vehicle():
    return dm.examples.vehicle_3axis()


@pytest.fixture(scope="module")
def effect(vehicle):
    with threadpool_limits(limits=1):
        # 0.15 s: exactly 30 periods of the engine order at 2,000 rpm
        return dm.housing_effect(vehicle, speeds=[SPEED], harmonics=2,
                                 couplings=("flexible",), mesh_scales=[0.0, 1.0],
                                 engine_scales=[0.0, 1.0], window=0.15)


def _direct(vehicle, coupling: str) -> dm.ForcedResponse:
    """The forced response with simulate's boundaries (torque input, held output)."""
    gear = vehicle.gears["E"]
    options = dm.BuildOptions(housing=coupling, housing_series="per_bore",
                              input_boundary="torque", output_boundary="speed")
    return dm.forced_response(vehicle, speeds=[SPEED], harmonics=2, options=options,
                              stations=[(gear.shaft, gear.position)], resolve=False)


def test_engine_order_alone_matches_the_direct_forced_response(vehicle, effect):
    """Engine order only (mesh scale 0): the speed fluctuation of E has RMS |w theta|/sqrt 2,
    B8's radial force the maximum of |F_0 + Re(F e^{iwt})| over a period (1e-3)."""
    k_sf = effect.signals.index("E.speed_fluctuation")
    k_b8 = effect.signals.index("B8.force.radial")
    engine_only = (0, 0, 1)  # speed, mesh scale 0, engine scale 1
    changes = {}
    for c, coupling in enumerate(("rigid", "flexible")):
        fr = _direct(vehicle, coupling)
        s = [src.kind for src in fr.sources].index("engine")
        w = fr.sources[s].factor * SPEED
        gear = vehicle.gears["E"]
        axis = np.array(vehicle.shafts[gear.shaft].axis)
        theta = fr.point_response[(gear.shaft, gear.position)][0, s, 3:] @ axis
        rms = abs(w * theta) / math.sqrt(2.0)
        assert effect.rms[c, k_sf][engine_only] == pytest.approx(rms, rel=1e-3)
        model = fr.linearization.model
        f0 = model.frame.to_housing(np.asarray(fr.linearization.static.bearing_loads["B8"][:3]))
        f = fr.bearing_force["B8"][0, s]
        t = np.linspace(0.0, 2 * math.pi, 20_001)
        total = f0[None] + np.real(np.outer(np.exp(1j * t), f))
        b_axis = np.array(vehicle.shafts[vehicle.bearings["B8"].shaft].axis)
        radial = np.linalg.norm(total - np.outer(total @ b_axis, b_axis), axis=1)
        assert effect.max[c, k_b8][engine_only] == pytest.approx(radial.max(), rel=1e-3)
        changes[coupling] = rms
    expected = 100.0 * (changes["flexible"] / changes["rigid"] - 1.0)
    assert effect.change("flexible")[k_sf][engine_only] == pytest.approx(expected, abs=0.05)


def test_scales_act_on_their_own_sources(effect):
    """Mesh-only and engine-only responses add: RMS^2 of a bending acceleration with both
    equals the sum of the two alone within the window's beat error (2 %)."""
    k = effect.signals.index("B.bending_acceleration")
    r = effect.rms[:, k, 0]
    assert np.all(r[:, 1, 1] ** 2 == pytest.approx(r[:, 1, 0] ** 2 + r[:, 0, 1] ** 2, rel=0.02))
    assert np.all(r[:, 0, 0] == 0.0)   # nothing excites: no dynamic part
    assert np.isnan(effect.change("flexible")[k, 0, 0, 0])


def test_housing_modal_energy_names_the_modes_meeting_the_mesh(effect):
    """The flexible housing's strain energy splits into bore (static) and modal parts. The
    engine order (200 Hz, far below the first fixed-interface mode, 1,449 Hz) deforms the
    housing quasi-statically (modal share measured 2.9e-5); the second mesh harmonics
    (2,200 and 2,259 Hz) meet its modes (measured 45 % and 59 %)."""
    assert effect.modal_energy.shape == (1, len(effect.sources), len(effect.housing_frequencies))
    share = effect.energy_share()
    assert np.all(share >= 0.0) and np.all(share.sum(axis=2) <= 1.0 + 1e-12)
    rows = {r[0]: r for r in effect.mechanism()}
    assert list(rows) == list(effect.sources)
    assert min(effect.housing_frequencies) > 1_000.0
    assert rows["input order 6"][2] < 1e-3
    assert rows["A-B x2"][2] > 0.2 and rows["C-E x2"][2] > 0.2


def test_small_study_map_structure(tmp_path, vehicle):
    """A small version of the bundled study: 2 housing scales x 1 speed x 2 x 2 scales."""
    study = dm.load_study("vehicle_3axis_housing_sensitivity", store=tmp_path / "store",
                          grid={"analysis.housing_scale": [0.5, 1.0],
                                "analysis.bearing_scale": [1.0]},
                          speeds=[SPEED], mesh_scales=[1.0, 4.0], engine_scales=[0.0, 1.0],
                          harmonics=2, window=0.03)
    with threadpool_limits(limits=1):
        study.run()
    ds = study.results()
    header, rows = housing_effect_map(ds)
    assert header[:2] == ["analysis.housing_scale", "analysis.bearing_scale"]
    assert header[-4:] == list(VARIABLES)
    assert len(rows) == 2 * 2 * 3 * 1 * 2 * 2   # scales x couplings x groups x speed x scales
    written = study.write_outputs(tmp_path / "out")
    names = {p.name for p in written}
    assert {"housing_effect_map.csv", "housing_effect_map.md"} <= names
    direct = dm.housing_effect(vehicle, speeds=[SPEED], harmonics=2, couplings=("flexible",),
                               mesh_scales=[4.0], engine_scales=[1.0], window=0.03)
    stored = ds["group_rms_change"].sel({"analysis.housing_scale": 1.0,
                                         "analysis.bearing_scale": 1.0, "compared": "flexible",
                                         "group": "bearing_force", "mesh_scale": 4.0,
                                         "engine_scale": 1.0}).item()
    assert stored == pytest.approx(direct.group_change("flexible")[2, 0, 0, 0], rel=1e-9)


def test_series_only_has_no_housing_modes(vehicle):
    """Without the flexible coupling the energy arrays are empty and `mechanism` says why."""
    series = dm.housing_effect(vehicle, speeds=[SPEED], harmonics=1, couplings=("series",),
                               window=0.01)
    assert series.modal_energy.shape == (1, len(series.sources), 0)
    assert series.to_arrays().to_dataset()["static_energy"].shape == (1, len(series.sources))
    with pytest.raises(ModelError, match="flexible"):
        series.mechanism()


def test_bad_arguments_are_refused_before_work(vehicle):
    with pytest.raises(ModelError, match="couplings"):
        dm.housing_effect(vehicle, speeds=[SPEED], couplings=("rigid",))
    with pytest.raises(ModelError, match="housing_scale"):
        dm.housing_effect(vehicle, speeds=[SPEED], housing_scale=0.0)
    with pytest.raises(ModelError, match="mesh_scales"):
        dm.housing_effect(vehicle, speeds=[SPEED], mesh_scales=[-1.0])
