"""Start-up of the short commands (issue 14): wall and CPU time of whole commands, what they import.

Every row times the whole command a user runs, as a subprocess (interpreter start, imports, the
run, the writer; output to a pipe): best and median of ``--repeats`` runs after one warm-up run
(which also fills numba's cache in a fresh tree), CPU from ``resource.getrusage(RUSAGE_CHILDREN)``
(user + system, like ``/usr/bin/time``). Then the ``-X importtime`` entries of ``wrdyn profile``
(the largest cumulative times at the top two levels, and the heavy packages by name) and
numba's own per-process cost (its import, the target initialisation at the first cached-kernel
load, each kernel's load).

Python's bytecode cache is allowed in the children (``PYTHONDONTWRITEBYTECODE`` removed, so the
warm-up run writes ``__pycache__`` and later runs load it, as in a user's installation);
``--no-bytecode`` keeps the environment's setting (where it is set, every run compiles wrdyn's
~60 modules from source: 0.2-0.3 s more here).

``--src DIR`` measures another tree's ``src`` (e.g. an export of main: ``git archive main | tar
-x -C /tmp/main``) with this interpreter, its examples from ``DIR/..``; the 1-minute load average
is printed before and after, since the 2 cores are shared.

    python scripts/bench_startup.py [--repeats 7] [--src /tmp/main/src]
"""

from __future__ import annotations

import argparse
import os
import resource
import statistics
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]

#: The commands (arguments of ``wrdyn``), examples relative to the tree's root.
COMMANDS = {
    "profile": ["profile", "examples/measured_profile.csv", "--speed-kmh", "120"],
    "assess": [
        "assess",
        "examples/recordings/sections.csv",
        "--speed-kmh",
        "120",
        "--scheduler",
        "in-process",
        "--quiet",
    ],
    "rms": ["rms", "--speed-kmh", "100"],
}

#: Reported by name in the import times wherever they appear.
HEAVY = (
    "numpy",
    "scipy.linalg",
    "scipy.signal",
    "scipy.stats",
    "scipy.optimize",
    "scipy.interpolate",
    "scipy.integrate",
    "pyarrow",
    "numba",
    "wrdyn.timedomain.kernel",
)

# numba's cost in a child: import, target initialisation, the first (cached) load of each kernel.
NUMBA_CHILD = """
import time
import numpy as np
import scipy.linalg
import wrdyn.timedomain
t = time.perf_counter(); import numba; t_import = time.perf_counter() - t
from wrdyn.timedomain import kernel
from numba.core.registry import cpu_target
t = time.perf_counter(); cpu_target.target_context.refresh(); t_init = time.perf_counter() - t
x = np.linspace(0.0, 1.0, 1000)
sos = np.array([[1.0, 2.0, 1.0, 1.0, -1.8, 0.81]])
loads = []
for name, call in (
    ("sos_filter", lambda: kernel.sos_filter(sos, x, np.zeros((1, 2)))),
    ("cubic_coefficients", lambda: kernel.cubic_coefficients(x, 0.1)),
    ("tails", lambda: kernel.tails(x, 3, 3)),
):
    t = time.perf_counter(); call(); loads.append(time.perf_counter() - t)
print(t_import, t_init, *loads)
"""


def _env(src: Path | None, bytecode: bool) -> dict[str, str]:
    env = dict(os.environ)
    if bytecode:
        env.pop("PYTHONDONTWRITEBYTECODE", None)
    if src is not None:
        env["PYTHONPATH"] = str(src) + os.pathsep + env.get("PYTHONPATH", "")
    return env


def _load() -> str:
    return " ".join(f"{v:.2f}" for v in os.getloadavg())


def whole_command(argv: list[str], repeats: int, cwd: Path, env: dict) -> tuple[list[float], list[float]]:
    """Wall and CPU times [s] of ``python -m wrdyn argv`` (one warm-up run first, not counted)."""
    cmd = [sys.executable, "-m", "wrdyn", *argv]
    subprocess.run(cmd, check=True, capture_output=True, cwd=cwd, env=env)
    walls, cpus = [], []
    for _ in range(repeats):
        before = resource.getrusage(resource.RUSAGE_CHILDREN)
        t0 = time.perf_counter()
        subprocess.run(cmd, check=True, capture_output=True, cwd=cwd, env=env)
        walls.append(time.perf_counter() - t0)
        after = resource.getrusage(resource.RUSAGE_CHILDREN)
        cpus.append(after.ru_utime - before.ru_utime + after.ru_stime - before.ru_stime)
    return walls, cpus


def import_times(argv: list[str], cwd: Path, env: dict) -> list[tuple[int, int, int, str]]:
    """``(self [us], cumulative [us], depth, module)`` of every import of ``python -X importtime``."""
    cmd = [sys.executable, "-X", "importtime", "-m", "wrdyn", *argv]
    err = subprocess.run(cmd, check=True, capture_output=True, text=True, cwd=cwd, env=env).stderr
    rows = []
    for line in err.splitlines():
        if not line.startswith("import time:") or "self [us]" in line:
            continue
        self_us, cum_us, name = line[len("import time:") :].split("|")
        depth = (len(name) - len(name.lstrip()) - 1) // 2
        rows.append((int(self_us), int(cum_us), depth, name.strip()))
    return rows


def _importtime_report(rows, top: int) -> None:
    print(f"  top {top} cumulative (levels 0-1):")
    for _, cum, depth, name in sorted((r for r in rows if r[2] <= 1), key=lambda r: -r[1])[:top]:
        print(f"    {cum / 1e3:8.1f} ms  {'  ' * depth}{name}")
    seen = {name: cum for _, cum, _, name in rows}
    print(
        "  heavy packages (cumulative, where imported): "
        + ", ".join(f"{m} {seen[m] / 1e3:.0f} ms" if m in seen else f"{m} -" for m in HEAVY)
    )


def _row(name: str, walls: list[float], cpus: list[float]) -> None:
    print(
        f"| {name} | {min(walls):.2f} | {statistics.median(walls):.2f} | {min(cpus):.2f} | "
        f"{statistics.median(cpus):.2f} |"
    )


def _child_output(code: str, env: dict, cwd) -> str:
    """What ``python -c code`` prints, run in ``cwd`` with ``env``."""
    return subprocess.run(
        [sys.executable, "-c", code], check=True, capture_output=True, text=True, env=env, cwd=cwd
    ).stdout


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeats", type=int, default=7)
    ap.add_argument(
        "--src", type=Path, default=None, help="the src directory to measure (default: this tree's)"
    )
    ap.add_argument("--top", type=int, default=12, help="import-time entries shown")
    ap.add_argument(
        "--no-bytecode", action="store_true", help="keep PYTHONDONTWRITEBYTECODE (compile from source)"
    )
    args = ap.parse_args()
    src = args.src.resolve() if args.src else None
    cwd = src.parent if src else ROOT
    env = _env(src, bytecode=not args.no_bytecode)
    where = _child_output("import wrdyn; print(wrdyn.__file__)", env, cwd).strip()
    cache = "no bytecode cache" if env.get("PYTHONDONTWRITEBYTECODE") else "bytecode cache on"
    stamp = time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime())
    print(f"wrdyn from {where}; {cache}; load average {_load()}; {stamp}")
    print(f"\nwhole commands, {args.repeats} runs after a warm-up [s]\n")
    print("| command | wall best | wall median | CPU best | CPU median |\n|---|---|---|---|---|")
    for argv in COMMANDS.values():
        _row(f"`wrdyn {' '.join(argv)}`", *whole_command(argv, args.repeats, cwd, env))
    print(f"\n-X importtime, wrdyn {' '.join(COMMANDS['profile'])}")
    _importtime_report(import_times(COMMANDS["profile"], cwd, env), args.top)
    runs = [[float(v) for v in _child_output(NUMBA_CHILD, env, cwd).split()] for _ in range(args.repeats)]
    med = [statistics.median(c) for c in zip(*runs, strict=True)]
    print(
        f"\nnumba per process (median of {args.repeats}): import {med[0]:.3f} s, target initialisation "
        f"{med[1]:.3f} s, kernel loads from the cache: sos_filter {med[2] * 1e3:.0f} ms, "
        f"cubic_coefficients {med[3] * 1e3:.0f} ms, tails {med[4] * 1e3:.0f} ms"
    )
    print(f"load average after: {_load()}")


if __name__ == "__main__":
    main()
