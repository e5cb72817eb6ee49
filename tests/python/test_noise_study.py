"""examples/python/noise_study.py with tiny settings (2 throws at 1 and 32 arcmin, on 2 threads): its
table is the per-trial results it wrote, and those are what the module gives run here, one loop at a
time (so the threads change nothing). Run by ctest with PYTHONPATH set to the package and
EYECATCH_NOISE_STUDY to the script."""

import json
import os
import statistics
import subprocess
import sys
import tempfile
import unittest

import eyecatch

sys.path.insert(0, os.path.dirname(os.environ["EYECATCH_NOISE_STUDY"]))
import noise_study  # noqa: E402


class NoiseStudyTest(unittest.TestCase):
    def test_tiny_study(self):
        with tempfile.TemporaryDirectory() as tmp:
            path = os.path.join(tmp, "trials.json")
            out = subprocess.run([sys.executable, "-B", os.environ["EYECATCH_NOISE_STUDY"], "--trials", "2",
                                  "--acuities", "1,32", "--jobs", "2", "--json", path],
                                 check=True, capture_output=True, text=True).stdout
            with open(path) as f:
                trials = json.load(f)
        self.assertEqual(len(trials), 4)
        lines = out.strip().splitlines()
        self.assertTrue(lines[0].startswith("acuity_arcmin"), out)
        self.assertEqual(len(lines), 3, out)
        for line, acuity in zip(lines[1:], (1.0, 32.0)):
            mine = [t for t in trials if t["acuity_arcmin"] == acuity]
            caught = sum(t["caught"] for t in mine)
            rmse = [t["position_rmse_m"] for t in mine]
            fields = line.split()
            self.assertEqual(float(fields[0]), acuity)
            self.assertEqual(fields[1], f"{caught}/2")
            self.assertEqual(float(fields[4]), round(statistics.median(rmse), 3), line)
            self.assertTrue(all(0 < r < 5 for r in rmse), rmse)
        # The two throws differ; each is what one loop run here gives.
        self.assertNotEqual(trials[0]["position_rmse_m"], trials[1]["position_rmse_m"])
        for t in trials[:2]:
            self.assertEqual(noise_study.run_trial(t["acuity_arcmin"], t["trial"]), t)
        # The default eye at 1 arcmin catches these throws (README: 30/30 over the same ranges).
        self.assertEqual(sum(t["caught"] for t in trials[:2]), 2)


if __name__ == "__main__":
    unittest.main()
