"""The README's library example runs as written, and its two Quickstart commands are what
.ci/run runs."""

import re

from conftest import ROOT


def test_readme_library_example_runs(monkeypatch):
    text = (ROOT / "README.md").read_text()
    code = re.search(r"## Library\n\n```python\n(.*?)```", text, re.S).group(1)
    monkeypatch.chdir(ROOT)
    namespace = {}
    exec(compile(code, "README.md", "exec"), namespace)
    assert namespace["result"].feasible
    assert namespace["res"].history.shape == (500,)


def test_ci_runs_the_readme_test_command_verbatim():
    text = (ROOT / "README.md").read_text()
    quick = text.split("## Quickstart", 1)[1].split("## ", 1)[0]
    commands = re.findall(r"```bash\n(.*?)\n```", quick, re.S)
    assert len(commands) == 2
    assert "jerklib plan data/paper_case.toml" in commands[0]
    assert commands[1] in (ROOT / ".ci" / "run").read_text().splitlines()


def test_readme_documents_the_extras_and_the_robot_keys():
    """Every optional extra of pyproject.toml (robots, ros2, ...) has its install line in the
    README and its packages in ``dev``; every [robot] key of a URDF robot and the torque keys
    appear in the README's case-file text."""
    import tomllib

    from jerklib.case import URDF_KEYS

    text = (ROOT / "README.md").read_text()
    extras = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"][
        "optional-dependencies"]
    for name in ("robots", "ros2"):
        assert f"pip install -e '.[{name}]'" in text, name
        assert set(extras[name]) <= set(extras["dev"]), name
    for key in (*URDF_KEYS, "torque", "torque_penalty"):
        assert re.search(rf"\b{key} = |`{key}`", text), key


def test_benchmarks_doc_holds_the_generated_tables_verbatim():
    doc = (ROOT / "docs" / "benchmarks.md").read_text(encoding="utf-8")
    tables = (ROOT / "data" / "bench" / "tables.md").read_text(encoding="utf-8")
    assert doc.endswith(tables), "docs/benchmarks.md's tables differ from data/bench/tables.md"
