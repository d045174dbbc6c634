"""Results of ray queries: one Hit, or Hits for a batch as a dict of arrays."""
import ctypes
from dataclasses import dataclass
from typing import Dict, Iterator, Optional, Tuple

import numpy as np

from . import _ffi


def _np_dtype(struct) -> np.dtype:
    """The numpy dtype of a ctypes struct, derived field by field from the
    one mirror in _ffi (Vec3 -> 3 float32s)."""
    m = {_ffi.Vec3: ("<f4", 3), ctypes.c_float: ("<f4",), ctypes.c_int32: ("<i4",),
         ctypes.c_uint32: ("<u4",)}
    dt = np.dtype([(n,) + m[t] for n, t in struct._fields_])
    assert dt.itemsize == ctypes.sizeof(struct)
    return dt


KIND_NAMES = _ffi.KIND_NAMES   # Hits.kind value -> name
HIT_DTYPE = _np_dtype(_ffi.Hit)   # structured dtype of rt_hit
RAY_DTYPE = _np_dtype(_ffi.Ray)   # structured dtype of rt_ray


@dataclass(frozen=True)
class Hit:
    """First hit of one ray (rt_hit); kind is "sphere", "plane", ..."""
    t: float
    point: Tuple[float, float, float]
    normal: Tuple[float, float, float]
    geom_normal: Tuple[float, float, float]
    object: int
    material: int
    kind: str
    inside: bool
    primitive: int = 0          # mesh: the face index; star polygon: its wedge
    u: float = 0.0              # barycentrics: point = (1-u-v) v0 + u v1 + v v2
    v: float = 0.0
    tex: Optional[Tuple[float, float]] = None   # interpolated uvs of a mesh that has them
    mesh: int = -1              # mesh kind: the mesh's id (an instance's, a group member's)

    @classmethod
    def _from_c(cls, h) -> "Hit":
        return cls(h.t, _ffi.tup(h.point), _ffi.tup(h.normal), _ffi.tup(h.geom_normal),
                   h.object, h.material, _ffi.KIND_NAMES[h.kind], bool(h.inside), h.primitive,
                   h.u, h.v, (h.tex_u, h.tex_v) if h.has_tex else None, h.mesh)


class Hits:
    """First hits of a batch of rays, as a dict of arrays shaped like the
    batch (`shape`: (n,) for n rays, (H, W) for an image's eye rays):

    hit          bool     True where the ray hit something
    t            float32  ray parameter of the hit (distance for unit
                          directions), inf on a miss
    point        float32  (..., 3) hit point, normal / geom_normal (..., 3)
                          shading and geometric normal (0 on a miss)
    object       int32    object id, -1 on a miss; material, kind likewise
                          (kind indexes KIND_NAMES: 0 sphere, 1 plane, ...)
    inside       bool     the ray hit the surface from inside
    primitive    int32    mesh: index of the face hit (0 for most kinds)
    u, v         float32  barycentrics of a triangle hit
    tex          float32  (..., 2) interpolated texture coordinates where
                          has_tex (a mesh added with uvs), else 0
    mesh         int32    mesh kind: id of the mesh hit (for an instance of
                          a group, the member; object is the instance), -1

    hits["t"] and hits.t are the same array; dict(hits) (or
    hits.as_dict()) gives them all and copies none.  hits.records is the
    raw structured array (rt_hit fields, HIT_DTYPE), flattened.  On a 1-D
    batch len(hits) is the number of rays, hits[i] a Hit or None, and
    iterating gives those.
    """

    FIELDS = ("hit", "t", "point", "normal", "geom_normal", "object", "material", "kind", "inside",
              "primitive", "u", "v", "tex", "has_tex", "mesh")

    def __init__(self, records: np.ndarray, shape: Tuple[int, ...]):
        self.records = records
        self.shape = tuple(shape)
        r = records

        def shaped(a, tail=()):
            return np.ascontiguousarray(a).reshape(self.shape + tail)
        self.t = shaped(r["t"])
        self.point = shaped(r["point"], (3,))
        self.normal = shaped(r["normal"], (3,))
        self.geom_normal = shaped(r["geom_normal"], (3,))
        self.object = shaped(r["object"])
        self.material = shaped(r["material"])
        self.kind = shaped(r["kind"])
        self.inside = shaped(r["inside"] != 0)
        self.primitive = shaped(r["primitive"])
        self.u = shaped(r["u"])
        self.v = shaped(r["v"])
        self.tex = np.stack([shaped(r["tex_u"]), shaped(r["tex_v"])], axis=-1)
        self.has_tex = shaped(r["has_tex"] != 0)
        self.mesh = shaped(r["mesh"])
        self.hit = self.object >= 0
        miss = ~self.hit
        self.t[miss] = np.inf          # rt_hit leaves t unset on a miss
        self.material[miss] = -1
        self.kind[miss] = -1
        self.inside[miss] = False
        self.mesh[miss] = -1

    def __getitem__(self, key):
        if isinstance(key, str):
            if key not in self.FIELDS:
                raise KeyError(key)
            return getattr(self, key)
        if len(self.shape) != 1:
            raise TypeError("hits[i] needs a 1-D batch; use the arrays (hits.t[...])")
        n = self.shape[0]
        if not -n <= key < n:
            raise IndexError(key)
        key %= n
        return Hit(float(self.t[key]), tuple(map(float, self.point[key])),
                   tuple(map(float, self.normal[key])), tuple(map(float, self.geom_normal[key])),
                   int(self.object[key]), int(self.material[key]),
                   _ffi.KIND_NAMES[self.kind[key]], bool(self.inside[key]), int(self.primitive[key]),
                   float(self.u[key]), float(self.v[key]),
                   tuple(map(float, self.tex[key])) if self.has_tex[key] else None, int(self.mesh[key])) \
            if self.hit[key] else None

    def keys(self) -> Tuple[str, ...]:
        """The field names (FIELDS)."""
        return self.FIELDS

    def as_dict(self) -> Dict[str, np.ndarray]:
        """{field: array} for every field."""
        return {k: getattr(self, k) for k in self.FIELDS}

    def __iter__(self) -> Iterator[Optional[Hit]]:
        return (self[i] for i in range(len(self)))

    def __len__(self) -> int:
        if len(self.shape) != 1:
            raise TypeError("len() of a %d-D batch; use hits.shape" % len(self.shape))
        return self.shape[0]

    @property
    def count(self) -> int:
        """Number of rays that hit."""
        return int(self.hit.sum())

    def __repr__(self) -> str:
        n = int(np.prod(self.shape))
        return "<whitted.Hits shape=%s: %d of %d rays hit>" % (self.shape, self.count, n)

