"""The README's example is the example file, and it runs."""
import os
import re

import whitted  # noqa: F401
from conftest import PYDIR, run_python


def test_readme_example_is_the_example_file_and_runs(tmp_path):
    with open(os.path.join(PYDIR, "README.md")) as f:
        readme = f.read()
    with open(os.path.join(PYDIR, "examples", "readme_example.py")) as f:
        example = f.read()
    block = re.search(r"```python\n(.*?)```", readme, re.S).group(1)
    assert block == example
    assert len(example.strip().split("\n")) == 10
    code = example.replace('"docs/python_example.png"', repr(str(tmp_path / "ex.png")))
    code = code.replace("render(480, 320", "render(48, 32")
    r = run_python(code, {"WHITTED_LIB": whitted.library_path})
    assert r.returncode == 0, r.stderr
    assert r.stdout.split() == ["(32,", "48,", "3)", "float32", str(48 * 32 * 4), "eye", "rays"]
    assert os.path.getsize(tmp_path / "ex.png") > 100
