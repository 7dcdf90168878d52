"""The README's two Quickstart commands are what .ci/run runs, the library examples of the
README and docs/library.md run as written, and every relative link of the README and docs/
resolves (file and heading)."""

import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
PAGES = [ROOT / "README.md", *sorted((ROOT / "docs").glob("*.md"))]
LINK = re.compile(r"\[[^\]]*\]\(([^)\s]+)\)")


def quickstart_commands() -> list[str]:
    text = (ROOT / "README.md").read_text(encoding="utf-8")
    quick = text.split("## Quickstart", 1)[1].split("\n## ", 1)[0]
    return re.findall(r"```bash\n(.*?)\n```", quick, re.S)


def anchors(page: Path) -> set[str]:
    """GitHub's anchors of a page's headings: lower case, punctuation dropped, spaces to -."""
    text = re.sub(r"```.*?```", "", page.read_text(encoding="utf-8"), flags=re.S)
    heads = re.findall(r"^#+ (.+)$", text, re.M)
    return {re.sub(r"[^\w\- ]", "", h.strip().lower()).replace(" ", "-") for h in heads}


def test_quickstart_has_the_plan_command_and_the_test_command_ci_runs():
    commands = quickstart_commands()
    assert len(commands) == 2
    assert commands[0].endswith("jerklib plan data/paper_case.toml --out out/paper")
    assert commands[1] in (ROOT / ".ci" / "run").read_text(encoding="utf-8").splitlines()


@pytest.mark.parametrize("page, heading", [("README.md", "Library"), ("docs/library.md", "A tour")])
def test_library_examples_run(monkeypatch, page, heading):
    text = (ROOT / page).read_text(encoding="utf-8")
    code = re.search(rf"## {heading}\n\n```python\n(.*?)```", text, re.S).group(1)
    monkeypatch.chdir(ROOT)
    namespace = {}
    exec(compile(code, page, "exec"), namespace)
    assert namespace["result"].feasible and namespace["exact"].feasible


@pytest.mark.parametrize("page", PAGES, ids=lambda p: p.name)
def test_relative_links_resolve(page):
    links = [link for link in LINK.findall(page.read_text(encoding="utf-8"))
             if not re.match(r"[a-z]+:", link)]
    for link in links:
        path, _, anchor = link.partition("#")
        target = (page.parent / path).resolve() if path else page
        assert target.exists(), f"{page.name}: {link} does not exist"
        assert ROOT in target.parents, f"{page.name}: {link} leaves the repository"
        if anchor:
            assert anchor in anchors(target), f"{page.name}: no heading #{anchor} in {path}"


def test_case_files_page_documents_every_key_and_the_extras():
    """Every key of the case-file schema appears in docs/case-files.md; every optional extra of
    pyproject.toml has its install line in docs/ and its packages in ``dev``."""
    import tomllib

    from jerklib.case import KEYS
    from jerklib.optimizers import ALGORITHMS

    page = (ROOT / "docs" / "case-files.md").read_text(encoding="utf-8")
    # the algorithms' own parameters are documented in their docstrings
    params = set().union(*(cls.defaults for cls in ALGORITHMS.values())) - {"k"}
    for section, keys in KEYS.items():
        for key in set(keys) - params:
            assert re.search(rf"\b{key} = |`{key}`|\[{key}\]", page), f"[{section}] {key}"
    docs = "".join(p.read_text(encoding="utf-8") for p in PAGES)
    extras = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"][
        "optional-dependencies"]
    for name in ("robots", "ros2", "cluster"):
        assert f"pip install -e '.[{name}]'" in docs, name
        assert set(extras[name]) <= set(extras["dev"]), name
