"""Random bars on random supports for property tests (seeded, reproducible)."""

import numpy as np

from boringbar.beam.model import Bar, BeamModel, PointMass, Support


def random_model(rng: np.random.Generator) -> BeamModel:
    """A bar with 0-4 supports of random kind (springs soft to stiff) and 0-2 masses."""
    length = rng.uniform(0.1, 1.0)
    e = rng.uniform(50e9, 300e9)
    rho = rng.uniform(2000.0, 9000.0)
    area = 10 ** rng.uniform(-4, -2.3)
    ix = area**2 / (4 * np.pi) * rng.uniform(0.5, 2.0)
    bar = Bar(length, e, rho, area, ix, ix * rng.uniform(0.5, 0.999))
    ei_l3 = e * ix / length**3
    ei_l = e * ix / length
    n_sup = int(rng.integers(0, 5))
    stations = np.sort(rng.choice(np.linspace(0, 1, 41), size=n_sup, replace=False)) * length
    supports = []
    for z in stations:
        kind = rng.choice(["clamped", "pinned", "elastic", "elastic"])
        if kind == "elastic":
            k_t = 0.0 if rng.random() < 0.15 else ei_l3 * 10 ** rng.uniform(-2, 6)
            k_r = 0.0 if rng.random() < 0.3 else ei_l * 10 ** rng.uniform(-2, 4)
            supports.append(Support(float(z), "elastic", k_t, k_r))
        else:
            supports.append(Support(float(z), str(kind)))
    masses = [
        PointMass(float(rng.choice(np.linspace(0, 1, 41)) * length), rho * area * length * 10 ** rng.uniform(-3, 0))
        for _ in range(int(rng.integers(0, 3)))
    ]
    return BeamModel(bar, tuple(supports), tuple(masses))
