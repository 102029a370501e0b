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


@pytest.fixture(scope="session")
def data_dir() -> Path:
    """tests/data: the small files the tests read, vendored with their source (README.md there)."""
    return Path(__file__).resolve().parent / "data"
