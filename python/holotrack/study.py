"""Robustness studies on Dask (docs/study.md).

A study's runs are cut into chunks; chunk k is a pure function of the study file and k (holotrack._core.study_chunk),
so any Dask worker can compute it. The client writes each chunk it receives to OUT/chunks/ atomically, skips the
chunks already there on a restart, and assembles OUT/runs.csv and OUT/summary.csv with the same C++ code as
`holotrack study` without --scheduler: the same bytes, wherever and in whatever order the chunks ran.

    import holotrack
    holotrack.study("examples/study/scleronomic_latency_offset.yaml", out="out/study")              # LocalCluster
    holotrack.study("study.yaml", client="tcp://10.0.0.1:8786", out="out/study")                   # a cluster

The study file, its scenario and model must be readable at the same path on every worker (a shared file system).
Command line (what `holotrack study --scheduler ADDRESS` runs):
    python3 -m holotrack.study STUDY.yaml --out DIR [--scheduler ADDRESS] [--no-resume]
"""
import argparse
import os
import shutil
import sys

from . import _core


def _run_chunk(path, chunk):
    """One chunk's file text, computed on a worker."""
    return chunk, _core.study_chunk(path, chunk)


def _default_out(path):
    return os.path.join("out", os.path.splitext(os.path.basename(path))[0])


def study(path, client=None, out=None, resume=True, on_chunk=None):
    """Run a study file's chunks on a Dask cluster and assemble its outputs.

    client: a distributed.Client, a scheduler address ("tcp://host:port"), or None for a LocalCluster of one
    single-threaded worker process per core. out: the output directory (default out/<study file name>).
    resume: keep the complete chunks of out/chunks (False: start again). on_chunk(k): called after chunk k is on
    disk. Returns {"out", "chunks", "computed", "skipped", "summary" (summary.csv's text)}.
    """
    from distributed import Client, LocalCluster, as_completed

    path = os.path.abspath(str(path))
    out = str(out) if out is not None else _default_out(path)
    info = _core.study_info(path)
    if not resume:
        shutil.rmtree(os.path.join(out, "chunks"), ignore_errors=True)
    done = _core.study_completed_chunks(path, out)
    todo = [k for k, complete in enumerate(done) if not complete]
    owned = []
    if client is None:
        cluster = LocalCluster(n_workers=os.cpu_count() or 1, threads_per_worker=1, processes=True,
                               dashboard_address=None)
        owned.append(cluster)
        client = Client(cluster)
        owned.insert(0, client)
    elif isinstance(client, str):
        client = Client(client)
        owned.append(client)
    futures = []
    try:
        futures = [client.submit(_run_chunk, path, k, pure=False) for k in todo]
        for future in as_completed(futures):
            chunk, text = future.result()
            _core.study_write_chunk(out, chunk, text)
            if on_chunk is not None:
                on_chunk(chunk)
    finally:
        if futures:
            client.cancel(futures)
        for thing in owned:
            thing.close()
    summary = _core.study_assemble(path, out)
    return {"out": out, "chunks": info["chunks"], "computed": len(todo), "skipped": info["chunks"] - len(todo),
            "summary": summary}


def main(argv=None):
    parser = argparse.ArgumentParser(prog="python3 -m holotrack.study", description=__doc__.splitlines()[0])
    parser.add_argument("study", help="study file (docs/study.md)")
    parser.add_argument("--out", help="output directory (default out/<study file name>)")
    parser.add_argument("--scheduler", help="Dask scheduler address (default: a LocalCluster)")
    parser.add_argument("--no-resume", action="store_true", help="recompute the chunks already in DIR/chunks")
    args = parser.parse_args(argv)
    try:
        result = study(args.study, client=args.scheduler, out=args.out, resume=not args.no_resume)
    except _core.Error as error:
        print(f"holotrack: {error}", file=sys.stderr)
        return 2
    print(f"study {args.study}: {result['chunks']} chunks ({result['skipped']} already on disk) in {result['out']}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
