"""The Python package against the command line: the same scene gives the same first eye frame, byte
for byte, the same trial.json and the same timeline.csv (result.timeline()'s arrays, to the CSV's digits); bad input raises ValueError with the CLI's message; the C++ runs
without the GIL. Run by ctest with PYTHONPATH set to the package and EYECATCH_EXE to the program."""

import csv
import json
import math
import os
import re
import subprocess
import tempfile
import threading
import time
import unittest

import numpy as np
from PIL import Image

import eyecatch

SHORT = {"duration_s": 0.3}  # the loop is causal: its first 0.3 s are the full trial's


class ClosedLoopTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.TemporaryDirectory()
        cls.out = os.path.join(cls.tmp.name, "cli")
        subprocess.run([os.environ["EYECATCH_EXE"], "catch", "--out", cls.out, "--set", "duration_s=0.3",
                        "--set", "output.video=false", "--set", "output.plots=false"],
                       check=True, stdout=subprocess.DEVNULL)

    @classmethod
    def tearDownClass(cls):
        cls.tmp.cleanup()

    def test_first_eye_frame_is_the_cli_png(self):
        loop = eyecatch.ClosedLoop(eyecatch.load_scene(set=SHORT))
        self.assertTrue(loop.step())
        frame = loop.eye_frame()
        self.assertEqual(frame.dtype, np.uint8)
        png = np.asarray(Image.open(os.path.join(self.out, "eye", "000000.png")).convert("RGB"))
        self.assertEqual(frame.shape, png.shape)
        self.assertEqual(frame.tobytes(), png.tobytes())

    def test_result_is_the_cli_trial_json(self):
        loop = eyecatch.ClosedLoop(eyecatch.load_scene(set=SHORT))
        steps = 0
        while loop.step():
            steps += 1
        self.assertTrue(loop.done)
        result = loop.result()
        got = result.to_dict()
        with open(os.path.join(self.out, "trial.json")) as f:
            want = json.load(f)
        for d in (got, want):
            for k in ("wall_s", "timing"):
                d.pop(k, None)
        self.assertEqual(got, want)
        self.assertEqual(result.frames, want["frames"])
        self.assertEqual(result.outcome, want["outcome"])
        self.assertGreater(steps, 10)

    def test_timeline_arrays_are_the_cli_timeline_csv(self):
        loop = eyecatch.ClosedLoop(eyecatch.load_scene(set=SHORT))
        while loop.step():
            pass
        result = loop.result()
        tl = result.timeline()
        with open(os.path.join(self.out, "timeline.csv"), newline="") as f:
            rows = list(csv.reader(f))
        header, rows = rows[0], rows[1:]
        self.assertEqual(list(tl), header)  # every column, in the CSV's order
        self.assertEqual(len(rows), result.ticks)
        self.assertGreater(len(rows), 10)
        strings = {"phase", "hand_phase", "meas_reason"}
        flags = {"meas", "ball_visible"}
        checked_nan = 0
        for c, name in enumerate(header):
            a = tl[name]
            self.assertEqual(a.shape, (len(rows),), name)
            cells = [r[c] for r in rows]
            if name in strings:
                self.assertEqual(a.dtype.kind, "U", name)
                self.assertEqual(a.tolist(), cells, name)
            elif name in flags:
                self.assertEqual(a.dtype, np.bool_, name)
                self.assertEqual(["1" if v else "0" for v in a], cells, name)
            else:
                self.assertEqual(a.dtype, np.float64, name)
                fmt = "%.6f" if name == "t_s" else "%.9g"
                # The CSV prints non-finite values as an empty cell, the rest with fixed digits.
                printed = [fmt % v if math.isfinite(v) else "" for v in a]
                checked_nan += cells.count("")
                self.assertEqual(printed, cells, name)
        self.assertGreater(checked_nan, 0)  # e.g. est_x before the first estimate: NaN both ways
        self.assertIn("saccade", set(tl["phase"]))
        self.assertTrue(tl["meas"].any())
        # Not a copy of one tick: time runs, the ball flies.
        self.assertTrue(np.all(np.diff(tl["t_s"]) > 0))
        self.assertGreater(np.ptp(tl["ball_x"]), 0.5)

    def test_the_default_throw_is_caught(self):
        loop = eyecatch.ClosedLoop(eyecatch.load_scene())
        while loop.step():
            pass
        result = loop.result()
        self.assertTrue(result.caught)
        self.assertEqual(result.outcome, "caught")
        self.assertTrue(result.to_dict()["caught"])

    def test_the_gil_is_released_while_a_step_runs(self):
        loop = eyecatch.ClosedLoop(eyecatch.load_scene(set=SHORT))
        spans = []

        def run():
            for _ in range(8):
                t0 = time.perf_counter()
                loop.step()
                spans.append((t0, time.perf_counter()))

        worker = threading.Thread(target=run)
        ticks = []
        worker.start()
        while worker.is_alive():
            ticks.append(time.perf_counter())
        worker.join()
        # With the GIL held through the C++ this thread could not run inside a step at all.
        inside = sum(1 for t in ticks for a, b in spans if a + 1e-3 < t < b - 1e-3)
        self.assertGreater(inside, 100, f"{inside} main-thread iterations inside {len(spans)} steps")


class BadInputTest(unittest.TestCase):
    def test_unknown_key(self):
        with self.assertRaisesRegex(ValueError, re.escape("--set eye.no_such_key=1: key 'eye.no_such_key': unknown key")):
            eyecatch.load_scene(set={"eye.no_such_key": 1})

    def test_value_out_of_range(self):
        with self.assertRaisesRegex(ValueError, "key 'duration_s'"):
            eyecatch.load_scene(set={"duration_s": -1})

    def test_bad_scene_file_names_file_line_and_key(self):
        with tempfile.NamedTemporaryFile("w", suffix=".yaml") as f:
            f.write("name: x\neye:\n  camera: banana\n")
            f.flush()
            with self.assertRaisesRegex(ValueError, f"{f.name}:3:[0-9]+: key 'eye.camera'"):
                eyecatch.load_scene(f.name)

    def test_missing_file(self):
        with self.assertRaises(ValueError):
            eyecatch.load_scene("/nonexistent/scene.yaml")

    def test_the_other_eye_is_the_cli_eye_left_png(self):
        tmp = tempfile.TemporaryDirectory()
        self.addCleanup(tmp.cleanup)
        out = os.path.join(tmp.name, "binocular")
        sets = ["duration_s=0.1", "eye.binocular=true", "output.eye_frames=true", "output.video=false",
                "output.plots=false"]
        subprocess.run([os.environ["EYECATCH_EXE"], "catch", "--out", out, "--quiet"] +
                       [a for s in sets for a in ("--set", s)], check=True, stdout=subprocess.DEVNULL)
        loop = eyecatch.ClosedLoop(eyecatch.load_scene(set={"duration_s": 0.1, "eye.binocular": True}))
        self.assertTrue(loop.step())
        left = np.asarray(Image.open(os.path.join(out, "eye_left", "000000.png")).convert("RGB"))
        right = np.asarray(Image.open(os.path.join(out, "eye", "000000.png")).convert("RGB"))
        self.assertEqual(loop.other_eye_frame().tobytes(), left.tobytes())
        self.assertEqual(loop.eye_frame().tobytes(), right.tobytes())
        self.assertNotEqual(left.tobytes(), right.tobytes())
        with self.assertRaisesRegex(RuntimeError, "binocular"):
            mono = eyecatch.ClosedLoop(eyecatch.load_scene(set=SHORT))
            mono.step()
            mono.other_eye_frame()

    def test_no_frame_before_the_first_step(self):
        with self.assertRaisesRegex(RuntimeError, "step"):
            eyecatch.ClosedLoop(eyecatch.load_scene()).eye_frame()


if __name__ == "__main__":
    unittest.main()
