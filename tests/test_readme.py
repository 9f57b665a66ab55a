"""The Python snippets of the README and of docs/ run as written."""

import pathlib
import re

import matplotlib
import pytest

matplotlib.use("Agg")

ROOT = pathlib.Path(__file__).parent.parent
PAGES = [ROOT / "README.md"] + sorted((ROOT / "docs").glob("*.md"))
SNIPPETS = [(page.name, code) for page in PAGES
            for code in re.findall(r"```python\n(.*?)```", page.read_text(encoding="utf-8"),
                                   flags=re.S)]


def test_readme_has_python_snippets():
    assert sum(1 for page, _ in SNIPPETS if page == "README.md") >= 2


@pytest.mark.parametrize("page, code", SNIPPETS, ids=[f"{p}-{i}" for i, (p, _) in
                                                       enumerate(SNIPPETS)])
def test_snippet_runs(page, code, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    exec(compile(code, page, "exec"), {})
    import matplotlib.pyplot as plt
    plt.close("all")
