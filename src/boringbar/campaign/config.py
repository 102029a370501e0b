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
    except (TypeError, ValueError) as exc:
        raise InputError(f"{where}: {exc}") from None


def campaign_from_dict(data: dict, source: str, base: Path = Path(".")) -> Campaign:
    """Validate a parsed campaign file (``source`` names it in errors)."""
    allowed = {"name", "seed", "acquisition", "identification", "setup", "measurement"}
    unknown = set(data) - allowed
    if unknown:
        raise InputError(f"{source}: unknown key(s) {', '.join(sorted(unknown))}")
    acq = _overrides(Acquisition, Acquisition(), data.get("acquisition", {}), f"{source}: [acquisition]")
    ident = _overrides(Identification, Identification(), data.get("identification", {}),
                       f"{source}: [identification]")
    points = []
    for i, s in enumerate(data.get("setup", [])):
        where = f"{source}: [[setup]] #{i + 1}"
        number = s.get("number")
        if number not in SETUPS:
            raise InputError(f"{where}: number must be one of {sorted(SETUPS)} (Table 3.1), got {number!r}")
        extra = set(s) - {"number", "torques", "levels"}
        if extra:
            raise InputError(f"{where}: unknown key(s) {', '.join(sorted(extra))}")
        for torque in s.get("torques", [30.0]):
            if not isinstance(torque, (int, float)) or not 0 < torque <= 60:
                raise InputError(f"{where}: torque must be a number in (0, 60] N m, got {torque!r}")
            for level in s.get("levels", [1, 2, 3, 4]):
                if level not in (1, 2, 3, 4):
                    raise InputError(f"{where}: level must be 1, 2, 3 or 4, got {level!r}")
                points.append(Point(int(number), float(torque), int(level)))
    for i, m in enumerate(data.get("measurement", [])):
        where = f"{source}: [[measurement]] #{i + 1}"
        if "file" not in m:
            raise InputError(f"{where}: 'file' is required")
        path = (base / m["file"]).resolve()
        if not path.is_file():
            raise InputError(f"{where}: file {path} does not exist")
        points.append(Point(int(m.get("setup", 0)), float(m.get("torque_nm", 0.0)), int(m.get("level", 0)),
                            str(path)))
    if not points:
        raise InputError(f"{source}: no [[setup]] or [[measurement]]: nothing to run")
    return Campaign(str(data.get("name", Path(source).stem)), tuple(points), acq, ident, int(data.get("seed", 1)))


def load_campaign(path: str | Path) -> Campaign:
    path = Path(path)
    try:
        data = tomllib.loads(path.read_text("utf-8"))
    except OSError as exc:
        raise InputError(f"{path}: cannot read ({exc.strerror})") from None
    except (tomllib.TOMLDecodeError, UnicodeDecodeError) as exc:
        raise InputError(f"{path}: malformed TOML: {exc}") from None
    return campaign_from_dict(data, str(path), path.parent)
