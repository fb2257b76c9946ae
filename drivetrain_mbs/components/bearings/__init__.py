"""TODO: describe bearings."""
