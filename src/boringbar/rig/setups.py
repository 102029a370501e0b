"""The report's setups (Table 3.1) as calibrated clamp models of the twin."""

from __future__ import annotations

from dataclasses import dataclass

from .clamp import SETUP_1, ClampModel


@dataclass(frozen=True)
class Setup:
    number: int
    bar: str
    screws: str
    tightened_first_from: str
    clamp: ClampModel


SETUPS = {
    1: Setup(1, "standard", "four M8", "top", SETUP_1),
}
