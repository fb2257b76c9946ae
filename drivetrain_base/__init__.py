"""drivetrain_base: the small shared base of drivetrain_mbs and housing_models.

Both packages import it; it imports neither (nor Exudyn). It holds what a model
description needs in both: the exceptions (`errors`), the input checks
(`validation`), the SI unit constants (`units`), the ordered read-only name map
(`namemap`), atomic file writing (`atomic_files`), the package version
(`version`), the linear-elastic material (`material`) and the rigid-body
transfer of a point's motion (`rigid_motion`). Users reach these through
`drivetrain_mbs` (``drivetrain_mbs.errors``, ``drivetrain_mbs.units``,
``drivetrain_mbs.Material``, ``drivetrain_mbs.NameMap``).
"""
