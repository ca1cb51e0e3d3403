#!/usr/bin/python3
"""Keeps the tables of docs/results.md equal to the comparisons that make them.

A section of docs/results.md made by a comparison sits between the lines
  <!-- begin: KEY -->  and  <!-- end: KEY -->
(KEY names the command, e.g. `compare.sh --short`). Its content is that comparison's compare.md
(or another script's markdown report) without the title, its headings one level down.

  results_section.py update KEY COMPARE_MD RESULTS_MD   replace the section with COMPARE_MD
  results_section.py check KEY COMPARE_MD RESULTS_MD   exit 1 if they differ in anything but the
                                                       timing columns (real-time factor)
Exit 2 on bad usage or a results file without the section.
"""
import difflib
import os
import sys

TIMING_COLUMNS = {"real-time factor"}


def fail(message, code=2):
    print(f"results_section: {message}", file=sys.stderr)
    sys.exit(code)


def section_text(compare_md):
    lines = open(compare_md, encoding="utf-8").read().splitlines()
    if not lines or not lines[0].startswith("# "):
        fail(f"{compare_md}:1: not a compare.md or report (no '# ' title)")
    out = ["#" + line if line.startswith("## ") else line for line in lines[1:]]
    while out and not out[0].strip():
        out.pop(0)
    return out


def find_section(lines, key, path):
    begin, end = f"<!-- begin: {key} -->", f"<!-- end: {key} -->"
    if lines.count(begin) != 1 or lines.count(end) != 1:
        fail(f"{path}: needs one '{begin}' and one '{end}' line")
    b, e = lines.index(begin), lines.index(end)
    if e < b:
        fail(f"{path}:{e + 1}: '{end}' before its begin line")
    return b, e


def without_timing(lines):
    """The lines with the timing columns of every markdown table removed."""
    out, drop = [], set()
    for line in lines:
        if not line.startswith("|"):
            drop = set()
            out.append(line)
            continue
        cells = line.strip().strip("|").split("|")
        if not drop and not set(c.strip() for c in cells).issubset({"---"}):
            names = [c.strip() for c in cells]
            if any(n in TIMING_COLUMNS for n in names):
                drop = {i for i, n in enumerate(names) if n in TIMING_COLUMNS}
        out.append("|".join(c for i, c in enumerate(cells) if i not in drop))
    return out


def main(argv):
    if len(argv) != 5 or argv[1] not in ("update", "check"):
        fail("usage: results_section.py update|check KEY COMPARE_MD RESULTS_MD")
    mode, key, compare_md, results_md = argv[1:]
    try:
        new = section_text(compare_md)
        lines = open(results_md, encoding="utf-8").read().splitlines()
    except OSError as e:
        fail(str(e))
    b, e = find_section(lines, key, results_md)
    if mode == "update":
        lines[b + 1:e] = [""] + new + [""]
        tmp = results_md + ".tmp"
        with open(tmp, "w", encoding="utf-8") as f:
            f.write("\n".join(lines) + "\n")
        os.replace(tmp, results_md)
        return 0
    old = [line for line in without_timing(lines[b + 1:e]) if line.strip()]
    made = [line for line in without_timing(new) if line.strip()]
    if old != made:
        diff = difflib.unified_diff(old, made, results_md, compare_md, lineterm="")
        print("\n".join(diff), file=sys.stderr)
        fail(f"{results_md}: section '{key}' differs from {compare_md} "
             f"(make it again: bash scripts/compare.sh {key.replace('compare.sh', '', 1).strip()} --update-results)", 1)
    print(f"results_section: {results_md} '{key}' matches {compare_md}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
