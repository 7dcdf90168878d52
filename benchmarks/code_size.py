"""The package's size: lines of code per folder (blank, comment and docstring lines not
counted), the longest functions (docstring included) and the import cycles between modules.

Run: ``.venv/bin/python benchmarks/code_size.py [PACKAGE_DIR]`` (default ``jerklib``).
``tests/test_size.py`` holds the package to its limits with the same counts.
"""

import ast
import io
import sys
import tokenize
from pathlib import Path

SKIPPED = {tokenize.COMMENT, tokenize.NL, tokenize.NEWLINE, tokenize.INDENT, tokenize.DEDENT,
           tokenize.ENDMARKER}
DOCUMENTED = (ast.Module, ast.FunctionDef, ast.AsyncFunctionDef, ast.ClassDef)


def code_lines(source: str) -> int:
    """Lines holding a token other than a comment, outside docstrings."""
    docstrings = set()
    for node in ast.walk(ast.parse(source)):
        if isinstance(node, DOCUMENTED) and node.body and isinstance(node.body[0], ast.Expr) \
                and isinstance(node.body[0].value, ast.Constant) \
                and isinstance(node.body[0].value.value, str):
            docstrings.update(range(node.body[0].lineno, node.body[0].end_lineno + 1))
    lines = set()
    for token in tokenize.generate_tokens(io.StringIO(source).readline):
        if token.type not in SKIPPED:
            lines.update(range(token.start[0], token.end[0] + 1))
    return len(lines - docstrings)


def module_name(path: Path, root: Path) -> str:
    parts = path.relative_to(root).with_suffix("").parts
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def imported(tree: ast.Module, me: str, is_package: bool) -> set[str]:
    """Every module name an import statement of the module ``me`` may refer to."""
    names = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            names.update(alias.name for alias in node.names)
        elif isinstance(node, ast.ImportFrom):
            base = me.split(".")
            if node.level:
                base = base[:len(base) - node.level + is_package]
                module = ".".join(base + ([node.module] if node.module else []))
            else:
                module = node.module or ""
            names.add(module)
            names.update(f"{module}.{alias.name}" for alias in node.names)
    return names


def measure(package: Path) -> tuple[dict[str, int], list[tuple[int, str]], set[tuple[str, ...]]]:
    """Code lines per folder, (length, name) of every function, and the import cycles."""
    root = package.resolve().parent
    per_folder, functions, graph = {}, [], {}
    paths = sorted(p for p in package.resolve().rglob("*.py") if "__pycache__" not in p.parts)
    modules = {module_name(p, root) for p in paths}
    for path in paths:
        source = path.read_text(encoding="utf-8")
        tree, me = ast.parse(source), module_name(path, root)
        folder = path.parent.relative_to(root).as_posix()
        per_folder[folder] = per_folder.get(folder, 0) + code_lines(source)
        functions += [(node.end_lineno - node.lineno + 1,
                       f"{path.relative_to(root).as_posix()}:{node.name}")
                      for node in ast.walk(tree)
                      if isinstance(node, ast.FunctionDef | ast.AsyncFunctionDef)]
        graph[me] = imported(tree, me, path.name == "__init__.py") & modules - {me}
    return per_folder, sorted(functions, reverse=True), cycles(graph)


def cycles(graph: dict[str, set[str]]) -> set[tuple[str, ...]]:
    """The import cycles of ``graph``, but a package importing its own submodules."""
    found = set()

    def visit(stack: list[str]) -> None:
        for nxt in graph.get(stack[-1], ()):
            if nxt in stack:
                cycle = stack[stack.index(nxt):]
                if not any(b.startswith(a + ".") for a in cycle for b in cycle):
                    found.add(tuple(sorted(cycle)))
            elif len(stack) < 12:
                visit(stack + [nxt])

    for module in sorted(graph):
        visit([module])
    return found


def main(package: str = "jerklib") -> None:
    per_folder, functions, found = measure(Path(package))
    print(f"{package}: {sum(per_folder.values())} lines of code")
    for folder, n in sorted(per_folder.items(), key=lambda item: -item[1]):
        print(f"  {n:6d}  {folder}/")
    print("longest functions (docstring included):")
    for n, name in functions[:8]:
        print(f"  {n:4d}  {name}")
    print("import cycles:", "; ".join(" <-> ".join(c) for c in sorted(found)) or "none")


if __name__ == "__main__":
    main(*sys.argv[1:2])
