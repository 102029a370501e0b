"""Write the fuzzing seed corpus (run once from this folder; the files are kept in the repository).

Small valid files, so that random mutations often land in headers: ours (binary and ASCII, time,
FRF and coherence), pyuff 2.5.8's (binary complex FRF with its misstated byte count, ASCII single
time), and the TOML files of a beam model and a campaign.
"""

from pathlib import Path

import numpy as np
import pyuff

from boringbar.io.uff import coherence_functions, frf_functions, time_functions, write_uff
from boringbar.types import FRF, Dof, TimeData

here = Path(__file__).parent
rng = np.random.default_rng(10)
td = TimeData(rng.standard_normal((2, 24)), 1 / 1024, (Dof(6, -2), Dof(3, 2)), ("force", "acceleration"))
write_uff(here / "ours_time_binary.uff", time_functions(td), overwrite=True)
write_uff(here / "ours_time_ascii_single.uff", time_functions(td), binary=False, double=False, overwrite=True)
f = np.arange(0, 6.0, 0.5)
frf = FRF(f, rng.standard_normal((f.size, 2, 1)) + 1j * rng.standard_normal((f.size, 2, 1)), (Dof(1, 3), Dof(2, -2)),
          (Dof(6, -2),), "accelerance")
coh = coherence_functions(f, rng.uniform(0.5, 1, (f.size, 2)), frf.responses)
write_uff(here / "ours_frf_binary.uff", frf_functions(frf) + coh, overwrite=True)
write_uff(here / "ours_frf_ascii.uff", frf_functions(frf), binary=False, overwrite=True)


def pyuff_set(func_type, rsp, x, data, binary, ord_type):
    return {"type": 58, "binary": binary, "func_type": func_type, "rsp_node": rsp.node, "rsp_dir": rsp.direction,
            "ref_node": 6, "ref_dir": -2, "ord_data_type": ord_type, "abscissa_spacing": 1, "x": x, "data": data,
            "abscissa_spec_data_type": 18 if func_type == 4 else 17, "ordinate_spec_data_type": 12,
            "orddenom_spec_data_type": 13 if func_type == 4 else 0}


for name, sets in {
    "pyuff_frf_binary.uff": [pyuff_set(4, r, f, frf.values[:, p, 0], 1, 6) for p, r in enumerate(frf.responses)],
    "pyuff_time_ascii_single.uff": [pyuff_set(1, r, np.arange(24) / 1024, td.data[k], 0, 2)
                                    for k, r in enumerate(td.dofs)],
}.items():
    (here / name).unlink(missing_ok=True)
    pyuff.UFF(str(here / name)).write_sets(sets, mode="add", force_double=False)
