"""campaign.load: a result directory as an xarray Dataset and a tidy DataFrame, equal to its CSV."""

import csv
import math
import shutil

import numpy as np
import pytest

from boringbar.campaign import load
from boringbar.campaign.config import load_campaign
from boringbar.campaign.execute import run_campaign
from boringbar.campaign.load import PARAMETERS, VARIABLES
from boringbar.errors import InputError

CAMPAIGN = """name = "load twin"
seed = 3
[acquisition]
averages = 6
[[setup]]
number = 1
torques = [10, 30]
levels = [1, 4]
"""


@pytest.fixture(scope="module")
def twin_run(tmp_path_factory):
    """The quick demo's matrix (10, 30 N m x levels 1, 4) with 6 averages, run once."""
    tmp = tmp_path_factory.mktemp("load")
    (tmp / "c.toml").write_text(CAMPAIGN)
    run_campaign(load_campaign(tmp / "c.toml"), tmp / "out", workers=1)
    return tmp / "out"


def csv_rows(directory):
    with open(directory / "measurements.csv", newline="") as fh:
        return list(csv.DictReader(fh))


def same(cell: str, value) -> bool:
    """A CSV cell against a loaded value: "" is NaN, numbers exactly as written (repr)."""
    if cell == "":
        return isinstance(value, float) and math.isnan(value)
    if isinstance(value, str):
        return cell == value
    return float(cell) == float(value)


def assert_dataset_equals_csv(directory, ds, rows) -> None:
    dims = [name for column, (name, _) in PARAMETERS.items() if column in rows[0]]
    checked = 0
    for row in rows:
        at = {PARAMETERS[c][0]: type(ds[PARAMETERS[c][0]].item(0))(row[c]) if PARAMETERS[c][0] != "screw_size"
              else row[c] for c in PARAMETERS if c in row}
        at["mode"] = int(row["mode"])
        cell = ds.sel({k: v for k, v in at.items() if k in ds.dims})
        for k, v in at.items():              # squeezed parameters: scalar coordinates
            assert cell[k].item() == v
        assert int(cell["index"]) == int(row["index"]) and cell["source"].item() == row["source"]
        assert (directory / cell["frf"].item()).is_file()
        for name, (column, _, _) in VARIABLES.items():
            if column in row:
                assert same(row[column], float(cell[name])), (name, row[column], float(cell[name]))
                checked += 1
        assert bool(cell["identified"]) == (row["frequency_hz"] != "")
    assert dims and checked == len(rows) * len([v for v in VARIABLES.values() if v[0] in rows[0]])


def test_every_csv_value_equals_the_dataset_and_the_frame(twin_run):
    rows = csv_rows(twin_run)
    ds, df = load(twin_run)
    assert len(rows) == len(df) == 8 and list(df.columns) == list(rows[0]) + ["frf"]
    for row, (_, got) in zip(rows, df.iterrows()):
        for column, cell in row.items():
            assert same(cell, got[column]), (column, cell, got[column])
    assert_dataset_equals_csv(twin_run, ds, rows)
    assert dict(ds.sizes) == {"torque": 2, "level": 2, "mode": 2} and ds["setup"].item() == 1
    assert ds.frequency.attrs["units"] == "Hz" and ds.damping.attrs["units"] == "%"
    assert ds.torque.attrs["units"] == "N m" and ds.attrs["missing"] == 0
    full = load(twin_run, squeeze=False).dataset
    assert dict(full.sizes) == {"setup": 1, "torque": 2, "level": 2, "mode": 2}
    assert_dataset_equals_csv(twin_run, full, rows)
    # the frequencies differ from cell to cell: the selection above could not pass by accident
    assert np.unique(ds.frequency.values).size == 8


def test_trend_plot_in_two_lines(twin_run, tmp_path):
    from matplotlib.figure import Figure     # no pyplot: no backend, no window

    ds = load(twin_run).dataset
    fig = Figure()
    lines = ds.frequency.sel(mode=1).plot.line(x="torque", hue="level", ax=fig.subplots())
    assert len(lines) == 2
    np.testing.assert_array_equal(lines[0].get_xdata(), [10.0, 30.0])
    np.testing.assert_array_equal(lines[1].get_ydata(), ds.frequency.sel(mode=1, level=4).values)
    fig.savefig(tmp_path / "trend.png")
    assert (tmp_path / "trend.png").stat().st_size > 5000


def test_an_unfinished_run_loads_what_is_there_and_says_what_is_missing(twin_run, tmp_path):
    part = tmp_path / "part"
    shutil.copytree(twin_run, part)
    (part / "points" / "00002.json").unlink()                    # never finished
    (part / "frf" / "00003_setup1_30Nm_level1_twin.uff").write_bytes(b"damaged")
    with pytest.warns(UserWarning, match=r"2 of 4 measurements missing or damaged \(measurement 2, 3\)"):
        res = load(part)
    assert res.missing == (2, 3) and res.expected == 4 and not res.complete
    assert len(res.frame) == 4 and sorted(set(res.frame["index"])) == [0, 3]
    ds = res.dataset
    assert ds.frf.sel(torque=10.0, level=4).item() == "" and ds.index.sel(torque=10.0, level=4).item() == -1
    assert bool(ds.frequency.sel(torque=10.0, level=4).isnull().all())
    assert not bool(ds.identified.sel(torque=10.0, level=4).any()) and bool(ds.identified.sel(torque=30.0, level=4).all())


def test_not_a_campaign_directory_is_refused_by_name(tmp_path, twin_run):
    with pytest.raises(InputError, match="not a campaign result directory"):
        load(tmp_path)
    empty = tmp_path / "empty"
    shutil.copytree(twin_run, empty)
    shutil.rmtree(empty / "points")
    with pytest.raises(InputError, match=r"none of the 4 measurements .* is stored yet"):
        load(empty)
