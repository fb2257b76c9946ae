"""Test correlation: simulated against measured signals, FRF estimation, mode-set comparison.

- `drivetrain_mbs.correlation.signal_correlation`: `correlate` pairs signals of two runs
  (simulated and measured, or two models) and gives the housing-coupling paper's
  Table 4 (RMS and maximum of each pair, percent error), overlaid time signals,
  spectra and order spectra;
- `drivetrain_mbs.correlation.frf`: `estimate_frf` gives H1, H2 and the coherence from
  time data of either side (Welch averaging by sdypy-frf / pyFRF);
- `drivetrain_mbs.correlation.modes`: `mac` and `compare_modes` give the modal assurance
  criterion matrix and a paired frequency table between two mode sets.

The inputs are duck-typed so that measured data read by another module and the
library's own results both fit: a run is anything with ``time``, ``signals`` and
``units`` (a `TimeResponse`); a mode set anything with ``frequencies`` (Hz) and
``shapes`` (n_dof, n_modes), optionally ``dof_labels`` (one label per row).
"""

from .frf import FRFEstimate, estimate_frf, frf_from_arrays
from .modes import ModeComparison, ModePair, compare_modes, mac
from .signal_correlation import Correlation, SignalPair, correlate

__all__ = ["Correlation", "FRFEstimate", "ModeComparison", "ModePair", "SignalPair",
           "compare_modes", "correlate", "estimate_frf", "frf_from_arrays", "mac"]
