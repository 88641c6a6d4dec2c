"""Starting and stopping the real molecube processes for the integration
tests: masters and workers over loopback TCP, with their logs in files."""
import json
import os
import re
import signal
import socket
import sqlite3
import subprocess
import tempfile
import time
import zlib

BIN = os.environ.get("MOLECUBE_BIN", "build/bin")
SOURCE = os.environ.get("MOLECUBE_SOURCE_DIR", ".")
# common/wire.h kProtocolVersion, for the tests that speak the wire format by hand.
PROTOCOL_VERSION = 3

# Small enough for seconds per run on 2 cores, large enough that every
# generation has work for several workers.
SMALL_EXPERIMENT = """
name: "itest"
seed: 5
population_size: 64
min_modules: 4
max_modules: 8
stop { generations: 3 }
"""


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


class Run:
    """A scratch dir with an experiment file, and the processes started in it."""

    def __init__(self, experiment=SMALL_EXPERIMENT):
        self.dir = tempfile.mkdtemp(prefix="molecube-itest-")
        self.config = os.path.join(self.dir, "experiment.pbtxt")
        with open(self.config, "w") as f:
            f.write(experiment)
        self.processes = []

    def path(self, name):
        return os.path.join(self.dir, name)

    def start(self, name, argv):
        with open(self.path(name + ".log"), "w") as log:
            p = subprocess.Popen(argv, stdout=log, stderr=subprocess.STDOUT)
        p.log_path = self.path(name + ".log")
        self.processes.append(p)
        return p

    def start_master(self, run_dir="run", workers=0, port=None, extra=(), program="molecube-master"):
        self.port = port or free_port()
        self.endpoint = f"tcp://127.0.0.1:{self.port}"
        self.run_dir = self.path(run_dir)
        argv = [f"{BIN}/{program}", "--config", self.config, "--run-dir", self.run_dir,
                "--workers", str(workers), "--bind", self.endpoint, *extra]
        self.master = self.start("master", argv)
        return self.master

    def start_worker(self, name, threads=1, extra=()):
        argv = [f"{BIN}/molecube-worker", "--connect", self.endpoint, "--threads", str(threads),
                *extra]
        return self.start(name, argv)

    def start_lying_worker(self, name):
        """A worker that adds 100 to every fitness (the test-only build
        molecube-test-lying-worker)."""
        argv = [f"{BIN}/molecube-test-lying-worker", "--connect", self.endpoint, "--threads", "1",
                "--master-timeout", "60"]
        return self.start(name, argv)

    def wait_stopped(self, process, timeout=60):
        """Until the process has stopped itself (molecube-test-master's
        --stop-* points): its state in /proc is T."""
        deadline = time.time() + timeout
        while time.time() < deadline:
            if process.poll() is not None:
                raise AssertionError(f"{process.args[0]} ended instead of stopping:\n{self.log(process)}")
            with open(f"/proc/{process.pid}/stat") as f:
                if f.read().rsplit(")", 1)[1].split()[0] == "T":
                    return
            time.sleep(0.02)
        raise AssertionError(f"{process.args[0]} did not stop within {timeout} s:\n{self.log(process)}")

    def log(self, process):
        with open(process.log_path) as f:
            return f.read()

    def wait_for_log(self, process, pattern, count=1, timeout=30):
        deadline = time.time() + timeout
        while time.time() < deadline:
            if len(re.findall(pattern, self.log(process))) >= count:
                return
            if process.poll() is not None:
                break
            time.sleep(0.05)
        raise AssertionError(f"no {count} x /{pattern}/ in {process.log_path}:\n{self.log(process)}")

    def wait(self, process, timeout=120):
        try:
            return process.wait(timeout=timeout)
        except subprocess.TimeoutExpired:
            raise AssertionError(f"{process.args[0]} still running after {timeout} s:\n"
                                 + self.log(process))

    def summary(self):
        with open(os.path.join(self.run_dir, "summary.json")) as f:
            return json.load(f)

    def close(self):
        for p in self.processes:
            if p.poll() is None:
                try:
                    os.kill(p.pid, signal.SIGCONT)
                except ProcessLookupError:
                    pass
                p.kill()
                p.wait()


# Every column of a stored creature that is a function of seed and config.
INDIVIDUAL_COLUMNS = "generation, rank, id, hash, fitness, status, steps"


def stored(run_dir, sql):
    """The rows of `sql` on run_dir's run.db, opened read-only."""
    with sqlite3.connect(f"file:{run_dir}/run.db?mode=ro", uri=True) as db:
        return db.execute(sql).fetchall()


def serve_with_a_liar(test, run, master, honest=2):
    """--verify-elites against a lying worker: the liar starts first (it
    answers the calibration honestly, is admitted and takes the first
    tasks, so its lies offer themselves), then `honest` honest workers.
    Waits for the master's exit 0, asserts the liar was marked suspect and
    dropped, and returns the master's log."""
    liar = run.start_lying_worker("liar")
    run.wait_for_log(master, r"joined")
    for i in range(honest):
        run.start_worker(f"honest{i}")
    test.assertEqual(run.wait(master, timeout=240), 0, run.log(master))
    log = run.log(master)
    liar_id = f"{socket.gethostname()}:{liar.pid}"
    test.assertIn(f"worker {liar_id} is SUSPECT", log)
    test.assertIn(f"worker {liar_id} lost: 2 results contradicted by other workers", log)
    return log, liar_id


def run_to_completion(workers_threads, experiment=SMALL_EXPERIMENT, local_workers=0):
    """One undisturbed run with remote workers of the given thread counts;
    returns its summary."""
    run = Run(experiment)
    try:
        master = run.start_master(workers=local_workers)
        for i, threads in enumerate(workers_threads):
            run.start_worker(f"worker{i}", threads)
        rc = run.wait(master)
        assert rc == 0, run.log(master)
        return run.summary()
    finally:
        run.close()


def run_master_to_end(run, *extra, workers=2):
    """molecube-master on the run's config with local workers, to its end;
    returns its summary."""
    run.run_dir = run.path("run")
    master = run.start("master", [f"{BIN}/molecube-master", "--config", run.config,
                                  "--run-dir", run.run_dir, "--workers", str(workers), *extra])
    assert run.wait(master, timeout=280) == 0, run.log(master)
    return run.summary()


def resumed_digest(experiment, stop_after=1):
    """The population digest of a run of `experiment` stopped after
    `stop_after` generations and resumed from its run dir to its end."""
    run = Run(experiment)
    try:
        run_master_to_end(run, "--generations", str(stop_after))
        return run_master_to_end(run, "--resume")["population_digest"]
    finally:
        run.close()


def sim_json(*args):
    """molecube-sim ... --json, parsed."""
    out = subprocess.run([f"{BIN}/molecube-sim", *args, "--json"], capture_output=True, text=True)
    assert out.returncode == 0, out.stderr
    return json.loads(out.stdout)


def report_best(run):
    """molecube-master report on the run's dir; the best.pbtxt it wrote."""
    report = subprocess.run([f"{BIN}/molecube-master", "report", "--run-dir", run.run_dir],
                            capture_output=True, text=True)
    assert report.returncode == 0, report.stderr
    return os.path.join(run.run_dir, "best.pbtxt")


def view_png(creature, png, at=8):
    """molecube-view CREATURE --png PNG under Xvfb, small; its stdout. Fails
    unless it exits 0, says the replay is the stored fitness bit for bit and
    wrote an image."""
    view = subprocess.run(["xvfb-run", "-a", "-s", "-screen 0 1280x1024x24",
                           f"{BIN}/molecube-view", creature, "--png", png, "--at", str(at),
                           "--width", "160", "--height", "100"],
                          capture_output=True, text=True)
    assert view.returncode == 0, view.stdout + view.stderr
    assert "the replay matches the stored fitness bit for bit" in view.stdout, view.stdout
    assert os.path.getsize(png) > 1000, png
    return view.stdout


def read_png(path):
    """(width, height, rows of (r, g, b)) of an 8-bit RGB PNG, with the
    standard's five row filters undone."""
    with open(path, "rb") as f:
        data = f.read()
    assert data[:8] == b"\x89PNG\r\n\x1a\n", path
    pos, idat = 8, b""
    while pos < len(data):
        length = int.from_bytes(data[pos:pos + 4], "big")
        kind, body = data[pos + 4:pos + 8], data[pos + 8:pos + 8 + length]
        if kind == b"IHDR":
            width, height = int.from_bytes(body[0:4], "big"), int.from_bytes(body[4:8], "big")
            assert body[8] == 8 and body[9] == 2, "8-bit RGB expected"
        elif kind == b"IDAT":
            idat += body
        pos += 12 + length
    raw, stride, rows, prev = zlib.decompress(idat), width * 3, [], bytearray(width * 3)
    for y in range(height):
        kind, line = raw[y * (stride + 1)], bytearray(raw[y * (stride + 1) + 1:(y + 1) * (stride + 1)])
        for i in range(stride):
            a = line[i - 3] if i >= 3 else 0
            b, c = prev[i], prev[i - 3] if i >= 3 else 0
            if kind == 1:
                line[i] = (line[i] + a) & 255
            elif kind == 2:
                line[i] = (line[i] + b) & 255
            elif kind == 3:
                line[i] = (line[i] + (a + b) // 2) & 255
            elif kind == 4:
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                line[i] = (line[i] + (a if pa <= pb and pa <= pc else b if pb <= pc else c)) & 255
        rows.append([tuple(line[x * 3:x * 3 + 3]) for x in range(width)])
        prev = line
    return width, height, rows


def children_of(pid):
    try:
        with open(f"/proc/{pid}/task/{pid}/children") as f:
            return [int(x) for x in f.read().split()]
    except FileNotFoundError:
        return []


def is_gone(pid):
    """True when the process no longer runs (gone, or a zombie nobody reaped)."""
    try:
        with open(f"/proc/{pid}/stat") as f:
            return f.read().split(")")[-1].split()[0] == "Z"
    except FileNotFoundError:
        return True


def varint(n):
    out = bytearray()
    while True:
        byte = n & 0x7F
        n >>= 7
        if n:
            out.append(byte | 0x80)
        else:
            out.append(byte)
            return bytes(out)


def field(number, payload):
    """A length-delimited protobuf field."""
    return varint(number << 3 | 2) + varint(len(payload)) + payload


def field_varint(number, value):
    return varint(number << 3) + varint(value)
