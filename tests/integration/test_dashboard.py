#!/usr/bin/python3
"""The dashboard (docs/dashboard.md) on real masters: `--http` during a run
and `serve` over finished run dirs. The JSON API returns exactly what run.db
holds; bad paths, methods and run numbers get 4xx; beyond loopback needs
--http-remote and then the token; an open event stream does not keep the
master from exiting; and Debian's headless Chromium, driven by
playwright-core (tests/browser/), sees the page of a live run: the name, the
generation count advancing, a drawn chart, the worker table, the replay
canvas with the creature, whose replayed fitness equals the stored one."""
import http.client
import json
import os
import pwd
import re
import shutil
import signal
import socket
import sqlite3
import subprocess
import sys
import tempfile
import time
import unittest
import urllib.error
import urllib.request

sys.path.insert(0, os.path.dirname(__file__))
from service_harness import BIN, SOURCE, Run  # noqa: E402

EXPERIMENT = """
name: "dash"
seed: 3
population_size: 32
min_modules: 4
max_modules: 8
stop { generations: 3 }
"""
BROWSER_DIR = os.path.join(SOURCE, "tests", "browser")


def get(url, method="GET", data=None, headers=None):
    """(status, parsed JSON or text, headers) of one request."""
    request = urllib.request.Request(url, method=method, data=data, headers=headers or {})
    try:
        with urllib.request.urlopen(request, timeout=30) as response:
            body, status, got = response.read(), response.status, response.headers
    except urllib.error.HTTPError as e:
        body, status, got = e.read(), e.code, e.headers
    if got.get("Content-Type", "").startswith("image/"):
        return status, body, got
    text = body.decode()
    if got.get("Content-Type", "").startswith("application/json"):
        return status, json.loads(text), got
    return status, text, got


def wait_for_file(path, process, timeout=30):
    deadline = time.time() + timeout
    while time.time() < deadline:
        if os.path.exists(path) and os.path.getsize(path) > 0:
            with open(path) as f:
                return f.read().strip()
        if process.poll() is not None:
            break
        time.sleep(0.05)
    raise AssertionError(f"no {path}")


def stored_generations(run_dir):
    with sqlite3.connect(f"file:{run_dir}/run.db?mode=ro", uri=True) as db:
        db.row_factory = sqlite3.Row
        return [dict(r) for r in db.execute("SELECT * FROM generation ORDER BY generation")]


def stored_operators(run_dir):
    with sqlite3.connect(f"file:{run_dir}/run.db?mode=ro", uri=True) as db:
        return {op: (applied, fallbacks, kept) for op, applied, fallbacks, kept in db.execute(
            "SELECT operator, SUM(applied), SUM(fallbacks), SUM(kept) FROM operator_stats GROUP BY operator")}


class Serving:
    """`molecube-master serve` over run dirs, for a `with` block: its URL."""

    def __init__(self, *run_dirs, http="127.0.0.1:0", extra=()):
        argv = [f"{BIN}/molecube-master", "serve", "--http", http, *extra]
        for d in run_dirs:
            argv += ["--run-dir", d]
        self.process = subprocess.Popen(argv, stdout=subprocess.PIPE, text=True)

    def __enter__(self):
        return self.process.stdout.readline().strip()

    def __exit__(self, *exc):
        self.process.terminate()
        self.code = self.process.wait(timeout=10)
        self.process.stdout.close()


def finished_run(experiment=EXPERIMENT, extra=()):
    run = Run(experiment)
    run.start_master(workers=2, extra=list(extra))
    assert run.wait(run.master) == 0, run.log(run.master)
    return run


class Api(unittest.TestCase):
    def assert_matches_store(self, base, run_dir):
        status, generations, _ = get(base + "api/runs/0/generations")
        self.assertEqual(status, 200)
        stored = stored_generations(run_dir)
        self.assertEqual(len(generations), len(stored))
        for served, row in zip(generations, stored):
            for key in ("generation", "best", "mean", "median", "worst", "best_modules", "ok", "unstable",
                        "invalid", "simulations", "requeued", "workers", "wall_seconds", "kept_spread",
                        "completed_at"):
                self.assertEqual(served[key], row[key], f"generation {row['generation']} {key}")
            self.assertEqual(served["digest"], row["population_digest"])
        status, operators, _ = get(base + "api/runs/0/operators")
        self.assertEqual({o["operator"]: (o["applied"], o["fallbacks"], o["kept"]) for o in operators},
                         stored_operators(run_dir))
        status, s, _ = get(base + "api/status")
        self.assertEqual(s["generation"], len(stored))
        self.assertEqual(s["best_fitness"], max(r["best"] for r in stored))
        self.assertEqual(s["evaluations"], len(stored) * 32)

    def test_live_run(self):
        run = Run(EXPERIMENT.replace("generations: 3", "generations: 200"))
        try:
            run.start_master(workers=2, extra=["--http", "127.0.0.1:0"])
            base = wait_for_file(os.path.join(run.run_dir, "dashboard.url"), run.master)
            self.assertRegex(base, r"^http://127\.0\.0\.1:\d+/$")
            run.wait_for_log(run.master, r"generation +1:", timeout=120)
            # The log line comes when the generation is done; its checkpoint
            # commits on the store's own thread beside the next one
            # (master/store/store_writer.h), and the status reads the store.
            deadline = time.time() + 30
            while True:
                status, s, _ = get(base + "api/status")
                if status != 200 or s.get("generation", 0) >= 2 or time.time() > deadline:
                    break
                time.sleep(0.1)
            self.assertEqual(status, 200)
            for key in ("experiment", "generation", "evaluations", "best_fitness", "workers"):
                self.assertIn(key, s)
            self.assertEqual((s["experiment"], s["state"], s["workers"]), ("dash", "running", 2))
            self.assertGreaterEqual(s["generation"], 2)
            status, workers, _ = get(base + "api/runs/0/workers")
            self.assertEqual(len(workers), 2)
            self.assertTrue(all(w["connected"] and w["threads"] == 1 for w in workers), workers)
            self.assertGreater(sum(w["tasks_done"] for w in workers), 0)
            # An event stream, held open while the master is stopped: it tells the
            # end, and ends, and so does the master.
            host, port = re.match(r"http://([^:]+):(\d+)/", base).groups()
            stream = http.client.HTTPConnection(host, int(port), timeout=30)
            stream.request("GET", "/api/events")
            events = stream.getresponse()
            self.assertEqual(events.getheader("Content-Type"), "text/event-stream")
            first = events.readline() + events.readline()
            self.assertTrue(first.startswith(b"event: status\ndata: ["), first)
            run.master.send_signal(2)
            self.assertEqual(run.wait(run.master, timeout=20), 130, run.log(run.master))
            rest = events.read()  # the stream ends with the master, its last state last
            stream.close()
            self.assertIn(b'"state":"interrupted"', rest.rsplit(b"event: status", 1)[-1])
        finally:
            run.close()

    def test_finished_run_exact_numbers_and_refusals(self):
        run = finished_run()
        serving = Serving(run.run_dir)
        try:
            with serving as base:
                self.check_finished_run(base, run)
            self.assertEqual(serving.code, 0)  # SIGTERM: a clean stop
        finally:
            run.close()

    def check_finished_run(self, base, run):
        """The API of `serve` over a finished run: run.db's numbers, the page
        and its scripts, the refusals, and the replay."""
        self.assertRegex(base, r"^http://127\.0\.0\.1:\d+/$")
        self.assert_matches_store(base, run.run_dir)
        _, s, _ = get(base + "api/status")
        self.assertEqual(s["state"], "finished")
        self.assertEqual(get(base + "api/runs/0/config")[1]["text"].count('name: "dash"'), 1)
        status, page, _ = get(base)
        self.assertEqual(status, 200)
        self.assertIn("<title>molecube-evo dashboard</title>", page)
        for path in ("dashboard.js", "vendor/chart.min.js", "vendor/three.min.js"):
            self.assertEqual(get(base + path)[0], 200, path)
        # Refusals: 4xx with a message, and the server still serves afterwards.
        for path, code in (("nothing", 404), ("api/runs/7/status", 404), ("api/runs/x/status", 404),
                           ("api/runs/0/replay/99", 404), ("api/runs/0/images/..%2Frun.db", 404),
                           ("api/runs/0/images/nope.png", 404)):
            status, body, _ = get(base + path)
            self.assertEqual(status, code, path)
            self.assertIn("error", body, path)
        for method in ("POST", "PUT", "DELETE", "PATCH"):
            status, body, headers = get(base + "api/status", method=method, data=b"x")
            self.assertEqual(status, 405, method)
            self.assertEqual(headers.get("Allow"), "GET")
        status, _, _ = get(base + "api/status", headers={"Range": "bytes=9-1"})
        self.assertLess(status, 500)
        self.assertEqual(get(base + "api/status")[0], 200)
        # The replay: the stored best of the last generation, replayed bit for bit.
        last = len(stored_generations(run.run_dir)) - 1
        status, replay, _ = get(base + f"api/runs/0/replay/{last}")
        self.assertEqual(status, 200)
        self.assertEqual(replay["format"], "molecube-replay-1")
        self.assertTrue(replay["matches_stored"], replay["stored_fitness"])
        self.assertEqual(replay["stored_fitness"], stored_generations(run.run_dir)[last]["best"])
        self.assertGreater(len(replay["frames"]), 100)
        self.assertTrue(os.path.exists(os.path.join(run.run_dir, "dashboard", f"replay-{last}.json")))

    def test_remote_needs_flag_and_token(self):
        run = finished_run()
        try:
            refused = subprocess.run([f"{BIN}/molecube-master", "serve", "--run-dir", run.run_dir,
                                      "--http", "0.0.0.0:0"], capture_output=True, text=True, timeout=30)
            self.assertEqual(refused.returncode, 2)
            self.assertIn("--http-remote", refused.stderr + refused.stdout)
            serving = Serving(run.run_dir, http="0.0.0.0:0", extra=["--http-remote"])
            with serving as url:
                # Links to click: this machine's name first, then its addresses, loopback last.
                match = re.match(r"^http://([^:/]+):(\d+)/\?token=([0-9a-f]{32})$", url)
                self.assertTrue(match, url)
                self.assertEqual(match.group(1), socket.gethostname())
                port, token = match.group(2), match.group(3)
                links = [url]
                while not links[-1].startswith("http://127."):
                    links.append(serving.process.stdout.readline().strip())
                    self.assertRegex(links[-1], rf"^http://[0-9.]+:{port}/\?token={token}$")
                base = f"http://127.0.0.1:{port}/"
                self.assertEqual(get(base + "api/status")[0], 401)
                self.assertEqual(get(base + "api/status?token=" + "0" * 32)[0], 401)
                status, _, headers = get(base + "?token=" + token)
                self.assertEqual(status, 200)
                cookie = headers.get("Set-Cookie").split(";")[0]
                self.assertEqual(get(base + "api/status", headers={"Cookie": cookie})[0], 200)
        finally:
            run.close()
        # The master's own dashboard: the log names the links without the
        # token, and the file beside the run, readable by its user only, has them.
        run = Run(EXPERIMENT)
        try:
            run.start_master(workers=2, extra=["--http", "0.0.0.0:0", "--http-remote"])
            self.assertEqual(run.wait(run.master), 0, run.log(run.master))
            log = run.log(run.master)
            url_file = os.path.join(run.run_dir, "dashboard.url")
            with open(url_file) as f:
                links = f.read().split()
            self.assertEqual(os.stat(url_file).st_mode & 0o777, 0o600)
            token = re.search(r"token=([0-9a-f]{32})", links[0]).group(1)
            self.assertNotIn(token, log)
            self.assertIn(f"http://{socket.gethostname()}:", log)
            self.assertIn(f"readable by you only", log)
            self.assertTrue(all(link.endswith("?token=" + token) for link in links), links)
        finally:
            run.close()

    def test_bad_http_flags(self):
        run = Run(EXPERIMENT)
        for spec, message in (("127.0.0.1:99999", "not a number in [0, 65535]"), ("host:", "is not a number"),
                              ("0.0.0.0:8080", "--http-remote")):
            result = subprocess.run([f"{BIN}/molecube-master", "--config", run.config, "--run-dir",
                                     run.path("bad-" + spec.replace(":", "_")), "--http", spec, "--workers", "0"],
                                    capture_output=True, text=True, timeout=30)
            self.assertEqual(result.returncode, 2, spec)
            self.assertIn(message, result.stderr + result.stdout, spec)
        missing = subprocess.run([f"{BIN}/molecube-master", "serve", "--run-dir", "/nonexistent", "--http", ":0"],
                                 capture_output=True, text=True, timeout=30)
        self.assertEqual(missing.returncode, 2)
        self.assertIn("/nonexistent: no run.db", missing.stderr + missing.stdout)


class Serve(unittest.TestCase):
    def test_two_runs_side_by_side_and_a_campaign_dir(self):
        a = finished_run()
        b = finished_run(EXPERIMENT.replace("seed: 3", "seed: 4"))
        campaign = os.path.join(a.dir, "campaign")
        os.makedirs(campaign)
        for name, run in (("dash-seed-3", a), ("dash-seed-4", b)):
            shutil.copytree(run.run_dir, os.path.join(campaign, name))
        try:
            for dirs in ([a.run_dir, b.run_dir], [campaign]):
                with Serving(*dirs) as base:
                    _, runs, _ = get(base + "api/runs")
                    self.assertEqual([r["seed"] for r in runs], [3, 4])
                    self.assertEqual(get(base + "api/campaign")[:2], (200, None))  # not a live campaign
                    for i, run in enumerate((a, b)):
                        _, generations, _ = get(base + f"api/runs/{i}/generations")
                        self.assertEqual([g["best"] for g in generations],
                                         [r["best"] for r in stored_generations(run.run_dir)])
        finally:
            a.close()
            b.close()


def as_nobody(argv):
    """argv run as the user nobody, who cannot write what root made (root
    ignores permission bits, so a test as root proves nothing)."""
    return ["setpriv", "--reuid=nobody", "--regid=nogroup", "--clear-groups", "--", *argv]


def files_of(tree):
    """Every file under tree with its size and mtime: what a reader must not change."""
    return {os.path.relpath(os.path.join(d, f), tree): (os.stat(os.path.join(d, f)).st_size,
                                                        os.stat(os.path.join(d, f)).st_mtime_ns)
            for d, _, names in os.walk(tree) for f in names}


class ReadOnlyRunDir(unittest.TestCase):
    """A colleague's finished run dir, which this user may read but not write:
    serve, report and molecube-view --run-dir all work, and change nothing in it."""

    def setUp(self):
        self.scratch = tempfile.mkdtemp(prefix="molecube-read-only-")
        self.addCleanup(shutil.rmtree, self.scratch, True)
        os.chmod(self.scratch, 0o755)
        # Programs nobody can execute (the build tree may sit under a private home).
        self.bin = os.path.join(self.scratch, "bin")
        os.makedirs(self.bin)
        for program in ("molecube-master", "molecube-sim", "molecube-view"):
            shutil.copy2(os.path.join(BIN, program), self.bin)
        self.writable = os.path.join(self.scratch, "mine")
        os.makedirs(self.writable)
        os.chmod(self.writable, 0o777)

    def read_only_copy(self, run_dir, name):
        shared = os.path.join(self.scratch, name)
        shutil.copytree(run_dir, shared)
        for d, dirs, names in os.walk(shared):
            for f in names:
                os.chmod(os.path.join(d, f), 0o444)
            os.chmod(d, 0o555)
        self.addCleanup(lambda: [os.chmod(d, 0o755) for d, _, _ in os.walk(shared)])
        return shared

    def run_as_nobody(self, *argv, screen=False):
        program = [os.path.join(self.bin, argv[0]), *argv[1:]]
        if screen:  # a virtual X server of nobody's own, as molecube-view needs a display
            program = ["xvfb-run", "-a", "-s", "-screen 0 640x480x24", *program]
        return subprocess.run(as_nobody(program), capture_output=True, text=True, timeout=120,
                              env={**os.environ, "HOME": self.writable})

    def test_serve_report_and_view_of_a_run_dir_the_user_cannot_write(self):
        run = finished_run()
        try:
            shared = self.read_only_copy(run.run_dir, "colleague")
        finally:
            run.close()
        before = files_of(shared)
        refused = self.run_as_nobody("molecube-master", "report", "--run-dir", shared, "--no-plot")
        self.assertEqual(refused.returncode, 2, refused.stderr)
        self.assertIn("give --out DIR", refused.stderr)
        out = os.path.join(self.writable, "report")
        report = self.run_as_nobody("molecube-master", "report", "--run-dir", shared, "--out", out, "--no-plot")
        self.assertEqual(report.returncode, 0, report.stderr)
        self.assertIn("branch_swap", report.stdout)
        self.assertTrue(os.path.exists(os.path.join(out, "fitness.csv")))
        self.assertTrue(os.path.exists(os.path.join(out, "best.pbtxt")))
        png = os.path.join(self.writable, "view.png")
        view = self.run_as_nobody("molecube-view", "--run-dir", shared, "--png", png, "--width", "160",
                                  "--height", "100", screen=True)
        self.assertEqual(view.returncode, 0, view.stderr)
        self.assertGreater(os.path.getsize(png), 1000)
        last = len(stored_generations(shared)) - 1
        # The replay cache: by default the user's cache folder, else --replay-cache.
        default_cache = os.path.join(self.writable, "xdg-cache")
        # Without a writable home: a private folder of the user's in the temporary folder.
        private = os.path.join(tempfile.gettempdir(), f"molecube-evo-replays-{pwd.getpwnam('nobody').pw_uid}")
        shutil.rmtree(private, ignore_errors=True)
        self.addCleanup(shutil.rmtree, private, True)
        for extra, env, cache in (([], {"XDG_CACHE_HOME": default_cache}, os.path.join(default_cache, "molecube-evo", "replays")),
                                  (["--replay-cache", os.path.join(self.writable, "chosen")], {},
                                   os.path.join(self.writable, "chosen")),
                                  ([], {"XDG_CACHE_HOME": "", "HOME": "/nonexistent"}, private)):
            serve = subprocess.Popen(as_nobody([os.path.join(self.bin, "molecube-master"), "serve", "--http",
                                                "127.0.0.1:0", "--run-dir", shared, *extra]),
                                     stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                                     env={**os.environ, **env})
            try:
                base = serve.stdout.readline().strip()
                self.assertTrue(base.startswith("http://"), serve.stderr.read() if not base else base)
                status, s, _ = get(base + "api/status")
                self.assertEqual((status, s["generation"]), (200, last + 1))
                status, replay, _ = get(base + f"api/runs/0/replay/{last}")
                self.assertEqual(status, 200, replay)
                self.assertTrue(replay["matches_stored"], replay["stored_fitness"])
            finally:
                serve.terminate()
                serve.wait(timeout=10)
                serve.stdout.close()
                serve.stderr.close()
            cached = [f for _, _, names in os.walk(cache) for f in names]
            self.assertIn(f"replay-{last}.json", cached, cache)
        self.assertEqual(os.stat(private).st_mode & 0o777, 0o700)
        self.assertEqual(files_of(shared), before)

    def test_an_older_run_dir_left_in_wal_mode_reads_too(self):
        # Fixture v5 was written before closed runs left WAL mode: a run.db in
        # WAL mode with no -shm beside it, in a folder nobody may write.
        shared = os.path.join(self.scratch, "old")
        os.makedirs(shared)
        shutil.copy(os.path.join(SOURCE, "tests", "fixtures", "run-store", "v5", "run.db"), shared)
        shared = self.read_only_copy(shared, "old-read-only")
        with open(os.path.join(shared, "run.db"), "rb") as f:
            self.assertEqual(f.read(20)[18:20], b"\x02\x02")  # WAL mode
        before = files_of(shared)
        report = self.run_as_nobody("molecube-master", "report", "--run-dir", shared, "--out",
                                    os.path.join(self.writable, "old"), "--no-plot")
        self.assertEqual(report.returncode, 0, report.stderr)
        self.assertIn("physics version 1", report.stdout)
        self.assertEqual(files_of(shared), before)

    def test_a_write_ahead_log_it_cannot_read_is_refused_not_hidden(self):
        # A live run's run.db and run.db-wal copied without the -shm onto a
        # folder nobody may write: SQLite cannot read the log there, and the
        # file alone would miss the latest generations. Refused, by name.
        shared = os.path.join(self.scratch, "wal")
        os.makedirs(shared)
        shutil.copy(os.path.join(SOURCE, "tests", "fixtures", "run-store", "v5", "run.db"), shared)
        with open(os.path.join(shared, "run.db-wal"), "wb") as f:
            f.write(b"\x37\x7f\x06\x82" + b"\0" * 28)
        shared = self.read_only_copy(shared, "wal-read-only")
        report = self.run_as_nobody("molecube-master", "report", "--run-dir", shared, "--out",
                                    os.path.join(self.writable, "wal"), "--no-plot")
        self.assertEqual(report.returncode, 2, report.stderr)
        self.assertIn("run.db-wal holds writes", report.stderr)


class Images(unittest.TestCase):
    def test_report_images_on_the_page(self):
        run = finished_run(EXPERIMENT.replace("generations: 3", "generations: 5"))
        try:
            drawn = subprocess.run([f"{BIN}/molecube-master", "report", "--run-dir", run.run_dir, "--no-plot",
                                    "--images", "--image-every", "2"], capture_output=True, text=True, timeout=120)
            self.assertEqual(drawn.returncode, 0, drawn.stderr)
            expected = ["contact-sheet.png", "gen-0000.png", "gen-0002.png", "gen-0004.png"]
            self.assertEqual(sorted(f for f in os.listdir(os.path.join(run.run_dir, "images")) if f.endswith(".png")),
                             expected)
            with Serving(run.run_dir) as base:
                self.assertEqual(get(base + "api/runs/0/images")[1], expected)
                status, png, headers = get(base + "api/runs/0/images/gen-0004.png")
                self.assertEqual((status, headers.get("Content-Type")), (200, "image/png"))
        finally:
            run.close()


def browser_available():
    if not os.path.exists("/usr/bin/chromium"):
        return "Debian's chromium is not installed (deploy/bootstrap.sh installs it)"
    if not os.path.isdir(os.path.join(BROWSER_DIR, "node_modules", "playwright-core")):
        return "tests/browser has no node_modules (deploy/bootstrap.sh runs npm ci there)"
    return None


def assemble_quick_start():
    """experiments/assemble-quick.pbtxt's first 3 generations: its best of
    generation 2 welds its copies in every trial (docs/reconfiguration.md)."""
    with open(os.path.join(SOURCE, "experiments", "assemble-quick.pbtxt")) as f:
        return re.sub(r"stop \{ generations: \d+ \}", "stop { generations: 3 }", f.read())


class BrowserAssembly(unittest.TestCase):
    def test_the_replay_of_an_assembly_run_shows_its_welds_stages_and_events(self):
        reason = browser_available()
        if reason:
            self.fail(reason)
        run = finished_run(assemble_quick_start())
        try:
            with Serving(run.run_dir) as base:
                _, replay, _ = get(base + "api/runs/0/replay/2")
                shot = os.path.join(os.path.dirname(os.path.abspath(BIN)), "dashboard-assembly-test.png")
                checked = subprocess.run(["node", os.path.join(BROWSER_DIR, "dashboard_check.js"), base,
                                          shot, "1"], capture_output=True, text=True, timeout=180,
                                         cwd=BROWSER_DIR)
            self.assertEqual(checked.returncode, 0, checked.stderr)
            seen = json.loads(checked.stdout.strip().splitlines()[-1])
            self.assertEqual(seen["errors"], [])
            self.assertEqual(seen["replay_matches"], "true", seen)
            self.assertGreater(seen["replay_creature_pixels"], 500, seen)
            # Its stages, in every frame of the motion; its events on the timeline.
            motion_frames = sum(frame["t"] > replay["rest_seconds"] for frame in replay["frames"])
            self.assertEqual(int(seen["replay_stage_frames"]), motion_frames, seen)
            self.assertFalse(seen["timeline_hidden"], seen)
            trial = [w for w in replay["welds"] if w["trial"] == replay["trial"]]
            self.assertEqual(seen["timeline_marks"], len(trial), seen)
            welded = sum(bool(frame["welded"]) for frame in replay["frames"])
            self.assertEqual(int(seen["replay_welded_frames"]), welded, seen)
            self.assertTrue(any(w["cause"] == "capture" for w in trial), trial)
            self.assertGreater(welded, 0, seen)
        finally:
            run.close()


def build_quick_start():
    """experiments/build-quick.pbtxt's first 3 generations, 32 creatures."""
    with open(os.path.join(SOURCE, "experiments", "build-quick.pbtxt")) as f:
        text = re.sub(r"stop \{ generations: \d+ \}", "stop { generations: 3 }", f.read())
    return re.sub(r"population_size: \d+", "population_size: 32", text)


class BrowserBuild(unittest.TestCase):
    def test_the_replay_of_a_build_run_shows_its_goal_slot_and_placed_blocks(self):
        reason = browser_available()
        if reason:
            self.fail(reason)
        run = finished_run(build_quick_start())
        try:
            with Serving(run.run_dir) as base:
                _, replay, _ = get(base + "api/runs/0/replay/2")
                shot = os.path.join(os.path.dirname(os.path.abspath(BIN)), "dashboard-build-test.png")
                checked = subprocess.run(["node", os.path.join(BROWSER_DIR, "dashboard_check.js"), base,
                                          shot, "1"], capture_output=True, text=True, timeout=180,
                                         cwd=BROWSER_DIR)
            self.assertEqual(checked.returncode, 0, checked.stderr)
            seen = json.loads(checked.stdout.strip().splitlines()[-1])
            self.assertEqual(seen["errors"], [])
            self.assertEqual(seen["replay_matches"], "true", seen)
            self.assertGreater(seen["replay_creature_pixels"], 500, seen)
            # The goal slot, and the frames with the block placed, as the replay has them.
            self.assertEqual(len(replay["scene"]["slots"]), 1)
            self.assertEqual(seen["replay_slots"], "1", seen)
            placed = sum(bool(frame["placed"]) for frame in replay["frames"])
            self.assertEqual(int(seen["replay_placed_frames"]), placed, seen)
            motion_frames = sum(frame["t"] > replay["rest_seconds"] for frame in replay["frames"])
            self.assertEqual(int(seen["replay_stage_frames"]), motion_frames, seen)
        finally:
            run.close()


class Browser(unittest.TestCase):
    def test_page_of_a_live_run(self):
        reason = browser_available()
        if reason:
            self.fail(reason)
        # On a slope: the replay draws its ground tilted (worker/sim/replay/upright_frame.h).
        run = Run(EXPERIMENT.replace("generations: 3", "generations: 200") +
                  "sim { ground_tilt_deg: 4 ground_tilt_azimuth_deg: 60 }\n")
        try:
            run.start_master(workers=2, extra=["--http", "127.0.0.1:0"])
            base = wait_for_file(os.path.join(run.run_dir, "dashboard.url"), run.master)
            run.wait_for_log(run.master, r"generation +1:", timeout=120)
            shot = os.path.join(os.path.dirname(os.path.abspath(BIN)), "dashboard-test.png")
            checked = subprocess.run(["node", os.path.join(BROWSER_DIR, "dashboard_check.js"), base, shot, "8"],
                                     capture_output=True, text=True, timeout=180, cwd=BROWSER_DIR)
            self.assertEqual(checked.returncode, 0, checked.stderr)
            seen = json.loads(checked.stdout.strip().splitlines()[-1])
            self.assertTrue(seen["experiment"].startswith("dash"), seen)
            self.assertEqual(seen["state"], "running")
            count = lambda text: int(text.split(" / ")[0])  # noqa: E731
            self.assertGreater(count(seen["generation_later"]), count(seen["generation_first"]), seen)
            self.assertGreater(seen["chart_pixels"], 1000, seen)
            self.assertEqual(seen["worker_rows"], 2, seen)
            self.assertEqual(seen["operator_rows"], 9, seen)
            self.assertGreater(seen["replay_creature_pixels"], 500, seen)
            self.assertEqual(seen["replay_matches"], "true", seen)
            self.assertIn("equal bit for bit", seen["replay_info"])
            self.assertAlmostEqual(float(seen["replay_ground_tilt_deg"]), 4, delta=1e-3)
            self.assertIn("4.00° slope", seen["replay_info"])
            self.assertEqual(seen["connection"], "live")
            self.assertEqual(seen["errors"], [])
            self.assertTrue(os.path.getsize(shot) > 10000)
        finally:
            run.close()


    def test_page_of_a_live_campaign(self):
        reason = browser_available()
        if reason:
            self.fail(reason)
        run = Run(EXPERIMENT.replace("generations: 3", "generations: 40"))
        try:
            run.run_dir = run.path("campaign")
            master = run.start("campaign", [f"{BIN}/molecube-master", "campaign", "--config", run.config,
                                            "--seeds", "3", "--parallel-runs", "2", "--run-dir", run.run_dir,
                                            "--workers", "2", "--http", "127.0.0.1:0"])
            base = wait_for_file(os.path.join(run.run_dir, "dashboard.url"), master)
            run.wait_for_log(master, r"generation +2:", timeout=120)
            status, campaign, _ = get(base + "api/campaign")
            self.assertEqual((status, campaign["runs_total"], campaign["state"]), (200, 3, "running"))
            shot = os.path.join(os.path.dirname(os.path.abspath(BIN)), "dashboard-campaign-test.png")
            checked = subprocess.run(["node", os.path.join(BROWSER_DIR, "campaign_check.js"), base, shot, "6"],
                                     capture_output=True, text=True, timeout=180, cwd=BROWSER_DIR)
            self.assertEqual(checked.returncode, 0, checked.stderr)
            seen = json.loads(checked.stdout.strip().splitlines()[-1])
            self.assertEqual(seen["errors"], [])
            later = seen["later"]
            self.assertFalse(later["campaign_hidden"])
            self.assertEqual(later["campaign_state"], "running")
            self.assertRegex(later["campaign_runs"], r"^\d of 3  \(\d running\)$")
            self.assertRegex(later["campaign_eta"], r"\d+ (s|min)")  # a duration, not a dash
            self.assertNotEqual(later["campaign_rate"], "–")
            # One row per run; the running ones with their rate and ETA.
            self.assertEqual(len(later["runs"]), 3)
            running = [row for row in later["runs"] if row[2] == "running"]
            self.assertTrue(running, later["runs"])
            for row in running:
                self.assertNotEqual(row[5], "–", row)
                self.assertRegex(row[6], r"\d+ (s|min)", row)
            # The generation count advances, and the curves are drawn.
            generations = lambda rows: sum(int(r[3].split(" / ")[0]) for r in rows if r[3] != "–")
            self.assertGreater(generations(later["runs"]), generations(seen["first"]["runs"]))
            self.assertGreater(later["curves"], 0)
            self.assertGreater(seen["chart_pixels"], 1000)
            master.send_signal(signal.SIGINT)
            self.assertEqual(run.wait(master), 130, run.log(master))
        finally:
            run.close()


if __name__ == "__main__":
    unittest.main()
