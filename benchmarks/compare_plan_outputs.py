"""Compare two ``jerklib plan`` output folders: result.json, baselines.json, trajectory.csv.

Run: ``.venv/bin/python benchmarks/compare_plan_outputs.py OLD_DIR NEW_DIR``. Timing fields
(any key with "wall" in it) are ignored; every other value must be equal. Keys present in only
one of the two are listed; keys that were renamed (``RENAMED``) are compared under both names.
Exit status 0 when equal apart from those, 1 otherwise.
"""

import json
import sys
from pathlib import Path

RENAMED = {  # old baselines.json key -> the common field that now carries its value
    "duration": "total_time",
    "wall_time": "wall_time_s",
    "max_jerk_fd": "max_jerk",
    "jerk_squared_integral_over_T_sampled": "mean_jerk_squared",
    "jerk_squared_integral_over_T": "mean_jerk_squared",
}


def walk(old, new, path, diffs, only_old, only_new):
    if isinstance(old, dict) and isinstance(new, dict):
        for key in old.keys() | new.keys():
            if "wall" in key:
                continue
            here = f"{path}.{key}" if path else key
            if key not in new:
                if key in RENAMED and RENAMED[key] in new:
                    walk(old[key], new[RENAMED[key]], f"{here}->{RENAMED[key]}", diffs,
                         only_old, only_new)
                else:
                    only_old.append(here)
            elif key not in old:
                only_new.append(here)
            else:
                walk(old[key], new[key], here, diffs, only_old, only_new)
    elif old != new:
        diffs.append(f"{path}: {str(old)[:80]} != {str(new)[:80]}")


def main(old_dir: str, new_dir: str) -> int:
    old_dir, new_dir = Path(old_dir), Path(new_dir)
    equal = True
    for name in ("result.json", "baselines.json"):
        diffs, only_old, only_new = [], [], []
        walk(json.loads((old_dir / name).read_text()), json.loads((new_dir / name).read_text()),
             "", diffs, only_old, only_new)
        print(f"{name}: {len(diffs)} differing values; only in old: {sorted(only_old) or '-'}; "
              f"only in new: {sorted(only_new) or '-'}")
        for d in diffs:
            print("  ", d)
        equal &= not diffs and not only_old
    same = (old_dir / "trajectory.csv").read_bytes() == (new_dir / "trajectory.csv").read_bytes()
    print(f"trajectory.csv: {'identical' if same else 'DIFFERENT'}")
    return 0 if equal and same else 1


if __name__ == "__main__":
    sys.exit(main(*sys.argv[1:3]))
