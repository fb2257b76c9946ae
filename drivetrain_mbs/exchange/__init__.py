"""Data exchange: measured signals, FRFs and modes in; runs, forced responses, modes and
bearing forces out, as Universal Files (pyuff) and CSV with a unit header.

See docs/data_exchange.md for the formats and the sign and frame conventions.
"""

from .signals_io import read_signals_csv, read_signals_uff, write_signals_csv, write_signals_uff

__all__ = ["read_signals_csv", "read_signals_uff", "write_signals_csv", "write_signals_uff"]
