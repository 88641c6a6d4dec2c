#!/usr/bin/python3
"""The exit codes scripts rely on, from the real programs: every command's
--help exits 0 and lists its exit codes, and a bad flag of any kind (an
unknown one, a value out of range, a missing required one) exits 2 with a
message that names it, never CLI11's internal codes. The codes of a run
(1, 130), of the worker (3, 4, 5) and of bad files are the other
integration tests'."""
import os
import subprocess
import sys
import unittest

sys.path.insert(0, os.path.dirname(__file__))
from service_harness import BIN  # noqa: E402

BAD_INPUT = 2

# (program and subcommand, a bad flag line, what the message must name)
BAD_FLAGS = [
    (["molecube-master"], ["--no-such-flag"], "--no-such-flag"),
    (["molecube-master"], ["--config", "x.pbtxt", "--run-dir", "r", "--heartbeat-ms", "1"], "--heartbeat-ms"),
    (["molecube-master", "campaign"], ["--seeds", "0", "--run-dir", "r"], "--seeds"),
    (["molecube-master", "serve"], [], "--run-dir"),
    (["molecube-master", "keygen"], [], "PREFIX"),
    (["molecube-worker"], [], "--connect"),
    (["molecube-worker"], ["--connect", "ipc:///tmp/x", "--threads", "0"], "--threads"),
    (["molecube-worker"], ["--connect", "ipc:///tmp/x", "--curve-secret", "/no/such/file"], "--curve-secret"),
    (["molecube-sim"], ["--no-such-flag"], "--no-such-flag"),
    (["molecube-sim"], ["--random", "nine"], "--random"),
    (["molecube-view"], ["--fps", "0"], "--fps"),
]

HELPS = [["molecube-master"], ["molecube-master", "campaign"], ["molecube-master", "report"],
         ["molecube-master", "serve"], ["molecube-master", "keygen"], ["molecube-worker"],
         ["molecube-sim"], ["molecube-view"]]


def command(program):
    return [os.path.join(BIN, program[0])] + program[1:]


class ExitCodes(unittest.TestCase):
    def setUp(self):
        self.programs = {p for p in os.listdir(BIN)}

    def test_every_help_exits_0_and_lists_the_exit_codes(self):
        for program in HELPS:
            if program[0] not in self.programs:
                continue  # molecube-view in a build without the viewer
            with self.subTest(program=" ".join(program)):
                run = subprocess.run(command(program) + ["--help"], capture_output=True, text=True, timeout=30)
                self.assertEqual(run.returncode, 0, run.stderr)
                self.assertIn("Exit codes", run.stdout.replace("\n", " "), run.stdout)

    def test_a_bad_flag_exits_2_and_names_it(self):
        for program, flags, named in BAD_FLAGS:
            if program[0] not in self.programs:
                continue
            with self.subTest(program=" ".join(program), flags=flags):
                run = subprocess.run(command(program) + flags, capture_output=True, text=True, timeout=30)
                self.assertEqual(run.returncode, BAD_INPUT, run.stdout + run.stderr)
                self.assertIn(named, run.stdout + run.stderr)


if __name__ == "__main__":
    unittest.main()
