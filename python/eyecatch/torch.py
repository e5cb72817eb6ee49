"""eyecatch.torch: a PyTorch dataset over a directory written by `eyecatch dataset` (README, "Datasets").

    from torch.utils.data import DataLoader
    import eyecatch.torch
    ds = eyecatch.torch.EyeDataset("out/dataset", depth=True, ids=True)
    image, target = ds[0]           # float32 (3, H, W) in [0, 1]; a dict of tensors
    loader = DataLoader(ds, batch_size=8, num_workers=2, collate_fn=eyecatch.torch.collate)

One item per line of DIR/labels.jsonl, in its order. `target` holds, as torchvision's detection models
take them, `boxes` (N, 4) float32 xyxy (the label's `bbox_visible`, the ball's seen pixels), `labels`
(N,) int64 (1, the ball) and `keypoints` (N, 1, 3) (the centre: x, y, COCO visibility), with N = 1 when
some of the ball is seen and 0 when none is; and for every frame `boxes_amodal` (1, 4) (the whole
projected ball), `centre_px` (2,), `centre_visibility` (int64: 0 outside the image, 1 hidden, 2
visible), `p_E` (3,) float64 (the ball's centre in the eye frame E, metres: x along the visual axis, y
left, z up; from the label's `p_W` and `X_WE`), `p_W` (3,), `X_WE` (3, 4) float64, `depth_m`,
`radius_px`, `visible_px`, `t_s`, `frame`, `trial` and `image_id` (the item's index). Coordinates are
the labels' own: pixel centres at integers (OpenCV's convention); COCO's and torchvision's pixel
corner at 0 is ours + 0.5. With `depth=True` also `depth` (1, H, W) float32 (the depth EXR's Z:
metres along each pixel's ray, +inf where nothing is hit) and with `ids=True` `ids` (H, W) int64 (0
background, 1 ball, 2 body, 3 distractor) and `masks` (N, H, W) uint8 (the ball's pixels), both read
with OpenImageIO. The frames of a dataset share one size, so images stack; the targets are a list
(N varies), hence `collate`.
"""

import json as _json
import os as _os

import numpy as _np
import torch as _torch
from PIL import Image as _Image

__all__ = ["EyeDataset", "collate", "read_exr_channel"]


def read_exr_channel(path, channel):
    """The one float channel `channel` of the EXR at `path` as float32 (H, W), read with OpenImageIO."""
    import OpenImageIO as oiio  # imported here: only depth and ids need it

    inp = oiio.ImageInput.open(str(path))
    if inp is None:
        raise OSError(f"{path}: {oiio.geterror()}")
    try:
        spec = inp.spec()
        names = list(spec.channelnames)
        if channel not in names:
            raise ValueError(f"{path}: no channel {channel!r} (has {names})")
        c = names.index(channel)
        pixels = inp.read_image(0, 0, c, c + 1, "float")
        if pixels is None:
            raise OSError(f"{path}: {inp.geterror()}")
    finally:
        inp.close()
    return _np.ascontiguousarray(pixels.reshape(spec.height, spec.width), dtype=_np.float32)


def _pose(text):
    m = _np.array([float(x) for x in text.split()], dtype=_np.float64)
    if m.size != 12:
        raise ValueError(f"X_WE has {m.size} numbers, not 12")
    return m.reshape(3, 4)


class EyeDataset(_torch.utils.data.Dataset):
    """The frames of an `eyecatch dataset` directory with their labels (see the module's doc)."""

    def __init__(self, root, depth=False, ids=False, transform=None):
        self.root = _os.fspath(root)
        self.depth = depth
        self.ids = ids
        self.transform = transform
        path = _os.path.join(self.root, "labels.jsonl")
        with open(path) as f:
            self.labels = [_json.loads(line) for line in f if line.strip()]
        if not self.labels:
            raise ValueError(f"{path}: no frames")

    def __len__(self):
        return len(self.labels)

    def __getitem__(self, index):
        label = self.labels[index]
        ball = label["ball"]
        with _Image.open(_os.path.join(self.root, label["image"])) as im:
            rgb = _np.asarray(im.convert("RGB"))
        image = _torch.from_numpy(rgb.transpose(2, 0, 1).astype(_np.float32) / 255.0)

        X_WE = _pose(label["X_WE"])
        p_W = _np.array(ball["p_W"], dtype=_np.float64)
        p_E = X_WE[:, :3].T @ (p_W - X_WE[:, 3])
        seen = ball["visible_px"] > 0
        n = 1 if seen else 0
        centre = _torch.tensor(ball["centre_px"], dtype=_torch.float32)
        vis = int(ball["centre_visibility"])
        target = {
            "boxes": _torch.tensor([ball["bbox_visible"]] if seen else [], dtype=_torch.float32).reshape(n, 4),
            "labels": _torch.ones(n, dtype=_torch.int64),
            "keypoints": _torch.tensor([[[*ball["centre_px"], vis]]] if seen else [],
                                       dtype=_torch.float32).reshape(n, 1, 3),
            "boxes_amodal": _torch.tensor([ball["bbox_amodal"]], dtype=_torch.float32),
            "centre_px": centre,
            "centre_visibility": _torch.tensor(vis, dtype=_torch.int64),
            "p_E": _torch.from_numpy(p_E),
            "p_W": _torch.from_numpy(p_W),
            "X_WE": _torch.from_numpy(X_WE),
            "depth_m": _torch.tensor(ball["depth_m"], dtype=_torch.float64),
            "radius_px": _torch.tensor(ball["radius_px"], dtype=_torch.float32),
            "visible_px": _torch.tensor(ball["visible_px"], dtype=_torch.int64),
            "t_s": _torch.tensor(label["t_s"], dtype=_torch.float64),
            "frame": _torch.tensor(label["frame"], dtype=_torch.int64),
            "trial": _torch.tensor(label["trial"], dtype=_torch.int64),
            "image_id": _torch.tensor(index, dtype=_torch.int64),
        }
        if self.depth:
            z = read_exr_channel(_os.path.join(self.root, label["depth"]), "Z")
            target["depth"] = _torch.from_numpy(z).unsqueeze(0)
        if self.ids:
            y = read_exr_channel(_os.path.join(self.root, label["ids"]), "Y")
            id_map = _torch.from_numpy(_np.rint(y).astype(_np.int64))
            target["ids"] = id_map
            target["masks"] = (id_map == 1).to(_torch.uint8).unsqueeze(0)[:n]
        if self.transform is not None:
            image, target = self.transform(image, target)
        return image, target


def collate(batch):
    """For DataLoader's collate_fn: (images stacked (B, 3, H, W), the B targets as a list)."""
    images, targets = zip(*batch)
    return _torch.stack(images), list(targets)
