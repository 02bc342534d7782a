"""How many of the case summaries' quantities a record (or a results folder) resolves: the `status` of every
summarised quantity under `summary` in each case file `fits/*.json` (janssen-fit case, docs/fit.md), counted by
status ("ok" and "resolved": a value; "not resolved": none), in all and by JSON path.

Usage: /usr/bin/python3 study/scripts/resolved_counts.py reproduction/quick [--by-path]
(study/config.yaml quotes its counts for the quick profile with two and with three repeats.)
"""
import argparse
import collections
import glob
import json
import os
import sys


def status_counts(summary):
    """(Counter of statuses, Counter of (path, status)) over the summary tree of one case file."""
    counts, by_path = collections.Counter(), collections.Counter()

    def walk(node, path):
        if isinstance(node, dict):
            if isinstance(node.get("status"), str):
                counts[node["status"]] += 1
                by_path[("/".join(path), node["status"])] += 1
            for key, value in node.items():
                walk(value, path + [key])
        elif isinstance(node, list):
            for value in node:
                walk(value, path)

    walk(summary, [])
    return counts, by_path


def record_counts(folder):
    files = sorted(glob.glob(os.path.join(folder, "fits", "*.json")))
    if not files:
        raise SystemExit(f"resolved_counts: no case files {os.path.join(folder, 'fits', '*.json')}")
    counts, by_path = collections.Counter(), collections.Counter()
    for path in files:
        with open(path) as f:
            c, p = status_counts(json.load(f)["summary"])
        counts.update(c)
        by_path.update(p)
    return len(files), counts, by_path


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("folder", help="a record (reproduction/<profile>) or results/<profile>")
    parser.add_argument("--by-path", action="store_true", help="also the not-resolved count per JSON path")
    args = parser.parse_args(argv)
    n, counts, by_path = record_counts(args.folder)
    total = sum(counts.values())
    print(f"{args.folder}: {n} cases, {total} summarised quantities: "
          + ", ".join(f"{s} {counts[s]}" for s in sorted(counts)))
    if args.by_path:
        for (path, status), k in sorted(by_path.items()):
            if status == "not resolved":
                print(f"  {k:4d}  {path}")


if __name__ == "__main__":
    sys.exit(main())
