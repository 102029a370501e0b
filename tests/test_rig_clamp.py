"""The twin's clamp joint calibrated to setup 1 (Tables 3.2 and 3.7, level 1)."""

import numpy as np

from boringbar import reference
from boringbar.rig.clamp import SETUP_1, comparison


def test_setup_1_frequencies_and_angles_at_level_1():
    rows = comparison(SETUP_1)
    for row in rows:
        f, ft = np.array(row["frequency_hz"]), np.array(row["report_frequency_hz"])
        assert np.all(np.abs(f / ft - 1) < 0.015), row          # issue bar: 1.5 %
        d = (np.array(row["angle_deg"]) - np.array(row["report_angle_deg"]) + 90) % 180 - 90
        assert np.all(np.abs(d) < 5.0), row                     # issue bar: 5 degrees
    # stiffening with torque, saturating: 30 N m adds less than 10 N m -> 15 N m
    f1 = [row["frequency_hz"][0] for row in rows]
    assert f1[1] - f1[0] > f1[4] - f1[3] > 0
    assert len(rows) == len(reference.TORQUES)


def test_rig_calibrate_command_reproduces_the_stored_fit(capsys):
    import json

    from boringbar.cli import main

    assert main(["rig", "calibrate", "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    p = data["parameters"]
    np.testing.assert_allclose([p["kt"], p["kr_major"], p["kr_minor"], p["preload_half"]],
                               [SETUP_1.kt, SETUP_1.kr_major, SETUP_1.kr_minor, SETUP_1.preload_half], rtol=0.02)
    assert len(data["comparison"]) == 5
