"""Beam models from TOML configuration files.

::

    [bar]                    # required
    length = 0.300           # m, z = 0 at the clamped end
    youngs_modulus = 205e9   # Pa
    density = 7850           # kg/m3
    area = 1.19330295e-3     # m2
    Ix = 1.13858895e-7       # m4, bending in y
    Iy = 1.13787080e-7       # m4, bending in x
    poissons_ratio = 0.3     # optional, Timoshenko only

    [bar]                    # or: the section's geometry and a named material
    length = 0.250
    diameter = 0.032         # m, a round section ...
    flats = [{side = "+y", depth = 0.0015}]      # ... with flats ground on it (optional)
    cavities = [{width = 0.006, height = 0.004, x = 0.0, y = -0.008}]   # along the whole bar (optional)
    material = "steel"       # boringbar.beam.materials, or the three numbers above

    [[supports]]             # any number
    z = 0.035
    kind = "elastic"         # "clamped" | "pinned" | "elastic"
    kT = 9.762e9             # N/m      (elastic)
    kR = 2.844e4             # N m/rad  (elastic)

    [clamping]               # optional: supports from screws instead of listing them
    planes = [0.035, 0.085]  # m, screw planes
    size = "M8"
    overhang = 1.5e-3        # m
    kind = "elastic"         # or "pinned"
    screws_per_plane = 2

    [[masses]]               # optional
    z = 0.275
    mass = 0.006             # kg
    rotary_inertia = 0.0     # kg m2, optional
"""

from __future__ import annotations

import tomllib
from pathlib import Path
from typing import Any

from ..errors import InputError
from .materials import material
from .model import Bar, BeamModel, PointMass, Support

_BAR_KEYS = {"length", "youngs_modulus", "density", "area", "Ix", "Iy", "poissons_ratio"}
_SECTION_KEYS = {"diameter", "flats", "cavities", "material"}
_MATERIAL_KEYS = ("youngs_modulus", "density", "poissons_ratio")
_SUPPORT_KEYS = {"z", "kind", "kT", "kR"}
_MASS_KEYS = {"z", "mass", "rotary_inertia"}
_CLAMPING_KEYS = {"planes", "size", "overhang", "kind", "screws_per_plane", "youngs_modulus"}


def _table(data: dict, key: str, where: str, allowed: set[str], required: set[str]) -> dict[str, Any]:
    if not isinstance(data, dict):
        raise InputError(f"{where}: expected a table, got {type(data).__name__}")
    unknown = sorted(set(data) - allowed)
    if unknown:
        raise InputError(f"{where}: unknown field {unknown[0]!r} (allowed: {', '.join(sorted(allowed))})")
    missing = sorted(required - set(data))
    if missing:
        raise InputError(f"{where}: missing field {missing[0]!r}")
    for name, value in data.items():
        if name not in ("kind", "size", "planes", "flats", "cavities", "material", "side") and (isinstance(value, bool) or not isinstance(value, (int, float))):
            raise InputError(f"{where}.{name} must be a number, got {value!r}")
    return data


def _build(where: str, factory, **kwargs):
    try:
        return factory(**kwargs)
    except InputError as exc:
        raise InputError(f"{where}: {exc}") from None


def bar_from_dict(data: Any, *, where: str) -> Bar:
    """The [bar] table: the section given (area, Ix, Iy) or its geometry (diameter, flats,
    cavities; :func:`~boringbar.beam.section.section_properties`), and the material as
    numbers or by name (:mod:`~boringbar.beam.materials`)."""
    if not isinstance(data, dict):
        raise InputError(f"{where}: expected a table, got {type(data).__name__}")
    geometric = "diameter" in data
    given = {"area", "Ix", "Iy"} & set(data)
    if geometric and given:
        raise InputError(f"{where}: give the section as diameter (with flats, cavities) or as area, Ix, Iy, "
                         f"not both ({sorted(given)[0]!r} beside 'diameter')")
    if not geometric:
        for key in ("flats", "cavities"):
            if key in data:
                raise InputError(f"{where}: {key!r} describes a round section: give 'diameter' too")
    allowed = (_BAR_KEYS - {"area", "Ix", "Iy"} | _SECTION_KEYS) if geometric else _BAR_KEYS | {"material"}
    required = {"length"} | ({"diameter"} if geometric else {"area", "Ix", "Iy"})
    if "material" in data:
        named = sorted(set(_MATERIAL_KEYS) & set(data))
        if named:
            raise InputError(f"{where}: give 'material' or {named[0]!r}, not both")
    else:
        required |= {"youngs_modulus", "density"}
    data = _table(data, "bar", where, allowed, required)
    values = {k: v for k, v in data.items() if k in _BAR_KEYS}
    if "material" in data:
        values.update(zip(_MATERIAL_KEYS, _build(f"{where}.material", material, name=data["material"])))
    if geometric:
        from .section import Cavity, Flat, section_properties

        def items(key, factory, fields_):
            raw = data.get(key, [])
            if not isinstance(raw, list):
                raise InputError(f"{where}.{key} must be an array of tables")
            out = []
            for i, item in enumerate(raw):
                at = f"{where}.{key} #{i + 1}"
                item = _table(item, key, at, set(fields_), set(fields_[:2]) if key == "cavities" else set(fields_))
                out.append(_build(at, factory, **item))
            return tuple(out)

        section = _build(where, section_properties, diameter=data["diameter"],
                         flats=items("flats", Flat, ("side", "depth")),
                         cavities=items("cavities", Cavity, ("width", "height", "x", "y")))
        values.update(area=section.area, Ix=section.Ix, Iy=section.Iy)
    return _build(where, Bar, **values)


def model_from_dict(data: dict[str, Any], *, source: str = "config") -> BeamModel:
    """A :class:`BeamModel` from parsed TOML; errors name ``source`` and the field."""
    from ..clamping.house import ClampingHouse, house_supports

    unknown = sorted(set(data) - {"bar", "supports", "masses", "clamping", "name"})
    if unknown:
        raise InputError(f"{source}: unknown section [{unknown[0]}]")
    if "bar" not in data:
        raise InputError(f"{source}: missing section [bar]")
    bar = bar_from_dict(data["bar"], where=f"{source}: [bar]")
    for key in ("supports", "masses"):
        if not isinstance(data.get(key, []), list):
            raise InputError(f"{source}: {key} must be an array of tables ([[{key}]])")
    supports = []
    for i, s in enumerate(data.get("supports", [])):
        where = f"{source}: [[supports]] #{i + 1}"
        s = _table(s, "supports", where, _SUPPORT_KEYS, {"z"})
        supports.append(_build(where, Support, **s))
    if "clamping" in data:
        where = f"{source}: [clamping]"
        c = _table(data["clamping"], "clamping", where, _CLAMPING_KEYS, {"planes"})
        planes = c["planes"]
        if not isinstance(planes, list) or not all(isinstance(p, (int, float)) for p in planes):
            raise InputError(f"{where}.planes must be a list of numbers (m)")
        house = _build(
            where, ClampingHouse, name="config", length=bar.length, screw_planes=tuple(float(p) for p in planes),
            screws_per_plane=c.get("screws_per_plane", 2),
        )
        kwargs = {k: c[k] for k in ("size", "overhang", "youngs_modulus", "kind") if k in c}
        supports.extend(_build(where, house_supports, house=house, **kwargs))
    masses = []
    for i, m in enumerate(data.get("masses", [])):
        where = f"{source}: [[masses]] #{i + 1}"
        m = _table(m, "masses", where, _MASS_KEYS, {"z", "mass"})
        masses.append(_build(where, PointMass, **m))
    return _build(source, BeamModel, bar=bar, supports=tuple(supports), masses=tuple(masses),
                  name=str(data.get("name", "")))


def load_model(path: str | Path) -> BeamModel:
    """Read a beam model from a TOML file."""
    path = Path(path)
    try:
        text = path.read_bytes()
    except OSError as exc:
        raise InputError(f"{path}: cannot read ({exc.strerror})") from None
    try:
        data = tomllib.loads(text.decode("utf-8-sig"))   # a byte-order mark (Windows editors) is no TOML
    except (tomllib.TOMLDecodeError, UnicodeDecodeError) as exc:
        raise InputError(f"{path}: malformed TOML: {exc}") from None
    return model_from_dict(data, source=str(path))
