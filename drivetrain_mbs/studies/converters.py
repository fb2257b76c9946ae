"""Result -> `Arrays` of the built-in analyses: each result's own ``to_arrays()``.

The conversion lives on the result classes (the result protocol of
`drivetrain_mbs.results`); a study calls ``result.to_arrays()`` for every
analysis registered without a converter of its own (see
`registry.register_analysis`). The names below are that method of each
built-in result, for code that converts a result outside a study.

Everything is SI (speeds rad/s, with ``speed_rpm`` alongside for reading);
nothing is indexed by degree of freedom: mode shapes and matrices are left
out, named quantities (meshes, bearings, gears, modes, sources) are kept.
"""

from __future__ import annotations

from ..analyses.campbell import CampbellResult
from ..analyses.damping_study import DampingStudy
from ..analyses.forced_response import ForcedResponse
from ..analyses.modal import ModalResult
from ..analyses.static import StaticResult

static_arrays = StaticResult.to_arrays
modal_arrays = ModalResult.to_arrays
campbell_arrays = CampbellResult.to_arrays
forced_response_arrays = ForcedResponse.to_arrays
damping_study_arrays = DampingStudy.to_arrays
