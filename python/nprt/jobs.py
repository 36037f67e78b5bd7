"""Batch jobs from Python: one manifest job run where this module is (a Dask worker, say), and its
result written into an output folder laid out as ``nprt batch`` lays it out (app/batch.hpp): each
job's files under DIR, one line per job run in DIR/status.jsonl."""

import fcntl
import json
import os
import shutil
import tempfile

from . import _nprt


def run(job, manifest_dir=".", threads=None):
    """Runs `job` ({"id", "args"}) with the nprt executable in a fresh staging folder and returns
    {"id", "done", "status_line", "files": {relative path: bytes}} (files only when it is done)."""
    work_root = tempfile.mkdtemp(prefix="nprt-job-")
    try:
        work = os.path.join(work_root, "out")
        r = _nprt.run_job(str(job["id"]), [str(a) for a in job["args"]], os.path.abspath(manifest_dir), work,
                          int(threads or 0))
        files = {}
        if r["done"]:
            for rel in r["outputs"]:
                with open(os.path.join(work, rel), "rb") as f:
                    files[rel] = f.read()
        return {"id": r["id"], "done": r["done"], "status_line": r["status_line"], "files": files}
    finally:
        shutil.rmtree(work_root, ignore_errors=True)


def write_atomic(path, data):
    """Writes bytes to `path` through a temporary in the same folder, fsync'ed and renamed over it."""
    folder = os.path.dirname(path) or "."
    os.makedirs(folder, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix="." + os.path.basename(path) + ".tmp", dir=folder)
    try:
        with os.fdopen(fd, "wb") as f:
            f.write(data)
            f.flush()
            os.fsync(f.fileno())
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise


def append_status(status_file, line):
    """Appends one line to status.jsonl under an flock, as nprt batch does (one write, fsync'ed; a last
    line left without its newline by a kill is ended first)."""
    fd = os.open(status_file, os.O_RDWR | os.O_CREAT | os.O_APPEND, 0o644)
    try:
        fcntl.flock(fd, fcntl.LOCK_EX)
        text = line + "\n"
        size = os.fstat(fd).st_size
        if size > 0 and os.pread(fd, 1, size - 1) != b"\n":
            text = "\n" + text
        os.write(fd, text.encode())
        os.fsync(fd)
    finally:
        os.close(fd)


def read_status(status_file):
    """Each id's last status in status.jsonl ("done" or "failed"); lines that do not parse are skipped."""
    last = {}
    if not os.path.exists(status_file):
        return last
    with open(status_file, encoding="utf-8", errors="replace") as f:
        for line in f:
            try:
                j = json.loads(line)
            except ValueError:
                continue
            if isinstance(j, dict) and isinstance(j.get("id"), str) and isinstance(j.get("status"), str):
                last[j["id"]] = j["status"]
    return last


def store(result, out_dir):
    """A result of run() written into `out_dir`: its files (atomically), then its status line."""
    for rel, data in sorted(result["files"].items()):
        write_atomic(os.path.join(out_dir, rel), data)
    append_status(os.path.join(out_dir, "status.jsonl"), result["status_line"])
