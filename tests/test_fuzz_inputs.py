"""Property tests: random truncation, byte flips and field mutations of valid files (ours and
pyuff's, tests/data/fuzz) never raise anything but InputError from the UFF reader and the TOML
loaders (warnings are allowed).

CI runs a small, derandomized budget; ``make fuzz`` sets BORINGBAR_FUZZ_EXAMPLES for a long,
random run.
"""

import copy
import math
import os
import tomllib
import warnings
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from boringbar.beam.config import load_model, model_from_dict
from boringbar.campaign.config import load_campaign
from boringbar.errors import InputError
from boringbar.io.uff import read_frf, read_time, read_time_records, read_uff
from boringbar.io.uff_modes import modes_of, read_model

CORPUS = Path(__file__).parent / "data" / "fuzz"
UFF_SEEDS = sorted(CORPUS.glob("*.uff")) + [Path(__file__).parent / "data" / "pyuff" / "MPSTD_short.uff"]
LONG = int(os.environ.get("BORINGBAR_FUZZ_EXAMPLES", "0"))


def fuzz(ci_examples: int) -> settings:
    """CI: ``ci_examples`` derandomized cases (the whole file under 30 s); ``make fuzz``: LONG random ones."""
    return settings(max_examples=LONG or ci_examples, deadline=None, derandomize=not LONG, database=None,
                    suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture])


# what a field may become: digits and signs that move counts, codes and offsets; markers; blanks
FIELDS = [b"0", b"-1", b"1", b"2", b"5", b"7", b"99999999", b"-99999", b"18446744073709551617", b"1e308", b"nan",
          b"    -1", b"    58", b"b", b"\n", b"\r\n", b" ", b"", b"E", b".", b"1.2.3", b"\x00", b"\xff"]


@st.composite
def mutated(draw, seeds):
    """A seed file's bytes after 1-4 random mutations."""
    data = bytearray(draw(st.sampled_from(seeds)).read_bytes())
    for _ in range(draw(st.integers(1, 4))):
        kind = draw(st.sampled_from(["truncate", "flip", "field", "insert", "delete"]))
        at = draw(st.integers(0, max(0, len(data) - 1)))
        if kind == "truncate":
            del data[at:]
        elif kind == "flip" and data:
            data[at] ^= draw(st.integers(1, 255))
        elif kind == "field":         # replace a run of digits (a header field) or any few bytes
            end = at
            while end < len(data) and chr(data[end]) in "0123456789.+-Ee":
                end += 1
            data[at:max(end, at + draw(st.integers(0, 3)))] = draw(st.sampled_from(FIELDS))
        elif kind == "insert":
            data[at:at] = draw(st.sampled_from(FIELDS))
        else:
            del data[at:at + draw(st.integers(1, 64))]
    return bytes(data)


def _only_input_errors(call, *args, **kwargs):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        try:
            return call(*args, **kwargs)
        except InputError:
            return None


@fuzz(400)
@given(data=mutated(UFF_SEEDS))
def test_uff_reader_raises_only_input_errors(tmp_path, data):
    path = tmp_path / "fuzz.uff"
    path.write_bytes(data)
    funcs = _only_input_errors(read_uff, path) or []
    for f in funcs:                    # binary data are read on demand: read them all
        assert f.values.shape == (f.n_points,) and f.x.shape == (f.n_points,)
    _only_input_errors(read_frf, path)
    source = _only_input_errors(read_time, path)
    if source is not None:
        _only_input_errors(source.load)
    _only_input_errors(read_time_records, path)


PEER = Path(__file__).parent / "data" / "pyuff"
MODEL_SEEDS = [CORPUS / "ours_modes.unv", PEER / "TestLab 161 164 18 15 82.uff", PEER / "uff55_translation.uff",
               PEER / "uff55 sample_test record10.uff", PEER / "mesh_Oros-modal_uff15_uff2412.uff"]


@pytest.mark.parametrize("seed", MODEL_SEEDS, ids=lambda p: p.name)
def test_model_seeds_are_valid(seed):
    model = read_model(seed)
    assert model.nodes is not None or model.shapes


@fuzz(300)
@given(data=mutated(MODEL_SEEDS))
def test_geometry_and_shape_readers_raise_only_input_errors(tmp_path, data):
    path = tmp_path / "fuzz.uff"
    path.write_bytes(data)
    model = _only_input_errors(read_model, path)
    if model is not None and model.shapes:
        _only_input_errors(modes_of, model)


TOML_SEEDS = sorted(CORPUS.glob("*.toml"))


@fuzz(150)
@given(data=mutated(TOML_SEEDS))
def test_toml_loaders_raise_only_input_errors(tmp_path, data):
    path = tmp_path / "fuzz.toml"
    path.write_bytes(data)
    (tmp_path / "ours_time_binary.uff").write_bytes((CORPUS / "ours_time_binary.uff").read_bytes())
    _only_input_errors(load_model, path)
    _only_input_errors(load_campaign, path)


# a value of any TOML type (and NaN, infinity, huge integers, nesting)
TOML_VALUES = st.recursive(
    st.one_of(st.integers(-10**20, 10**20), st.floats(allow_nan=True, allow_infinity=True), st.booleans(),
              st.text(max_size=6), st.sampled_from(["clamped", "pinned", "elastic", "M8", "M30", "polylsce"])),
    lambda inner: st.one_of(st.lists(inner, max_size=4), st.dictionaries(st.text(max_size=4), inner, max_size=3)),
    max_leaves=6)


def _paths(tree, prefix=()):
    """Every (path, value) of a parsed TOML tree, tables and lists included."""
    yield prefix
    items = tree.items() if isinstance(tree, dict) else enumerate(tree) if isinstance(tree, list) else ()
    for key, value in items:
        yield from _paths(value, prefix + (key,))


@st.composite
def mutated_tree(draw, seed: Path):
    tree = tomllib.loads(seed.read_text())
    for _ in range(draw(st.integers(1, 3))):
        paths = [p for p in _paths(tree) if p]
        if not paths:
            break
        path = draw(st.sampled_from(paths))
        parent = tree
        for key in path[:-1]:
            parent = parent[key]
        action = draw(st.sampled_from(["replace", "delete", "add"]))
        if action == "delete":
            del parent[path[-1]]
        elif action == "add" and isinstance(parent, dict):
            parent[draw(st.sampled_from(["z", "kind", "kT", "mass", "extra", "planes", "number", "file"]))] = \
                draw(TOML_VALUES)
        else:
            parent[path[-1]] = draw(TOML_VALUES)
    return copy.deepcopy(tree)


@fuzz(100)
@given(tree=st.one_of(mutated_tree(CORPUS / "beam.toml"), mutated_tree(CORPUS / "beam_clamping.toml")))
def test_beam_model_from_dict_raises_only_input_errors(tree):
    model = _only_input_errors(model_from_dict, tree, source="fuzz")
    if model is not None:           # what it accepts is physical
        assert model.bar.length > 0 and math.isfinite(model.bar.length)
        assert all(0 <= s.z <= model.bar.length for s in model.supports)
        assert all(0 <= m.z <= model.bar.length and m.mass >= 0 for m in model.masses)


@fuzz(100)
@given(tree=mutated_tree(CORPUS / "campaign.toml"))
def test_campaign_from_dict_raises_only_input_errors(tmp_path, tree):
    from boringbar.campaign.config import campaign_from_dict

    (tmp_path / "ours_time_binary.uff").write_bytes((CORPUS / "ours_time_binary.uff").read_bytes())
    campaign = _only_input_errors(campaign_from_dict, tree, "fuzz", base=tmp_path)
    if campaign is not None:
        assert campaign.points and campaign.acquisition.averages >= 1


@pytest.mark.parametrize("seed", UFF_SEEDS + TOML_SEEDS, ids=lambda p: p.name)
def test_seed_corpus_is_valid(seed):
    with warnings.catch_warnings(record=True):
        warnings.simplefilter("always")
        if seed.suffix == ".uff":
            assert read_uff(seed)
        elif seed.name.startswith("beam"):
            assert load_model(seed).bar.length == 0.3
        else:
            assert len(load_campaign(seed).points) == 5


# the defects the fuzzing found, kept as plain cases
@pytest.mark.parametrize("key, value", [("supports", 0), ("masses", {"z": 0.1})])
def test_beam_sections_that_are_not_arrays_of_tables_are_refused(key, value):
    tree = tomllib.loads((CORPUS / "beam.toml").read_text())
    tree[key] = value
    with pytest.raises(InputError, match=rf"^fuzz: {key} must be an array of tables \(\[\[{key}\]\]\)$"):
        model_from_dict(tree, source="fuzz")


@pytest.mark.parametrize("key, value, message", [
    ("setup", 0, r"setup must be an array of tables"), ("measurement", ["a.uff"], r"measurement must be an array"),
    ("setup", [{"number": [1]}], r"\[\[setup\]\] #1: number must be one of")])
def test_campaign_tables_of_the_wrong_type_are_refused(tmp_path, key, value, message):
    from boringbar.campaign.config import campaign_from_dict

    tree = tomllib.loads((CORPUS / "campaign.toml").read_text())
    tree[key] = value
    with pytest.raises(InputError, match=rf"^fuzz: {message}"):
        campaign_from_dict(tree, "fuzz", base=tmp_path)
