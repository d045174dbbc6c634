"""Type-checked against the installed package by `make test-wheel` (mypy):
fails unless the wheel ships py.typed and the hints say what the calls
return.  Not a pytest module (no test_ prefix)."""
from typing import Dict, Optional

import numpy as np

import whitted

scene: whitted.Scene = whitted.Scene.builtin("default")
img: whitted.Image = scene.render(8, 6, spp=1, progress=None)
pixels: np.ndarray = img.pixels
width: int = img.width
stats: Optional[whitted.RenderStats] = img.stats
hits: whitted.Hits = scene.camera_hits(8, 6)
seen: np.ndarray = scene.visible(np.zeros((4, 3)), np.ones((4, 3)))
blocked: np.ndarray = scene.occluded(np.zeros((4, 3)), np.ones((4, 3)))
layers: Dict[str, np.ndarray] = scene.layers(8, 6)
one: Optional[whitted.Hit] = scene.pick(4, 3, 8, 6)
srgb: np.ndarray = whitted.to_srgb8(img)
err: type = whitted.errors.ParseError
