"""The README's Python example runs as written."""
import re
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[2]


def test_readme_python_example_runs(monkeypatch):
    text = (ROOT / "README.md").read_text()
    blocks = re.findall(r"```python\n(.*?)```", text, flags=re.S)
    assert blocks, "the README has no python example"
    monkeypatch.chdir(ROOT)
    namespace = {}
    exec(compile(blocks[0], "README.md", "exec"), namespace)
    assert namespace["status"] == "completed"
    assert namespace["image"].shape[1] == 640 and namespace["image"].dtype == np.uint8
    assert namespace["front"][-1] > namespace["front"][0]
