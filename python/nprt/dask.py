"""Runs a batch manifest on a Dask distributed cluster: one task per job, the results gathered here.

    python3 -m nprt.dask jobs.jsonl --out DIR --scheduler tcp://HOST:8786
    python3 -m nprt.dask jobs.jsonl --out DIR --local 4        # a cluster of 4 worker processes here

Each task runs its job on a worker through the module (nprt.jobs.run: the nprt executable in a
staging folder there) and returns the job's files; this process writes them into DIR, atomically,
and appends the job's line to DIR/status.jsonl, so DIR looks as ``nprt batch`` leaves it, and only
this process writes it (a worker that dies mid-job leaves nothing behind; the scheduler gives its
task to another worker). A rerun skips the jobs status.jsonl says are done. The workers read the
meshes by the paths the manifest gives (relative to its folder): on a cluster, keep them on a
shared file system, or at the same paths on every machine, as nprt itself (NPRT_EXECUTABLE).
"""

import argparse
import json
import os
import sys
import time

from . import jobs, read_manifest


def _fail(job, error):
    return {"id": job["id"], "done": False, "files": {},
            "status_line": json.dumps({"id": job["id"], "status": "failed", "exit": None, "seconds": 0,
                                       "outputs": [], "error": error}, separators=(",", ":"))}


def run(manifest, out, scheduler=None, local=None, job_threads=None, connect_timeout=5.0, log=sys.stderr):
    """Runs the manifest's jobs not yet done in `out` on the cluster; returns the exit status (0 when
    every job is done, 1 when one failed or a line is not a job)."""
    m = read_manifest(manifest)
    for _, message in m["errors"]:
        print("nprt: error: " + message, file=log)
    os.makedirs(out, exist_ok=True)
    try:
        lock = jobs.lock_folder(out)
    except RuntimeError as e:
        print("nprt: error: %s" % e, file=log)
        return 1
    try:
        return _run_locked(m, manifest, out, scheduler, local, job_threads, connect_timeout, log)
    finally:
        os.close(lock)


def _run_locked(m, manifest, out, scheduler, local, job_threads, connect_timeout, log):
    status = jobs.read_status(os.path.join(out, "status.jsonl"))
    todo = [j for j in m["jobs"] if status.get(j["id"]) != "done"]
    skipped = len(m["jobs"]) - len(todo)
    manifest_dir = os.path.dirname(os.path.abspath(manifest))

    from distributed import Client, LocalCluster, as_completed
    cluster = None
    try:
        if local:
            cluster = LocalCluster(n_workers=local, threads_per_worker=1, processes=True, dashboard_address=None)
            client = Client(cluster)
        else:
            client = Client(scheduler, timeout=connect_timeout)
    except (OSError, TimeoutError) as e:
        print("nprt: error: cannot reach the Dask scheduler at %s within %g s (%s); start one with `dask scheduler`, "
              "or run here with --local N" % (scheduler, connect_timeout, e), file=log)
        return 1
    try:
        workers = len(client.scheduler_info()["workers"])
        print("nprt: dask: %d jobs (%d done before) on %s, %d workers" %
              (len(todo), skipped, scheduler or "a local cluster", workers), file=log)
        t0 = time.monotonic()
        futures = {client.submit(jobs.run, j, manifest_dir, job_threads, pure=False,
                                 key="nprt-job-%d-%s" % (j["index"], j["id"])): j for j in todo}
        done = failed = 0
        for k, fut in enumerate(as_completed(futures), 1):
            job = futures[fut]
            try:
                result = fut.result()
            except Exception as e:  # the task itself failed (a worker lost too often, say), not the job
                result = _fail(job, "dask: %s: %s" % (type(e).__name__, e))
            try:
                jobs.store(result, out)
            except (OSError, ValueError) as e:  # a planted symlink, a full disk: this job fails, not the run
                result = _fail(job, "cannot store its outputs: %s" % e)
                jobs.append_status(os.path.join(out, "status.jsonl"), result["status_line"])
            done += result["done"]
            failed += not result["done"]
            print("nprt: dask: %d/%d %s %s, %.1f s" % (k, len(todo), job["id"], "done" if result["done"] else
                  "failed: " + json.loads(result["status_line"]).get("error", ""), time.monotonic() - t0), file=log)
        seconds = time.monotonic() - t0
        print("nprt: dask: %d jobs: %d done, %d skipped (done before), %d failed; %d bad lines; %.1f s, %.2f jobs/s "
              "-> %s" % (len(m["jobs"]), done, skipped, failed, len(m["errors"]), seconds,
                         (done + failed) / seconds if seconds > 0 else 0.0, os.path.join(out, "status.jsonl")),
              file=log)
        return 0 if failed == 0 and not m["errors"] else 1
    finally:
        client.close()
        if cluster is not None:
            cluster.close()


def main(argv=None):
    p = argparse.ArgumentParser(prog="python3 -m nprt.dask", description=__doc__.split("\n\n")[0])
    p.add_argument("manifest", help="jobs, one JSON object per line, as nprt batch takes them")
    p.add_argument("--out", required=True, help="folder for the jobs' outputs and status.jsonl")
    where = p.add_mutually_exclusive_group(required=True)
    where.add_argument("--scheduler", help="the cluster's scheduler, tcp://HOST:PORT")
    where.add_argument("--local", type=int, metavar="N", help="start a cluster of N worker processes here")
    p.add_argument("--job-threads", type=int, default=None,
                   help="--threads for each job (default: nprt's, every core of the worker's machine)")
    p.add_argument("--connect-timeout", type=float, default=5.0, help="seconds to wait for the scheduler")
    a = p.parse_args(argv)
    if a.local is not None and a.local < 1:
        p.error("--local: expected a number of workers >= 1")
    try:
        return run(a.manifest, a.out, a.scheduler, a.local, a.job_threads, a.connect_timeout)
    except ValueError as e:  # the manifest cannot be read
        print("nprt: error: %s" % e, file=sys.stderr)
        return 1


if __name__ == "__main__":
    sys.exit(main())
