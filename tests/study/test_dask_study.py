"""Robustness studies on a real Dask cluster on loopback (docs/study.md): a dask-scheduler and two dask-worker
processes (without nannies, so a killed worker stays dead). The reference is the single-process CLI run
(`holotrack study --jobs 1`, no Python and no Dask in it); the Dask outputs must equal it byte for byte after a
worker is killed mid-study, after the client is interrupted and resumed, and through `holotrack study --scheduler`.
"""
import os
import pathlib
import signal
import socket
import subprocess
import sys
import time

import pytest

SOURCE = pathlib.Path(os.environ.get("HOLOTRACK_SOURCE_DIR", pathlib.Path(__file__).resolve().parents[2]))
SCENARIO = SOURCE / "examples" / "thesis" / "scleronomic_experiment.yaml"
CHUNKS = 12  # 3 weights x 4 seeds, one run a chunk

# sqp_recommended (about 0.4 ms a step) over 8 s: long enough a run that the cluster is still busy when a worker is
# killed after the first chunk; latency, offset and the start configuration drawn per seed.
STUDY = f"""
scenario: {SCENARIO}
method: sqp_recommended
set: [task.duration_s=8]
alpha: [0.1, 0.5, 0.9]
seeds: 4
chunk_runs: 1
plant:
  latency_s: {{uniform: [0, 0.02]}}
  position_disturbance_m: {{uniform: [0.0025, 0.0075]}}
  start_radius_rad: 0.02
bootstrap: {{resamples: 200, seed: 3}}
"""


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def wait_for_workers(address, count, timeout_s=120):
    from distributed import Client

    with Client(address, timeout=timeout_s) as client:
        client.wait_for_workers(count, timeout=timeout_s)


@pytest.fixture()
def cluster(tmp_path):
    """(address, [worker processes]) of a scheduler and two single-threaded workers on 127.0.0.1."""
    port = free_port()
    address = f"tcp://127.0.0.1:{port}"
    env = dict(os.environ)
    logs = open(tmp_path / "cluster.log", "w")
    procs = [subprocess.Popen([sys.executable, "-m", "distributed.cli.dask_scheduler", "--host", "127.0.0.1",
                               "--port", str(port), "--no-dashboard"], env=env, stdout=logs, stderr=logs)]
    time.sleep(1.0)
    workers = [subprocess.Popen([sys.executable, "-m", "distributed.cli.dask_worker", address, "--nthreads", "1",
                                 "--no-nanny", "--no-dashboard", "--host", "127.0.0.1"], env=env, stdout=logs,
                                stderr=logs) for _ in range(2)]
    procs += workers
    try:
        wait_for_workers(address, 2)
        yield address, workers
    finally:
        for p in reversed(procs):
            if p.poll() is None:
                p.terminate()
        for p in procs:
            try:
                p.wait(timeout=30)
            except subprocess.TimeoutExpired:
                p.kill()
        logs.close()


@pytest.fixture()
def study_file(tmp_path):
    path = tmp_path / "small_study.yaml"
    path.write_text(STUDY)
    return path


@pytest.fixture()
def reference(tmp_path, study_file):
    """The single-process CLI run's runs.csv and summary.csv."""
    cli = os.environ.get("HOLOTRACK_CLI")
    if not cli or not os.path.exists(cli):
        pytest.fail("HOLOTRACK_CLI is not set: run this test through ctest, which sets it")
    out = tmp_path / "reference"
    subprocess.run([cli, "study", str(study_file), "--out", str(out), "--jobs", "1"], check=True,
                   stdout=subprocess.DEVNULL)
    return (out / "runs.csv").read_bytes(), (out / "summary.csv").read_bytes()


def outputs(out):
    return (out / "runs.csv").read_bytes(), (out / "summary.csv").read_bytes()


def test_a_killed_worker_changes_no_byte(cluster, study_file, reference, tmp_path):
    import holotrack
    from distributed import Client

    address, workers = cluster
    killed = []

    def kill_after_first(chunk):
        if not killed:
            workers[0].send_signal(signal.SIGKILL)
            workers[0].wait(timeout=30)
            killed.append(len(list((tmp_path / "dask" / "chunks").glob("chunk_*.csv"))))

    with Client(address) as client:
        result = holotrack.study(study_file, client=client, out=tmp_path / "dask", on_chunk=kill_after_first)
    assert killed and killed[0] < CHUNKS, "the worker must die while chunks are still to run"
    assert workers[0].poll() is not None and workers[1].poll() is None
    assert result["computed"] == CHUNKS
    runs, summary = outputs(tmp_path / "dask")
    assert runs == reference[0]
    assert summary == reference[1]
    # One row per run under the JSON header and the CSV header.
    assert runs.count(b"\n") == 2 + CHUNKS
    assert runs.startswith(b'# {"alpha":[0.1,0.5,0.9]')


def test_an_interrupted_client_resumes_to_the_same_bytes(cluster, study_file, reference, tmp_path):
    import holotrack

    address, _ = cluster
    out = tmp_path / "resumed"
    seen = []

    def interrupt_after_three(chunk):
        seen.append(chunk)
        if len(seen) == 3:
            raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        holotrack.study(study_file, client=address, out=out, on_chunk=interrupt_after_three)
    on_disk = len(list((out / "chunks").glob("chunk_*.csv")))
    assert 3 <= on_disk < CHUNKS
    assert not (out / "runs.csv").exists(), "no output is assembled from an unfinished study"
    result = holotrack.study(study_file, client=address, out=out)
    assert result["skipped"] == on_disk and result["computed"] == CHUNKS - on_disk
    assert outputs(out) == reference


def test_the_cli_scheduler_path_gives_the_same_bytes(cluster, study_file, reference, tmp_path):
    address, _ = cluster
    out = tmp_path / "cli_dask"
    subprocess.run([os.environ["HOLOTRACK_CLI"], "study", str(study_file), "--out", str(out), "--scheduler", address],
                   check=True, stdout=subprocess.DEVNULL)
    assert outputs(out) == reference
