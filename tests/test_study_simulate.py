"""Time-domain runs in studies: the `simulate` analysis over housing couplings.

Reference: the same runs made directly with `dm.simulate` (a study only organizes them).
"""

import numpy as np
import pytest

import drivetrain_mbs as dm
from drivetrain_mbs.exudyn_model.time_integration import NEWTON_RELATIVE_TOLERANCE


def test_simulate_study_over_couplings_equals_direct_runs(tmp_path):
    box = dm.examples.vehicle_3axis()
    args = dict(duration=0.01, step=5e-5, discard=0.002)
    study = dm.Study("simulate", box, grid={"housing": ["rigid", "flexible"]},
                     store=tmp_path / "store", **args)
    report = study.run("serial", progress=False)
    assert report.failed == 0 and report.computed == 2
    data = study.results()
    for housing in ("rigid", "flexible"):
        direct = dm.simulate(box, housing=housing, progress=False, **args)
        case = data.sel(housing=housing)
        for name in ("A-B.force", "B5.force.radial", "E.speed_fluctuation"):
            # the same computation; its histories agree to the Newton tolerance (BLAS
            # summation order may differ between the study's worker and this process)
            assert float(case["rms"].sel(signal=name)) == pytest.approx(
                direct.rms(name), rel=NEWTON_RELATIVE_TOLERANCE)
        assert np.asarray(case["history"].sel(signal="A-B.force")) == pytest.approx(
            direct.signals["A-B.force"])
    assert float(data["erp"].sel(housing="flexible")) > 0
    assert set(np.ravel(data["unit"].sel(signal="A-B.force").values)) == {"N"}


def test_bundled_housing_study_file_builds():
    study = dm.load_study("vehicle_3axis_housing")
    assert len(study.table()) == 3
