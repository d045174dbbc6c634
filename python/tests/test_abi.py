"""The binding's struct mirrors against the compiler's view of whitted.h,
and what a stale or missing library does at import."""
import ctypes
import os
import shutil

import pytest

import whitted
from whitted import _ffi
from conftest import build_dir, cc_build, run_python

SIZES_C = r"""
#include <stdio.h>
#include "whitted.h"
int main(void)
{
    printf("%u %u\n", (unsigned)RT_ABI_CHECK, (unsigned)((WHITTED_VERSION_MAJOR << 16) |
           (WHITTED_VERSION_MINOR << 8) | WHITTED_VERSION_PATCH));
    printf("%zu %zu %zu %zu %zu %zu %zu %zu %zu %zu %zu %zu %zu\n", sizeof(rt_vec3), sizeof(rt_capacity),
           sizeof(rt_material), sizeof(rt_camera), sizeof(rt_ray), sizeof(rt_hit),
           sizeof(rt_settings), sizeof(rt_stats), sizeof(rt_image), sizeof(rt_nff_info),
           sizeof(rt_light), sizeof(rt_texture), sizeof(rt_nff_image));
    printf("%zu %zu %zu %zu\n", offsetof(rt_hit, object), offsetof(rt_material, flags),
           offsetof(rt_settings, seed), offsetof(rt_light, samples));
    return 0;
}
"""


def test_mirrors_match_the_header_as_compiled(tmp_path):
    # The C compiler reading whitted.h is the reference, not the library.
    exe = cc_build(tmp_path, "sizes", SIZES_C.replace("<stdio.h>", "<stdio.h>\n#include <stddef.h>"),
                   link_whitted=False)
    import subprocess
    lines = subprocess.run([exe], capture_output=True, text=True, check=True).stdout.split("\n")
    abi, version = map(int, lines[0].split())
    sizes = list(map(int, lines[1].split()))
    offs = list(map(int, lines[2].split()))
    assert abi == _ffi.ABI_CHECK
    assert version == _ffi.VERSION
    assert sizes == [ctypes.sizeof(m) for _, _, m in _ffi.STRUCT_IDS]
    assert offs == [_ffi.Hit.object.offset, _ffi.Material.flags.offset,
                    _ffi.Settings.seed.offset, _ffi.Light.samples.offset]


def test_library_reports_what_the_binding_mirrors():
    lib = _ffi.lib
    assert lib.rt_version() == _ffi.VERSION
    assert whitted.__version__ == "%d.%d.%d" % (_ffi.VERSION >> 16, (_ffi.VERSION >> 8) & 255,
                                                _ffi.VERSION & 255)
    for sid, _, mirror in _ffi.STRUCT_IDS:
        assert lib.rt_struct_size(sid) == ctypes.sizeof(mirror)
    assert lib.rt_struct_size(len(_ffi.STRUCT_IDS)) == 0  # RT_STRUCT_COUNT: unknown id
    assert lib.rt_abi_check() == _ffi.ABI_CHECK


def test_check_abi_rejects_a_changed_struct():
    class FatHit(ctypes.Structure):
        _fields_ = _ffi.Hit._fields_ + [("extra", ctypes.c_int32)]
    structs = [(sid, name, FatHit if name == "rt_hit" else m) for sid, name, m in _ffi.STRUCT_IDS]
    with pytest.raises(whitted.WhittedLibraryError) as ei:
        _ffi.check_abi(_ffi.lib, "libwhitted.so", structs=structs)
    assert ei.value.status == _ffi.RT_ERR_ABI
    assert "rt_hit is %d bytes in the library, %d in the binding" % (
        ctypes.sizeof(_ffi.Hit), ctypes.sizeof(FatHit)) in str(ei.value)


def test_check_abi_rejects_another_version_and_abi_value():
    with pytest.raises(whitted.WhittedLibraryError, match="needs 1.0.0"):
        _ffi.check_abi(_ffi.lib, "libwhitted.so", expect_version=1 << 16)
    with pytest.raises(whitted.WhittedLibraryError, match="rt_abi_check"):
        _ffi.check_abi(_ffi.lib, "libwhitted.so", abi_check=_ffi.ABI_CHECK ^ 1)
    assert isinstance(whitted.WhittedLibraryError(-6, "x"), ImportError)


def test_library_refuses_a_wrong_abi_value():
    # The C-side guard (zlib's deflateInit_ trick) behind rt_scene_init.
    cap = _ffi.Capacity(materials=1, spheres=1)
    n = _ffi.lib.rt_scene_bytes(ctypes.byref(cap))
    block = ctypes.create_string_buffer(n)
    out = ctypes.c_void_p()
    e = _ffi.lib.rt_scene_init_abi(block, n, ctypes.byref(cap), _ffi.ABI_CHECK ^ 0x40,
                                   ctypes.byref(out))
    assert e == _ffi.RT_ERR_ABI and not out.value
    assert _ffi.lib.rt_scene_init_abi(block, n, ctypes.byref(cap), _ffi.ABI_CHECK,
                                      ctypes.byref(out)) == 0


# A stale library: the right names, another rt_hit (as if a field was added).
FAKE_C = r"""
#include <stddef.h>
#include <stdint.h>
uint32_t rt_version(void) { return %(version)d; }
uint32_t rt_abi_check(void) { return %(abi)du; }
size_t rt_struct_size(int32_t which)
{
    static const size_t sizes[] = { %(sizes)s };
    return which >= 0 && which < (int32_t)(sizeof sizes / sizeof sizes[0]) ? sizes[which] : 0;
}
"""


def _fake_lib(tmp_path, version=_ffi.VERSION, hit_extra=0):
    sizes = [ctypes.sizeof(m) + (hit_extra if name == "rt_hit" else 0)
             for _, name, m in _ffi.STRUCT_IDS]
    d = tmp_path / "fake"
    d.mkdir()
    so = cc_build(d, "libwhitted", FAKE_C % dict(version=version, abi=_ffi.ABI_CHECK,
                                                sizes=", ".join(map(str, sizes))),
                  shared=True, link_whitted=False)
    # The tools library must exist beside it; it is never loaded when the
    # core fails its check.
    shutil.copy(os.path.join(build_dir(), "libwhitted_tools.so"), d / "libwhitted_tools.so")
    return so


def test_import_fails_cleanly_on_a_stale_library(tmp_path):
    so = _fake_lib(tmp_path, hit_extra=4)
    r = run_python("import whitted", {"WHITTED_LIB": so})
    assert r.returncode != 0
    assert "WhittedLibraryError" in r.stderr
    assert "rt_hit is %d bytes in the library" % (ctypes.sizeof(_ffi.Hit) + 4) in r.stderr


def test_import_fails_cleanly_on_another_major_version(tmp_path):
    so = _fake_lib(tmp_path, version=(1 << 16))
    r = run_python("import whitted", {"WHITTED_LIB": so})
    assert r.returncode != 0
    assert "is version 1.0.0" in r.stderr


def test_import_says_where_it_looked(tmp_path):
    missing = str(tmp_path / "nope" / "libwhitted.so")
    r = run_python("import whitted", {"WHITTED_LIB": missing})
    assert r.returncode != 0
    assert "libwhitted.so not found" in r.stderr and missing in r.stderr
    assert "WHITTED_LIB" in r.stderr
