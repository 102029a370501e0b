"""Clamping houses: where the screw planes are, and the supports they give the bar."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

from ..beam.model import Bar, BeamModel, PointMass, Support
from ..errors import InputError
from .stiffness import DEFAULT_OVERHANG, SCREW_YOUNGS_MODULUS, ScrewSpring, plane_stiffness


@dataclass(frozen=True)
class ClampingHouse:
    """A clamping house: its length (m) and the stations z (m) of its screw planes.

    Each plane holds ``screws_per_plane`` screws acting in parallel on the bar (top and
    bottom in the report's house).
    """

    name: str
    length: float
    screw_planes: tuple[float, ...]
    screws_per_plane: int = 2

    def __post_init__(self) -> None:
        count = self.screws_per_plane
        if isinstance(count, bool) or not float(count).is_integer() or count < 1:
            raise InputError(f"clamping house {self.name!r}: screws per plane must be a whole number >= 1, "
                             f"got {count!r}")
        object.__setattr__(self, "screws_per_plane", int(count))
        if not self.screw_planes:
            raise InputError(f"clamping house {self.name!r} has no screw planes")
        for z in self.screw_planes:
            if not 0.0 <= z <= self.length:
                raise InputError(f"clamping house {self.name!r}: screw plane z={z} m outside the house")

    @property
    def screw_count(self) -> int:
        return self.screws_per_plane * len(self.screw_planes)


def house_supports(
    house: ClampingHouse,
    *,
    kind: Literal["elastic", "pinned"] = "elastic",
    size: str = "M8",
    overhang: float = DEFAULT_OVERHANG,
    youngs_modulus: float = SCREW_YOUNGS_MODULUS,
) -> tuple[Support, ...]:
    """One support per screw plane: pinned, or elastic springs from the screws."""
    if kind == "pinned":
        return tuple(Support(z, "pinned") for z in house.screw_planes)
    if kind != "elastic":
        raise InputError(f"support kind for a house must be 'elastic' or 'pinned', got {kind!r}")
    k_t, k_r = plane_stiffness(ScrewSpring(size, overhang, youngs_modulus), screws_per_plane=house.screws_per_plane)
    return tuple(Support(z, "elastic", k_t, k_r) for z in house.screw_planes)


def clamped_bar(
    bar: Bar,
    house: ClampingHouse,
    *,
    kind: Literal["elastic", "pinned"] = "elastic",
    size: str = "M8",
    overhang: float = DEFAULT_OVERHANG,
    masses: tuple[PointMass, ...] = (),
    youngs_modulus: float = SCREW_YOUNGS_MODULUS,
) -> BeamModel:
    """The beam model of ``bar`` held by ``house`` (one call from screws to supports)."""
    supports = house_supports(house, kind=kind, size=size, overhang=overhang, youngs_modulus=youngs_modulus)
    label = f"{kind}-{house.screw_count}" + (f"-{size.upper()}" if kind == "elastic" else "")
    return BeamModel(bar, supports, masses, name=label)
