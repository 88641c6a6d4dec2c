#!/usr/bin/python3
"""What the dashboard's status costs on a long run: a real run.db (a tiny
run made here) grown to N generations by copying its last generation's rows
(generation, operators, individuals, trials), then `molecube-master serve`
over it, timed per request for /api/status (what every event of the event
stream sends) beside /api/runs/0/generations (which reads every generation's
row, as the status did before it asked SQLite for the best). One table of
median times and their ratio, measured in the same run (this machine is
noisy: compare the ratio, not the times).

    tests/bench/status_query.py [--generations 10000] [--requests 20] [--bin build/bin]
"""
import argparse
import os
import shutil
import sqlite3
import statistics
import subprocess
import tempfile
import time
import urllib.request

EXPERIMENT = """
name: "status-bench"
seed: 1
population_size: 16
min_modules: 2
max_modules: 4
stop { generations: 2 }
"""


def grow(db_path, generations):
    """Copies the last generation's rows until the run has `generations`."""
    db = sqlite3.connect(db_path)
    last = db.execute("SELECT MAX(generation) FROM generation").fetchone()[0]
    tables = [t for t in ("generation", "operator_stats", "individual", "individual_trial")
              if db.execute("SELECT 1 FROM sqlite_master WHERE name = ?", (t,)).fetchone()]
    columns = {t: [r[1] for r in db.execute(f"PRAGMA table_info({t})")] for t in tables}
    with db:
        for g in range(last + 1, generations):
            for t in tables:
                names = ", ".join(columns[t])
                values = ", ".join("?" if c == "generation" else c for c in columns[t])
                db.execute(f"INSERT INTO {t} ({names}) SELECT {values} FROM {t} WHERE generation = ?",
                           (g, last))
    db.execute("PRAGMA journal_mode=DELETE")
    db.close()


def median_ms(url, requests):
    times = []
    for _ in range(requests):
        start = time.perf_counter()
        with urllib.request.urlopen(url, timeout=600) as response:
            response.read()
        times.append((time.perf_counter() - start) * 1000)
    return statistics.median(times)


def main():
    parser = argparse.ArgumentParser(description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--generations", type=int, default=10000)
    parser.add_argument("--requests", type=int, default=20)
    parser.add_argument("--bin", default="build/bin")
    args = parser.parse_args()
    scratch = tempfile.mkdtemp(prefix="molecube-status-bench-")
    try:
        config = os.path.join(scratch, "bench.pbtxt")
        with open(config, "w") as f:
            f.write(EXPERIMENT)
        run_dir = os.path.join(scratch, "run")
        subprocess.run([os.path.join(args.bin, "molecube-master"), "--config", config, "--run-dir", run_dir,
                        "--workers", "2", "--log-level", "warn"], check=True)
        print(f"growing {run_dir}/run.db to {args.generations} generations ...", flush=True)
        grow(os.path.join(run_dir, "run.db"), args.generations)
        size_mb = os.path.getsize(os.path.join(run_dir, "run.db")) / 1e6
        serve = subprocess.Popen([os.path.join(args.bin, "molecube-master"), "serve", "--http", "127.0.0.1:0",
                                  "--run-dir", run_dir], stdout=subprocess.PIPE, text=True)
        try:
            base = serve.stdout.readline().strip()
            if not base.startswith("http://"):
                raise SystemExit(f"molecube-master serve did not start (exit {serve.wait()})")
            status = median_ms(base + "api/status", args.requests)
            generations = median_ms(base + "api/runs/0/generations", max(3, args.requests // 4))
        finally:
            serve.terminate()
            serve.wait(timeout=10)
        print(f"\n| run.db | request | median ms |\n|---|---|---|")
        print(f"| {args.generations} generations, {size_mb:.0f} MB | /api/status | {status:.1f} |")
        print(f"| | /api/runs/0/generations (every row) | {generations:.1f} |")
        print(f"\nstatus / every row: {status / generations:.3f}")
    finally:
        shutil.rmtree(scratch, ignore_errors=True)


if __name__ == "__main__":
    main()
