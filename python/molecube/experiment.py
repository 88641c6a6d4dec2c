"""Starting a run from Python: the real molecube-master and its local
workers, as `molecube-master --config FILE --run-dir DIR` starts them."""
import os
import pathlib
import shutil
import signal
import subprocess
import sys
import tempfile

from molecube._molecube import ExperimentConfig
from molecube.run import Run

__all__ = ["programs_dir", "run_experiment"]

_PACKAGE = pathlib.Path(__file__).resolve().parent


def programs_dir():
    """Where molecube-master and molecube-worker are: $MOLECUBE_BIN_DIR; else
    beside this package, the build tree's bin/ (build/python/molecube ->
    build/bin) or the install prefix's (PREFIX/lib/python3.X/dist-packages/
    molecube -> PREFIX/bin); else the directory of molecube-master on PATH."""
    candidates = []
    if os.environ.get("MOLECUBE_BIN_DIR"):
        candidates.append(pathlib.Path(os.environ["MOLECUBE_BIN_DIR"]))
    candidates += [_PACKAGE.parents[1] / "bin", _PACKAGE.parents[3] / "bin"]
    on_path = shutil.which("molecube-master")
    if on_path:
        candidates.append(pathlib.Path(on_path).parent)
    for folder in candidates:
        if (folder / "molecube-master").is_file() and (folder / "molecube-worker").is_file():
            return folder
    raise FileNotFoundError("molecube-master and molecube-worker are not beside the package "
                            f"(looked in {', '.join(map(str, candidates))}): set MOLECUBE_BIN_DIR")


def _stop(master, log):
    """Stops the master as Ctrl-C on it does (it stops its workers, and every
    completed generation is saved), and waits for it: a minute at most, then
    SIGKILL (its workers then exit when they miss it). A second Ctrl-C kills
    it at once."""
    master.send_signal(signal.SIGINT)
    try:
        rest, _ = master.communicate(timeout=60)
        log.write(rest or "")
    except subprocess.TimeoutExpired:
        master.kill()
        master.communicate()
    except KeyboardInterrupt:
        master.kill()
        master.communicate()
        raise


def run_experiment(config, run_dir, workers=None, http=None, resume=False, log=None):
    """Runs the experiment into run_dir and returns its Run.

    config: an ExperimentConfig or the path of an experiment file. workers:
    local worker processes (default: one per core). http: ADDR:PORT (or
    ":0") for the live dashboard. resume: continue the run in run_dir. The
    master's log lines (its progress) are written to `log` (default
    sys.stdout, so that a notebook shows them).

    Ctrl-C (KeyboardInterrupt) stops the master and its workers as Ctrl-C
    on the master does, waits for them, and raises KeyboardInterrupt again:
    every completed generation is in run_dir, and resume=True continues it.
    A bad config or run dir raises ValueError with the master's message; a
    run that could not go on raises RuntimeError.
    """
    log = sys.stdout if log is None else log
    run_dir = pathlib.Path(run_dir)
    with tempfile.TemporaryDirectory(prefix="molecube-experiment-") as scratch:
        if isinstance(config, ExperimentConfig):
            config_path = pathlib.Path(scratch) / "experiment.pbtxt"
            config_path.write_text(config.to_text())
        else:
            config_path = pathlib.Path(config)
            if not config_path.is_file():
                raise FileNotFoundError(f"{config_path}: no such experiment file")
        command = [str(programs_dir() / "molecube-master"), "--config", str(config_path),
                   "--run-dir", str(run_dir)]
        if workers is not None:
            command += ["--workers", str(int(workers))]
        if http is not None:
            command += ["--http", str(http)]
        if resume:
            command.append("--resume")
        # Its own process group, so that a terminal's Ctrl-C reaches only
        # this process; the master is then stopped the way it documents.
        master = subprocess.Popen(command, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                                  text=True, bufsize=1, start_new_session=True)
        tail = []
        try:
            for line in master.stdout:
                log.write(line)
                log.flush()
                tail = (tail + [line.rstrip("\n")])[-20:]
            code = master.wait()
        except KeyboardInterrupt:
            _stop(master, log)
            raise
    if code == 2:
        raise ValueError("molecube-master refused the input:\n" + "\n".join(tail[-5:]))
    if code != 0:
        raise RuntimeError(f"molecube-master exited with {code}:\n" + "\n".join(tail[-10:]))
    return Run(run_dir)
