"""Studies at scale: one analysis over many model and argument variants.

>>> import drivetrain_mbs as dm
>>> study = dm.Study("static", dm.examples.ev_two_stage(),
...                  grid={"operating.input_torque": [160.0, 320.0]})
>>> study.dims, len(study.cases)
(('operating.input_torque',), 2)

`Study` runs the cases serially, on local processes or on any
``concurrent.futures``-style executor (a Dask ``distributed.Client``
included), stores each finished or failed case in its own file, resumes
from the store, and collects the results into an `xarray.Dataset` and CSV
tables. `load_study` reads a TOML study file. New analyses plug in with
`register_analysis`.
"""

from .arrays import Arrays
from .cases import Case
from .analysis_registry import AnalysisEntry, analysis_entry, register_analysis, registered
from . import builtin_analyses  # noqa: F401  (registers the built-in analyses)
from .lock import StoreLocked
from .runner import StudyInterrupted, execute_case
from .store import STORE_SCHEMA, ResultStore
from .study import RunReport, Study
from .study_file import STUDY_SCHEMA, bundled_studies, load_study, study_file

__all__ = ["AnalysisEntry", "Arrays", "Case", "ResultStore", "RunReport", "STORE_SCHEMA",
           "STUDY_SCHEMA", "StoreLocked", "Study", "StudyInterrupted", "analysis_entry",
           "bundled_studies", "execute_case", "load_study", "register_analysis", "registered",
           "study_file"]
