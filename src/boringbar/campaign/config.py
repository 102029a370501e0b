"""Campaign files: the experiment matrix in TOML.

::

    name = "setup 1, torque and level sweep"
    seed = 1

    [acquisition]            # optional, overrides Table 2.3's settings
    averages = 200

    [identification]         # optional
    band = [440.0, 640.0]
    max_order = 12

    [[setup]]                # measured on the twin: every torque x level
    number = 1
    torques = [10, 15, 20, 25, 30]
    levels = [1, 2, 3, 4]

    [[measurement]]          # or a measured UFF file of time records
    file = "s1_30Nm_l1.uff"  # relative to the campaign file
    setup = 1
    torque_nm = 30
    level = 1

    [[measurement]]          # or FRFs measured elsewhere (UFF 58, function type 4)
    frf = "impact_test.uff"  # straight to identification
"""

from __future__ import annotations

import tomllib
from dataclasses import dataclass, fields, replace
from pathlib import Path

from ..errors import InputError
from ..rig.acquisition import Acquisition
from ..rig.setups import SETUPS
from .run import Identification, Point


@dataclass(frozen=True)
class Campaign:
    name: str
    points: tuple[Point, ...]
    acquisition: Acquisition
    identification: Identification
    seed: int = 1


def _overrides(cls, defaults, table: dict, where: str):
    known = {f.name for f in fields(cls)}
    unknown = set(table) - known
    if unknown:
        raise InputError(f"{where}: unknown key(s) {', '.join(sorted(unknown))}; known: {', '.join(sorted(known))}")
    values = {k: tuple(v) if isinstance(v, list) else v for k, v in table.items()}
    try:
        return replace(defaults, **values)
    except InputError as exc:
        raise InputError(f"{where}: {exc}") from None
    except (TypeError, ValueError) as exc:
        raise InputError(f"{where}: {exc}") from None


def _is_number(value) -> bool:
    return isinstance(value, (int, float)) and not isinstance(value, bool)


def _list(table: dict, key: str, default: list, where: str) -> list:
    value = table.get(key, default)
    if not isinstance(value, list) or not value:
        raise InputError(f"{where}: {key} must be a non-empty list, got {value!r}")
    return value


def _torque(value, where: str) -> float:
    if not _is_number(value) or not 0 < value <= 60:
        raise InputError(f"{where}: torque must be a number in (0, 60] N m, got {value!r}")
    return float(value)


def _level(value, where: str) -> int:
    if isinstance(value, bool) or value not in (1, 2, 3, 4):
        raise InputError(f"{where}: level must be 1, 2, 3 or 4, got {value!r}")
    return int(value)


def _tables(data: dict, key: str, source: str) -> list[dict]:
    value = data.get(key, [])
    if not isinstance(value, list) or not all(isinstance(t, dict) for t in value):
        raise InputError(f"{source}: {key} must be an array of tables ([[{key}]]), got {value!r}")
    return value


def campaign_from_dict(data: dict, source: str, *, base: Path = Path(".")) -> Campaign:
    """Validate a parsed campaign file (``source`` names it in errors)."""
    allowed = {"name", "seed", "acquisition", "identification", "setup", "measurement"}
    unknown = set(data) - allowed
    if unknown:
        raise InputError(f"{source}: unknown key(s) {', '.join(sorted(unknown))}")
    seed = data.get("seed", 1)
    if not isinstance(seed, int) or isinstance(seed, bool) or seed < 0:
        raise InputError(f"{source}: seed must be an integer >= 0, got {seed!r}")
    for key in ("acquisition", "identification"):
        if not isinstance(data.get(key, {}), dict):
            raise InputError(f"{source}: [{key}] must be a table")
    acq = _overrides(Acquisition, Acquisition(), data.get("acquisition", {}), f"{source}: [acquisition]")
    ident = _overrides(Identification, Identification(), data.get("identification", {}),
                       f"{source}: [identification]")
    points = []
    for i, s in enumerate(_tables(data, "setup", source)):
        where = f"{source}: [[setup]] #{i + 1}"
        extra = set(s) - {"number", "torques", "levels"}
        if extra:
            raise InputError(f"{where}: unknown key(s) {', '.join(sorted(extra))}")
        number = s.get("number")
        if not isinstance(number, int) or isinstance(number, bool) or number not in SETUPS:
            raise InputError(f"{where}: number must be one of {sorted(SETUPS)} (Table 3.1), got {number!r}")
        for torque in _list(s, "torques", [30.0], where):
            for level in _list(s, "levels", [1, 2, 3, 4], where):
                points.append(Point(int(number), _torque(torque, where), _level(level, where)))
    for i, m in enumerate(_tables(data, "measurement", source)):
        where = f"{source}: [[measurement]] #{i + 1}"
        extra = set(m) - {"file", "frf", "setup", "torque_nm", "level"}
        if extra:
            raise InputError(f"{where}: unknown key(s) {', '.join(sorted(extra))}")
        given = [key for key in ("file", "frf") if key in m]
        if len(given) != 1 or not isinstance(m[given[0]], str):
            raise InputError(f"{where}: 'file' (a path) is required (time records), or 'frf' (FRF records); "
                             "give one of them")
        path = (base / m[given[0]]).resolve()
        if not path.is_file():
            raise InputError(f"{where}: file {path} does not exist")
        setup = m.get("setup", 0)
        if not isinstance(setup, int) or isinstance(setup, bool):
            raise InputError(f"{where}: setup must be an integer, got {setup!r}")
        torque = _torque(m["torque_nm"], where) if "torque_nm" in m else 0.0
        level = _level(m["level"], where) if "level" in m else 0
        points.append(Point(setup, torque, level, str(path), "frf" if given[0] == "frf" else "time"))
    if not points:
        raise InputError(f"{source}: no [[setup]] or [[measurement]]: nothing to run")
    return Campaign(str(data.get("name", Path(source).stem)), tuple(points), acq, ident, seed)


def load_campaign(path: str | Path) -> Campaign:
    path = Path(path)
    try:
        data = tomllib.loads(path.read_text("utf-8"))
    except OSError as exc:
        raise InputError(f"{path}: cannot read ({exc.strerror})") from None
    except (tomllib.TOMLDecodeError, UnicodeDecodeError) as exc:
        raise InputError(f"{path}: malformed TOML: {exc}") from None
    return campaign_from_dict(data, str(path), base=path.parent)
