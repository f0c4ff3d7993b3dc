"""The command line at the speed of the API (issue 16, item 6): whole-command rows for bench.py.

Every row times the whole command a user runs (a subprocess: start-up, parsing, the sweep and
the writer, output to a pipe or /dev/null). The memory rows run a sweep at n/10 and n in a child
that reports its peak resident set (VmHWM): streaming means it does not grow with n. The
other sweeps (psd, frf, joint, spectrum) are run at 10^3 and 10^4 speeds of the issue's
``1:2:10000000`` range (spectrum: 10^5 and 10^6 wavenumbers): constant memory and their rate, from
which the time of 10^7 is extrapolated (printed, not claimed as run).
"""

from __future__ import annotations

import io
import json
import math
import resource
import statistics
import subprocess
import sys
import time
from pathlib import Path

WRDYN = str(Path(sys.executable).with_name("wrdyn"))

# A child that runs one command with stdout to /dev/null and prints its wall time and VmHWM [KiB].
CHILD = """
import os, sys, time
t0 = time.perf_counter()
from wrdyn.cli import main
sys.stdout = open(os.devnull, "w")
status = main(sys.argv[1:])
el = time.perf_counter() - t0
peak = next(float(l.split()[1]) for l in open("/proc/self/status") if l.startswith("VmHWM:"))
print(el, peak, status, file=sys.stderr)
"""


def _child(argv: list[str]) -> tuple[float, float]:
    """(wall time [s] inside the child after interpreter start, peak RSS [KiB]) of one command."""
    out = subprocess.run([sys.executable, "-c", CHILD, *argv], capture_output=True, text=True, check=True)
    el, peak, status = out.stderr.split()[-3:]
    if status != "0":
        raise RuntimeError(f"wrdyn {' '.join(argv)} exited {status}")
    return float(el), float(peak)


def _whole_command(argv: list[str], repeats: int) -> tuple[float, float, bytes]:
    """Median wall time [s] and CPU time [s] of ``wrdyn argv`` as a subprocess; its last output."""
    walls, cpus, out = [], [], b""
    for _ in range(repeats):
        before = resource.getrusage(resource.RUSAGE_CHILDREN)
        t0 = time.perf_counter()
        out = subprocess.run([WRDYN, *argv], check=True, capture_output=True).stdout
        walls.append(time.perf_counter() - t0)
        after = resource.getrusage(resource.RUSAGE_CHILDREN)
        cpus.append(after.ru_utime - before.ru_utime + after.ru_stime - before.ru_stime)
    return statistics.median(walls), statistics.median(cpus), out


def _old_emit_seconds(n: int) -> float:
    """The writer before issue 16 (a dict per case, json.dump with indent=1), in process, on n cases."""
    import numpy as np

    from wrdyn.cli.options import spectrum_keys
    from wrdyn.frequency import force_mean_square
    from wrdyn.models import Model
    from wrdyn.spectra import get_spectrum

    spec, kmh = get_spectrum("high"), np.linspace(1.0, 300.0, n)
    ms = force_mean_square(Model("wheel_track", c_t=89442.71909999159), kmh / 3.6, spec)
    t0 = time.perf_counter()
    cases = [
        {
            "m_w_kg": 2000.0,
            "k_t_N_per_m": 1e8,
            "zeta": 0.1,
            "c_t_N_s_per_m": 89442.71909999159,
            "m_t_kg": 0.0,
            "speed_kmh": float(k),
            "speed_m_per_s": float(k) / 3.6,
            **spectrum_keys(spec),
            "f_min_Hz": 0.0,
            "f_max_Hz": 100.0,
            "mean_square_force_N2": float(m),
            "rms_force_N": math.sqrt(max(float(m), 0.0)),
        }
        for k, m in zip(kmh, ms, strict=True)
    ]
    json.dump({"cases": cases}, io.StringIO(), indent=1)
    return time.perf_counter() - t0


def _strict_cases(text: bytes) -> int:
    def refuse(token):
        raise ValueError(f"non-strict JSON token {token}")

    return len(json.loads(text, parse_constant=refuse)["cases"])


def bench_rms_command(Row, n: int, repeats: int):
    """``wrdyn rms --speed-kmh 1:300:n --json``: the whole command against the 1 s target."""
    argv = ["rms", "--speed-kmh", f"1:300:{n}", "--json"]
    wall, cpu, out = _whole_command(argv, repeats)
    row = Row(
        f"wrdyn {' '.join(argv)} (whole command)",
        f"{n:.0e} cases",
        wall,
        baseline="the old writer: a dict per case + json.dump(indent=1), in process, writer only",
        baseline_median_s=_old_emit_seconds(n),
        target="< 1 s" if n >= 10**5 else "(CI size: no target)",
        passed=wall < 1.0 if n >= 10**5 else None,
        checks={"cpu_s": cpu, "output_MB": len(out) / 1e6, "cases_strict_json": _strict_cases(out)},
    )
    row.items_per_s = n / wall
    row.speedup = row.baseline_median_s / wall
    return row


def bench_rms_memory(Row, n: int, memory_checks, formats=("json", "csv")):
    """``wrdyn rms --speed-kmh 1:2:n --format F`` to /dev/null at n/10 and n: fixed memory."""
    rows = []
    for fmt in formats:
        argv = ["rms", "--speed-kmh", f"1:2:{n}", "--format", fmt]
        _, small = _child(["rms", "--speed-kmh", f"1:2:{n // 10}", "--format", fmt])
        el, rss = _child(argv)
        checks, ok = memory_checks(small, rss, n)
        row = Row(f"wrdyn {' '.join(argv)} > /dev/null", f"{n:.0e} cases", el, target="memory not O(n)")
        row.checks, row.passed, row.items_per_s = checks, ok, n / el
        rows.append(row)
    return rows


def bench_other_sweeps(Row, memory_checks, n_small: int = 1000, n: int = 10000):
    """psd, frf, joint, spectrum over the issue's 1:2:10000000 grid, run on its first n values."""
    rows = []
    commands = {
        "psd": ["psd", "--speed-kmh"],
        "frf": ["frf", "--points", "21", "--speed-kmh"],
        "joint": ["joint", "--speed-kmh"],
        "spectrum": ["spectrum", "--speed-kmh", "100", "--wavenumber-rad-m"],
    }
    for name, head in commands.items():
        # spectrum evaluates blocks of 65536 wavenumbers: both sizes hold a full block, else the
        # smaller run's smaller block reads as growth (it did: 50.7 B/case at 1e4 -> 1e5)
        big, small = (100 * n, 100 * n_small) if name == "spectrum" else (n, n_small)
        grid = lambda k: f"1:2:{k}"  # noqa: E731 (the issue's range, at k values)
        _, rss_small = _child([*head, grid(small), "--format", "jsonl"])
        el, rss = _child([*head, grid(big), "--format", "jsonl"])
        checks, _ = memory_checks(rss_small, rss, big)
        ok = checks["growth_bytes_per_item"] < 50  # a case held would cost ~1-2 KiB (its dict)
        checks["extrapolated_s_for_1e7"] = el / big * 1e7
        row = Row(f"wrdyn {name} sweep, streamed (jsonl)", f"{big:.0e} cases", el)
        row.target = "< 50 B/case growth"
        row.checks, row.passed, row.items_per_s = checks, ok, big / el
        rows.append(row)
    return rows


def compare_rms(other_src: str, n: int = 10**5, runs: int = 9) -> dict[str, dict[str, float]]:
    """``wrdyn rms --speed-kmh 1:300:n --json`` of this tree against another tree's ``src``.

    Alternating runs of ``python -m wrdyn`` with the same interpreter, the other tree first on
    ``PYTHONPATH``: on a loaded machine the ratio of the CPU times is what can be compared. Both
    outputs must hold the same cases, keys and values (since the JSON columns are padded with
    spaces the bytes differ from a tree before that: ``max_rel_diff`` must be empty).
    """
    report = compare_command(other_src, ["rms", "--speed-kmh", f"1:300:{n}", "--json"], runs, identical=False)
    if report.get("max_rel_diff"):
        raise RuntimeError(f"the two trees write different values: {report['max_rel_diff']}")
    return report


def compare_command(other_src: str, argv: list[str], runs: int, identical: bool = True) -> dict:
    """``wrdyn argv`` (a ``--json`` sweep) of this tree against another tree's ``src``, as
    :func:`compare_rms`. With ``identical=False`` the outputs need only the same cases and keys;
    the largest relative difference of each numeric key is reported (``max_rel_diff``)."""
    import os

    argv = [sys.executable, "-m", "wrdyn", *argv]
    envs = {"other": {**os.environ, "PYTHONPATH": other_src}, "this": dict(os.environ)}
    walls: dict[str, list[float]] = {k: [] for k in envs}
    cpus: dict[str, list[float]] = {k: [] for k in envs}
    outs: dict[str, bytes] = {}
    for _ in range(runs):
        for name, env in envs.items():
            before = resource.getrusage(resource.RUSAGE_CHILDREN)
            t0 = time.perf_counter()
            outs[name] = subprocess.run(argv, check=True, capture_output=True, env=env).stdout
            walls[name].append(time.perf_counter() - t0)
            after = resource.getrusage(resource.RUSAGE_CHILDREN)
            cpus[name].append(after.ru_utime - before.ru_utime + after.ru_stime - before.ru_stime)
    report: dict = {
        k: {
            "wall_median_s": statistics.median(walls[k]),
            "wall_min_s": min(walls[k]),
            "cpu_median_s": statistics.median(cpus[k]),
            "cpu_min_s": min(cpus[k]),
        }
        for k in envs
    }
    if outs["other"] == outs["this"]:
        report["identical"] = True
    elif identical:
        raise RuntimeError("the two trees write different output")
    else:
        report["identical"] = False
        report["max_rel_diff"] = _max_rel_diff(outs["other"], outs["this"])
    return report


def _max_rel_diff(a: bytes, b: bytes) -> dict[str, float]:
    """The largest ``|x - y| / |x|`` of each numeric key over the cases of two ``--json`` outputs."""
    ca, cb = json.loads(a)["cases"], json.loads(b)["cases"]
    if len(ca) != len(cb) or any(list(x) != list(y) for x, y in zip(ca, cb, strict=True)):
        raise RuntimeError("the two trees write different cases or keys")
    worst: dict[str, float] = {}
    for x, y in zip(ca, cb, strict=True):
        for k, v in x.items():
            if isinstance(v, float) and v != y[k]:
                worst[k] = max(worst.get(k, 0.0), abs(v - y[k]) / abs(v))
            elif not isinstance(v, float) and v != y[k]:
                raise RuntimeError(f"{k}: {v!r} against {y[k]!r}")
    return worst


if __name__ == "__main__":
    # python scripts/bench_cli.py OTHER_TREE/src [RUNS]: this tree's rms sweep against another's;
    # python scripts/bench_cli.py OTHER_TREE/src RUNS wrdyn ARGS...: any --json sweep, same cases
    runs = int(sys.argv[2]) if len(sys.argv) > 2 else 9
    if len(sys.argv) > 3 and sys.argv[3] == "wrdyn":
        result = compare_command(sys.argv[1], sys.argv[4:], runs, identical=False)
    else:
        result = compare_rms(sys.argv[1], runs=runs)
    print(json.dumps(result, indent=1))
