"""A real Dask cluster on loopback (a scheduler and two worker processes, started and stopped here):
``--scheduler ADDR`` gives the same results as a local run, for ``hfa eval`` and ``hfa shaping run``."""

import json
import subprocess
import sys
import time
from pathlib import Path

import pytest

from teleop.recording import record

distributed = pytest.importorskip("dask.distributed")
DASK = Path(sys.executable).with_name("dask")


@pytest.fixture(scope="module")
def scheduler(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("cluster")
    address_file = tmp / "scheduler.json"
    common = ["--no-dashboard"]
    procs = [subprocess.Popen([str(DASK), "scheduler", "--host", "127.0.0.1", "--port", "0", "--scheduler-file", str(address_file),
                               *common], cwd=tmp, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)]
    try:
        deadline = time.monotonic() + 60
        while not address_file.exists():
            if time.monotonic() > deadline or procs[0].poll() is not None:
                pytest.fail("the Dask scheduler did not start")
            time.sleep(0.2)
        for _ in range(2):
            procs.append(subprocess.Popen([str(DASK), "worker", "--scheduler-file", str(address_file), "--host", "127.0.0.1",
                                           "--nthreads", "1", "--nworkers", "1", *common], cwd=tmp,
                                          stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL))
        address = json.loads(address_file.read_text())["address"]
        assert address.startswith("tcp://127.0.0.1:")
        with distributed.Client(address, timeout=30) as client:
            client.wait_for_workers(2, timeout=120)
        yield address
    finally:
        for proc in reversed(procs):
            proc.terminate()
        for proc in reversed(procs):
            try:
                proc.wait(timeout=30)
            except subprocess.TimeoutExpired:
                proc.kill()
                proc.wait()


def _json(capsys, argv):
    from hfa.cli import main

    assert main(argv) == 0
    out = json.loads(capsys.readouterr().out)
    out.pop("wall_time_s", None)
    return out


def test_eval_on_the_cluster_gives_the_local_results(scheduler, tmp_path, capsys):
    lib = tmp_path / "library.json"
    record("ball-servo", world={"kind": "toy", "params": {}}, library=lib)
    argv = ["eval", "ball_servo", "--library", str(lib), "--world", "toy", "--trials", "3", "--time-limit", "60", "--json"]
    local = _json(capsys, argv + ["--jobs", "2"])
    assert _json(capsys, argv + ["--scheduler", scheduler]) == local
    assert local["per_start"]["1"]["n_trials"] == 3


def test_a_shaping_experiment_on_the_cluster_gives_the_local_results(scheduler, tmp_path, capsys):
    argv = ["shaping", "run", "table-4.5", "--runs", "2", "--scale", "0.02", "--json"]
    local = _json(capsys, argv + ["--jobs", "2", "--out", str(tmp_path / "local")])
    remote = _json(capsys, argv + ["--scheduler", scheduler, "--out", str(tmp_path / "remote")])
    local.pop("files"), remote.pop("files")
    assert remote == local
