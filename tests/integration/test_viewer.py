#!/usr/bin/python3
"""Tests of molecube-view as a user runs it, headless under Xvfb: frames
show the creature and its motion, the replay scores what molecube-sim
scores, bit for bit, and bad input gets a clear error."""
import json
import os
import subprocess
import sys
import tempfile
import unittest

sys.path.insert(0, os.path.dirname(__file__))
from service_harness import BIN, SOURCE, Run, read_png  # noqa: E402

WALKER = os.path.join(SOURCE, "examples/walker.pbtxt")


def view(*args):
    return subprocess.run(["xvfb-run", "-a", "-s", "-screen 0 1280x1024x24",
                           f"{BIN}/molecube-view", *args], capture_output=True, text=True)


def creature_pixels(rows):
    """Positions of pixels in the (lit) colours of the two halves: orange
    (the "-" half) and blue (the "+" half). Sky, ground, grid, path and
    start marker are none of these."""
    orange, blue = [], []
    for y, row in enumerate(rows):
        for x, (r, g, b) in enumerate(row):
            if r > 90 and r - b > 70 and g > 0.35 * r:
                orange.append((x, y))
            elif b > 90 and b - r > 70 and b - g > 40:
                blue.append((x, y))
    return orange, blue


class Frames(unittest.TestCase):
    def test_the_walker_is_drawn_and_moves(self):
        out = tempfile.mkdtemp(prefix="molecube-view-")
        centres = []
        for seconds in ("2", "19"):
            png = os.path.join(out, f"walker-{seconds}.png")
            result = view(WALKER, "--png", png, "--at", seconds, "--width", "480", "--height", "300")
            self.assertEqual(result.returncode, 0, result.stderr)
            _, _, rows = read_png(png)
            orange, blue = creature_pixels(rows)
            self.assertGreater(len(orange), 100, f"no orange half at {seconds} s")
            self.assertGreater(len(blue), 100, f"no blue half at {seconds} s")
            pixels = orange + blue
            centres.append((sum(p[0] for p in pixels) / len(pixels), sum(p[1] for p in pixels) / len(pixels)))
        (x0, y0), (x1, y1) = centres
        self.assertGreater(((x1 - x0) ** 2 + (y1 - y0) ** 2) ** 0.5, 20, centres)

    def test_a_tilted_ground_is_drawn_as_a_slope(self):
        """The simulator tilts gravity, not the ground; the viewer draws the
        scene turned so that gravity points down. A short replay, framed
        close (from -y, looking along +y): on flat ground the ground fills
        the picture; a ground falling away along +y drops below the top
        of its right half and shows the sky; one rising shows none. (A
        viewer that drew every ground flat shows no sky in any.)"""
        out = tempfile.mkdtemp(prefix="molecube-view-")
        sky = (219, 232, 247)  # the renderer's clear colour

        def sky_rows(tilt):
            config = os.path.join(out, f"tilt-{tilt}.pbtxt")
            with open(config, "w") as f:
                f.write(f"rest_s: 0.5 motion_s: 1 ground_tilt_deg: {abs(tilt)} "
                        f"ground_tilt_azimuth_deg: {90 if tilt > 0 else -90}\n")
            png = os.path.join(out, f"tilt-{tilt}.png")
            result = view(WALKER, "--sim-config", config, "--png", png, "--at", "0")
            self.assertEqual(result.returncode, 0, result.stderr)
            width, height, rows = read_png(png)
            orange, blue = creature_pixels(rows)
            self.assertGreater(len(orange) + len(blue), 100, f"no creature on the {tilt} degree slope")
            # Per column of the right half (clear of the overlay's text), the
            # rows of sky above the ground, on average.
            columns = range(width // 2, width, 8)
            above = [next((y for y in range(height)
                           if sum(abs(a - b) for a, b in zip(rows[y][x], sky)) > 12), height)
                     for x in columns]
            return sum(above) / len(above)

        rising, flat, falling = sky_rows(-10), sky_rows(0), sky_rows(10)
        self.assertGreater(falling, flat + 30, (rising, flat, falling))
        self.assertLessEqual(rising, flat, (rising, flat, falling))

    def test_an_animation(self):
        out = tempfile.mkdtemp(prefix="molecube-view-")
        gif = os.path.join(out, "walker.gif")
        result = view(WALKER, "--gif", gif, "--fps", "4", "--width", "240", "--height", "160")
        self.assertEqual(result.returncode, 0, result.stderr + result.stdout)
        with open(gif, "rb") as f:
            self.assertEqual(f.read(6), b"GIF89a")


class Fitness(unittest.TestCase):
    def test_the_replay_scores_what_molecube_sim_scores(self):
        png = os.path.join(tempfile.mkdtemp(prefix="molecube-view-"), "end.png")
        result = view(WALKER, "--png", png, "--width", "160", "--height", "100")
        self.assertEqual(result.returncode, 0, result.stderr)
        sim = subprocess.run([f"{BIN}/molecube-sim", WALKER, "--json"], capture_output=True, text=True, check=True)
        expected = json.loads(sim.stdout)["fitness"]
        printed = float(result.stdout.split("fitness ")[1].split(" ")[0])
        self.assertEqual(printed, expected)
        self.assertIn(f"fitness {expected!r} (OK)", result.stdout)

    def test_a_run_s_best_matches_its_stored_fitness(self):
        run = Run()
        try:
            run.run_dir = run.path("run")
            master = run.start("master", [f"{BIN}/molecube-master", "--config", run.config,
                                          "--run-dir", run.run_dir, "--generations", "2"])
            self.assertEqual(run.wait(master), 0, run.log(master))
            png = run.path("best.png")
            result = view("--run-dir", run.run_dir, "--png", png, "--width", "160", "--height", "100")
            self.assertEqual(result.returncode, 0, result.stdout + result.stderr)
            self.assertIn("matches the stored fitness bit for bit", result.stdout)
            result = view("--run-dir", run.run_dir, "--rank", "5", "--generation", "0",
                          "--png", png, "--width", "160", "--height", "100")
            self.assertEqual(result.returncode, 0, result.stdout + result.stderr)
            self.assertIn("generation 0 rank 5", result.stdout)

            result = view("--run-dir", run.run_dir, "--rank", "64", "--png", png)
            self.assertEqual(result.returncode, 2)
            self.assertIn("rank 64 of generation 1: ranks are 0-63", result.stderr)
            result = view("--run-dir", run.run_dir, "--id", "77777777", "--png", png)
            self.assertEqual(result.returncode, 2)
            self.assertIn("no individual with id 77777777", result.stderr)
        finally:
            run.close()


class BadInput(unittest.TestCase):
    def test_missing_things_are_named(self):
        result = view("/nonexistent/genome.pbtxt", "--png", "/tmp/x.png")
        self.assertEqual(result.returncode, 2)
        self.assertIn("/nonexistent/genome.pbtxt: cannot open", result.stderr)
        result = view("--run-dir", "/nonexistent/run", "--png", "/tmp/x.png")
        self.assertEqual(result.returncode, 2)
        self.assertIn("/nonexistent/run: no such run dir", result.stderr)
        result = subprocess.run([f"{BIN}/molecube-view", WALKER, "--png", "/tmp/x.png"],
                                capture_output=True, text=True, env={"PATH": os.environ["PATH"]})
        self.assertEqual(result.returncode, 2)
        self.assertIn("xvfb-run", result.stderr)

    def test_help_lists_the_keys(self):
        result = subprocess.run([f"{BIN}/molecube-view", "--help"], capture_output=True, text=True)
        self.assertEqual(result.returncode, 0)
        for key in ("space pause", "step", "restart", "faster", "slower", "orbit", "zoom"):
            self.assertIn(key, result.stdout)


if __name__ == "__main__":
    unittest.main()
