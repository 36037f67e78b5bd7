"""`nprt batch` and `python3 -m nprt.dask` on a real Dask cluster here (a scheduler and two worker
processes on 127.0.0.1, started and stopped by the test): the same bytes as the serial run, every
job once in status.jsonl when a worker is killed mid-run, reruns that skip what is done and redo
what was cut off, shards that split a manifest exactly, and a clear error when there is no
scheduler. Label python (ctest), Debian's python3-distributed."""

import hashlib
import json
import os
import shutil
import signal
import socket
import subprocess
import sys
import time

import pytest

import nprt

NPRT = os.environ.get("NPRT") or nprt._nprt.executable()
MESHES = ["horse", "camel", "data/models/fandisk.off", "meshes/bunny.off"]  # the last relative to the manifest
STYLES = ["three-tone", "pencil", "normals"]
VIEWS = ["0,0", "90,10", "200,-20", "300,40"]


def job_id(mesh, style, view):
    return "%s-%s-%s" % (os.path.basename(mesh).split(".")[0], style, view.replace(",", "_"))


@pytest.fixture(scope="module")
def manifest(tmp_path_factory):
    """48 render jobs over 4 meshes, 3 styles and 4 views (their outputs in subfolders per mesh)."""
    d = tmp_path_factory.mktemp("manifest")
    (d / "meshes").mkdir()
    shutil.copy(nprt.resolve_mesh("bunny"), d / "meshes" / "bunny.off")
    lines = []
    for mesh in MESHES:
        for style in STYLES:
            for view in VIEWS:
                i = job_id(mesh, style, view)
                out = "%s/%s.png" % (i.split("-")[0], i)
                lines.append(json.dumps({"id": i, "args": ["render", "--mesh", mesh, "--style", style, "--view", view,
                                                           "--width", "160", "--height", "120", "--out", out]}))
    (d / "jobs.jsonl").write_text("\n".join(lines) + "\n")
    return d / "jobs.jsonl"


def batch(manifest, out, *extra, threads="1"):
    return subprocess.run([NPRT, "--threads", threads, "batch", "--manifest", str(manifest), "--out", str(out), *extra],
                          capture_output=True, text=True, timeout=600)


def status_lines(out):
    return [json.loads(l) for l in (out / "status.jsonl").read_text().splitlines() if l.strip()]


def outputs(out):
    """Every output file under `out` (the batch's own, status.jsonl and .nprt-*, aside) with the
    SHA-256 of its bytes."""
    files = {}
    for root, _, names in os.walk(out):
        for n in names:
            p = os.path.join(root, n)
            rel = os.path.relpath(p, out)
            if rel != "status.jsonl" and not rel.startswith(".nprt-"):
                files[rel] = hashlib.sha256(open(p, "rb").read()).hexdigest()
    return files


@pytest.fixture(scope="module")
def serial(manifest, tmp_path_factory):
    out = tmp_path_factory.mktemp("serial")
    r = batch(manifest, out)
    assert r.returncode == 0, r.stderr
    return out


def test_serial_batch_runs_every_job_once(serial):
    lines = status_lines(serial)
    assert len(lines) == 48 and len({l["id"] for l in lines}) == 48
    assert all(l["status"] == "done" and l["exit"] == 0 and len(l["outputs"]) == 1 for l in lines)
    files = outputs(serial)
    assert len(files) == 48 and all(f.endswith(".png") for f in files)
    assert not list(serial.glob(".nprt-staging-*"))  # the staging folder is gone


def test_the_batch_output_is_the_plain_commands_output(serial, manifest, tmp_path):
    job = json.loads(manifest.read_text().splitlines()[-1])  # the bunny, by a path relative to the manifest
    args = [a if a != "meshes/bunny.off" else str(manifest.parent / a) for a in job["args"]]
    args[args.index("--out") + 1] = str(tmp_path / "one.png")
    subprocess.run([NPRT, *args], check=True, capture_output=True)
    out = job["args"][job["args"].index("--out") + 1]
    assert (tmp_path / "one.png").read_bytes() == (serial / out).read_bytes()


def test_rerun_skips_what_is_done_and_redoes_what_was_cut_off(serial, manifest, tmp_path):
    out = tmp_path / "rerun"
    shutil.copytree(serial, out)
    r = batch(manifest, out)
    assert r.returncode == 0 and "0 done, 48 skipped (done before)" in r.stderr
    assert len(status_lines(out)) == 48
    # A job cut off: its output gone, its status line never written, a staging folder and half a
    # status line left behind (a kill in the middle of the append).
    victim = status_lines(out)[5]
    want = (out / victim["outputs"][0]).read_bytes()
    kept = [l for l in (out / "status.jsonl").read_text().splitlines() if json.loads(l)["id"] != victim["id"]]
    (out / "status.jsonl").write_text("\n".join(kept) + '\n{"id": "' + victim["id"][:4])
    (out / victim["outputs"][0]).unlink()
    (out / ".nprt-staging-x1y2z3" / "out").mkdir(parents=True)  # a killed run's

    r = batch(manifest, out)
    assert r.returncode == 0 and "1 done, 47 skipped (done before)" in r.stderr, r.stderr
    assert (out / victim["outputs"][0]).read_bytes() == want
    assert not list(out.glob(".nprt-staging-*"))
    lines = status_lines_tolerant(out)
    assert [l["id"] for l in lines].count(victim["id"]) == 1 and len(lines) == 48


def status_lines_tolerant(out):
    lines = []
    for l in (out / "status.jsonl").read_text().splitlines():
        try:
            lines.append(json.loads(l))
        except ValueError:
            pass
    return lines


def test_shards_split_the_manifest_exactly(serial, manifest, tmp_path):
    out = tmp_path / "shards"
    for i in range(3):
        r = batch(manifest, out, "--shard", "%d/3" % i)
        assert r.returncode == 0, r.stderr
        assert "%d/3: 16 jobs: 16 done" % i in r.stderr
    ids = [l["id"] for l in status_lines(out)]
    assert len(ids) == 48 and len(set(ids)) == 48
    assert outputs(out) == outputs(serial)
    for bad in ("3/3", "1", "a/2", "0/0"):
        r = batch(manifest, out, "--shard", bad)
        assert r.returncode == 2 and "--shard: expected I/N with 0 <= I < N" in r.stderr


def test_bad_lines_are_named_and_the_other_jobs_still_run(tmp_path):
    m = tmp_path / "jobs.jsonl"
    good = {"id": "ok", "args": ["render", "--mesh", "horse", "--width", "32", "--height", "24", "--out", "ok.png"]}
    m.write_text("\n".join([json.dumps(good), "{not json", json.dumps({"id": "x"}), "",
                            json.dumps({"id": "fails", "args": ["render", "--mesh", "no-such-mesh", "--out", "f.png"]}),
                            json.dumps(good)]) + "\n")
    r = batch(m, tmp_path / "out")
    assert r.returncode == 1
    assert "jobs.jsonl:2: expected one JSON object" in r.stderr
    assert 'jobs.jsonl:3: expected a JSON object with "id"' in r.stderr
    assert "jobs.jsonl:6: expected a new id, found 'ok' again (first on line 1)" in r.stderr
    by_id = {l["id"]: l for l in status_lines(tmp_path / "out")}
    assert by_id["ok"]["status"] == "done" and (tmp_path / "out" / "ok.png").exists()
    assert by_id["fails"]["status"] == "failed" and by_id["fails"]["exit"] == 2
    assert "no-such-mesh" in by_id["fails"]["error"] and not (tmp_path / "out" / "f.png").exists()


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def start(args, log):
    return subprocess.Popen([sys.executable, "-m", *args], stdout=log, stderr=subprocess.STDOUT)


def test_dask_cluster_same_bytes_and_a_killed_worker_loses_nothing(serial, manifest, tmp_path):
    port = free_port()
    address = "tcp://127.0.0.1:%d" % port
    log = open(tmp_path / "cluster.log", "w")
    procs = [start(["distributed.cli.dask_scheduler", "--host", "127.0.0.1", "--port", str(port), "--no-dashboard"],
                   log)]
    try:
        workers = [start(["distributed.cli.dask_worker", address, "--nthreads", "1", "--no-nanny", "--no-dashboard",
                          "--name", "w%d" % k], log) for k in range(2)]
        procs += workers
        from distributed import Client
        with Client(address, timeout=60) as c:
            c.wait_for_workers(2, timeout=60)
        out = tmp_path / "dask"
        driver = subprocess.Popen([sys.executable, "-m", "nprt.dask", str(manifest), "--out", str(out), "--scheduler",
                                   address, "--job-threads", "1"], stderr=subprocess.PIPE, text=True)
        status = out / "status.jsonl"
        deadline = time.monotonic() + 300
        while not (status.exists() and len(status.read_text().splitlines()) >= 8):
            assert driver.poll() is None and time.monotonic() < deadline, "the run ended before the kill"
            time.sleep(0.05)
        workers[0].send_signal(signal.SIGKILL)  # in the middle of a job, most likely
        _, err = driver.communicate(timeout=300)
        assert driver.returncode == 0, err
        assert "48 jobs: 48 done" in err
        lines = status_lines(out)
        ids = [l["id"] for l in lines]
        assert len(ids) == 48 and len(set(ids)) == 48 and all(l["status"] == "done" for l in lines)
        assert outputs(out) == outputs(serial)
        # A rerun on the one worker left: nothing to do.
        r = subprocess.run([sys.executable, "-m", "nprt.dask", str(manifest), "--out", str(out), "--scheduler",
                            address], capture_output=True, text=True, timeout=120)
        assert r.returncode == 0 and "0 done, 48 skipped (done before)" in r.stderr, r.stderr
    finally:
        for p in procs:
            p.kill()
            p.wait()
        log.close()


def test_an_unreachable_scheduler_is_a_clear_error_within_10_s(manifest, tmp_path):
    t0 = time.monotonic()
    r = subprocess.run([sys.executable, "-m", "nprt.dask", str(manifest), "--out", str(tmp_path / "o"), "--scheduler",
                        "tcp://127.0.0.1:%d" % free_port()], capture_output=True, text=True, timeout=60)
    assert time.monotonic() - t0 < 10
    assert r.returncode == 1
    assert "nprt: error: cannot reach the Dask scheduler at tcp://127.0.0.1:" in r.stderr, r.stderr
