"""Every check of the paper's own numbers (``jerklib.paper.checks``), as a markdown table.

Run: ``.venv/bin/python benchmarks/paper_checks.py`` (output pasted into docs/findings.md).
"""

from jerklib.case import example_case
from jerklib.paper.checks import all_checks, to_markdown


def main() -> None:
    print(to_markdown(all_checks(example_case("paper"))), end="")


if __name__ == "__main__":
    main()
