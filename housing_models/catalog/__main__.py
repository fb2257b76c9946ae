"""``python -m housing_models.catalog``: regenerate the bundled housings (needs gmsh)."""

from drivetrain_mbs.examples.housings import main

main()
