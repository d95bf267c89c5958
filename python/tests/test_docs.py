"""Every example of docs/python.md, run in order in one namespace from the
repository's root: a page whose examples do not run is a broken page."""

import os
import pathlib
import re

ROOT = pathlib.Path(__file__).resolve().parents[2]


def test_the_python_guide_runs(tmp_path, capsys):
    page = (ROOT / "docs" / "python.md").read_text()
    blocks = re.findall(r"```python\n(.*?)```", page, re.S)
    assert len(blocks) >= 6, "the guide lost its examples"
    namespace = {"output_directory": tmp_path, "__name__": "docs_python"}
    cwd = os.getcwd()
    os.chdir(ROOT)
    try:
        for index, block in enumerate(blocks):
            exec(compile(block, f"docs/python.md, example {index + 1}", "exec"), namespace)
    finally:
        os.chdir(cwd)
    assert (tmp_path / "wedge-crossing.png").stat().st_size > 10_000
    printed = capsys.readouterr().out
    assert "in the air for" in printed, printed
