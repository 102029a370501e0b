import numpy as np
import pytest

from boringbar.beam.model import Bar


@pytest.fixture
def rng():
    return np.random.default_rng(20070301)


@pytest.fixture
def unit_bar():
    """A bar with EI = rho A = L = 1 in SI units: w2 equals omega^2."""
    return Bar(length=1.0, youngs_modulus=1.0, density=1.0, area=1.0, Ix=1.0, Iy=0.5)
