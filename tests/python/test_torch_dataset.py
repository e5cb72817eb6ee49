"""eyecatch.torch.EyeDataset over a small dataset made by the program (`eyecatch dataset`, 2 trials,
every 15th frame, a large distractor sphere hiding the ball at the start, so some frames have no box):
its items and DataLoader's batches (2 workers) against labels.jsonl, the PNGs and the
EXRs' own numbers (the ball's pixels in the id map are the label's visible_px and bbox_visible). Run by
ctest with PYTHONPATH set to the package, EYECATCH_EXE to the program and EYECATCH_SCENE to
scenes/default.yaml. Trains nothing."""

import json
import math
import os
import subprocess
import tempfile
import unittest

import numpy as np
import torch
from PIL import Image
from torch.utils.data import DataLoader

import eyecatch.torch


class EyeDatasetTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.TemporaryDirectory()
        cls.dir = os.path.join(cls.tmp.name, "ds")
        subprocess.run([os.environ["EYECATCH_EXE"], "dataset", os.environ["EYECATCH_SCENE"], "--trials", "2",
                        "--every", "15", "--jobs", "1", "--quiet", "--out", cls.dir,
                        "--set", "vary.ball_color_jitter=0.1", "--set", "vary.sun_intensity=[0.4,1.1]",
                        "--set", "world.distractors=[{position: [2.0, 0.08, 1.5], radius_m: 0.25, color: [0.2, 0.3, 0.9]}]"],
                       check=True, stdout=subprocess.DEVNULL)
        with open(os.path.join(cls.dir, "labels.jsonl")) as f:
            cls.labels = [json.loads(line) for line in f]

    @classmethod
    def tearDownClass(cls):
        cls.tmp.cleanup()

    def check_item(self, image, target, label, maps):
        ball = label["ball"]
        png = np.asarray(Image.open(os.path.join(self.dir, label["image"])).convert("RGB"))
        self.assertEqual(image.dtype, torch.float32)
        self.assertEqual(tuple(image.shape), (3, png.shape[0], png.shape[1]))
        self.assertGreaterEqual(float(image.min()), 0.0)
        self.assertLessEqual(float(image.max()), 1.0)
        self.assertTrue(torch.equal(torch.round(image * 255).to(torch.uint8),
                                    torch.from_numpy(png.copy()).permute(2, 0, 1).contiguous()))
        seen = ball["visible_px"] > 0
        self.assertEqual(tuple(target["boxes"].shape), (1 if seen else 0, 4))
        self.assertEqual(tuple(target["keypoints"].shape), (1 if seen else 0, 1, 3))
        self.assertEqual(target["labels"].tolist(), [1] if seen else [])
        if seen:
            self.assertTrue(np.allclose(target["boxes"][0].numpy(), ball["bbox_visible"], atol=1e-4))
            self.assertTrue(np.allclose(target["keypoints"][0, 0].numpy(),
                                        [*ball["centre_px"], ball["centre_visibility"]], atol=1e-4))
        self.assertTrue(np.allclose(target["boxes_amodal"][0].numpy(), ball["bbox_amodal"], atol=1e-4))
        self.assertEqual(int(target["centre_visibility"]), ball["centre_visibility"])
        self.assertEqual(int(target["frame"]), label["frame"])
        self.assertEqual(int(target["trial"]), label["trial"])
        self.assertEqual(float(target["t_s"]), label["t_s"])
        # The eye frame E has its origin at the eye's centre of rotation, x along the visual axis: the
        # label's depth_m and eccentricity_deg are the norm and the angle off x of p_E.
        p_E = target["p_E"].numpy()
        self.assertAlmostEqual(np.linalg.norm(p_E), ball["depth_m"], places=9)
        ecc = math.degrees(math.atan2(math.hypot(p_E[1], p_E[2]), p_E[0]))
        self.assertAlmostEqual(ecc, ball["eccentricity_deg"], places=6)
        if not maps:
            self.assertNotIn("depth", target)
            self.assertNotIn("ids", target)
            return
        depth, ids = target["depth"], target["ids"]
        self.assertEqual(tuple(depth.shape), (1, png.shape[0], png.shape[1]))
        self.assertEqual(tuple(ids.shape), png.shape[:2])
        self.assertTrue(set(ids.unique().tolist()) <= {0, 1, 2, 3})
        ball_px = ids == 1
        self.assertEqual(int(ball_px.sum()), ball["visible_px"])
        self.assertEqual(tuple(target["masks"].shape), (1 if seen else 0, *png.shape[:2]))
        if seen:
            self.assertTrue(torch.equal(target["masks"][0].bool(), ball_px))
            rows, cols = np.nonzero(ball_px.numpy())
            # bbox_visible: the pixel edges (centres at integers) of the ball's pixels.
            self.assertEqual([cols.min() - 0.5, rows.min() - 0.5, cols.max() + 0.5, rows.max() + 0.5],
                             ball["bbox_visible"])
            # The ball's pixels are its near surface: about its centre's distance, less up to a radius
            # (a few cm; a limb pixel's ray may reach a fraction of a mm beyond the centre's distance).
            z = depth[0][ball_px]
            self.assertTrue(bool(torch.all(z < ball["depth_m"] + 0.005)), f"{float(z.max())} {ball['depth_m']}")
            self.assertTrue(bool(torch.all(z > ball["depth_m"] - 0.1)), f"{float(z.min())} {ball['depth_m']}")
        self.assertTrue(bool(torch.isinf(depth).any()) or bool((ids == 0).sum() == 0))

    def test_items_match_the_labels(self):
        ds = eyecatch.torch.EyeDataset(self.dir)
        self.assertEqual(len(ds), len(self.labels))
        self.assertGreater(len(ds), 8)
        seen = hidden = 0
        for i in range(len(ds)):
            image, target = ds[i]
            self.check_item(image, target, self.labels[i], maps=False)
            self.assertEqual(int(target["image_id"]), i)
            seen += int(self.labels[i]["ball"]["visible_px"] > 0)
            hidden += int(self.labels[i]["ball"]["centre_visibility"] == 1)
        self.assertGreater(seen, 3)
        self.assertGreater(len(ds) - seen, 0)  # frames with no box: the distractor hides the ball
        self.assertGreater(hidden, 0)

    def test_dataloader_with_two_workers_and_maps(self):
        ds = eyecatch.torch.EyeDataset(self.dir, depth=True, ids=True)
        loader = DataLoader(ds, batch_size=4, shuffle=True, num_workers=2, collate_fn=eyecatch.torch.collate,
                            generator=torch.Generator().manual_seed(1))
        got, distractor_px = [], 0
        for images, targets in loader:
            self.assertEqual(images.dim(), 4)
            self.assertEqual(images.shape[0], len(targets))
            for image, target in zip(images, targets):
                i = int(target["image_id"])
                self.check_item(image, target, self.labels[i], maps=True)
                distractor_px += int((target["ids"] == 3).sum())
                got.append(i)
        self.assertGreater(distractor_px, 0)
        self.assertEqual(sorted(got), list(range(len(ds))))  # every frame once

    def test_no_labels_is_an_error(self):
        with tempfile.TemporaryDirectory() as empty:
            with self.assertRaises(FileNotFoundError):
                eyecatch.torch.EyeDataset(empty)


if __name__ == "__main__":
    unittest.main()
