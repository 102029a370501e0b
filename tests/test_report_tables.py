"""Acceptance: the report's analytical frequency tables (3.11-3.13), every entry within 0.05 Hz."""

import numpy as np
import pytest

from boringbar import reference
from boringbar.beam.solver import natural_modes
from boringbar.presets import beam_preset

CASES = [
    (table, preset, direction, published)
    for table, presets in reference.FREQUENCY_TABLES.items()
    for preset, directions in presets.items()
    for direction, published in directions.items()
]


@pytest.mark.parametrize("table, preset, direction, published", CASES,
                         ids=[f"{t}-{p}-{d}" for t, p, d, _ in CASES])
def test_frequency_table(table, preset, direction, published):
    got = natural_modes(beam_preset(preset), direction, 3).frequencies_hz
    np.testing.assert_allclose(got, published, atol=0.05, rtol=0)
