#!/usr/bin/env python3
"""How the scores move when the same runs are scored against another reference.

    reference_change.py A/compare.csv B/compare.csv > table.md

A and B are two `hvio compare` outputs of the same configs on datasets that differ only in their
reference (e.g. rtk0 from the white-noise receiver, then from the receiver model: the estimator
never reads rtk0, so the runs are the same). Rows are paired by dataset and config; a pair where
either run failed is left out and counted. Prints a markdown table per config and group (the long
flight, whose dataset name starts with `long`, and the take-offs): the pairs, the median ATE and
init-window RMSE (x, y, z norm) under A and under B, and the median of the per-pair ATE change.
Exit 2 with a message naming the file on a missing file or column.
"""
import csv
import math
import statistics
import sys

NEEDED = ["dataset", "config", "status", "ate_rmse_m", "init_rmse_x_m", "init_rmse_y_m",
          "init_rmse_z_m"]


def fail(message):
    print(f"reference_change.py: {message}", file=sys.stderr)
    sys.exit(2)


def rows(path):
    """(dataset, config) -> (ATE, init RMSE norm) of the ok runs; and the number of others."""
    try:
        with open(path, newline="") as f:
            reader = csv.DictReader(f)
            missing = [c for c in NEEDED if c not in (reader.fieldnames or [])]
            if missing:
                fail(f"{path}: no column {', '.join(missing)} (not a compare.csv?)")
            out, failed = {}, 0
            for r in reader:
                if r["status"] != "ok" or not r["ate_rmse_m"] or not r["init_rmse_x_m"]:
                    failed += 1
                    continue
                init = math.sqrt(sum(float(r[f"init_rmse_{a}_m"]) ** 2 for a in "xyz"))
                out[(r["dataset"], r["config"])] = (float(r["ate_rmse_m"]), init)
            return out, failed
    except OSError as e:
        fail(f"{path}: {e.strerror}")
    except ValueError as e:
        fail(f"{path}: {e}")


def main(argv):
    if len(argv) != 3:
        fail("usage: reference_change.py A/compare.csv B/compare.csv")
    a, failed_a = rows(argv[1])
    b, failed_b = rows(argv[2])
    configs = []
    for _, config in list(a) + list(b):
        if config not in configs:
            configs.append(config)
    print("| runs | config | pairs | ATE, A [m] | ATE, B [m] | ATE change, median | "
          "init RMSE, A [m] | init RMSE, B [m] |")
    print("|---|---|---|---|---|---|---|---|")
    for group in ("take-offs", "long flight"):
        for config in configs:
            keys = [k for k in a if k in b and k[1] == config and
                    k[0].startswith("long") == (group == "long flight")]
            if not keys:
                continue
            med = lambda values: statistics.median(values)
            change = med([100.0 * (b[k][0] / a[k][0] - 1.0) for k in keys])
            change = change if abs(change) >= 0.05 else 0.0  # no "-0.0 %"
            print(f"| {group} | {config} | {len(keys)} | {med([a[k][0] for k in keys]):.3f} | "
                  f"{med([b[k][0] for k in keys]):.3f} | {change:+.1f} % | "
                  f"{med([a[k][1] for k in keys]):.3f} | {med([b[k][1] for k in keys]):.3f} |")
    unpaired = len(set(a) ^ set(b))
    print(f"\nLeft out: {failed_a} failed runs in A, {failed_b} in B, {unpaired} unpaired.")


if __name__ == "__main__":
    main(sys.argv)
