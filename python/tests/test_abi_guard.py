"""The ABI guard covers every public struct, end to end: a program compiled
against a copy of whitted.h with one field added to any one public struct
gets RT_ERR_ABI from rt_scene_init (the unedited header gets RT_OK), and the
binding refuses a library whose size of any one struct differs from its
mirror.  tests/check_abi.c checks the fold itself."""
import ctypes
import os
import re
import subprocess

import pytest

import whitted
from whitted import _ffi
from conftest import REPO, cc_build

PROGRAM = r"""
#include <stdio.h>
#include "whitted.h"
static unsigned char block[1 << 20];
int main(void)
{
    rt_capacity cap = {0};
    rt_scene *s = NULL;
    rt_status e = rt_scene_init(block, sizeof block, &cap, &s);
    printf("%d %d\n", (int)e, s != NULL);
    return 0;
}
"""

HEADER = open(os.path.join(REPO, "include", "whitted.h")).read()


def edited_header(struct):
    """whitted.h with an int32_t appended to the typedef of struct."""
    text, n = re.subn(r"\}\s*%s;" % struct, "int32_t abi_test_extra; } %s;" % struct, HEADER)
    assert n == 1, struct
    return text


def init_status(tmp_path, header_text):
    tmp_path.mkdir(parents=True, exist_ok=True)
    (tmp_path / "whitted.h").write_text(header_text)  # "whitted.h" finds this copy first
    exe = cc_build(tmp_path, "init", PROGRAM)
    out = subprocess.run([exe], capture_output=True, text=True, check=True).stdout.split()
    return int(out[0]), out[1] == "1"


def test_the_unedited_header_gets_a_scene(tmp_path):
    assert init_status(tmp_path, HEADER) == (0, True)


@pytest.mark.parametrize("struct", [name for _, name, _ in _ffi.STRUCT_IDS])
def test_an_extra_field_in_any_public_struct_is_refused(tmp_path, struct):
    assert init_status(tmp_path / struct, edited_header(struct)) == (_ffi.RT_ERR_ABI, False)


def test_every_public_struct_is_mirrored():
    # The header's list, as the C compiler sees it, against the binding's.
    m = re.search(r"#define RT_PUBLIC_STRUCTS\(X\)(.*?)\n\n", HEADER, re.S)
    listed = re.findall(r"X\((RT_STRUCT_\w+), (rt_\w+)\)", m.group(1))
    assert [name for _, name in listed] == [name for _, name, _ in _ffi.STRUCT_IDS]
    assert _ffi.lib.rt_struct_size(len(listed)) == 0


@pytest.mark.parametrize("struct", [name for _, name, _ in _ffi.STRUCT_IDS])
def test_the_binding_refuses_any_one_struct_of_another_size(struct):
    structs = []
    for sid, name, mirror in _ffi.STRUCT_IDS:
        if name == struct:
            mirror = type("Fat" + mirror.__name__, (ctypes.Structure,),
                          {"_fields_": list(mirror._fields_) + [("extra", ctypes.c_int32)]})
        structs.append((sid, name, mirror))
    assert _ffi.abi_check_value(structs) != _ffi.ABI_CHECK
    with pytest.raises(whitted.WhittedLibraryError, match="%s is " % struct):
        _ffi.check_abi(_ffi.lib, "libwhitted.so", structs=structs)


def test_the_binding_refuses_a_library_with_a_struct_it_does_not_mirror():
    with pytest.raises(whitted.WhittedLibraryError, match="does not mirror"):
        _ffi.check_abi(_ffi.lib, "libwhitted.so", structs=_ffi.STRUCT_IDS[:-1])
