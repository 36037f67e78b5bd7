"""Batch jobs from Python: one manifest job run where this module is (a Dask worker, say), and its
result written into an output folder laid out as ``nprt batch`` lays it out (app/batch.hpp): each
job's files under DIR, one line per job run in DIR/status.jsonl."""

import fcntl
import json
import os
import shutil
import tempfile

from . import _nprt


def run(job, manifest_dir=".", threads=None, timeout=86400.0):
    """Runs `job` ({"id", "args"}) with the nprt executable in a fresh private staging folder (killed
    after `timeout` seconds) and returns {"id", "done", "status_line", "files": {relative path:
    bytes}} (files only when it is done)."""
    work_root = tempfile.mkdtemp(prefix="nprt-job-")
    try:
        work = os.path.join(work_root, "out")
        r = _nprt.run_job(str(job["id"]), [str(a) for a in job["args"]], os.path.abspath(manifest_dir), work_root,
                          int(threads or 0), float(timeout))
        files = {}
        if r["done"]:
            for rel in r["outputs"]:
                with open(os.path.join(work, rel), "rb") as f:
                    files[rel] = f.read()
        return {"id": r["id"], "done": r["done"], "status_line": r["status_line"], "files": files}
    finally:
        shutil.rmtree(work_root, ignore_errors=True)


def _open_folder(out_dir, rel_parent):
    """The folder `rel_parent` under `out_dir` as a descriptor, made as needed, each step opened
    with O_NOFOLLOW: a symlink planted under out_dir is refused, never followed (app/batch.cpp)."""
    fd = os.open(out_dir, os.O_RDONLY | os.O_DIRECTORY)
    try:
        for part in [p for p in rel_parent.split("/") if p]:
            if part in ("..", "."):
                raise ValueError("cannot move into %s: expected a plain relative path" % out_dir)
            try:
                os.mkdir(part, 0o755, dir_fd=fd)
            except FileExistsError:
                pass
            try:
                nxt = os.open(part, os.O_RDONLY | os.O_DIRECTORY | os.O_NOFOLLOW, dir_fd=fd)
            except OSError as e:
                raise ValueError("cannot move into %s: %s is not a folder (a symlink?): %s" %
                                 (out_dir, os.path.join(out_dir, rel_parent), e.strerror)) from None
            os.close(fd)
            fd = nxt
        return fd
    except BaseException:
        os.close(fd)
        raise


def write_atomic(path, data, out_dir=None):
    """Writes bytes to `path` through a temporary in the same folder, fsync'ed and renamed over it;
    with `out_dir`, `path` is relative to it and no symlink under it is followed."""
    if out_dir is None:
        out_dir, path = os.path.dirname(os.path.abspath(path)), os.path.basename(path)
    rel_parent, name = os.path.split(path)
    dfd = _open_folder(out_dir, rel_parent)
    tmp = ".%s.tmp%d" % (name, os.getpid())
    try:
        fd = os.open(tmp, os.O_WRONLY | os.O_CREAT | os.O_EXCL | os.O_NOFOLLOW, 0o644, dir_fd=dfd)
        try:
            with os.fdopen(fd, "wb") as f:
                f.write(data)
                f.flush()
                os.fsync(f.fileno())
            os.replace(tmp, name, src_dir_fd=dfd, dst_dir_fd=dfd)
        except BaseException:
            try:
                os.unlink(tmp, dir_fd=dfd)
            except FileNotFoundError:
                pass
            raise
    finally:
        os.close(dfd)


def append_status(status_file, line):
    """Appends one line to status.jsonl as nprt batch does (app/batch.hpp appendStatus: one write
    under an flock, fsync'ed, the line whole or not at all; a torn last line removed first)."""
    _nprt.append_status(str(status_file), line)


def lock_folder(out_dir, wait=False):
    """The lock a whole nprt batch run holds on its output folder (every byte of
    DIR/.nprt-batch.lock, app/batch.cpp): a descriptor to keep open for the run; raises
    RuntimeError when another run, or a shard, holds it."""
    fd = os.open(os.path.join(out_dir, ".nprt-batch.lock"), os.O_RDWR | os.O_CREAT | os.O_NOFOLLOW, 0o644)
    try:
        fcntl.lockf(fd, fcntl.LOCK_EX | (0 if wait else fcntl.LOCK_NB), 0, 0)
    except OSError:
        os.close(fd)
        raise RuntimeError("%s: another nprt batch is running on this output folder (it holds .nprt-batch.lock); "
                           "wait for it to end" % out_dir) from None
    return fd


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
        write_atomic(rel, data, out_dir)
    append_status(os.path.join(out_dir, "status.jsonl"), result["status_line"])
