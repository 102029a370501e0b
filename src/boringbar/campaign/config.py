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

    [[setup]]                # a parameter study: every combination of the lists
    number = 1
    torques = [30]
    levels = [1, 4]
    overhangs = [0.19, 0.2, 0.21]   # m beyond the house (the bar's length changes)
    screw_sizes = ["M8", "M10"]     # the preload a torque gives
    screw_counts = [4, 6]           # the house's two or three screw planes
    seeds = 5                       # five repeats (seeds 1..5), or a list: [1, 2, 7]

    [[measurement]]          # or a measured UFF file of time records
    file = "s1_30Nm_l1.uff"  # relative to the campaign file
    setup = 1
    torque_nm = 30
    level = 1

    [[measurement]]          # or FRFs measured elsewhere (UFF 58, function type 4)
    frf = "impact_test.uff"  # straight to identification

``seeds`` may also stand at the top, for every ``[[setup]]`` that names none.  A parameter
that one ``[[setup]]`` sweeps is listed for every twin measurement of the campaign (the
setup's own value where its table names none): it becomes a column of the results and a
dimension of :func:`~boringbar.campaign.load`'s Dataset.  A study's points are checked
before anything runs: the twin's linear fundamentals must lie in the identification band.
"""

from __future__ import annotations

import itertools
import math
import tomllib
from dataclasses import dataclass, fields, replace
from pathlib import Path

from ..errors import InputError
from ..rig.acquisition import SECONDS_PER_SAMPLE, Acquisition, duration
from ..rig.setups import SETUPS
from ..rig.twin import FUNDAMENTALS, modal_model
from .run import STUDY, Identification, Point

# [[setup]] key -> Point field of a parameter study
SWEEPS = {"overhangs": "overhang_m", "screw_sizes": "screw_size", "screw_counts": "screws", "seeds": "seed"}
# measurements a campaign may hold: 100 000 of Table 2.3's take 5 days on one core (4.5 s
# each), 1.3 h on 100 workers; each takes some 300 bytes of the manifest (30 MB at the limit)
MAX_POINTS = 100_000
MANIFEST_BYTES_PER_POINT = 300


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


def _too_many(count: int, acq: Acquisition, where: str) -> InputError:
    """The refusal of a campaign of ``count`` measurements, with what it would take."""
    seconds = count * acq.samples * SECONDS_PER_SAMPLE
    size = count * MANIFEST_BYTES_PER_POINT
    unit, scale = next((u, k) for u, k in (("TB", 1e12), ("GB", 1e9), ("MB", 1e6), ("kB", 1e3), ("bytes", 1))
                       if size >= k)
    return InputError(f"{where}: {count} measurements, more than the {MAX_POINTS} a campaign may hold (about "
                      f"{size / scale:.3g} {unit} of manifest and {duration(seconds)} of "
                      "twin measurements on one core); split it into campaigns of their own")


def _seeds(value, where: str, acq: Acquisition | None = None) -> list[int]:
    """``seeds = N`` (seeds 1..N, N at most :data:`MAX_POINTS`) or a list of distinct integers >= 0."""
    if isinstance(value, int) and not isinstance(value, bool):
        if value < 1:
            raise InputError(f"{where}: seeds must be a count >= 1 or a list of integers, got {value!r}")
        if value > MAX_POINTS:
            raise _too_many(value, acq or Acquisition(), f"{where}: seeds = {value}")
        return list(range(1, value + 1))
    seeds = _list({"seeds": value}, "seeds", [], where)
    if not all(isinstance(v, int) and not isinstance(v, bool) and v >= 0 for v in seeds) or len(set(seeds)) < len(seeds):
        raise InputError(f"{where}: seeds must be distinct integers >= 0, got {value!r}")
    return seeds


def _study(table: dict, where: str, seeds, acq: Acquisition) -> dict[str, list]:
    """The [[setup]] table's sweeps: Point field -> its values (checked on the setup)."""
    out = {}
    for key, field in SWEEPS.items():
        if key == "seeds":
            value = table.get(key, seeds)
            if value is not None:
                out[field] = _seeds(value, f"{where} (seeds)" if key not in table else where, acq)
            continue
        if key not in table:
            continue
        values = _list(table, key, [], where)
        if len(set(map(repr, values))) < len(values):
            raise InputError(f"{where}: {key} lists a value twice: {values!r}")
        setup = SETUPS[table["number"]]
        for v in values:
            try:
                Point(setup.number, 30.0, 1, **{field: v}).bench(setup)
            except InputError as exc:
                raise InputError(f"{where}: {key}: {exc}") from None
        out[field] = [float(v) if field == "overhang_m" else v for v in values]
    return out


def _own(point: Point, field: str):
    """The setup's own value of a study field (None for a measured file)."""
    if point.source != "twin":
        return None
    setup = SETUPS[point.setup]
    return {"overhang_m": round(setup.overhang, 12), "screw_size": setup.screw_size, "screws": setup.screw_count,
            "seed": None}[field]


def _check_bands(points: list[Point], acq: Acquisition, ident: Identification, source: str) -> None:
    """The twin's linear fundamentals of each study point lie in the identification band and
    the excitation band: a study cannot move the modes out of what is measured."""
    seen = set()
    for p in points:
        key = (p.setup, p.torque_nm, p.overhang_m, p.screw_size, p.screws)
        if p.source != "twin" or not any(v is not None for v in key[2:]) or key in seen:
            continue
        seen.add(key)
        bench = p.bench(SETUPS[p.setup])
        freqs = modal_model(bench.clamp, p.torque_nm, bar=bench.bar, layout=bench.layout).frequencies_hz[:FUNDAMENTALS]
        lo, hi = max(ident.band[0], acq.band[0]), min(ident.band[1], acq.band[1])
        if not (lo < freqs.min() and freqs.max() < hi):
            what = ", ".join(text for text, value in ((f"overhang {p.overhang_m} m", p.overhang_m),
                                                      (f"screw size {p.screw_size}", p.screw_size),
                                                      (f"{p.screws} screws", p.screws)) if value is not None)
            raise InputError(f"{source}: setup {p.setup} at {p.torque_nm:g} N m, {what}: the twin's fundamentals "
                             f"({', '.join(f'{f:.1f}' for f in freqs)} Hz) lie outside the identification band "
                             f"[{ident.band[0]:g}, {ident.band[1]:g}] Hz (excitation [{acq.band[0]:g}, "
                             f"{acq.band[1]:g}] Hz); set [identification] band to cover them")


def _tables(data: dict, key: str, source: str) -> list[dict]:
    value = data.get(key, [])
    if not isinstance(value, list) or not all(isinstance(t, dict) for t in value):
        raise InputError(f"{source}: {key} must be an array of tables ([[{key}]]), got {value!r}")
    return value


def campaign_from_dict(data: dict, source: str, *, base: Path = Path(".")) -> Campaign:
    """Validate a parsed campaign file (``source`` names it in errors)."""
    allowed = {"name", "seed", "seeds", "acquisition", "identification", "setup", "measurement"}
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
    seeds = data.get("seeds")
    if seeds is not None:
        _seeds(seeds, source, acq)
    points = []
    setups = _tables(data, "setup", source)
    if setups:
        try:
            acq.check_size()           # the twin's measurements fit in memory
        except InputError as exc:
            raise InputError(f"{source}: [acquisition]: {exc}") from None
    measurements = _tables(data, "measurement", source)
    count = len(measurements)
    for i, s in enumerate(setups):
        where = f"{source}: [[setup]] #{i + 1}"
        extra = set(s) - {"number", "torques", "levels", *SWEEPS}
        if extra:
            raise InputError(f"{where}: unknown key(s) {', '.join(sorted(extra))}")
        number = s.get("number")
        if not isinstance(number, int) or isinstance(number, bool) or number not in SETUPS:
            raise InputError(f"{where}: number must be one of {sorted(SETUPS)} (Table 3.1), got {number!r}")
        study = _study(s, where, seeds, acq)
        torques, levels = _list(s, "torques", [30.0], where), _list(s, "levels", [1, 2, 3, 4], where)
        count += len(torques) * len(levels) * math.prod(map(len, study.values()))
        if count > MAX_POINTS:                   # counted before the points are made
            raise _too_many(count, acq, source)
        for torque in torques:
            for level in levels:
                for values in itertools.product(*study.values()):
                    points.append(Point(int(number), _torque(torque, where), _level(level, where),
                                        **dict(zip(study, values))))
    for i, m in enumerate(measurements):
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
            what = ("is a directory" if path.is_dir() else "is not a regular file (a device, pipe or socket)"
                    if path.exists() else "does not exist")
            raise InputError(f"{where}: {given[0]} {path} {what}; give a UFF file")
        setup = m.get("setup", 0)
        if not isinstance(setup, int) or isinstance(setup, bool):
            raise InputError(f"{where}: setup must be an integer, got {setup!r}")
        torque = _torque(m["torque_nm"], where) if "torque_nm" in m else 0.0
        level = _level(m["level"], where) if "level" in m else 0
        points.append(Point(setup, torque, level, str(path), kind="frf" if given[0] == "frf" else "time"))
    if not points:
        raise InputError(f"{source}: no [[setup]] or [[measurement]]: nothing to run")
    swept = [name for name in STUDY if any(getattr(p, name) is not None for p in points)]
    points = [replace(p, **{name: _own(p, name) for name in swept if getattr(p, name) is None}) for p in points]
    _check_bands(points, acq, ident, source)
    return Campaign(str(data.get("name", Path(source).stem)), tuple(points), acq, ident, seed)


def load_campaign(path: str | Path) -> Campaign:
    path = Path(path)
    try:
        data = tomllib.loads(path.read_text("utf-8-sig"))   # a byte-order mark (Windows editors) is no TOML
    except OSError as exc:
        raise InputError(f"{path}: cannot read ({exc.strerror})") from None
    except (tomllib.TOMLDecodeError, UnicodeDecodeError) as exc:
        raise InputError(f"{path}: malformed TOML: {exc}") from None
    return campaign_from_dict(data, str(path), base=path.parent)
