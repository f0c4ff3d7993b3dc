"""`wrdyn assess` on Dask as meant (issue 14, item 6): files read on the workers, the same floats
on every scheduler with more than one thread, one line and exit 3 when the cluster cannot run
the tasks, the rows finished so far kept, --resume, and the metadata of the table."""

from __future__ import annotations

import json
import subprocess
import sys
import time

import numpy as np
import pytest

from wrdyn.assess import PAPER_VEHICLE, InProcessScheduler, assess_files, synthetic_section
from wrdyn.assess.scheduler import DaskScheduler, SchedulerLost
from wrdyn.cli import main

distributed = pytest.importorskip("distributed")


def _files(tmp_path, n=3, length=120.0):
    paths = []
    for seed in range(n):
        s = synthetic_section(seed + 11, length)
        x = s.x0_m + s.step_m * np.arange(s.n_points)
        rows = "".join(f"{a!r},{b * 1e3!r}\n" for a, b in zip(x.tolist(), s.values.tolist(), strict=True))
        p = tmp_path / f"r{seed}.csv"
        p.write_text("position_m,irregularity_mm\n" + rows)
        paths.append(str(p))
    return paths


def _body(path) -> list[str]:
    return [ln for ln in open(path).read().splitlines() if not ln.startswith("#")]


def test_the_same_floats_on_a_cluster_with_two_threads_per_worker(tmp_path):
    files = _files(tmp_path, n=2, length=60.0)
    args = ([PAPER_VEHICLE], [80.0, 140.0], 25.0)
    here, _ = assess_files(files, InProcessScheduler(), *args)
    with distributed.LocalCluster(n_workers=1, threads_per_worker=2, processes=False) as cluster:
        with distributed.Client(cluster) as client:
            there, _ = assess_files(files, DaskScheduler(client), *args)
    assert len(here) == 4 and here == there  # dicts of floats compared with ==: bit for bit


def test_no_workers_is_one_line_and_exit_3(tmp_path, capsys):
    files = _files(tmp_path, n=1)
    with distributed.LocalCluster(n_workers=0, processes=False) as cluster:
        t0 = time.monotonic()
        argv = ["assess", *files, "--speed-kmh", "100", "--scheduler", cluster.scheduler_address]
        assert main([*argv, "--timeout-s", "1", "--quiet"]) == 3
        assert time.monotonic() - t0 < 10
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "no Dask worker" in err and "--timeout-s" in err


def test_workers_that_cannot_import_wrdyn(tmp_path, capsys):
    files = _files(tmp_path, n=1)
    with distributed.LocalCluster(n_workers=0, processes=False, protocol="tcp", host="127.0.0.1") as cluster:
        code = (
            "import sys; sys.modules['wrdyn'] = None\n"
            "from distributed.cli.dask_worker import main\n"
            f"sys.argv = ['dask-worker', {cluster.scheduler_address!r}, '--nthreads', '1', '--no-nanny']\n"
            "main()\n"
        )
        worker = subprocess.Popen([sys.executable, "-c", code], stderr=subprocess.DEVNULL)
        try:
            argv = ["assess", *files, "--speed-kmh", "100", "--scheduler", cluster.scheduler_address]
            assert main([*argv, "--timeout-s", "30", "--quiet"]) == 3
        finally:
            worker.kill()
            worker.wait()
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "cannot run wrdyn's tasks" in err and "ModuleNotFoundError" in err


class _Slow:
    def __call__(self):
        time.sleep(3.0)
        return 1


def test_losing_the_last_worker_gives_up_within_the_timeout():
    with distributed.LocalCluster(n_workers=1, threads_per_worker=1, processes=False) as cluster:
        with distributed.Client(cluster) as client:
            sched = DaskScheduler(client, timeout_s=1.0)
            results = sched.map(iter([_Slow(), _Slow()]))
            t0 = time.monotonic()
            cluster.scale(0)
            with pytest.raises(SchedulerLost, match="no Dask worker left"):
                list(results)
            assert time.monotonic() - t0 < 15


def test_rows_finished_so_far_are_written_and_resume_goes_on(tmp_path, capsys, monkeypatch):
    files = _files(tmp_path)
    full, part = tmp_path / "full.csv", tmp_path / "part.csv"
    common = ["--speed-kmh", "80,120", "--quiet"]
    assert main(["assess", *files, *common, "--out", str(full)]) == 0
    # the scheduler is lost after the first file: that file's rows are written, exit 3
    real_map = InProcessScheduler.map

    def lost_after_one(self, tasks):
        it = real_map(self, tasks)
        yield next(it)
        raise SchedulerLost("--scheduler: test: lost")

    monkeypatch.setattr(InProcessScheduler, "map", lost_after_one)
    assert main(["assess", *files, *common, "--out", str(part)]) == 3
    err = capsys.readouterr().err
    errors = [line for line in err.splitlines() if "warning:" not in line]  # grid-too-coarse lines
    assert len(errors) == 1 and "2 rows written" in errors[0]
    assert len(_body(part)) == 1 + 2
    monkeypatch.setattr(InProcessScheduler, "map", real_map)
    assert main(["assess", *files, *common, "--out", str(part), "--resume"]) == 0
    assert part.read_bytes() == full.read_bytes()


def test_metadata_in_csv_and_parquet(tmp_path, capsys):
    pq = pytest.importorskip("pyarrow.parquet")
    files = _files(tmp_path, n=1)
    csv_out, pq_out = tmp_path / "t.csv", tmp_path / "t.parquet"
    for out in (csv_out, pq_out):
        assert main(["assess", *files, "--speed-kmh", "100", "--out", str(out), "--quiet"]) == 0
    head = [ln for ln in csv_out.read_text().splitlines() if ln.startswith("# ")]
    meta = {ln[2:].split(": ", 1)[0]: json.loads(ln.split(": ", 1)[1]) for ln in head}
    assert meta["wrdyn_version"] and meta["speeds_kmh"] == [100.0]
    assert meta["vehicles"][0]["m_w"] == 2000.0 and "waveband" in meta and "reconstruction" in meta
    assert json.loads(pq.read_schema(pq_out).metadata[b"wrdyn"]) == meta
    assert pq.read_table(pq_out).num_rows == 1


def test_a_file_task_is_small_and_pins_blas_to_one_thread(tmp_path):
    # The driver ships a path and the options, never the samples: the pickled task does not grow
    # with the file; inside a task every BLAS/OpenMP pool has one thread.
    import pickle

    from threadpoolctl import threadpool_info

    from wrdyn.assess.run import FileTask, one_thread

    short, long = _files(tmp_path, n=1, length=20.0)[0], _files(tmp_path / "..", n=1, length=2000.0)[0]
    sizes = [len(pickle.dumps(FileTask(p, (PAPER_VEHICLE,), (100.0,), 1e4))) for p in (short, long)]
    assert sizes[0] == sizes[1] - (len(long) - len(short)) and sizes[1] < 2000
    with one_thread(), one_thread():
        pools = threadpool_info()
        assert pools and all(pool["num_threads"] == 1 for pool in pools)  # numpy's BLAS at least


def test_the_pin_finds_the_libraries_again_after_an_import(monkeypatch):
    # the libraries are found once (~1.5 ms, more than a 1 km file's statistics) and found again
    # whenever a module was imported since (a BLAS library is loaded only with one)
    import sys
    import types

    from threadpoolctl import threadpool_info

    from wrdyn.assess import run

    with run.one_thread():
        pass
    first = run._CONTROLLER["controller"]
    with run.one_thread():
        assert all(pool["num_threads"] == 1 for pool in threadpool_info())
    assert run._CONTROLLER["controller"] is first
    monkeypatch.setitem(sys.modules, "_wrdyn_test_new_module", types.ModuleType("_wrdyn_test_new_module"))
    with run.one_thread():
        assert all(pool["num_threads"] == 1 for pool in threadpool_info())
    assert run._CONTROLLER["controller"] is not first


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="VmHWM is Linux's")
def test_a_spawned_workers_peak_memory_is_its_own():
    # ru_maxrss keeps the high-water mark across the fork and exec that spawn a process: a worker
    # started while the driver holds 400 MB would report them; VmHWM is the worker's own
    import multiprocessing

    from wrdyn.assess.scheduler import _peak_rss_bytes

    held = np.ones(50_000_000)  # 400 MB resident here while the child starts
    with multiprocessing.get_context("spawn").Pool(1) as pool:
        child = pool.apply(_peak_rss_bytes)
    assert held[-1] == 1.0 and child < 300 * 2**20 < _peak_rss_bytes()


def test_progress_shows_km_rate_and_eta(tmp_path, capsys):
    files = _files(tmp_path, n=2)
    assert main(["assess", *files, "--speed-kmh", "100"]) == 0
    err = capsys.readouterr().err
    assert "2/2 files, 0.240 km of ~0.240 km assessed" in err and "km/s, ETA" in err
