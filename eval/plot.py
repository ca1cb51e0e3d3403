#!/usr/bin/python3
"""Plots of hvio's evaluation outputs (run with Debian's /usr/bin/python3, which has matplotlib).

  plot.py eval OUT_DIR [--run-json RUN_JSON] [--formats png,pdf,svg]   # errors.csv, metrics.json
  plot.py compare OUT_DIR [--formats png,pdf,svg] [--svg-copy DIR]   # compare.csv, runs' evals

Each figure is written in every format asked for (default png), drawn for a one-column figure of a
paper (3.5 in wide, 7 pt text; the init-window grid spans two columns, 7.16 in), in the Okabe-Ito
colour-blind-safe palette. In a comparison each config keeps its colour in every figure: its
place among the configs of compare.csv, failed runs included.

Figures follow the paper: error vs time with dashed RMSE lines (Fig. 5, 8, 10), box plots of the
init-window errors per method (Fig. 6), histogram of the homography indicator (Fig. 9); and the
back end's pixel deviations and whitened residuals per solve (features.csv beside run.json).
"""
import argparse
import csv
import io
import json
import os
import re
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

AXES = {"enu": ("east", "north", "up"), "ned": ("north", "east", "down")}
# Okabe & Ito (2008): blue, vermillion, bluish green, orange, reddish purple, sky blue, yellow.
COLORS = ["#0072B2", "#D55E00", "#009E73", "#E69F00", "#CC79A7", "#56B4E9", "#F0E442"]
ONE_COLUMN_IN = 3.5
TWO_COLUMN_IN = 7.16
FORMATS = ("png", "pdf", "svg")
matplotlib.rcParams.update({
    "font.family": "DejaVu Sans",
    "font.size": 7,
    "axes.titlesize": 7,
    "axes.labelsize": 7,
    "xtick.labelsize": 6,
    "ytick.labelsize": 6,
    "legend.fontsize": 5.5,
    "figure.titlesize": 8,
    "lines.linewidth": 0.8,
    "axes.linewidth": 0.5,
    "grid.linewidth": 0.4,
    "savefig.dpi": 200,
    "pdf.fonttype": 42,  # TrueType in PDF, as journals ask, not Type 3
    "svg.fonttype": "none",  # text stays text in SVG
    "svg.hashsalt": "hvio",  # the same figure, the same file
})
GROUPS = [  # (title, errors.csv columns, metrics.json init_window key, metrics sub-keys, unit)
    ("translation", ["e_x", "e_y", "e_z"], "rmse_translation_m", ["x", "y", "z"], "m"),
    ("velocity", ["e_vx", "e_vy", "e_vz"], "rmse_velocity_mps", ["x", "y", "z"], "m/s"),
    ("Euler angle", ["e_roll", "e_pitch", "e_yaw"], "rmse_euler_deg", ["roll", "pitch", "yaw"],
     "deg"),
]


def read_errors(path):
    """errors.csv as a dict of numpy columns (header names without units)."""
    with open(path) as f:
        header = f.readline().lstrip("#").strip().split(",")
    names = [re.sub(r"\s*\[.*\]$", "", h.strip()) for h in header]
    data = np.genfromtxt(path, delimiter=",", comments="#", ndmin=2)
    return {name: data[:, i] for i, name in enumerate(names)}


class Formats(list):
    """The formats to write; svg_copy: a folder that also gets an SVG of every figure."""

    def __init__(self, names, svg_copy=""):
        super().__init__(names)
        self.svg_copy = svg_copy


def save(fig, path, formats):
    """Writes the figure as path (its .png name) in each of formats."""
    fig.tight_layout()
    stem = os.path.splitext(path)[0]
    files = ["%s.%s" % (stem, fmt) for fmt in formats]
    if formats.svg_copy:
        files.append(os.path.join(formats.svg_copy, os.path.basename(stem) + ".svg"))
    for name in files:
        fmt = os.path.splitext(name)[1][1:]
        if fmt == "svg":
            write_svg(fig, name)
        else:
            fig.savefig(name, metadata={"Date": None} if fmt == "pdf" else {})
        print("wrote", name)
    plt.close(fig)


SVG_COORDINATE = re.compile(r"(-?\d+\.\d\d)\d+")


def write_svg(fig, name):
    """The figure as SVG with its path and position coordinates to 0.01 pt (matplotlib writes 6
    decimals): a quarter smaller, the same to the eye at any zoom. Text is left as drawn."""
    buffer = io.StringIO()
    fig.savefig(buffer, format="svg", metadata={"Date": None})
    svg = re.sub(r' d="[^"]*"', lambda m: SVG_COORDINATE.sub(r"\1", m.group(0)),
                 buffer.getvalue())
    svg = re.sub(r' (x|y)="(-?\d+\.\d\d)\d+"', r' \1="\2"', svg)
    with open(name, "w", encoding="utf-8") as f:
        f.write(svg)


def label(frame, i):
    return "%s [m] (%s)" % ("xyz"[i], AXES[frame][i])


def shade_init(ax, metrics):
    window = metrics.get("init_window")
    if window:
        ax.axvspan(window["t_start"], window["t_end"], color="0.85", zorder=0,
                   label="init window")


def reference_label(metrics):
    source = (metrics.get("reference") or {}).get("positions") or ""
    return "reference (RTK)" if "rtk0" in source else "reference"


def plot_trajectory(out_dir, e, metrics, formats):
    frame = metrics["frame"]
    ref_label = reference_label(metrics)
    fig, ax = plt.subplots(figsize=(ONE_COLUMN_IN, ONE_COLUMN_IN))
    ax.plot(e["p_ref_x"], e["p_ref_y"], "k-", lw=1.5, label=ref_label)
    ax.plot(e["p_est_x"], e["p_est_y"], "-", color=COLORS[0], lw=1.2,
            label="estimate (%s aligned)" % metrics["align"])
    ax.plot(e["p_ref_x"][:1], e["p_ref_y"][:1], "ko", label="start")
    ax.set_xlabel(label(frame, 0))
    ax.set_ylabel(label(frame, 1))
    ax.set_aspect("equal", adjustable="datalim")
    ax.grid(True, alpha=0.3)
    ax.legend()
    ax.set_title("Trajectory, top view")
    save(fig, os.path.join(out_dir, "trajectory_top.png"), formats)

    fig, axs = plt.subplots(1, 2, figsize=(ONE_COLUMN_IN, 2.0))
    for ax, i in zip(axs, (0, 1)):
        c = "xyz"[i]
        ax.plot(e["p_ref_" + c], e["p_ref_z"], "k-", lw=1.5, label=ref_label)
        ax.plot(e["p_est_" + c], e["p_est_z"], "-", color=COLORS[0], lw=1.2, label="estimate")
        ax.set_xlabel(label(frame, i))
        ax.set_ylabel(label(frame, 2))
        if frame == "ned":
            ax.invert_yaxis()
        ax.grid(True, alpha=0.3)
    axs[0].legend()
    fig.suptitle("Trajectory, side views")
    save(fig, os.path.join(out_dir, "trajectory_side.png"), formats)


def plot_position_errors(out_dir, e, metrics, formats):
    """Fig. 8/10: position error per axis over the run, dashed long-term RMSE."""
    frame = metrics["frame"]
    rmse = metrics["long_term"]["ate_rmse_m"]
    fig, axs = plt.subplots(3, 1, figsize=(ONE_COLUMN_IN, 3.6), sharex=True)
    for i, ax in enumerate(axs):
        c = "xyz"[i]
        shade_init(ax, metrics)
        ax.plot(e["t"], e["e_" + c], color=COLORS[0], lw=1.0, label="error")
        ax.axhline(rmse[c], color=COLORS[0], ls="--", lw=1.0, label="RMSE %.3g m" % rmse[c])
        ax.axhline(0.0, color="k", lw=0.5)
        ax.set_ylabel("e_%s [m] (%s)" % (c, AXES[frame][i]))
        ax.grid(True, alpha=0.3)
        ax.legend(loc="upper left")
    axs[-1].set_xlabel("time from start [s]")
    fig.suptitle("Position error (%s, %s alignment)" % (frame.upper(), metrics["align"]))
    save(fig, os.path.join(out_dir, "errors_position.png"), formats)


def plot_init_errors(out_dir, e, metrics, formats):
    """Fig. 5: translation, velocity and Euler errors inside the init window, dashed RMSE."""
    window = metrics.get("init_window")
    if not window:
        return
    inside = e["in_init_window"] > 0.5
    groups = [g for g in GROUPS if window.get(g[2])]
    if not inside.any() or not groups:
        return
    fig, axs = plt.subplots(len(groups), 3, figsize=(TWO_COLUMN_IN, 1.6 * len(groups)), squeeze=False)
    t = e["t"][inside]
    for row, (title, cols, key, subkeys, unit) in enumerate(groups):
        for k in range(3):
            ax = axs[row][k]
            r = window[key][subkeys[k]]
            ax.plot(t, e[cols[k]][inside], color=COLORS[0], lw=1.0)
            ax.axhline(r, color=COLORS[0], ls="--", lw=1.0, label="RMSE %.3g %s" % (r, unit))
            ax.axhline(0.0, color="k", lw=0.5)
            ax.set_title("%s %s" % (title, subkeys[k]))
            ax.set_ylabel("[%s]" % unit)
            ax.grid(True, alpha=0.3)
            ax.legend()
    for ax in axs[-1]:
        ax.set_xlabel("time from start [s]")
    fig.suptitle("Errors in the init window %.2f..%.2f s" % (window["t_start"], window["t_end"]))
    save(fig, os.path.join(out_dir, "errors_init_window.png"), formats)


def plot_indicator(out_dir, run_json, formats):
    """Fig. 9: per-feature homography reprojection indicator (paper eq. 21)."""
    values = indicator_values(run_json)
    if not values:
        return
    fig, ax = plt.subplots(figsize=(ONE_COLUMN_IN, 2.3))
    ax.hist(values, bins=min(50, max(10, len(values) // 5)), color=COLORS[0], edgecolor="k",
            linewidth=0.3)
    ax.set_xlabel("homography indicator (eq. 21)")
    ax.set_ylabel("features")
    ax.set_title("Homography indicator at initialization (%d features)" % len(values))
    ax.grid(True, alpha=0.3)
    save(fig, os.path.join(out_dir, "homography_indicator.png"), formats)


def plot_pixel_deviation(out_dir, run_json, formats):
    """The back end's weighting over the run: each solve's pixel deviations (type 1 and 2, median
    and 90th percentile) and its whitened residuals, from features.csv beside run.json."""
    path = os.path.join(os.path.dirname(run_json), "features.csv") if run_json else ""
    if not path or not os.path.exists(path):
        return
    with open(path) as f:
        rows = list(csv.DictReader(f))
    key = next((k for k in (rows[0] if rows else {}) if k.startswith("#timestamp")), None)
    rows = [r for r in rows if r.get("sigma_stereo_px")]
    if key is None or not rows:
        return
    t0 = int(rows[0][key])
    t = [1e-9 * (int(r[key]) - t0) for r in rows]
    column = lambda name: [float(r[name]) for r in rows]  # noqa: E731
    fig, (top, bottom) = plt.subplots(2, 1, figsize=(ONE_COLUMN_IN, 3.4), sharex=True)
    for i, (kind, name) in enumerate((("type 1 (stereo)", "stereo"), ("type 2 (temporal)",
                                                                      "temporal"))):
        top.plot(t, column("sigma_%s_px" % name), color=COLORS[i], label=kind + " median")
        top.plot(t, column("sigma_%s_p90_px" % name), color=COLORS[i], linestyle="--",
                 label=kind + " 90th percentile")
    top.set_ylabel("sigma [px]")
    top.set_title("Pixel deviation of each solve")
    top.legend()
    top.grid(True, alpha=0.3)
    bottom.plot(t, column("whitened_median"), color=COLORS[2], label="median")
    bottom.plot(t, column("whitened_p90"), color=COLORS[2], linestyle="--",
                label="90th percentile")
    bottom.axhline(1.0, color="k", linewidth=0.8, label="1 (errors as large as sigma)")
    bottom.set_ylabel("error / sigma")
    bottom.set_xlabel("t [s] from the first solve")
    bottom.set_title("Whitened visual residuals after each solve")
    bottom.legend()
    bottom.grid(True, alpha=0.3)
    save(fig, os.path.join(out_dir, "pixel_deviation.png"), formats)


def cmd_eval(args):
    with open(os.path.join(args.out_dir, "metrics.json")) as f:
        metrics = json.load(f)
    e = read_errors(os.path.join(args.out_dir, "errors.csv"))
    plot_trajectory(args.out_dir, e, metrics, args.formats)
    plot_position_errors(args.out_dir, e, metrics, args.formats)
    plot_init_errors(args.out_dir, e, metrics, args.formats)
    plot_indicator(args.out_dir, args.run_json, args.formats)
    plot_pixel_deviation(args.out_dir, args.run_json, args.formats)


def cmd_compare(args):
    with open(os.path.join(args.out_dir, "compare.csv")) as f:
        all_rows = list(csv.DictReader(f))
    # A config's colour is its place among all configs, so that it is the same in every figure
    # even where some of its runs failed.
    colors = {}
    for r in all_rows:
        colors.setdefault(r["config"], COLORS[len(colors) % len(COLORS)])
    rows = [r for r in all_rows if r["status"] == "ok" and r["eval_dir"]]
    datasets = []
    for r in rows:
        if r["dataset"] not in datasets:
            datasets.append(r["dataset"])
    for d in datasets:
        runs = []
        for r in (r for r in rows if r["dataset"] == d):
            with open(os.path.join(r["eval_dir"], "metrics.json")) as f:
                runs.append((r["config"], read_errors(os.path.join(r["eval_dir"], "errors.csv")),
                             json.load(f)))
        plot_boxes(args.out_dir, d, runs, colors, args.formats)
        plot_overlay(args.out_dir, d, runs, colors, args.formats)
    for c in colors:
        plot_indicator_per_dataset(args.out_dir, c, [r for r in rows if r["config"] == c],
                                   args.formats)


def indicator_values(run_json):
    if not run_json or not os.path.exists(run_json):
        return []
    with open(run_json) as f:
        run = json.load(f)
    return (run.get("init") or {}).get("homography_indicator") or []


def plot_indicator_per_dataset(out_dir, config, rows, formats):
    """Fig. 9 across scenes: the indicator of one config on every dataset."""
    series = [(r["dataset"], indicator_values(os.path.join(r["run_dir"], "run.json")))
              for r in rows]
    series = [(d, v) for d, v in series if v]
    if not series:
        return
    fig, ax = plt.subplots(figsize=(ONE_COLUMN_IN, 2.6))
    ax.hist([v for _, v in series], bins=30, label=["%s (%d)" % (d, len(v)) for d, v in series],
            color=COLORS[:len(series)] if len(series) <= len(COLORS) else None)
    ax.set_xlabel("homography indicator (eq. 21)")
    ax.set_ylabel("features")
    ax.set_title("Homography indicator at initialization, %s" % config)
    ax.grid(True, alpha=0.3)
    ax.legend(ncol=2)
    save(fig, os.path.join(out_dir, "homography_indicator_%s.png" % config), formats)


def plot_boxes(out_dir, dataset, runs, colors, formats):
    """Fig. 6: init-window error distributions per component, one box per config."""
    groups = []
    for g in GROUPS:
        per_run = []
        for name, e, m in runs:
            inside = e["in_init_window"] > 0.5
            cols = [e[c][inside] for c in g[1]]
            cols = [c[np.isfinite(c)] for c in cols]
            per_run.append((name, cols))
        if any(len(c) for _, cols in per_run for c in cols):
            groups.append((g, per_run))
    if not groups:
        return
    # One column: the groups (translation, velocity, Euler angles) one above the other.
    fig, axs = plt.subplots(len(groups), 1, figsize=(ONE_COLUMN_IN, 1.5 * len(groups) + 0.4),
                            squeeze=False)
    n = len(runs)
    width = 0.8 / n
    for ax, ((title, _, _, subkeys, unit), per_run) in zip(axs[:, 0], groups):
        for j, (name, cols) in enumerate(per_run):
            pos = [k + (j - (n - 1) / 2) * width for k in range(3)]
            bp = ax.boxplot(cols, positions=pos, widths=width * 0.9, patch_artist=True,
                            showfliers=True, flierprops={"markersize": 1.5},
                            boxprops={"linewidth": 0.5}, medianprops={"linewidth": 0.8},
                            whiskerprops={"linewidth": 0.5}, capprops={"linewidth": 0.5})
            for box in bp["boxes"]:
                box.set_facecolor(colors[name])
                box.set_alpha(0.7)
            ax.plot([], [], "s", color=colors[name], alpha=0.7, label=name)
        ax.set_xticks(range(3))
        ax.set_xticklabels(subkeys)
        ax.axhline(0.0, color="k", lw=0.5)
        ax.set_ylabel("%s error [%s]" % (title, unit))
        ax.grid(True, axis="y", alpha=0.3)
    axs[0, 0].legend(ncol=2)
    fig.suptitle("Init-window errors on %s" % dataset)
    save(fig, os.path.join(out_dir, "init_boxplots_%s.png" % dataset), formats)


def plot_overlay(out_dir, dataset, runs, colors, formats):
    """Fig. 10: position error per axis over time, one line and a dashed RMSE per config."""
    frame = runs[0][2]["frame"]
    fig, axs = plt.subplots(3, 1, figsize=(ONE_COLUMN_IN, 3.8), sharex=True)
    for i, ax in enumerate(axs):
        c = "xyz"[i]
        for name, e, m in runs:
            color = colors[name]
            r = m["long_term"]["ate_rmse_m"][c]
            ax.plot(e["t"], e["e_" + c], color=color, lw=1.0, label=name)
            ax.axhline(r, color=color, ls="--", lw=1.0)
        ax.axhline(0.0, color="k", lw=0.5)
        ax.set_ylabel("e_%s [m] (%s)" % (c, AXES[frame][i]))
        ax.grid(True, alpha=0.3)
    # Above the plots, out of the curves' way, however many configs there are; each config's
    # RMSE per axis is its dashed line (and compare.md's number).
    axs[0].legend(loc="lower left", bbox_to_anchor=(0.0, 1.02), ncol=3, borderaxespad=0.0,
                  frameon=False, handlelength=1.5, columnspacing=1.0)
    axs[-1].set_xlabel("time from start [s]")
    fig.suptitle("Position error on %s" % dataset)
    save(fig, os.path.join(out_dir, "errors_position_%s.png" % dataset), formats)


def formats(text):
    """--formats png,pdf,svg: the figure formats, each once, in the order given."""
    names = [f.strip() for f in text.split(",")]
    for f in names:
        if f not in FORMATS:
            raise argparse.ArgumentTypeError("unknown format '%s' (png, pdf, svg)" % f)
    if len(set(names)) != len(names):
        raise argparse.ArgumentTypeError("a format given twice in '%s'" % text)
    return names


def main():
    parser = argparse.ArgumentParser(description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = parser.add_subparsers(dest="command", required=True)
    p = sub.add_parser("eval")
    p.add_argument("out_dir")
    p.add_argument("--run-json", default="")
    p.add_argument("--formats", type=formats, default=["png"])
    p = sub.add_parser("compare")
    p.add_argument("out_dir")
    p.add_argument("--formats", type=formats, default=["png"])
    p.add_argument("--svg-copy", default="", help="also an SVG of every figure into this folder")
    args = parser.parse_args()
    args.formats = Formats(args.formats, getattr(args, "svg_copy", ""))  # eval has no --svg-copy
    {"eval": cmd_eval, "compare": cmd_compare}[args.command](args)
    return 0


if __name__ == "__main__":
    sys.exit(main())
