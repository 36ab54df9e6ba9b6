#!/usr/bin/python3
"""sphere_front.py's verdict on issue 3's target (coflux's error-against-time front at or below
OpenFOAM's) on CSVs made up here with known answers, and its refusal of a malformed one. The real
CSV comes from bench/sphere_vs_openfoam.sh, minutes of both codes; this checks the arithmetic that
reads it."""

import os
import subprocess
import sys
import tempfile
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
SCRIPT = os.path.join(HERE, "..", "..", "launch", "plot", "sphere_front.py")
sys.dont_write_bytecode = True  # no __pycache__ in the source tree
sys.path.insert(0, os.path.dirname(SCRIPT))
import sphere_front as sf  # noqa: E402

HEADER = "code,variant,re,cd,rel_error,wall_s\n"


def run(code, variant, re, error, wall):
    return {"code": code, "variant": variant, "re": re, "error": abs(error), "wall": wall}


class Front(unittest.TestCase):
    def test_the_front_keeps_only_runs_nothing_beats_in_both(self):
        runs = [run("coflux", "a", 20, 0.05, 1), run("coflux", "b", 20, 0.02, 5),
                run("coflux", "c", 20, 0.03, 9),  # b is better and faster: off the front
                run("coflux", "d", 20, 0.001, 50)]
        self.assertEqual([r["variant"] for r in sf.pareto_front(runs)], ["a", "b", "d"])

    def test_met_only_when_every_peer_run_has_an_answer(self):
        runs = [run("openfoam", "moderate", 20, 0.013, 14), run("openfoam", "fine", 20, -0.017, 28),
                run("coflux", "m", 20, 0.019, 6), run("coflux", "n", 20, 0.009, 9),
                run("openfoam", "moderate", 100, 0.23, 12), run("openfoam", "fine", 100, 0.024, 30),
                run("coflux", "m", 100, 0.097, 5), run("coflux", "f", 100, 0.008, 110)]
        v = sf.verdict(runs)
        self.assertTrue(v[20][0])  # n (0.9% in 9 s) answers both
        self.assertIn("coflux n", v[20][1][0])
        self.assertFalse(v[100][0])  # nothing within 2.4% in 30 s
        self.assertIn("no coflux run", v[100][1][1])
        # Equal error and equal time count as an answer ("at least as accurate in no more time").
        tie = [run("openfoam", "x", 20, 0.01, 10), run("coflux", "y", 20, -0.01, 10)]
        self.assertTrue(sf.verdict(tie)[20][0])


class Script(unittest.TestCase):
    def test_draws_the_png_and_prints_the_verdict(self):
        with tempfile.TemporaryDirectory() as d:
            csv = os.path.join(d, "runs.csv")
            with open(csv, "w") as f:
                f.write(HEADER + "openfoam,moderate,20,2.77,0.0128,14.2\n"
                        "coflux,box24_9,20,2.7589,0.0087,5.9\n")
            png = os.path.join(d, "front.png")
            r = subprocess.run(["/usr/bin/python3", SCRIPT, csv, png], capture_output=True,
                               text=True)
            self.assertEqual(r.returncode, 0, r.stderr)
            self.assertIn("Re 20: coflux's front at or below OpenFOAM's", r.stdout)
            with open(png, "rb") as f:
                self.assertEqual(f.read(8), b"\x89PNG\r\n\x1a\n")

    def test_a_malformed_row_is_refused_naming_the_line(self):
        with tempfile.TemporaryDirectory() as d:
            csv = os.path.join(d, "bad.csv")
            with open(csv, "w") as f:
                f.write(HEADER + "coflux,a,20,2.7,0.01,3\ncoflux,b,20,2.7,n/a,3\n")
            r = subprocess.run(["/usr/bin/python3", SCRIPT, csv, os.path.join(d, "x.png")],
                               capture_output=True, text=True)
            self.assertEqual(r.returncode, 2)
            self.assertIn("bad.csv:3", r.stderr)


if __name__ == "__main__":
    unittest.main()
