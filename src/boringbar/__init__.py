"""boringbar: dynamics of boring bars in their clamping houses.

The public API, re-exported from the modules that own it.
"""

from .beam.fe import FiniteElementModel
from .beam.model import Bar, BeamModel, PointMass, Support
from .beam.solver import BeamModes, DynamicStiffnessSolver, natural_modes
from .clamping.house import ClampingHouse, clamped_bar, house_supports
from .clamping.preload import preload
from .clamping.stiffness import ScrewSpring, plane_stiffness
from .clamping.threads import SCREW_SIZES, thread
from .errors import BoringBarError, ConvergenceError, InputError
from .presets import BEAM_PRESETS, STANDARD_BAR, beam_preset

__version__ = "0.1.0"

__all__ = [
    "BEAM_PRESETS", "Bar", "BeamModel", "BeamModes", "BoringBarError", "ClampingHouse", "ConvergenceError",
    "DynamicStiffnessSolver", "FiniteElementModel", "InputError", "PointMass", "SCREW_SIZES", "STANDARD_BAR",
    "ScrewSpring", "Support", "beam_preset", "clamped_bar", "house_supports", "natural_modes", "plane_stiffness",
    "preload", "thread",
]
