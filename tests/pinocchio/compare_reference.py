"""Checks that two reference files from generate_reference.py hold the same states and
agree to 1e-13 relative: the committed data is what the installed Pinocchio computes."""

import json
import sys


def numbers(value, path=""):
    if isinstance(value, dict):
        for key in sorted(value):
            yield from numbers(value[key], f"{path}.{key}")
    elif isinstance(value, list):
        for i, item in enumerate(value):
            yield from numbers(item, f"{path}[{i}]")
    elif isinstance(value, (int, float)) and not isinstance(value, bool):
        yield path, float(value)


def main(committed_path, fresh_path):
    committed = json.load(open(committed_path))["sets"]
    fresh = json.load(open(fresh_path))["sets"]
    a, b = list(numbers(committed)), list(numbers(fresh))
    if [p for p, _ in a] != [p for p, _ in b]:
        sys.exit(f"{committed_path} and {fresh_path} differ in structure: regenerate the data")
    worst, where = 0.0, ""
    for (path, x), (_, y) in zip(a, b):
        err = abs(x - y) / max(abs(y), 1e-300) if abs(x - y) > 1e-15 else 0.0
        if err > worst:
            worst, where = err, path
    if worst > 1e-13:
        sys.exit(f"committed reference differs from Pinocchio's by {worst:.3e} at {where}")
    print(f"{len(a)} reference numbers agree with a fresh Pinocchio run (worst {worst:.1e} relative)")


if __name__ == "__main__":
    main(*sys.argv[1:3])
