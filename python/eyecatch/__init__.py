"""eyecatch: a person catching a thrown ball, with ray-traced vision in the loop.

    import eyecatch
    scene = eyecatch.load_scene()              # the built-in default; or a path, and set={"key": value}
    loop = eyecatch.ClosedLoop(scene)
    while loop.step():
        img = loop.eye_frame()                 # numpy uint8 (H, W, 3): the pixels of the CLI's PNG
    result = loop.result()                     # .caught, .outcome, ...; .to_dict() as trial.json
    tl = result.timeline()                     # {column: numpy array}: timeline.csv, one row per tick

Stages on their own, and the command line's batch tools:

    X_WE = eyecatch.look_at((0, 0, 1.6), (3, 0, 1.6))   # eye pose: 4x4 (x along the visual axis, y left, z up)
    img = eyecatch.render(scene, X_WE, ball=(3, 0, 1.6))  # uint8 (H, W, 3), as `eyecatch render`
    det = eyecatch.detect(scene, img, X_WE)   # dict: measured, reason, z, R, p_E, p_W, centre_px, ...
    rows = eyecatch.batch(scene, trials=20, out="runs/b")   # summary.csv's rows, as dicts
    rows = eyecatch.sweep(scene, {"eye.camera": ["foveated", "pinhole"]}, trials=20, out="runs/s")
    eyecatch.dataset(scene, trials=20, out="runs/d")        # a directory for eyecatch.torch.EyeDataset

Bad input (a scene file, key or value) raises ValueError with the command line's message, naming the
file, line, column and key. The C++ runs without the GIL, so other Python threads go on meanwhile.

eyecatch.torch (imported on its own; it needs torch) has EyeDataset, a torch Dataset over a directory
written by `eyecatch dataset`.
"""

import csv as _csv
import json as _json
import os as _os

import numpy as _np

from ._eyecatch import ClosedLoop, Scene, TrialResult, _batch, _dataset, _detect, _load_scene, _render, _sweep

__all__ = ["ClosedLoop", "Scene", "TrialResult", "batch", "dataset", "detect", "load_scene", "look_at", "render",
           "sweep"]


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


def _scene(scene):
    # A Scene, None (the built-in default) or a scene file's path.
    if isinstance(scene, Scene):
        return scene
    if scene is None or isinstance(scene, (str, _os.PathLike)):
        return load_scene(scene)
    raise ValueError(f"argument scene: expected a Scene, a scene file's path or None, got {type(scene).__name__}")


def _vector(value, n, name):
    try:
        v = _np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        raise ValueError(f"argument {name}: expected {n} numbers, got {value!r}") from None
    if v.shape != (n,) or not _np.all(_np.isfinite(v)):
        raise ValueError(f"argument {name}: expected {n} finite numbers, got {value!r}")
    return v


def _pose(X, name):
    # A 4x4 rigid transform, or (position, quaternion (w, x, y, z)), to a float64 4x4 array.
    if isinstance(X, (tuple, list)) and len(X) == 2:
        p = _vector(X[0], 3, name + " position")
        w, x, y, z = _vector(X[1], 4, name + " quaternion (w, x, y, z)")
        norm = _np.sqrt(w * w + x * x + y * y + z * z)
        if norm < 1e-9:
            raise ValueError(f"argument {name}: the quaternion is zero")
        w, x, y, z = w / norm, x / norm, y / norm, z / norm
        M = _np.eye(4)
        M[:3, :3] = [[1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
                     [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
                     [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)]]
        M[:3, 3] = p
        return M
    try:
        M = _np.array(X, dtype=float)
    except (TypeError, ValueError):
        M = None
    if M is None or M.shape != (4, 4):
        raise ValueError(f"argument {name}: expected a 4x4 array or (position, quaternion (w, x, y, z))")
    R = M[:3, :3]
    if (not _np.all(_np.isfinite(M)) or not _np.allclose(M[3], [0, 0, 0, 1]) or
            not _np.allclose(R.T @ R, _np.eye(3), atol=1e-6) or _np.linalg.det(R) < 0):
        raise ValueError(f"argument {name}: not a rigid transform (a rotation and a translation, last row 0 0 0 1)")
    return M


def look_at(eye, target):
    """The eye pose (4x4, numpy) at `eye` looking at `target` (world points), level: x along the visual
    axis, y left, z up, the world's z up."""
    eye, target = _vector(eye, 3, "eye"), _vector(target, 3, "target")
    x = target - eye
    if _np.linalg.norm(x) < 1e-9:
        raise ValueError("argument target: the same point as the eye")
    x = x / _np.linalg.norm(x)
    y = _np.cross([0.0, 0.0, 1.0], x)
    y = _np.array([0.0, 1.0, 0.0]) if _np.linalg.norm(y) < 1e-9 else y / _np.linalg.norm(y)
    M = _np.eye(4)
    M[:3, :3] = _np.column_stack([x, y, _np.cross(x, y)])
    M[:3, 3] = eye
    return M


def render(scene, X_WE, t_s=0.0, ball=None, *, ball_visible=None, camera=None, samples=None, exposure_s=None,
           X_WE_open=None, frame=0, aovs=False, sensor_noise=True):
    """One eye frame, as `eyecatch render` makes it: numpy uint8 (H, W, 3), sRGB (the PNG's pixels).

    scene:   a Scene (load_scene), a scene file's path, or None for the built-in default.
    X_WE:    the eye pose: a 4x4 array (x along the visual axis, y left, z up) or (position,
             quaternion (w, x, y, z)); e.g. look_at(eye, target), or a frame's eyecatch:X_WE.
    t_s:     time after release; the ball is where its flight puts it then, unless `ball` (x, y, z)
             places it (standing still). The body is in its rest posture (the eye view does not draw
             the head).
    ball_visible: False hides the ball; default: hidden inside perception.occlusions at t_s.
    camera:  a camera description ("pinhole width=64 height=64 hfov_rad=1.0", a frame's eyecatch:camera);
             default: the scene's eye camera (eye.*), the loop's.
    samples, exposure_s: default eye.samples_per_pixel and eye.exposure_s (the shutter is open over
             [t_s - exposure_s, t_s]; the ball moves along its flight).
    X_WE_open: with an exposure, the eye pose at shutter open: the eye turns from it to X_WE at
             constant speed (a saccade's blur, as `eyecatch render --saccade-from`); default: still.
    frame:   the frame index keying the random streams (sensor noise, jitter).
    aovs:    also return depth (float32 (H, W), metres along the centre ray, inf where nothing is hit)
             and ids (uint32 (H, W): 0 background, 1 ball, 2 body, 3 distractor): (rgb, depth, ids).
    The GIL is released while it renders."""
    scene = _scene(scene)
    ball = None if ball is None else _vector(ball, 3, "ball")
    X_open = None if X_WE_open is None else _pose(X_WE_open, "X_WE_open")
    return _render(scene, _pose(X_WE, "X_WE"), X_open, float(t_s), ball, ball_visible, camera,
                   None if samples is None else int(samples), None if exposure_s is None else float(exposure_s),
                   int(frame), bool(aovs), bool(sensor_noise))


def detect(scene, image, X_WE, t_s=0.0, *, frame=0, camera=None, exposure_s=0.0, X_WE_open=None):
    """Perception on one eye frame: the detector the scene configures (ball colour and size, sensor,
    perception.*), as the loop runs it but without a gate.

    image: numpy uint8 (H, W, 3), sRGB, of the camera's size; X_WE the eye pose it was taken from (as
    for render); camera as for render. With exposure_s > 0 the frame is an exposure ending at t_s and
    X_WE_open the eye pose at shutter open (the measurement is then at mid-exposure).
    Returns a dict: measured (bool), reason ('' or no_blob, too_small, at_border, occluded, smeared,
    low_snr), blobs, area_px, centre_px (u, v), radius_px and, when measured (else None): t_s, z
    (azimuth, elevation in rad, range in m, in the eye frame), R (3x3 covariance of z), X_WE, p_E and
    p_W (the measured position in the eye frame and the world); streak: with perception.retinal_motion
    and an exposure, the ball's retinal path over it (d_azel_rad, cov_rad2, length_rad, resolved: as
    detect's JSON), else None."""
    scene = _scene(scene)
    if not isinstance(image, _np.ndarray):
        raise ValueError(f"argument image: expected a numpy uint8 array (H, W, 3), got {type(image).__name__}")
    X_open = None if X_WE_open is None else _pose(X_WE_open, "X_WE_open")
    return _detect(scene, image, _pose(X_WE, "X_WE"), float(t_s), int(frame), camera, float(exposure_s), X_open)


def _csv_rows(path):
    with open(path, newline="") as f:
        return list(_csv.DictReader(f))


def batch(scene, trials, out, *, jobs=None, shard=None, frames=False):
    """`eyecatch batch`: `trials` closed-loop trials of the scene (trial i: the scene varied by vary.*
    with index i) into the directory `out` (trials/, summary.csv, report.md, manifest.json; resumable:
    finished trials are kept), over `jobs` workers (default: all cores). shard "I/K" runs a slice;
    frames=True also writes the eye frames. No plots. Returns summary.csv's rows as dicts of strings."""
    _batch(_scene(scene), int(trials), _os.fspath(out), None if jobs is None else int(jobs), shard, bool(frames))
    return _csv_rows(_os.path.join(_os.fspath(out), "summary.csv"))


def sweep(scene, set, trials, out, *, jobs=None):
    """`eyecatch sweep`: every combination of the values in `set` ({"key": [v1, v2, ...]}; a key with
    one value is fixed, applied to every setting) times the same `trials` throws, into `out`
    (settings/NNN/, sweep.csv, report.md). No plots. Returns sweep.csv's rows as dicts of strings.
    With a scene file's path (or None: the built-in default) each setting loads it with its overrides,
    as the command line does; with a Scene, its YAML (Scene.to_yaml(), where every key counts as given:
    of eye.image_size, fov_deg and mar0_arcmin sweep only those it gave)."""
    if isinstance(scene, Scene):
        base, path = scene, None
    else:
        _scene(scene)  # a bad type or scene file raises ValueError here, before any work
        base, path = None, None if scene is None else _os.fspath(scene)
    axes, fixed = [], []
    for key, values in dict(set).items():
        if isinstance(values, (str, bytes)) or not hasattr(values, "__iter__"):
            raise ValueError(f"argument set: key '{key}': expected a list of values, got {values!r}")
        values = [_yaml_value(v) for v in values]
        if not values:
            raise ValueError(f"argument set: key '{key}': no values")
        if len(values) > 1:
            axes.append((str(key), values))
        else:
            fixed.append((str(key), values[0]))
    _sweep(base, path, axes, fixed, int(trials), _os.fspath(out), None if jobs is None else int(jobs))
    return _csv_rows(_os.path.join(_os.fspath(out), "sweep.csv"))


def dataset(scene, trials, out, *, every=1, coco=False, jobs=None, shard=None):
    """`eyecatch dataset`: a batch whose trials also write every `every`-th eye frame (PNG with its
    metadata), its depth and id AOVs (EXR) and labels, then out/labels.jsonl (and COCO
    annotations.json with coco=True). Returns `out` (eyecatch.torch.EyeDataset reads it)."""
    _dataset(_scene(scene), int(trials), _os.fspath(out), None if jobs is None else int(jobs), int(every), bool(coco),
             shard)
    return _os.fspath(out)
