"""Data exchange: measured signals, FRFs and modes in; runs, forced responses, modes and
bearing forces out, as Universal Files (pyuff) and CSV with a unit header.

See docs/data_exchange.md for the formats and the sign and frame conventions.
"""

from .forced_io import (HarmonicAmplitudes, amplitudes_of, bearing_points, read_forced_csv,
                        read_forced_uff, write_bearing_forces, write_forced_csv,
                        write_forced_uff)
from .frf_io import FrequencyFunctions, read_frf_uff, write_frf_uff
from .modes_io import (ModeSet, mode_set_of, read_modes_csv, read_modes_uff, real_shapes,
                       write_modes_csv, write_modes_uff)
from .signals_io import read_signals_csv, read_signals_uff, write_signals_csv, write_signals_uff

__all__ = ["FrequencyFunctions", "HarmonicAmplitudes", "ModeSet", "amplitudes_of",
           "bearing_points", "mode_set_of", "read_forced_csv", "read_forced_uff",
           "read_frf_uff", "read_modes_csv", "read_modes_uff", "read_signals_csv", "read_signals_uff",
           "real_shapes", "write_bearing_forces", "write_forced_csv", "write_forced_uff",
           "write_frf_uff", "write_modes_csv", "write_modes_uff", "write_signals_csv", "write_signals_uff"]
