"""Docs that run: every command in README.md's `sh` blocks runs against the built program, in a
temporary directory and with small sizes, and must exit 0; the figures the README states next to a
command must be what the command gives. A claim that no longer holds fails the suite (issue 20).

How the README is run:
- A `sh` block is a list of commands (backslash continuations joined). They run in order, each by
  `bash -e -o pipefail` in one temporary directory holding links to the checkout's `scenes/` and
  `tools/`, with `eyecatch` on PATH (EYECATCH_EXE). Later commands use what earlier ones wrote
  (`out/demo`, `out/dataset`), as a reader following the page would.
- Small sizes, by two rules. No command writes what no later command or check reads and other tests
  cover (OUTPUT_OFF: no video and no trial plots; `--no-plots` for batch and sweep, `--no-plot` for
  decompose). A command whose figures are checked (FIGURES) runs otherwise as written; every other one
  runs small: a 64 x 64 eye (SMALL_EYE), `--trials N` at most SMALL_TRIALS, and a sweep's `--set
  KEY=v1,v2,...` cut to its first SWEEP_VALUES values. Those are tested for their exit code only.
- SKIP lists, with the reason, the commands the suite cannot run; REPLACE what a script runs in place
  of the script. A SKIP or REPLACE entry the README no longer holds fails, so the lists stay honest.
- A `yaml` block is a scene: it must load (`eyecatch keys FILE`). `python`, `cmake` and `json` blocks
  are not run here (the Python API is tests/python's, the CMake package install_consumer's, and the JSON
  an excerpt of labels.jsonl); an unlabelled block is the output of the `sh` block before it. Beyond the blocks: every option the
  command table names must be in that command's `--help`, and every `section.key` the text names must
  be a key `eyecatch keys` lists.
- Figures: an output block must match a line its block's commands printed; the decompose onsets and
  residual and the camera-eyed observer's error must be what the commands give. A figure matches when it is within
  FIGURE_TOLERANCE of the stated value (relative) or within half a unit of its last printed digit:
  about a tick of a time, so that another Embree ISA (README, Determinism) passes as regress does.
  Wall and CPU times are never compared: speed is measured in bench/, not asserted.
The tables checked elsewhere are not repeated: the perception grid (perception_grid_test) and the
comparison with human catching (human_comparison_test) check theirs against their commands' output.
Not checked, for their cost: the dataset example's frame count, size and COCO figures (4 trials at the
full eye: a quarter of this test's CPU time again, so it runs small), the noise, delay and interocular
sweeps' tables (440 trials; the two-eye claims are binocular_trial_test's and stereo_depth_test's) and
the speed figures (bench/).

Run by ctest (readme_commands) with EYECATCH_EXE and EYECATCH_SOURCE_DIR; exits 77 (skipped) under the
sanitizers, where it would take minutes.
"""

import json
import os
import re
import resource
import shutil
import subprocess
import sys
import tempfile
import time
import unittest

SOURCE = os.environ.get("EYECATCH_SOURCE_DIR", os.path.join(os.path.dirname(__file__), "..", ".."))
EXE = os.environ.get("EYECATCH_EXE", "")
SMALL_TRIALS = 2
SWEEP_VALUES = 2
SMALL_EYE = "--set 'eye.image_size=[64,64]'"
OUTPUT_OFF = "--set output.video=false --set output.plots=false"
# The commands whose figures the checks below read: run at the README's sizes (matched at the start).
FIGURES = (
    "tools/demo",  # its output line; out/demo feeds detect and decompose
    "eyecatch catch --set perception.noise_model=image --set perception.latency_s=0",
    "eyecatch decompose out/demo/timeline.csv",
)
# Files a check reads, kept when the command that wrote them has run (a later command may rewrite them).
KEEP = {
    "eyecatch decompose out/demo/timeline.csv": ("out/decompose/decomposition.json", "out/demo/trial.json"),
}
FIGURE_TOLERANCE = 0.02
# The scene's sections: a `section.key` in the README's text must be a key `eyecatch keys` lists.
SECTIONS = ("ball", "character", "eye", "perception", "motor", "estimator", "sim", "light", "world",
            "third_person", "output", "vary")
NOT_KEYS = {"ball.in_image"}  # a field of labels.jsonl

# Commands the suite does not run (matched at the start of a command), each with the reason.
SKIP = {
    "tools/test": "builds the project twice and runs every suite, this one included",
    "cmake -S examples/consumer": "needs an installed prefix P: ctest install_consumer installs one and builds the consumer",
    "out/consumer/catch_default": "the consumer above (install_consumer runs it and compares its trial.json)",
    "build/release/bin/render_bench": "a benchmark: speed is measured in bench/, never asserted by a test",
    "build/release/bin/trial_bench": "a benchmark: speed is measured in bench/, never asserted by a test",
    "build/release/bin/batch_bench": "a benchmark: speed is measured in bench/, never asserted by a test",
    "tools/memory_check": "two datasets of 10 and 1000 trials (about 3 minutes with 2 jobs): the memory a long run "
                          "keeps is measured by the script (it exits 1 over 1.10 x), not in the suite",
    "tools/slurm/submit": "needs a Slurm cluster: ctest slurm_array starts one on localhost (as root) and runs submit",
    "eyecatch compare-human": "118 fixed trials (about 45 s with 2 jobs, no --trials); human_comparison_test runs "
                              "the same experiments and checks the README's table against them",
}
# A script replaced by what it runs once the build is done (tools/demo's last line).
REPLACE = {
    "tools/demo": "eyecatch catch --out out/demo",
}


def ReadReadme():
    with open(os.path.join(SOURCE, "README.md"), encoding="utf-8") as f:
        return f.read()


def Blocks(readme):
    """[(language, text, line)] of every fenced block, in order."""
    blocks, lang, body, start = [], None, [], 0
    for n, line in enumerate(readme.splitlines(), 1):
        if line.startswith("```"):
            if lang is None:
                lang, body, start = line[3:].strip(), [], n
            else:
                blocks.append((lang, "\n".join(body), start))
                lang = None
        elif lang is not None:
            body.append(line)
    return blocks


def Commands(text):
    """The commands of a sh block: continuations joined, blank and comment-only lines dropped."""
    joined = re.sub(r"\\\n\s*", "", text)
    return [c.strip() for c in joined.splitlines() if c.strip() and not c.strip().startswith("#")]


def SplitValues(value):
    """A sweep value list split at commas outside brackets and quotes (as `eyecatch sweep` does)."""
    parts, depth, quote, cur = [], 0, None, ""
    for ch in value:
        if quote:
            quote = None if ch == quote else quote
        elif ch in "'\"":
            quote = ch
        elif ch in "[{":
            depth += 1
        elif ch in "]}":
            depth -= 1
        elif ch == "," and depth == 0:
            parts.append(cur)
            cur = ""
            continue
        cur += ch
    return parts + [cur]


SCENE_COMMAND = re.compile(r"\beyecatch (catch|batch|sweep|dataset|render|decompose)\b")


def Shrink(readme_command, command):
    """COMMAND (README_COMMAND, or what replaces it) by the size rules of the module's docstring."""
    full = readme_command.startswith(FIGURES)

    def sets(m):
        if m[1] == "decompose":
            return m[0] + " --no-plot"
        extra = [] if m[1] == "render" else [OUTPUT_OFF]
        if m[1] in ("batch", "sweep"):
            extra.append("--no-plots")
        if not full:
            extra.append(SMALL_EYE)
        return " ".join([m[0]] + extra)

    out = SCENE_COMMAND.sub(sets, command)
    if full:
        return out
    out = re.sub(r"--trials (\d+)", lambda m: f"--trials {min(int(m[1]), SMALL_TRIALS)}", out)
    if out.startswith("eyecatch sweep "):
        def cut(m):
            values = SplitValues(m[2])
            return m[0] if len(values) <= SWEEP_VALUES else f"--set {m[1]}={','.join(values[:SWEEP_VALUES])}"
        out = re.sub(r"--set ([\w.]+)=([^\s']+)", cut, out)
    return out


def Holds(stated, actual):
    """Whether a figure the README states (a string, as printed) holds for the value a command gave."""
    value = float(stated)
    digits = len(stated.split(".")[1]) if "." in stated else 0
    return abs(actual - value) <= max(FIGURE_TOLERANCE * abs(value), 0.5 * 10.0 ** -digits) + 1e-12


NUMBER = re.compile(r"-?\d+(?:\.\d+)?")


def LineMatches(stated, printed):
    """An output line of the README against a printed one: the same words, numbers that hold, fields
    (split at ' | ') with a wall time left out."""
    a, b = stated.split(" | "), printed.split(" | ")
    if len(a) != len(b):
        return False
    for x, y in zip(a, b):
        if "wall" in x:
            continue
        if NUMBER.sub("#", x) != NUMBER.sub("#", y):
            return False
        if not all(Holds(s, float(p)) for s, p in zip(NUMBER.findall(x), NUMBER.findall(y))):
            return False
    return True


def Find(pattern, text, what):
    """PATTERN (spaces in it match any run of white space) in TEXT, or a failure naming WHAT."""
    m = re.search(pattern.replace(" ", r"\s+"), text, re.S)
    if not m:
        raise AssertionError(f"README.md no longer states {what} (/{pattern}/)")
    return m


class ReadmeCommands(unittest.TestCase):
    readme = ""
    runs = []  # [{"block": its line, "command": as written, "ran": as run, "code", "out", "err", "s", "kept"}]

    @classmethod
    def setUpClass(cls):
        cls.readme = ReadReadme()
        cls.tmp = tempfile.mkdtemp(prefix="eyecatch_readme_")
        os.makedirs(os.path.join(cls.tmp, "bin"))
        os.symlink(os.path.abspath(EXE), os.path.join(cls.tmp, "bin", "eyecatch"))
        for d in ("scenes", "tools"):
            os.symlink(os.path.join(os.path.abspath(SOURCE), d), os.path.join(cls.tmp, d))
        env = dict(os.environ, PATH=os.path.join(cls.tmp, "bin") + os.pathsep + os.environ["PATH"])
        cls.used_skips, cls.used_replaces = set(), set()
        cls.runs = []
        for lang, text, line in Blocks(cls.readme):
            if lang not in ("sh", "console"):
                continue
            for command in Commands(text):
                run = {"block": line, "command": command}
                skip = next((k for k in SKIP if command.startswith(k)), None)
                if skip:
                    cls.used_skips.add(skip)
                    print(f"README.md:{line}: skipped: {command}\n  ({SKIP[skip]})", flush=True)
                    continue
                ran = command
                for k, v in REPLACE.items():
                    if command.startswith(k):
                        cls.used_replaces.add(k)
                        ran = v
                ran = Shrink(command, ran)
                t0 = time.monotonic()
                p = subprocess.run(["bash", "-e", "-o", "pipefail", "-c", ran], cwd=cls.tmp, env=env,
                                   capture_output=True, text=True, timeout=600)
                run.update(ran=ran, code=p.returncode, out=p.stdout, err=p.stderr, s=time.monotonic() - t0, kept={})
                for path in next((v for k, v in KEEP.items() if command.startswith(k)), ()):
                    if os.path.exists(os.path.join(cls.tmp, path)):
                        with open(os.path.join(cls.tmp, path)) as f:
                            run["kept"][path] = f.read()
                print(f"README.md:{line}: {run['s']:5.1f} s, exit {p.returncode}: {ran}", flush=True)
                cls.runs.append(run)
        cpu = resource.getrusage(resource.RUSAGE_CHILDREN)
        print(f"{len(cls.runs)} commands: {sum(r['s'] for r in cls.runs):.1f} s wall, "
              f"{cpu.ru_utime + cpu.ru_stime:.1f} s CPU", flush=True)

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp, ignore_errors=True)

    def Run(self, prefix):
        """The run of the README command that starts with PREFIX (exactly one)."""
        found = [r for r in self.runs if r["command"].startswith(prefix)]
        self.assertEqual(len(found), 1, f"README.md commands starting with {prefix!r}: {len(found)}")
        self.assertEqual(found[0]["code"], 0, found[0]["err"])
        return found[0]

    def test_every_command_exits_0(self):
        self.assertGreaterEqual(len(self.runs), 15)
        for r in self.runs:
            with self.subTest(line=r["block"], command=r["ran"]):
                self.assertEqual(r["code"], 0, f"README.md:{r['block']}: {r['ran']}\n{r['out'][-2000:]}{r['err'][-2000:]}")

    def test_the_skip_and_replace_lists_name_commands_the_readme_has(self):
        self.assertEqual(self.used_skips, set(SKIP), "stale SKIP entries")
        self.assertEqual(self.used_replaces, set(REPLACE), "stale REPLACE entries")

    def test_an_output_block_is_a_line_its_commands_print(self):
        blocks = Blocks(self.readme)
        checked = 0
        for i, (lang, text, line) in enumerate(blocks):
            if lang or i == 0 or blocks[i - 1][0] != "sh":
                continue
            before = blocks[i - 1][2]
            printed = "".join(r["out"] for r in self.runs if r["block"] == before).splitlines()
            for stated in text.splitlines():
                checked += 1
                with self.subTest(line=line, stated=stated):
                    self.assertTrue(any(LineMatches(stated, p) for p in printed),
                                    f"README.md:{line}: {stated!r} is not what the commands of line {before} print:\n"
                                    + "\n".join(printed))
        self.assertGreaterEqual(checked, 1)

    def test_a_yaml_block_is_a_scene_that_loads(self):
        scenes = [(text, line) for lang, text, line in Blocks(self.readme) if lang == "yaml"]
        self.assertGreaterEqual(len(scenes), 1)
        for text, line in scenes:
            path = os.path.join(self.tmp, f"readme_{line}.yaml")
            with open(path, "w") as f:
                f.write(text + "\n")
            p = subprocess.run([EXE, "keys", path], capture_output=True, text=True)
            self.assertEqual(p.returncode, 0, f"README.md:{line}: {p.stderr}")

    def test_the_command_tables_options_are_in_each_commands_help(self):
        rows = re.findall(r"^\| `(\w[\w-]*) [^`]*` \|.*$", self.readme, re.M)
        lines = re.findall(r"^\| `\w[\w-]* [^`]*` \|.*$", self.readme, re.M)
        self.assertGreaterEqual(len(rows), 10)
        helps = subprocess.run([EXE, "--help-all"], capture_output=True, text=True, check=True).stdout
        parts = re.split(r"^(\S+)\n", helps.split("\nSubcommands:\n", 1)[1], flags=re.M)
        helps = dict(zip(parts[1::2], parts[2::2]))  # command: its help, as `eyecatch COMMAND --help` says it
        for name, row in zip(rows, lines):
            self.assertIn(name, helps, f"README's command table has `{name}`; `eyecatch --help-all` does not")
            for option in re.findall(r"--[a-z][\w-]*", row):
                self.assertIn(option, helps[name], f"README's `{name}` row names {option}; `eyecatch {name} --help` does not")

    def test_every_scene_key_the_readme_names_exists(self):
        named = set(re.findall(r"`((?:%s)\.[a-z0-9_]+)(?:[:=][^`]*)?`" % "|".join(SECTIONS), self.readme))
        self.assertGreaterEqual(len(named), 40)
        keys = subprocess.run([EXE, "keys"], capture_output=True, text=True, check=True).stdout
        listed = set(re.findall(r"^\s*((?:%s)\.[a-z0-9_.]+)" % "|".join(SECTIONS), keys, re.M))
        self.assertEqual(sorted(named - listed - NOT_KEYS), [], "keys the README names that `eyecatch keys` does not list")

    def test_decompose_finds_the_submovements_the_readme_states(self):
        m = Find(r"it finds three submovements at ([\d.]+), ([\d.]+) and ([\d.]+) s, where the saccades start "
                 r"\(([\d.]+), ([\d.]+), ([\d.]+) s\), to ([\d.]+) mm RMS", self.readme, "the decompose example's onsets")
        run = self.Run("eyecatch decompose out/demo/timeline.csv")
        fit = json.loads(run["kept"]["out/decompose/decomposition.json"])
        onsets = sorted(s["onset_s"] for s in fit["submovements"])
        self.assertEqual(len(onsets), 3, run["out"])
        for stated, got in zip(m.groups()[0:3], onsets):
            self.assertTrue(Holds(stated, got), f"README: onset {stated} s; decompose: {onsets}\n{run['out']}")
        saccades = [s["onset_s"] for s in json.loads(run["kept"]["out/demo/trial.json"])["saccades"]]
        self.assertEqual(len(saccades), 3, saccades)
        for stated, got in zip(m.groups()[3:6], saccades):
            self.assertTrue(Holds(stated, got), f"README: saccade onset {stated} s; trial.json: {saccades}")
        rms_mm = fit["residual"]["rms"] * 1000
        self.assertTrue(Holds(m[7], rms_mm), f"README: {m[7]} mm RMS; decompose: {rms_mm:.4f} mm\n{run['out']}")

    def test_the_camera_eyed_observer_gives_the_error_the_readme_states(self):
        m = Find(r"gives the camera-eyed\s+observer's (\d+) mm", self.readme, "the camera-eyed observer's error")
        run = self.Run("eyecatch catch --set perception.noise_model=image --set perception.latency_s=0")
        rmse = float(re.search(r"est\. RMSE ([\d.]+) m", run["out"])[1])
        self.assertTrue(Holds(m[1], rmse * 1000), f"README: {m[1]} mm; catch: {run['out']}")


if __name__ == "__main__":
    if os.environ.get("EYECATCH_SANITIZE", "OFF").upper() in ("ON", "1", "TRUE"):
        print("skipped under the sanitizers: some 25 runs of the program, a minute in the release suite and many there")
        sys.exit(77)
    unittest.main()
