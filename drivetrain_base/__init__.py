"""TODO: describe drivetrain_base."""
