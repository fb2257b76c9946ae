"""Analyses: each takes a Gearbox (and an operating point) and returns a result object."""

from .campbell import CampbellResult, Crossing, campbell
from .damping_spec import DampingSpec, article_cases
from .damping_study import DampingStudy, damping_study
from .comparison import Comparison
from .forced_response import ForcedResponse, Peak, forced_response
from .housing_effect import HousingEffect, housing_effect
from .signals import Spectrum, Waterfall
from .time_response import TimeResponse
from .simulate import compare, simulate
from .linearization import Linearization, linearize
from .modal import ModalResult, modal
from .erp_field import ErpField
from .erp_region import Region
from .housing_response import HousingResponse, housing_response
from .erp_power import erp, erp_db, surface_erp
from .erp_spectrum import ErpSpectrum, erp_spectrum
from .erp_history import ErpHistory, erp_history
from .mesh_alignment import MeshAlignment, mesh_alignment
from .static import BearingLoad, GearState, MeshLoad, MountLoad, StaticResult, static

__all__ = ["ErpField", "ErpHistory", "ErpSpectrum", "HousingResponse", "Region", "erp",
           "erp_db", "erp_history", "erp_spectrum", "housing_response", "surface_erp",
           "Comparison", "Spectrum", "TimeResponse", "Waterfall", "compare", "simulate",
           "DampingSpec", "DampingStudy", "ForcedResponse", "Peak", "article_cases",
           "damping_study", "forced_response", "HousingEffect", "housing_effect",
           "BearingLoad", "CampbellResult", "Crossing", "GearState", "Linearization", "MeshLoad",
           "MeshAlignment", "ModalResult", "MountLoad", "StaticResult", "campbell", "linearize", "mesh_alignment", "modal", "static"]
