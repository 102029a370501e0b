import os
from pathlib import Path

import numpy as np
import pytest

from boringbar.beam.model import Bar

# --doctest-modules imports every module it collects: the scripts that made the vendored
# data (tests/data/*/*.py) must not run and rewrite it
collect_ignore_glob = ["data/*"]


@pytest.fixture
def rng():
    return np.random.default_rng(20070301)


@pytest.fixture
def unit_bar():
    """A bar with EI = rho A = L = 1 in SI units: w2 equals omega^2."""
    return Bar(length=1.0, youngs_modulus=1.0, density=1.0, area=1.0, Ix=1.0, Iy=0.5)


def peer_data_dir() -> Path | None:
    """../shared/peer-data beside the repository (or $BORINGBAR_PEER_DATA)."""
    env = os.environ.get("BORINGBAR_PEER_DATA")
    path = Path(env) if env else Path(__file__).resolve().parents[2] / "shared" / "peer-data"
    return path if path.is_dir() else None


@pytest.fixture(scope="session")
def peer_data() -> Path:
    """The peer-data folder. Missing: a skip on a workstation, a failure in CI."""
    path = peer_data_dir()
    if path is None:
        if os.environ.get("CI"):
            pytest.fail("peer data not found beside the repository (../shared/peer-data) in CI")
        pytest.skip("peer data not present (../shared/peer-data)")
    return path


@pytest.fixture(scope="session")
def data_dir() -> Path:
    """tests/data: the small files the tests read, vendored with their source (README.md there)."""
    return Path(__file__).resolve().parent / "data"
