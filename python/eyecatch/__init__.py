"""eyecatch: a person catching a thrown ball, with ray-traced vision in the loop.

    import eyecatch
    scene = eyecatch.load_scene()              # the built-in default; or a path, and set={"key": value}
    loop = eyecatch.ClosedLoop(scene)
    while loop.step():
        img = loop.eye_frame()                 # numpy uint8 (H, W, 3): the pixels of the CLI's PNG
    result = loop.result()                     # .caught, .outcome, ...; .to_dict() as trial.json
    tl = result.timeline()                     # {column: numpy array}: timeline.csv, one row per tick

Bad input (a scene file, key or value) raises ValueError with the command line's message, naming the
file, line, column and key. The C++ runs without the GIL, so other Python threads go on meanwhile.

eyecatch.torch (imported on its own; it needs torch) has EyeDataset, a torch Dataset over a directory
written by `eyecatch dataset`.
"""

import json as _json

import numpy as _np

from ._eyecatch import ClosedLoop, Scene, TrialResult, _load_scene

__all__ = ["ClosedLoop", "Scene", "TrialResult", "load_scene"]


def _yaml_value(value):
    # A string is YAML text as it is (like `--set k=v`); anything else in JSON, which YAML's flow
    # syntax reads the same (True -> true, [1, 2] -> [1, 2]).
    return value if isinstance(value, str) else _json.dumps(value)


def load_scene(path=None, set=None):
    """The scene file at `path` (default: the built-in default scene) with `set` applied on top: a
    dict of dotted keys to values, e.g. {"eye.camera": "pinhole", "perception.occlusions": [[0.3, 0.6]]}."""
    overrides = [(str(k), _yaml_value(v)) for k, v in (set or {}).items()]
    return _load_scene(None if path is None else str(path), overrides)


def _to_dict(self):
    """The summary as trial.json holds it."""
    return _json.loads(self._json())


def _timeline_arrays(self):
    """The timeline as timeline.csv holds it: a dict of its columns, in its order, to numpy arrays of
    one value per tick. Numbers are float64 (NaN where the CSV's cell is empty), `meas` and
    `ball_visible` bool, `phase`, `hand_phase` and `meas_reason` str ('' where the CSV's is empty)."""
    columns = self._timeline()
    for name, values in columns.items():
        if isinstance(values, list):
            columns[name] = _np.array(values, dtype=str)
    return columns


TrialResult.to_dict = _to_dict
TrialResult.timeline = _timeline_arrays
