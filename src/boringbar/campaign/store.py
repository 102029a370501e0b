"""A campaign's output directory: one small result file per measurement, beside its FRF and
modes files.

::

    DIR/campaign.json           the manifest: campaign fingerprint, every file this run writes
    DIR/points/00017.json       measurement 17 of the matrix: its results and rows, and the name,
                                size and SHA-256 of its FRF and modes files
    DIR/frf/00017_setup1_10Nm_level1_twin.uff     its FRFs (UFF 58b)
    DIR/modes/00017_setup1_10Nm_level1_twin.uff   its identified modes (UFF 164, 15, 82, 55)
    DIR/measurements.csv        the summary, written at the end from points/
    DIR/results.json            ... with the measurements that failed, by index and message

The modes file holds the identified modes with the bar's geometry: the nodes at the stations
of the point's transducers (:meth:`~boringbar.campaign.run.Point.transducers`), so another
modal program draws and animates them.  A measurement whose DOFs are not the layout's (a
measured file of other nodes) has no known geometry: it gets no modes file, and its result
file says why (``"modes": {"file": null, "skipped": ...}``).

The manifest is written once, before the first measurement.  Each measurement is then stored
on its own as it finishes, FRF and modes files first and the result file that names them
last, each by temporary file and rename: a result file never exists without its files, and a
run stopped at any moment keeps every measurement it finished.  Storing a measurement touches
nothing but its own files, so measurements can be stored in any order, as they finish.
Only the files the manifest names are ever replaced or removed.  A directory of an older
format (1: no modes files) is another run's: refused, or replaced with ``overwrite``.
"""

from __future__ import annotations

import csv
import hashlib
import io
import json
from dataclasses import dataclass
from pathlib import Path, PurePosixPath

import numpy as np

from ..errors import InputError
from ..io.atomic import leftovers, write_text
from ..io.uff_modes import format_modes, write_formatted
from ..rig.layout import mode_positions
from ..spectral.pipeline import write_frf_file
from .run import MeasurementResult, Point, tidy_rows

MANIFEST = "campaign.json"
SUMMARY = ("measurements.csv", "results.json")
FORMAT = 2        # of the manifest and the result files (1: without modes files)
SUBDIRS = ("points", "frf", "modes")


def point_file(index: int) -> str:
    """The result file of the measurement at ``index`` (0-based) of the matrix."""
    return f"points/{index + 1:05d}.json"


def frf_file(index: int, point: Point) -> str:
    """The FRF file of the measurement at ``index`` (0-based) of the matrix."""
    return f"frf/{_stem(index, point)}.uff"


def modes_file(index: int, point: Point) -> str:
    """The modes file (UFF 55 with the geometry) of the measurement at ``index`` (0-based)."""
    return f"modes/{_stem(index, point)}.uff"


def _stem(index: int, point: Point) -> str:
    """``00017_setup1_30Nm_level1[_overhang190mm][_M10][_6screws][_seed2]_twin``: the study's
    parameters where the point sets them, so that a file says which point it is."""
    origin = "twin" if point.source == "twin" else Path(point.source).stem
    study = "".join(part for part, given in (
        (f"_overhang{1e3 * (point.overhang_m or 0):.4g}mm", point.overhang_m is not None),
        (f"_{point.screw_size}", point.screw_size is not None),
        (f"_{point.screws}screws", point.screws is not None),
        (f"_seed{point.seed}", point.seed is not None)) if given)
    return f"{index + 1:05d}_setup{point.setup}_{point.torque_nm:g}Nm_level{point.level}{study}_{origin}"


class ExistingRun(InputError):
    """The output directory already holds a run: ``state`` is "unfinished" (this run, part
    done), "finished" (this run, all done) or "other" (another campaign)."""

    def __init__(self, message: str, state: str) -> None:
        super().__init__(message, state)
        self.state = state

    def __str__(self) -> str:
        return self.args[0]


@dataclass(frozen=True)
class Manifest:
    """What one run writes into its directory."""

    fingerprint: str                 # of the campaign's parameters (see ``execute.fingerprint``)
    campaign: str                    # its name
    points: int                      # measurements in the matrix
    frf: dict[int, str]              # matrix index -> FRF file
    modes: dict[int, str]            # matrix index -> modes file (none in format 1)
    extra: tuple[str, ...] = ()      # other files the job writes (the demo's report and figures)
    format: int = FORMAT             # of the directory: an older one is another run's

    @property
    def indices(self) -> list[int]:
        return sorted(self.frf)

    def files(self) -> list[str]:
        """Every file of the run, relative to its directory (the manifest itself aside)."""
        own = [name for i in self.indices for name in (self.frf[i], *self._modes(i), point_file(i))]
        return own + list(SUMMARY) + list(self.extra)

    def _modes(self, index: int) -> list[str]:
        return [self.modes[index]] if index in self.modes else []

    def as_dict(self) -> dict:
        return {"format": self.format, "fingerprint": self.fingerprint, "campaign": self.campaign,
                "points": self.points,
                "measurements": [{"index": i, "frf": self.frf[i], **{"modes": m for m in self._modes(i)}}
                                 for i in self.indices],
                "extra": list(self.extra), "files": self.files()}

    @classmethod
    def from_dict(cls, doc: dict, where: str) -> Manifest:
        """A manifest as read; format 1 (an older boringbar's, without modes files) is read so
        that its files can be named and replaced, as another run's."""
        try:
            if doc["format"] not in (1, FORMAT):
                raise ValueError(f"format {doc['format']!r}, this boringbar writes {FORMAT}")
            frf = {int(m["index"]): str(m["frf"]) for m in doc["measurements"]}
            modes = {} if doc["format"] == 1 else {int(m["index"]): str(m["modes"]) for m in doc["measurements"]}
            if set(modes) != set(frf) and doc["format"] != 1:
                raise ValueError("its measurements do not all name a modes file")
            # an older boringbar's "shard" [K, N] needs nothing: its measurements say which points it has
            out = cls(str(doc["fingerprint"]), str(doc["campaign"]), int(doc["points"]), frf, modes,
                      tuple(str(e) for e in doc["extra"]), int(doc["format"]))
            for name in out.files():
                _check_name(name)
            if doc["files"] != out.files():
                raise ValueError("its file list does not match its measurements")
        except (KeyError, TypeError, ValueError, AttributeError) as exc:
            raise InputError(f"{where}: not a boringbar campaign manifest ({exc})") from None
        return out


def _check_name(name: str) -> None:
    """A manifest names files inside its directory only."""
    parts = PurePosixPath(name).parts
    if not parts or name.startswith("/") or "\\" in name or any(p in ("..", ".") for p in parts):
        raise ValueError(f"file name {name!r} leaves the directory")


def read_manifest(out: str | Path) -> Manifest | None:
    """The manifest of ``out`` (None when there is none)."""
    path = Path(out) / MANIFEST
    try:
        text = path.read_text("utf-8")
    except FileNotFoundError:
        return None
    except (OSError, UnicodeDecodeError) as exc:
        raise InputError(f"{path}: cannot read ({exc})") from None
    try:
        doc = json.loads(text)
    except json.JSONDecodeError as exc:
        raise InputError(f"{path}: not a boringbar campaign manifest ({exc})") from None
    if not isinstance(doc, dict):
        raise InputError(f"{path}: not a boringbar campaign manifest (not a JSON object)")
    return Manifest.from_dict(doc, str(path))


def _clean(value):
    """NaN -> None, so that the files are standard JSON."""
    if isinstance(value, float) and not np.isfinite(value):
        return None
    if isinstance(value, dict):
        return {k: _clean(v) for k, v in value.items()}
    if isinstance(value, list):
        return [_clean(v) for v in value]
    return value


def _write_json(path: Path, doc: dict) -> str:
    """Write ``doc`` as standard JSON (atomically); returns the text written."""
    text = json.dumps(_clean(doc), indent=1, allow_nan=False)
    write_text(path, text, overwrite=True)
    return text


def file_sha256(path: str | Path) -> str:
    """SHA-256 of a file's content, read 1 MiB at a time."""
    h = hashlib.sha256()
    with open(path, "rb") as fh:
        while block := fh.read(1 << 20):
            h.update(block)
    return h.hexdigest()


def _digest(path: Path) -> tuple[int, str]:
    """Size (bytes) and SHA-256 of a file."""
    return path.stat().st_size, file_sha256(path)


def _write_modes(out: Path, name: str, result: MeasurementResult) -> dict:
    """Write the measurement's identified modes with the geometry of its transducers to
    ``name``; returns the result file's entry for it: name, size and SHA-256, or no file and
    why (no setup, DOFs the layout does not place, shapes the format cannot hold).  A failure
    to write the file is raised, never recorded as a skip."""
    found = result.modal.modes
    try:
        layout = result.point.transducers()
        if layout is None:
            raise InputError(f"setup {result.point.setup} is not one of Table 3.10's: where its transducers sit is "
                             "unknown")
        text = format_modes(found, positions=mode_positions(found, layout),
                            description=f"boringbar campaign {PurePosixPath(name).stem}")
    except InputError as exc:
        (out / name).unlink(missing_ok=True)      # an earlier attempt's: the result says there is none
        return {"file": None, "skipped": str(exc)}
    write_formatted(out / name, text, overwrite=True)
    size, sha = _digest(out / name)
    return {"file": name, "bytes": size, "sha256": sha}


def store(out: str | Path, result: MeasurementResult, *, fingerprint: str, frf: str, modes: str) -> dict:
    """Write one finished measurement: its FRF file ``frf`` and modes file ``modes`` (relative
    to ``out``), then its result file naming their sizes and SHA-256 (or why there is no modes
    file).  Returns the result file's content."""
    out = Path(out)
    write_frf_file(result.frf, out / frf, overwrite=True)
    size, sha = _digest(out / frf)
    record = {"format": FORMAT, "fingerprint": fingerprint, "index": result.index,
              "frf": {"file": frf, "bytes": size, "sha256": sha}, "modes": _write_modes(out, modes, result),
              "measurement": result.as_dict(), "rows": tidy_rows([result])}
    return json.loads(_write_json(out / point_file(result.index), record))


def _check_file(out: Path, entry: dict, what: str) -> str:
    """Why the file a result file names (``entry``: file, bytes, sha256) is not whole, or ""."""
    name = entry["file"]
    path = out / name
    if not path.is_file():
        return f"its {what} file {name} is missing"
    try:
        found = _digest(path)
    except OSError as exc:
        return f"its {what} file {name} is unreadable ({exc.strerror})"
    if found != (int(entry["bytes"]), str(entry["sha256"])):
        return f"its {what} file {name} does not match its result (size or SHA-256)"
    return ""


def _stored(out: Path, manifest: Manifest, index: int) -> tuple[dict | None, str]:
    """The result file of measurement ``index`` if it, its FRF file and its modes file are whole and belong to
    ``manifest``'s run; otherwise None and why not."""
    name = point_file(index)
    try:
        record = json.loads((out / name).read_text("utf-8"))
    except FileNotFoundError:
        return None, f"no result file {name}"
    except (OSError, UnicodeDecodeError, json.JSONDecodeError) as exc:
        return None, f"{name} unreadable ({exc})"
    try:
        modes = record["modes"]
        ok = (record["format"] == FORMAT == manifest.format and record["fingerprint"] == manifest.fingerprint
              and record["index"] == index and record["frf"]["file"] == manifest.frf[index]
              and (modes["file"] == manifest.modes[index] or (modes["file"] is None
                                                               and isinstance(modes["skipped"], str))))
        why = _check_file(out, record["frf"], "FRF") if ok else ""
        why = why or (_check_file(out, modes, "modes") if ok and modes["file"] is not None else "")
    except (KeyError, TypeError, ValueError):
        ok = False
    if not ok:
        return None, f"{name} belongs to another run or is damaged"
    return (None, why) if why else (record, "")


def stored(out: str | Path, manifest: Manifest) -> dict[int, dict]:
    """Matrix index -> result of every measurement of ``manifest``'s run stored whole in ``out``."""
    found = {i: _stored(Path(out), manifest, i)[0] for i in manifest.indices}
    return {i: r for i, r in found.items() if r is not None}


def complete(out: str | Path, manifest: Manifest) -> list[dict]:
    """Every result of ``manifest``'s run in matrix order; raises naming the directory and the
    first missing or damaged measurement unless all are stored whole."""
    out = Path(out)
    checked = {i: _stored(out, manifest, i) for i in manifest.indices}
    bad = [(i, why) for i, (record, why) in checked.items() if record is None]
    if bad:
        i, why = bad[0]
        raise InputError(f"{out}: campaign {manifest.campaign!r} is incomplete: {len(bad)} of {len(checked)} "
                         f"measurements missing or damaged (measurement {i + 1}: {why})")
    return [checked[i][0] for i in manifest.indices]


def _describe(out: Path, old: Manifest, new: Manifest, found: dict[int, dict] | None) -> ExistingRun:
    """Why ``out`` is refused; ``found``: the results stored there when ``old`` is this run."""
    if found is None:
        if old.format != new.format:
            what = f"a run of another boringbar's format ({old.format}; this one writes {new.format})"
        elif old.fingerprint == new.fingerprint:
            what = f"another job on campaign {old.campaign!r}"
        else:
            what = (f"a run of another campaign ({old.campaign!r}, fingerprint {old.fingerprint}; this one is "
                    f"{new.fingerprint})")
        return ExistingRun(f"{out} holds {what}", "other")
    done = len(found)
    if done == len(old.indices) and (out / SUMMARY[-1]).is_file():
        return ExistingRun(f"{out} holds the finished results of campaign {old.campaign!r}", "finished")
    return ExistingRun(f"{out} holds an unfinished run of campaign {old.campaign!r}: {done} of {len(old.indices)} "
                       "measurements done", "unfinished")


def remove_leftovers(out: str | Path, manifest: Manifest) -> None:
    """Delete the temporary files an interrupted write of one of the run's files left."""
    for name in manifest.files() + [MANIFEST]:
        for tmp in leftovers(Path(out) / name):
            tmp.unlink(missing_ok=True)


def remove(out: str | Path, manifest: Manifest) -> None:
    """Delete the files of ``manifest``'s run (and nothing else), the manifest last."""
    out = Path(out)
    remove_leftovers(out, manifest)
    for name in manifest.files():
        (out / name).unlink(missing_ok=True)
    for sub in sorted({PurePosixPath(n).parent for n in manifest.files()} - {PurePosixPath(".")}, reverse=True):
        try:
            (out / sub).rmdir()          # only when empty: a user's own files there stay
        except OSError:
            pass
    (out / MANIFEST).unlink()


def prepare(out: str | Path, manifest: Manifest, *, resume: bool = False, overwrite: bool = False) -> dict[int, dict]:
    """Make ``out`` ready for ``manifest``'s run, before any measurement: returns the results
    already stored there (only with ``resume``).

    A directory holding a run is refused (:class:`ExistingRun`) unless ``resume`` (the same
    run: campaign fingerprint and files) or ``overwrite`` (its files, as its manifest
    lists them, are removed first).  A file there that no manifest names is never touched: one
    that the run would write is refused.
    """
    if resume and overwrite:
        raise InputError("resume and overwrite exclude each other")
    out = Path(out)
    if out.exists() and not out.is_dir():
        raise InputError(f"{out} exists and is not a directory")
    old = read_manifest(out) if out.is_dir() else None
    if old is not None and not overwrite:
        found = stored(out, old) if old == manifest else None    # the same run (hashes its FRFs once)
        if resume and found is not None:
            remove_leftovers(out, old)
            for sub in SUBDIRS:                                  # one removed since: made again, not skipped
                (out / sub).mkdir(exist_ok=True)
            return found
        raise _describe(out, old, manifest, found)
    ours = set(old.files()) | {MANIFEST} if old is not None else set()
    for name in [MANIFEST] + manifest.files():
        if name not in ours and (out / name).exists():
            raise InputError(f"{out / name} exists and was not written by this campaign run (no {MANIFEST} lists "
                             "it); move it away or choose another directory")
    if old is not None:
        remove(out, old)
    for sub in SUBDIRS:
        (out / sub).mkdir(parents=True, exist_ok=True)
    _write_json(out / MANIFEST, manifest.as_dict())
    return {}


def write_summary(out: str | Path, manifest: Manifest, records: list[dict], *,
                  failed: dict[int, str] | None = None) -> list[Path]:
    """measurements.csv (one row per measurement and fundamental) and results.json, in
    matrix order, from the stored results; ``failed`` (matrix index -> message) is listed in
    results.json."""
    out = Path(out)
    records = sorted(records, key=lambda r: r["index"])
    rows = [row for r in records for row in r["rows"]]
    buf = io.StringIO()
    if rows:
        writer = csv.DictWriter(buf, fieldnames=list(dict.fromkeys(k for r in rows for k in r)), lineterminator="\n")
        writer.writeheader()
        writer.writerows(rows)
    doc = {"campaign": manifest.campaign, "fingerprint": manifest.fingerprint, "points": manifest.points,
           "measurements": [r["measurement"] for r in records],
           "failed": [{"index": i, "error": why} for i, why in sorted((failed or {}).items())]}
    write_text(out / SUMMARY[0], buf.getvalue(), overwrite=True)
    _write_json(out / SUMMARY[1], doc)
    return [out / name for name in SUMMARY]

