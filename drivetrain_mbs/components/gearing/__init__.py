"""TODO: describe gearing."""
