"""Linear-elastic isotropic material."""

from __future__ import annotations

from dataclasses import dataclass

from .validation import check_name, check_real


@dataclass(frozen=True)
class Material:
    """An isotropic linear-elastic material.

    Parameters
    ----------
    name : str
        Name by which model files refer to the material.
    youngs_modulus : float
        Young's modulus E (Pa).
    poissons_ratio : float
        Poisson's ratio nu (-), in (-1, 0.5).
    density : float
        Mass density rho (kg/m^3).

    Examples
    --------
    >>> from drivetrain_mbs import Material
    >>> Material.steel().shear_modulus / 1e9
    79.23076923076923
    """

    name: str
    youngs_modulus: float
    poissons_ratio: float
    density: float

    def __post_init__(self) -> None:
        name = check_name(self.name, "materials")
        base = f"materials.{name}"
        values = {
            "youngs_modulus": check_real(self.youngs_modulus, f"{base}.youngs_modulus",
                                         unit="Pa", minimum=0.0, strict_minimum=True,
                                         plausible=(1e8, 1.5e12)),
            "poissons_ratio": check_real(self.poissons_ratio, f"{base}.poissons_ratio",
                                         unit="-", minimum=-1.0, maximum=0.5,
                                         strict_minimum=True, strict_maximum=True),
            "density": check_real(self.density, f"{base}.density", unit="kg/m^3",
                                  minimum=0.0, strict_minimum=True,
                                  plausible=(100.0, 25_000.0)),
        }
        for key, value in values.items():
            object.__setattr__(self, key, value)

    @classmethod
    def steel(cls) -> "Material":
        """Gear and shaft steel: E = 206 GPa, nu = 0.3, rho = 7,850 kg/m^3.

        E = 206,000 N/mm^2 is the steel modulus on which ISO 6336-1 bases its
        mesh stiffness values.

        Returns
        -------
        Material
            The material named ``"steel"``.
        """
        return cls("steel", youngs_modulus=206e9, poissons_ratio=0.3, density=7850.0)

    @classmethod
    def aluminium(cls) -> "Material":
        """Die-cast housing aluminium: E = 71 GPa, nu = 0.33, rho = 2,710 kg/m^3.

        Typical datasheet values of the gearbox-housing alloy A380
        (EN AC-46500, AlSi9Cu3(Fe)).

        Returns
        -------
        Material
            The material named ``"aluminium"``.
        """
        return cls("aluminium", youngs_modulus=71e9, poissons_ratio=0.33, density=2710.0)

    @property
    def shear_modulus(self) -> float:
        """Shear modulus G = E / (2 (1 + nu)) (Pa)."""
        return self.youngs_modulus / (2.0 * (1.0 + self.poissons_ratio))
