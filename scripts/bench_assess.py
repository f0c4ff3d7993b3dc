"""Benchmark of ``wrdyn assess`` at network scale: a synthetic network on a local Dask cluster.

The network is ``--km`` of track cut into ``--section-km`` sections, each a seeded random profile
(the paper's high-quality German spectrum, wavelengths 0.5-300 m) on a ``--step-m`` grid. Each
section is GENERATED ON THE WORKER from its seed (the network is never materialised) and assessed
for 3 vehicles x 3 speeds in chunks of ``--chunk-m``. Reports grid and computation samples per
second and the peak resident memory of each worker, which is bounded by the section and chunk
lengths, not by the network length (compare two --km).

    python scripts/bench_assess.py --km 20            # quick
    python scripts/bench_assess.py --km 2000          # the issue's network
    python scripts/bench_assess.py --compute          # compute ms per km-case of each model

``--compute`` runs one ``--compute-km`` section in this process (no Dask, no file reading) for each
model at the three speeds (BLAS pinned to one thread, as in every file task), and reports the best
of ``--repeat`` runs (after one warm-up call, timed as ``first_call_s``: it loads the compiled
kernels from numba's cache, or compiles them in a fresh installation) as wall and CPU ms per
km-case (one km for one vehicle at one speed; CPU time because the machine is shared) and the
projection for 100 000 km x 9 vehicle-speed cases on this machine's cores (``os.cpu_count()``),
assuming the cases spread evenly over the cores.
    python scripts/bench_assess.py --parse-only       # parse ms/km of the recording reader
    python scripts/bench_assess.py --files 200        # the whole per-file path, 200 files of 1 km

The parse figures time the whole reader path a user runs (``read_sections``: the file read by
pyarrow, the columns and units found, the checks, the resampling) on a 50 km recording at 0.25 m
in four spellings: plain, semicolons with decimal commas and km chainage, a section column with
two channels (per km of track, and per km of one channel), and columns aligned by runs of spaces
(whitespace-delimited; also its two steps alone: the marking of the delimiters and pyarrow on the
marked bytes); best of ``--parse-repeat``, wall and CPU time, with the 1-minute load average
before and after.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import sys
import time

from wrdyn.assess import (
    PAPER_VEHICLE,
    SyntheticSectionTask,
    Vehicle,
    assess_section,
    run_plan,
    synthetic_section,
)
from wrdyn.assess.run import one_thread
from wrdyn.assess.scheduler import open_scheduler

VEHICLES = (
    PAPER_VEHICLE,  # 2000 kg wheelset, 1e8 N/m, zeta 0.1
    Vehicle("heavy-wheelset", values=(("m_w", 2600.0),)),
    Vehicle("soft-track", values=(("k_t", 6.0e7), ("c_t", 6.0e4))),
)


COMPUTE_MODELS = ("wheel_track", "primary_suspension", "wheel_rail_contact")
PROJECTION_KM, PROJECTION_CASES = 100_000.0, 9


def compute_figures(km: float, step_m: float, speeds: list[float], repeat: int, chunk_m: float) -> dict:
    """Compute ms per km-case of each model in this process, and the 100 000 km x 9 projection."""
    section = synthetic_section(1, km * 1000.0, step_m)
    cores = os.cpu_count() or 1
    out = {"section_km": km, "step_m": step_m, "speeds_kmh": speeds, "cores": cores}
    out |= {"load_average_1min": os.getloadavg()[0], "models": {}}
    for model in COMPUTE_MODELS:
        plans = [run_plan(Vehicle(model, model=model), v / 3.6, step_m) for v in speeds]
        chunk = max(1, round(chunk_m / step_m))
        with one_thread():  # as every file task of wrdyn assess runs (BLAS/OpenMP: one thread)
            # warm the caches (plans, imports; the compiled kernels: loaded, or compiled once)
            run = lambda plans=plans, chunk=chunk: assess_section(section, plans, chunk)  # noqa: E731
            first_wall, first_cpu = _best(run, 1)
            wall, cpu = _best(run, repeat)
        ms, cpu_ms = (1e3 * t / (km * len(plans)) for t in (wall, cpu))
        out["models"][model] = {
            "first_call_s": first_wall,
            "first_call_cpu_s": first_cpu,
            "ms_per_km_case": ms,
            "cpu_ms_per_km_case": cpu_ms,
            "substeps": [p.substeps for p in plans],
            "projection_100000km_9cases_h": ms * PROJECTION_KM * PROJECTION_CASES / cores / 3.6e6,
            "projection_100000km_9cases_cpu_h": cpu_ms * PROJECTION_KM * PROJECTION_CASES / cores / 3.6e6,
        }
    out["varying_speed"] = _varying_figures(section, step_m, repeat, chunk_m)
    return out


def _varying_figures(section, step_m: float, repeat: int, chunk_m: float) -> dict:
    """The paper's model on the same section with a speed that varies along it (issue 14 §1):
    ``120 + 40 sin(2 pi x / 2 km)`` km/h at each grid step, followed step by step."""
    import numpy as np

    from wrdyn.assess.plan import speed_profile_plan

    x = section.x0_m + step_m * np.arange(section.n_points - 1)
    kmh = 120.0 + 40.0 * np.sin(2.0 * np.pi * x / 2000.0)
    plan = speed_profile_plan(PAPER_VEHICLE, kmh / 3.6, step_m)
    chunk = max(1, round(chunk_m / step_m))
    km = section.length_m / 1000.0
    with one_thread():
        assess_section(section, [plan], chunk)
        wall, cpu = _best(lambda: assess_section(section, [plan], chunk), repeat)
    return {
        "speeds_kmh": "120 + 40 sin(2 pi x / 2 km), each grid step its own (rounded to 0.1 km/h)",
        "distinct_speeds": int(np.unique(plan.step_speeds_m_s).size),
        "runs": int(np.count_nonzero(np.diff(plan.step_speeds_m_s)) + 1),
        "ms_per_km_case": 1e3 * wall / km,
        "cpu_ms_per_km_case": 1e3 * cpu / km,
    }


def _recording_texts(km: float, step: float) -> dict[str, str]:
    """A ``km`` long recording at ``step`` in four spellings a user brings (seeded random values)."""
    import numpy as np

    n = int(round(km * 1000 / step)) + 1
    x = step * np.arange(n)
    mm = np.round(np.random.default_rng(3).normal(0.0, 1.0, n), 4)
    xs, vs = np.char.mod("%.2f", x), np.char.mod("%.4f", mm)
    plain = "\n".join(np.char.add(np.char.add(xs, ","), vs))
    km_x = np.char.mod("%.5f", x / 1000)
    german = "\n".join(np.char.replace(np.char.add(np.char.add(km_x, ";"), vs), ".", ","))
    two = "\n".join(
        np.char.add(np.char.add(np.char.add(np.char.add("L1,", xs), ","), vs), np.char.add(",", vs))
    )
    aligned = "\n".join(np.char.add(np.char.rjust(xs, 14), np.char.rjust(vs, 12)))
    return {
        "plain": "# position and one channel\nposition_m,irregularity_mm\n" + plain + "\n",
        "semicolon_decimal_comma_km": "Chainage [km];Irregularity_mm\n" + german + "\n",
        "section_two_channels": "section,position_m,left_mm,right_mm\n" + two + "\n",
        "whitespace_aligned": f"{'Position [m]':>14}{'Level [mm]':>12}\n" + aligned + "\n",
    }


def _best(fn, repeat: int) -> tuple[float, float]:
    """Best wall and best CPU time [s] of ``repeat`` calls (CPU time: the machine is shared)."""
    wall = cpu = math.inf
    for _ in range(repeat):
        w0, c0 = time.perf_counter(), time.process_time()
        fn()
        wall, cpu = min(wall, time.perf_counter() - w0), min(cpu, time.process_time() - c0)
    return wall, cpu


def _pyarrow_alone(path: str, threads: bool = False, two_channels: bool = False) -> None:
    """The floor: pyarrow's CSV reader on the same file, its columns typed, nothing else
    (``threads``: arrow's own thread pool, which the reader does not use)."""
    import pyarrow as pa
    import pyarrow.csv as pc

    if two_channels:  # the section-column file: the ids as a dictionary, as the reader reads them
        types = {"section": pa.dictionary(pa.int32(), pa.string())}
        types |= {k: pa.float64() for k in ("position_m", "left_mm", "right_mm")}
        opts = pc.ReadOptions(use_threads=threads)
    else:
        types = {"position_m": pa.float64(), "irregularity_mm": pa.float64()}
        opts = pc.ReadOptions(skip_rows=1, use_threads=threads)
    pc.read_csv(path, read_options=opts, convert_options=pc.ConvertOptions(column_types=types))


def _whitespace_steps(path: str, repeat: int) -> dict[str, tuple[float, float]]:
    """Best wall and CPU time [s] of the whitespace reader's two steps on ``path``: the marking of
    the delimiters (numpy) and pyarrow reading the marked bytes (two float columns, one thread,
    the reader's options)."""
    import pyarrow as pa
    import pyarrow.csv as pc

    from wrdyn.excitations.csvtable import NULLS, open_table
    from wrdyn.excitations.whitespace import MARK, mark_whitespace

    body = open_table(path).body
    marked = mark_whitespace(body)
    names = ["x", "v"]
    opts = pc.ReadOptions(column_names=names, use_threads=False, block_size=marked.size + 1)
    convert = pc.ConvertOptions(  # as the reader converts: its null spellings, no inference
        column_types=dict.fromkeys(names, pa.float64()), null_values=list(NULLS), strings_can_be_null=False
    )
    parse = pc.ParseOptions(delimiter=MARK)

    def arrow() -> None:
        pc.read_csv(pa.py_buffer(marked), read_options=opts, parse_options=parse, convert_options=convert)

    return {
        "whitespace_marking": _best(lambda: mark_whitespace(body), repeat),
        "pyarrow_alone_whitespace_marked": _best(arrow, repeat),
    }


def parse_figures(km: float, step: float, repeat: int = 9) -> dict:
    """Parse time [ms per km] of the whole reader path (file -> resampled Sections), best of ``repeat``.

    Wall and CPU time of ``read_sections`` per km of track (and per km of one channel), and the
    floor: pyarrow alone on the plain file, on one thread (as the reader) and on arrow's pool,
    and on the section-column file (one thread).
    """
    import os
    import tempfile

    from wrdyn.assess import read_sections

    out = {"parse_km": km, "parse_step_m": step, "parse_repeat": repeat}
    out["load_average_1min"] = os.getloadavg()[0]
    with tempfile.TemporaryDirectory() as tmp:
        for name, text in _recording_texts(km, step).items():
            path = os.path.join(tmp, f"{name}.csv")
            with open(path, "w") as fh:
                fh.write(text)
            channels = len(read_sections(path))
            wall, cpu = _best(lambda path=path: read_sections(path), repeat)
            out[f"parse_ms_per_km_{name}"] = 1e3 * wall / km
            out[f"parse_cpu_ms_per_km_{name}"] = 1e3 * cpu / km
            out[f"parse_cpu_ms_per_channel_km_{name}"] = 1e3 * cpu / (km * channels)
            if name == "plain":
                wall, cpu = _best(lambda path=path: _pyarrow_alone(path), repeat)
                out["parse_ms_per_km_pyarrow_alone"] = 1e3 * wall / km
                out["parse_cpu_ms_per_km_pyarrow_alone"] = 1e3 * cpu / km
                wall, cpu = _best(lambda path=path: _pyarrow_alone(path, threads=True), repeat)
                out["parse_ms_per_km_pyarrow_alone_threads"] = 1e3 * wall / km
                out["parse_cpu_ms_per_km_pyarrow_alone_threads"] = 1e3 * cpu / km
            if name == "whitespace_aligned":  # its two steps: the marking, pyarrow on the marked bytes
                for key, (wall, cpu) in _whitespace_steps(path, repeat).items():
                    out[f"parse_ms_per_km_{key}"] = 1e3 * wall / km
                    out[f"parse_cpu_ms_per_km_{key}"] = 1e3 * cpu / km
            if name == "section_two_channels":
                wall, cpu = _best(lambda path=path: _pyarrow_alone(path, two_channels=True), repeat)
                out["parse_ms_per_km_pyarrow_alone_section_two_channels"] = 1e3 * wall / km
                out["parse_cpu_ms_per_km_pyarrow_alone_section_two_channels"] = 1e3 * cpu / km
    out["load_average_1min_after"] = os.getloadavg()[0]
    return out


def files_figures(n: int, km: float, step: float, speeds: list[float], repeat: int) -> dict:
    """The whole per-file path of ``wrdyn assess`` in this process (the command line's ``main``:
    reading, planning, the statistics of 3 speeds, the rows, the table written) over ``n`` files
    of ``km`` each (the plain spelling, seeded random values), best of ``repeat`` passes over all
    of them after a warm-up on three: CPU ms per file and per km-case, and the reader alone
    (``read_sections`` of every file) per file. Shows the fixed cost of a file, which the
    ``--compute`` figures (one long section) do not."""
    import contextlib
    import io
    import tempfile

    from wrdyn.assess import read_sections
    from wrdyn.cli import main as cli_main

    text = _recording_texts(km, step)["plain"]
    out = {"files": n, "file_km": km, "files_speeds_kmh": speeds, "load_average_1min": os.getloadavg()[0]}
    with tempfile.TemporaryDirectory() as tmp:
        paths = []
        for i in range(n):
            paths.append(os.path.join(tmp, f"f{i:05d}.csv"))
            with open(paths[-1], "w") as fh:
                fh.write(text)
        table = os.path.join(tmp, "table.csv")
        argv = ["--speed-kmh", ",".join(f"{v:g}" for v in speeds), "--quiet", "--out", table]

        def run(files) -> None:
            with contextlib.redirect_stdout(io.StringIO()), contextlib.redirect_stderr(io.StringIO()):
                if cli_main(["assess", *files, *argv]) != 0:
                    raise RuntimeError("wrdyn assess failed on the benchmark's files")

        run(paths[:3])
        wall, cpu = _best(lambda: run(paths), repeat)
        _, read_cpu = _best(lambda: [read_sections(p) for p in paths], repeat)
    out["files_cpu_ms_per_file"] = 1e3 * cpu / n
    out["files_ms_per_file"] = 1e3 * wall / n
    out["files_cpu_ms_per_km_case"] = 1e3 * cpu / (n * km * len(speeds))
    out["files_reader_cpu_ms_per_file"] = 1e3 * read_cpu / n
    return out


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--km", type=float, default=2000.0, help="network length [km] (2000)")
    ap.add_argument("--section-km", type=float, default=10.0, help="section length [km] (10)")
    ap.add_argument("--step-m", type=float, default=0.25, help="grid step [m] (0.25)")
    ap.add_argument("--chunk-m", type=float, default=10000.0, help="chunk length [m] (10000)")
    ap.add_argument("--speeds-kmh", default="80,120,160", help="three speeds [km/h] (80,120,160)")
    ap.add_argument("--scheduler", default="local", help="local (default), in-process or tcp://host:port")
    ap.add_argument("--workers", type=int, default=None, help="local workers (default: cores)")
    ap.add_argument("--json", action="store_true", help="print the figures as one JSON object")
    ap.add_argument("--compute", action="store_true", help="compute ms per km-case of each model, in process")
    ap.add_argument("--compute-km", type=float, default=10.0, help="section length of --compute [km] (10)")
    ap.add_argument("--repeat", type=int, default=3, help="runs of --compute, best taken (3)")
    ap.add_argument("--parse-km", type=float, default=50.0, help="length of the parse benchmark [km] (50)")
    ap.add_argument("--parse-only", action="store_true", help="only the parse figures")
    ap.add_argument("--parse-repeat", type=int, default=9, help="runs of each parse, best taken (9)")
    ap.add_argument("--files", type=int, default=0, help="N: the per-file path over N files (0: off)")
    ap.add_argument("--file-km", type=float, default=1.0, help="length of each --files file [km] (1)")
    args = ap.parse_args()
    speeds = [float(v) for v in args.speeds_kmh.split(",")]
    if args.files:
        print(json.dumps(files_figures(args.files, args.file_km, 0.25, speeds, args.repeat), indent=1))
        return
    if args.compute:
        out = compute_figures(args.compute_km, args.step_m, speeds, args.repeat, args.chunk_m)
        print(json.dumps(out, indent=1))
        return
    if args.parse_only:
        parsed = parse_figures(args.parse_km, 0.25, args.parse_repeat)
        print(
            json.dumps(parsed, indent=1)
            if args.json
            else "\n".join(f"{k:56s} {v:.4g}" for k, v in parsed.items())
        )
        return

    plans = tuple(run_plan(v, kmh / 3.6, args.step_m) for v in VEHICLES for kmh in speeds)
    n_sections = max(1, math.ceil(args.km / args.section_km))
    sec_m = args.km * 1000.0 / n_sections
    chunk_points = max(1, round(args.chunk_m / args.step_m))
    tasks = (
        SyntheticSectionTask(seed, sec_m, seed * sec_m, plans, chunk_points, args.step_m)
        for seed in range(n_sections)
    )
    with open_scheduler(args.scheduler, n_workers=args.workers) as sched:
        idle = sched.worker_peak_memory()
        t0 = time.perf_counter()
        samples = grid = done = 0
        worst = 0.0
        for stats in sched.map(tasks):
            done += 1
            samples += sum(s.samples for s in stats)
            grid += round(sec_m / args.step_m) * len(plans)
            worst = max(worst, max(s.max_force_N for s in stats))
            if done % max(1, n_sections // 20) == 0:
                el = time.perf_counter() - t0
                print(f"  {done}/{n_sections} sections, {samples / el:.3g} samples/s", file=sys.stderr)
        wall = time.perf_counter() - t0
        peak = sched.worker_peak_memory()
        name, workers = sched.name, sched.n_workers
    # after the network: local workers may be forked from this process, and their resident sets
    # would count what the parse figures load here (numba, the 50 km texts)
    parsed = parse_figures(args.parse_km, 0.25, args.parse_repeat)
    out = {
        "network_km": args.km,
        "sections": n_sections,
        "section_km": sec_m / 1000.0,
        "step_m": args.step_m,
        "chunk_m": args.chunk_m,
        "vehicles": [v.name for v in VEHICLES],
        "speeds_kmh": speeds,
        "scheduler": name,
        "workers": workers,
        "wall_s": wall,
        "grid_samples_x_cases": grid,
        "computation_samples": samples,
        "grid_samples_x_cases_per_s": grid / wall,
        "computation_samples_per_s": samples / wall,
        "substeps": sorted({p.substeps for p in plans}),
        "warmup_m_max": max(p.warmup_m for p in plans),
        "max_force_N": worst,
        "worker_peak_rss_MiB": {k: v / 2**20 for k, v in peak.items()},
        "worker_rss_before_MiB": {k: v / 2**20 for k, v in idle.items()},
        **parsed,
    }
    if args.json:
        print(json.dumps(out, indent=1))
        return
    for k, v in out.items():
        print(f"{k:28s} {v}")


if __name__ == "__main__":
    main()
