"""python/README.md: the example is the example file and runs as written;
every other Python block runs too, and a `# <whitted...>` comment after an
expression is what its repr prints."""
import importlib.util
import os
import re

import whitted  # noqa: F401
from conftest import PYDIR, run_python


def blocks():
    with open(os.path.join(PYDIR, "README.md")) as f:
        return re.findall(r"```python\n(.*?)```", f.read(), re.S)


def test_readme_example_is_the_example_file_and_runs(tmp_path):
    with open(os.path.join(PYDIR, "examples", "readme_example.py")) as f:
        example = f.read()
    assert blocks()[0] == example
    assert len(example.strip().split("\n")) == 10
    code = example.replace('"docs/python_example.png"', repr(str(tmp_path / "ex.png")))
    code = code.replace("render(480, 320", "render(48, 32")
    r = run_python(code, {"WHITTED_LIB": whitted.library_path})
    assert r.returncode == 0, r.stderr
    assert r.stdout.split() == ["(32,", "48,", "3)", "float32", str(48 * 32 * 4), "eye", "rays"]
    assert os.path.getsize(tmp_path / "ex.png") > 100


def test_every_other_block_runs_and_its_reprs_are_true(tmp_path):
    others = blocks()[1:]
    assert len(others) >= 4
    ran = 0
    for code in others:
        # A block for an optional package (trimesh) runs where it is installed.
        needs = re.findall(r"^(?:import|from) (\w+)", code, re.M)
        if any(importlib.util.find_spec(m) is None for m in needs):
            continue
        ran += 1
        # An expression line with `# <whitted...>` must print exactly that.
        lines = []
        for line in code.splitlines():
            m = re.match(r"^(\w[\w.]*)\s+# (<whitted\..*>)$", line)
            if m:
                line = "assert repr(%s) == %r, repr(%s)" % (m.group(1), m.group(2), m.group(1))
            lines.append(line)
        r = run_python("\n".join(lines), {"WHITTED_LIB": whitted.library_path})
        assert r.returncode == 0, code + "\n" + r.stderr
    assert ran >= 4
