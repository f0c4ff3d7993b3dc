"""The measured route's start-up (issue 14): `wrdyn profile`, `wrdyn assess` and `wrdyn.assess`
import none of scipy's heavy subpackages (scipy.signal alone costs 2-2.5 s with scipy.stats).

One child process runs the three routes in turn and reports, after each, the scipy subpackages
that have appeared, so a later import that brings the cost back fails here by name.
"""

import json
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
PROFILE = str(ROOT / "examples" / "measured_profile.csv")
SECTIONS = str(ROOT / "examples" / "recordings" / "sections.csv")
RAMP = str(ROOT / "examples" / "recordings" / "ramp.csv")

#: Not on the measured route (scipy.linalg is: the exact discretisation's expm).
HEAVY = ("scipy.signal", "scipy.stats", "scipy.optimize", "scipy.interpolate", "scipy.integrate")

CHILD = """
import contextlib, io, json, sys
HEAVY = {heavy!r}
seen = {{}}

def check(name):
    seen[name] = [m for m in HEAVY if m in sys.modules]

def cli(*argv):
    from wrdyn.cli import main
    with contextlib.redirect_stdout(io.StringIO()), contextlib.redirect_stderr(io.StringIO()) as err:
        status = main(list(argv))
    assert status == 0, (argv, status, err.getvalue())

cli("profile", {profile!r}, "--speed-kmh", "120")
check("wrdyn profile, one speed")
cli("assess", {sections!r}, "--speed-kmh", "120", "--scheduler", "in-process", "--quiet")
check("wrdyn assess, one speed")
cli("assess", {ramp!r}, "--scheduler", "in-process", "--quiet")
check("wrdyn assess, the speed column (varying)")
cli("assess", {near!r}, "--scheduler", "in-process", "--quiet")
check("wrdyn assess, a speed column of one rounded speed (run by run)")
from wrdyn.assess import PAPER_VEHICLE, InProcessScheduler, assess_files
rows, rejected = assess_files([{sections!r}], InProcessScheduler(), [PAPER_VEHICLE], [80.0], 100.0)
assert rows and rejected == 0
check("wrdyn.assess.assess_files")
print(json.dumps(seen))
"""


def _near_constant_speed(path: Path) -> str:
    """A recording whose speed column varies by 0.01 km/h: one speed after rounding to 0.1 km/h."""
    lines = ["position_m,irregularity_mm,speed_kmh"]
    lines += [f"{0.25 * i:.2f},{(i % 7) * 0.3:.1f},{120.0 + 0.01 * (i % 2):.2f}" for i in range(401)]
    path.write_text("\n".join(lines) + "\n")
    return str(path)


def test_measured_route_imports_no_heavy_scipy(tmp_path):
    near = _near_constant_speed(tmp_path / "near.csv")
    code = CHILD.format(heavy=HEAVY, profile=PROFILE, sections=SECTIONS, ramp=RAMP, near=near)
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd=ROOT)
    assert out.returncode == 0, out.stderr
    seen = json.loads(out.stdout.strip().splitlines()[-1])
    assert len(seen) == 5
    assert all(not mods for mods in seen.values()), seen
