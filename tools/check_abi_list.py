#!/usr/bin/env python3
"""check_abi_list.py -- every public struct of include/whitted.h is in
RT_PUBLIC_STRUCTS, so that RT_ABI_CHECK folds its size (issue 16: a header
with an extra field in any public struct must get RT_ERR_ABI).  The C test
tests/check_abi.c checks the list's ids and sizes; only the header's text
can say whether a struct is missing from it."""
import re
import sys

path = sys.argv[1] if len(sys.argv) > 1 else "include/whitted.h"
text = open(path).read()
structs = set(re.findall(r"typedef\s+struct\s*\{.*?\}\s*(rt_\w+)\s*;", text, re.S))
m = re.search(r"#define RT_PUBLIC_STRUCTS\(X\)((?:.*\\\n)*.*)", text)
if not m:
    sys.exit("check_abi_list: no RT_PUBLIC_STRUCTS in %s" % path)
listed = set(re.findall(r"X\(RT_STRUCT_\w+,\s*(rt_\w+)\)", m.group(1)))
missing, extra = sorted(structs - listed), sorted(listed - structs)
if missing or extra:
    if missing:
        print("check_abi_list: public structs missing from RT_PUBLIC_STRUCTS: " + ", ".join(missing))
    if extra:
        print("check_abi_list: RT_PUBLIC_STRUCTS names what is no struct of the header: " + ", ".join(extra))
    sys.exit(1)
print("check_abi_list: all %d public structs are in RT_PUBLIC_STRUCTS" % len(structs))
