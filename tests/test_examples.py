"""Every script in examples/ runs headless and writes its figure."""

import os
import pathlib
import subprocess
import sys

import pytest

EXAMPLES = sorted((pathlib.Path(__file__).parent.parent / "examples").glob("*.py"))


@pytest.mark.parametrize("script", EXAMPLES, ids=lambda p: p.name)
def test_example_runs_and_saves_its_figure(script, tmp_path):
    result = subprocess.run([sys.executable, str(script), str(tmp_path)], capture_output=True,
                            text=True, check=False, env={**os.environ, "MPLBACKEND": "Agg"})
    assert result.returncode == 0, result.stderr
    assert list(tmp_path.glob("*.png"))


def test_there_are_examples():
    assert EXAMPLES


def _run(name, tmp_path):
    script = next(p for p in EXAMPLES if p.name == name)
    result = subprocess.run([sys.executable, str(script), str(tmp_path)], capture_output=True,
                            text=True, check=True, env={**os.environ, "MPLBACKEND": "Agg"})
    return result.stdout


def test_fig9_states_what_is_and_is_not_reproduced(tmp_path):
    """The shares printed by the script, against the same shares computed here."""
    import numpy as np

    import pt_active_mount as pam
    system = pam.example("park-singh-active")
    f = np.linspace(1.0, 50.0, 491)
    off = pam.harmonic_response(system, f).magnitude("rx")
    out_of_phase = pam.harmonic_response(system, f, commands={"m1": (1.5e-3, 180.0)})
    in_phase = pam.harmonic_response(system, f, commands={"m1": (1.0e-3, 0.0)})
    reduced = 100 * np.mean(out_of_phase.magnitude("rx") < off)
    amplified = 100 * np.mean(in_phase.magnitude("rx") > off)
    assert 70 < reduced < 100 and 70 < amplified < 100  # the trends, not "overall"
    text = _run("fig09_actuator_cases.py", tmp_path)
    assert (f"out of phase reduces the roll over the whole band -> NOT reproduced over the "
            f"whole band: reduced over {reduced:.0f} % of 1-50 Hz") in text
    assert f"in phase amplifies the roll -> reproduced in part: amplified over {amplified:.0f} %" \
        in text


def test_fig10_says_its_claim_is_not_reproduced(tmp_path):
    import dataclasses

    import numpy as np

    import pt_active_mount as pam
    base = pam.example("park-singh-active")
    f = np.linspace(1.0, 50.0, 491)
    command = {"m1": (1.5e-3, 180.0)}
    vertical = pam.harmonic_response(base, f, commands=command).magnitude("rx")
    text = _run("fig10_orientation.py", tmp_path)
    for phi in (30.0, -30.0):
        m1 = dataclasses.replace(base.mounts[0], angles_deg=(phi, 0.0, 0.0))
        tilted = pam.harmonic_response(base.replace(mounts=[m1, *base.mounts[1:]]), f,
                                       commands=command).magnitude("rx")
        share = 100 * np.mean(vertical < tilted)
        assert share < 100 and np.sqrt(np.mean(vertical ** 2)) > np.sqrt(np.mean(tilted ** 2))
        assert f"phi = {phi:+g} deg: the vertical mount gives less roll over {share:.0f} %" in text
    assert "-> NOT reproduced for either lean direction" in text


def test_road_shake_absorber_against_the_rubber_bounce(tmp_path):
    """The printed rubber bounce peak is the analytic-free witness: recomputed here directly."""
    import re

    import numpy as np

    import pt_active_mount as pam
    text = _run("road_shake.py", tmp_path)
    rubber = pam.example("park-singh-passive")
    f = np.linspace(2.0, 40.0, 1901)
    z = pam.base_transmissibility(rubber, f, ["xb_z"], ["z"], method="direct").frdata[0, 0]
    assert f"bounce peak {np.abs(z).max():6.2f} mm per mm of road at {f[np.argmax(np.abs(z))]:5.2f}" \
        in text
    reduction = float(re.search(r"lowers the bounce peak by ([\d.]+) dB", text)[1])
    assert reduction > 20.0


def test_flexible_body_example_numbers_are_the_apis(tmp_path):
    import sys

    import numpy as np

    import pt_active_mount as pam
    sys.path.insert(0, str(EXAMPLES[0].parent))
    from flexible_body import vehicle_body
    system = pam.example("park-singh-active").replace(receiver=vehicle_body())
    f = np.linspace(5.0, 50.0, 451)
    off = pam.harmonic_response(system, f).acceleration_db("b_seat_rail_z")
    text = _run("flexible_body.py", tmp_path)
    assert (f"actuator off                  : seat rail cancelled over   0 % of the band, "
            f"elsewhere median {np.median(off):6.1f} dB, peak {off.max():5.1f} dB") in text
    design = pam.design_actuator(system, f, targets=["b_seat_rail_z"], stroke_limit=2e-3)
    share = 100 * np.mean(design.cancelled("b_seat_rail_z"))
    assert f"designed against b_seat_rail_z: seat rail cancelled over {share:3.0f} %" in text
    assert "body_mode1" in text and "receiver" in text
