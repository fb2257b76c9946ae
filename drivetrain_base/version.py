"""Version of the drivetrain_mbs package."""

__version__ = "0.1.0"
