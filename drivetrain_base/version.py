"""Version of the drivetrain_mbs distribution (drivetrain_base, housing_models, drivetrain_mbs).

The three packages ship together in one distribution; pyproject.toml reads the
version from here, files written by either package record it.
"""

__version__ = "0.1.0"
