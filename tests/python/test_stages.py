"""eyecatch.render, detect, batch, sweep and dataset against the command line: a Python render of
the CLI's eye pose is the CLI's PNG byte for byte (still, and a saccade over an exposure with sensor
noise); detect on that PNG gives what `eyecatch detect` prints; a ball rendered at a known place is
measured within 3 sigma, an empty frame is no_blob; batch, sweep and dataset write the CLI's
summary.csv, manifest.json (which hashes every trial file but timing.json), sweep.csv, labels.jsonl
and annotations.json byte for byte; bad input raises ValueError naming the argument. Run by ctest
with PYTHONPATH set to the package, EYECATCH_EXE to the program and EYECATCH_SCENE to
scenes/default.yaml."""

import csv
import json
import math
import os
import subprocess
import tempfile
import threading
import time
import unittest

import numpy as np
from PIL import Image

import eyecatch

EXE = os.environ.get("EYECATCH_EXE", "eyecatch")
SCENE = os.environ["EYECATCH_SCENE"]  # scenes/default.yaml: the CLI's commands want a file
SMALL = {"eye.image_size": [64, 64]}
SMALL_SETS = ["--set", "eye.image_size=[64,64]"]


def cli(*args):
    command, rest = args[0], args[1:]
    if command != "detect":
        rest = (SCENE, *rest)
    return subprocess.run([EXE, command, *rest], check=True, capture_output=True, text=True).stdout


def png_with_pose(path):
    image = Image.open(path)
    pose = [float(x) for x in image.info["eyecatch:X_WE"].split()]
    X_WE = np.eye(4)
    X_WE[:3, :] = np.reshape(pose, (3, 4))
    return np.asarray(image.convert("RGB")), X_WE, image.info


def eye_spherical(p_E):
    x, y, z = p_E
    return np.array([math.atan2(y, x), math.atan2(z, math.hypot(x, y)), math.sqrt(x * x + y * y + z * z)])


class RenderDetectTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.TemporaryDirectory()
        cls.still = os.path.join(cls.tmp.name, "still.png")
        cli("render", "--time", "0.25", "--out", cls.still, *SMALL_SETS)
        cls.blurred = os.path.join(cls.tmp.name, "blurred.png")
        cli("render", "--time", "0.3", "--frame", "7", "--saccade-from", "10,5", "--out", cls.blurred, *SMALL_SETS,
            "--set", "eye.exposure_s=0.02", "--set", "eye.light_level=2000")
        cls.streaked = os.path.join(cls.tmp.name, "streaked.png")  # the ball rising through the still eye's view
        cli("render", "--time", "0.1", "--out", cls.streaked, *SMALL_SETS, "--set", "eye.exposure_s=0.01")

    @classmethod
    def tearDownClass(cls):
        cls.tmp.cleanup()

    def test_render_is_the_cli_png(self):
        png, X_WE, _ = png_with_pose(self.still)
        img = eyecatch.render(eyecatch.load_scene(SCENE, set=SMALL), X_WE, t_s=0.25)
        self.assertEqual((img.dtype, img.shape), (np.uint8, (64, 64, 3)))
        self.assertEqual(img.tobytes(), png.tobytes())
        self.assertGreater(len(np.unique(img.reshape(-1, 3), axis=0)), 20)  # not a blank frame

    def test_render_of_a_saccade_with_sensor_noise_is_the_cli_png(self):
        png, X_WE, info = png_with_pose(self.blurred)
        X_WE_open = np.eye(4)
        X_WE_open[:3, :] = np.reshape([float(x) for x in info["eyecatch:X_WE_open"].split()], (3, 4))
        scene = eyecatch.load_scene(SCENE, set={**SMALL, "eye.exposure_s": 0.02, "eye.light_level": 2000})
        img = eyecatch.render(scene, X_WE, t_s=0.3, X_WE_open=X_WE_open, frame=7)
        self.assertEqual(img.tobytes(), png.tobytes())
        self.assertNotEqual(eyecatch.render(scene, X_WE, t_s=0.3, X_WE_open=X_WE_open, frame=8).tobytes(),
                            png.tobytes())  # the noise is keyed by frame
        self.assertNotEqual(eyecatch.render(scene, X_WE, t_s=0.3, frame=7).tobytes(), png.tobytes())  # the blur

    def test_pose_as_position_and_quaternion(self):
        scene = eyecatch.load_scene(SCENE, set=SMALL)
        X = eyecatch.look_at((0, 0, 1.6), (2, 1, 1.9))
        w = math.sqrt(1 + np.trace(X[:3, :3])) / 2
        q = (w, (X[2, 1] - X[1, 2]) / (4 * w), (X[0, 2] - X[2, 0]) / (4 * w), (X[1, 0] - X[0, 1]) / (4 * w))
        a = eyecatch.render(scene, X, ball=(2, 1, 1.9))
        b = eyecatch.render(scene, (X[:3, 3], q), ball=(2, 1, 1.9))
        self.assertEqual(a.tobytes(), b.tobytes())

    def test_detect_is_the_cli_detect(self):
        png, X_WE, _ = png_with_pose(self.still)
        want = json.loads(cli("detect", self.still, "--quiet", *SMALL_SETS))["detections"][0]
        got = eyecatch.detect(eyecatch.load_scene(SCENE, set=SMALL), png, X_WE, t_s=0.25)
        self.assertTrue(want["measured"])
        self.assertEqual((got["measured"], got["reason"], got["blobs"]), (want["measured"], want["reason"], want["blobs"]))
        for key in ("z", "p_E", "p_W", "centre_px"):
            np.testing.assert_allclose(got[key], want[key], rtol=1e-12, atol=1e-12, err_msg=key)
        np.testing.assert_allclose(got["R"], want["R"], rtol=1e-12, atol=0, err_msg="R")
        self.assertAlmostEqual(got["area_px"], want["area_px"], places=9)

    def test_detect_gives_the_cli_streak(self):
        png, X_WE, info = png_with_pose(self.streaked)
        X_WE_open = np.eye(4)
        X_WE_open[:3, :] = np.reshape([float(x) for x in info["eyecatch:X_WE_open"].split()], (3, 4))
        want = json.loads(cli("detect", self.streaked, "--quiet", *SMALL_SETS, "--set", "perception.retinal_motion=true"))
        want = want["detections"][0]
        scene = eyecatch.load_scene(SCENE, set={**SMALL, "perception.retinal_motion": True})
        got = eyecatch.detect(scene, png, X_WE, t_s=0.1, exposure_s=0.01, X_WE_open=X_WE_open)
        self.assertTrue(want["streak"]["resolved"])
        np.testing.assert_allclose(got["streak"]["d_azel_rad"], want["streak"]["d_azel_rad"], rtol=1e-12, atol=1e-15)
        np.testing.assert_allclose(got["streak"]["cov_rad2"], want["streak"]["cov_rad2"], rtol=1e-12, atol=0)
        self.assertTrue(got["streak"]["resolved"])
        without = eyecatch.detect(eyecatch.load_scene(SCENE, set=SMALL), png, X_WE, t_s=0.1, exposure_s=0.01,
                                  X_WE_open=X_WE_open)
        self.assertTrue(without["measured"])
        self.assertIsNone(without["streak"])

    def test_a_ball_at_a_known_place_is_measured_within_three_sigma(self):
        scene = eyecatch.load_scene(SCENE, set={**SMALL, "eye.camera": "pinhole", "eye.fov_deg": 20})
        ball = np.array([1.5, 0.08, 1.68])
        X_WE = eyecatch.look_at((0, 0, 1.6), (1.5, 0.03, 1.64))  # a little off the visual axis
        rgb, depth, ids = eyecatch.render(scene, X_WE, ball=ball, aovs=True)
        self.assertEqual((depth.dtype, depth.shape, ids.dtype, ids.shape), (np.float32, (64, 64), np.uint32, (64, 64)))
        self.assertGreater(np.count_nonzero(ids == 1), 10)  # the ball
        self.assertTrue(np.all((depth[ids == 1] > 1.4) & (depth[ids == 1] < 1.6)))
        det = eyecatch.detect(scene, rgb, X_WE)
        self.assertTrue(det["measured"], det["reason"])
        self.assertEqual(det["R"].shape, (3, 3))
        truth = eye_spherical(np.linalg.inv(X_WE)[:3] @ np.append(ball, 1))
        sigma = np.sqrt(np.diag(det["R"]))
        err = det["z"] - truth
        self.assertTrue(np.all(np.abs(err) < 3 * sigma), f"error {err}, sigma {sigma}")
        self.assertLess(np.linalg.norm(det["p_W"] - ball), 0.2)
        np.testing.assert_allclose(det["p_W"], X_WE[:3, :3] @ det["p_E"] + X_WE[:3, 3], atol=1e-12)
        u, v = det["centre_px"]
        self.assertEqual(ids[int(round(v)), int(round(u))], 1)

        empty = eyecatch.render(scene, X_WE, ball=ball, ball_visible=False)
        none = eyecatch.detect(scene, empty, X_WE)
        self.assertEqual((none["measured"], none["reason"], none["z"], none["p_W"]), (False, "no_blob", None, None))

    def test_the_gil_is_released_while_rendering(self):
        scene = eyecatch.load_scene(SCENE, set={"eye.image_size": [192, 192]})
        X = eyecatch.look_at((0, 0, 1.6), (3, 0, 1.6))
        spans, ticks = [], []

        def run():
            for _ in range(2):
                t0 = time.perf_counter()
                eyecatch.render(scene, X)
                spans.append((t0, time.perf_counter()))

        worker = threading.Thread(target=run)
        worker.start()
        while worker.is_alive():
            ticks.append(time.perf_counter())
        worker.join()
        inside = sum(1 for t in ticks for a, b in spans if a + 1e-3 < t < b - 1e-3)
        self.assertGreater(inside, 100)


class BadInputTest(unittest.TestCase):
    scene = eyecatch.load_scene(SCENE, set=SMALL)
    X = eyecatch.look_at((0, 0, 1.6), (3, 0, 1.6))

    def test_wrong_image_shape_or_type(self):
        for image, what in ((np.zeros((64, 64), np.uint8), "shape"), (np.zeros((64, 64, 4), np.uint8), "shape"),
                            (np.zeros((32, 64, 3), np.uint8), "64x32"), (np.zeros((64, 64, 3), np.float32), "float32"),
                            ([[0, 0, 0]], "numpy")):
            with self.assertRaisesRegex(ValueError, "argument image: .*" + what):
                eyecatch.detect(self.scene, image, self.X)

    def test_bad_pose(self):
        for X in (np.eye(3), np.diag([1.0, 1.0, -1.0, 1.0]), 2 * np.eye(4), "x", ((0, 0), (1, 0, 0, 0))):
            with self.assertRaisesRegex(ValueError, "argument X_WE"):
                eyecatch.render(self.scene, X)

    def test_bad_scene_camera_and_values(self):
        with self.assertRaisesRegex(ValueError, "argument scene"):
            eyecatch.render(42, self.X)
        with self.assertRaises(ValueError):
            eyecatch.render(self.scene, self.X, camera="banana width=3")
        with self.assertRaisesRegex(ValueError, "argument ball"):
            eyecatch.render(self.scene, self.X, ball=(1, 2))
        with self.assertRaisesRegex(ValueError, "argument samples"):
            eyecatch.render(self.scene, self.X, samples=0)
        with self.assertRaisesRegex(ValueError, "argument t_s"):
            eyecatch.render(self.scene, self.X, t_s=-1)
        with self.assertRaisesRegex(ValueError, "argument trials"):
            eyecatch.batch(self.scene, 0, "unused")
        with self.assertRaisesRegex(ValueError, "argument set: key 'eye.fov_deg'"):
            eyecatch.sweep(self.scene, {"eye.fov_deg": 40}, 1, "unused")


class BatchTest(unittest.TestCase):
    SETS = {"duration_s": 0.3, **SMALL}
    CLI_SETS = ["--set", "duration_s=0.3", *SMALL_SETS]

    def test_batch_is_the_cli_batch(self):
        with tempfile.TemporaryDirectory() as tmp:
            a, b = os.path.join(tmp, "cli"), os.path.join(tmp, "py")
            cli("batch", "--trials", "2", "--jobs", "2", "--out", a, "--no-plots", "--quiet", *self.CLI_SETS)
            rows = eyecatch.batch(eyecatch.load_scene(SCENE, set=self.SETS), trials=2, out=b, jobs=1)
            with open(os.path.join(a, "summary.csv"), newline="") as f:
                want = list(csv.DictReader(f))
            self.assertEqual(len(rows), 2)
            self.assertEqual(rows, want)
            # The manifest hashes every trial's files (all but timing.json) and the index files.
            for name in ("summary.csv", "batch.json", "report.md", "manifest.json"):
                with open(os.path.join(a, name), "rb") as f, open(os.path.join(b, name), "rb") as g:
                    self.assertEqual(f.read(), g.read(), name)

    def test_sweep_is_the_cli_sweep(self):
        with tempfile.TemporaryDirectory() as tmp:
            a, b = os.path.join(tmp, "cli"), os.path.join(tmp, "py")
            cli("sweep", "--trials", "1", "--jobs", "2", "--out", a, "--no-plots", "--quiet", *self.CLI_SETS,
                "--set", "eye.fov_deg=60,90", "--set", "eye.camera=pinhole")
            rows = eyecatch.sweep(eyecatch.load_scene(SCENE, set=self.SETS), {"eye.fov_deg": [60, 90], "eye.camera": ["pinhole"]},
                                  trials=1, out=b, jobs=2)
            self.assertEqual(len(rows), 2)
            with open(os.path.join(a, "sweep.csv"), "rb") as f, open(os.path.join(b, "sweep.csv"), "rb") as g:
                self.assertEqual(f.read(), g.read())
            self.assertEqual([r["eye.fov_deg"] for r in rows], ["60", "90"])

    def test_dataset_is_the_cli_dataset(self):
        with tempfile.TemporaryDirectory() as tmp:
            a, b = os.path.join(tmp, "cli"), os.path.join(tmp, "py")
            cli("dataset", "--trials", "1", "--every", "5", "--format", "coco", "--jobs", "1", "--out", a, "--quiet",
                *self.CLI_SETS)
            self.assertEqual(eyecatch.dataset(eyecatch.load_scene(SCENE, set=self.SETS), trials=1, out=b, every=5,
                                              coco=True, jobs=1), b)
            for name in ("labels.jsonl", "annotations.json", "manifest.json"):
                with open(os.path.join(a, name), "rb") as f, open(os.path.join(b, name), "rb") as g:
                    self.assertEqual(f.read(), g.read(), name)
            with open(os.path.join(b, "labels.jsonl")) as f:
                self.assertGreater(len(f.readlines()), 1)


if __name__ == "__main__":
    unittest.main()
