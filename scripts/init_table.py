#!/usr/bin/env python3
"""The init-window table of an `hvio compare` with a --sweep over estimator.init.start_height_m.

    init_table.py COMPARE_DIR > table.md

Reads COMPARE_DIR/plan.json and every run's eval/metrics.json; prints, per config, start height
and take-off type (the dataset name's first word, `vertical` or `oblique`), how many runs
initialized, the medians over them of the init window's RMSE (x, y, z, roll, pitch, velocity;
paper IV.A), how many met every target of issue 16 (x, y, z < 0.05 m, roll and pitch
< 0.5 deg, velocity < 0.1 m/s; a run that never initialized meets none) and how many of the
initialized took the IMU alignment's scale (run.json init.scale_source "imu").
"""
import json
import os
import statistics
import sys

KEY = "estimator.init.start_height_m"
COLUMNS = ["x", "y", "z", "roll", "pitch", "velocity"]


def init_window(metrics_file):
    """The init window's metrics of one run, or None if it did not initialize."""
    if not os.path.exists(metrics_file):
        return None
    with open(metrics_file) as f:
        metrics = json.load(f)
    window = metrics.get("init_window") or {}
    if not metrics.get("initialized") or not window.get("rmse_translation_m"):
        return None
    t = window["rmse_translation_m"]
    e = window["rmse_euler_deg"]
    return {"x": t["x"], "y": t["y"], "z": t["z"], "roll": e["roll"], "pitch": e["pitch"],
            "velocity": window["rmse_velocity_mps"]["norm"]}


def scale_from_imu(run_json):
    """Whether the run's initializer took the IMU's scale; a run without run.json did not."""
    if not os.path.exists(run_json):
        return False
    with open(run_json) as f:
        run = json.load(f)
    init = run.get("init") if isinstance(run, dict) else None
    return isinstance(init, dict) and init.get("scale_source") == "imu"


def meets_targets(w):
    return (max(w["x"], w["y"], w["z"]) < 0.05 and max(w["roll"], w["pitch"]) < 0.5
            and w["velocity"] < 0.1)


def main(argv):
    if len(argv) != 2:
        sys.stderr.write(__doc__)
        return 2
    plan_file = os.path.join(argv[1], "plan.json")
    try:
        with open(plan_file) as f:
            plan = json.load(f)
    except (OSError, ValueError) as e:
        sys.stderr.write(f"init_table.py: {plan_file}: {e}\n")
        return 2
    groups = {}
    order = []
    for n, run in enumerate(plan.get("runs", []) if isinstance(plan, dict) else []):
        try:
            heights = [o.split("=", 1)[1] for o in run.get("overrides", [])
                       if o.startswith(KEY + "=")]
            if len(heights) != 1:
                raise ValueError(f"has no {KEY}")
            key = (run["config"].split("@", 1)[0], float(heights[0]),
                   run["dataset"].split("_", 1)[0])
            run_dir = run["run_dir"]
        except (AttributeError, KeyError, TypeError, ValueError) as e:
            sys.stderr.write(f"init_table.py: {plan_file}: run {n}: {e}\n")
            return 2
        if key not in groups:
            groups[key] = []
            order.append(key)
        try:
            window = init_window(os.path.join(run_dir, "eval", "metrics.json"))
            if window:
                window["imu_scale"] = scale_from_imu(os.path.join(run_dir, "run.json"))
        except (OSError, ValueError) as e:
            sys.stderr.write(f"init_table.py: {run_dir}: {e}\n")
            return 2
        groups[key].append(window)
    configs = list(dict.fromkeys(k[0] for k in order))
    print(f"# Init window by {KEY}\n")
    print("| config | start height [m] | take-off | initialized | init RMSE x [m] | y [m] | z [m] "
          "| roll [deg] | pitch [deg] | velocity [m/s] | all targets met | IMU scale |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|")
    for config in configs:
        rows = sorted((k for k in order if k[0] == config), key=lambda k: (k[1], k[2] != "vertical"))
        for key in rows:
            runs = groups[key]
            ok = [w for w in runs if w]
            medians = [f"{statistics.median(w[c] for w in ok):.3f}" if ok else "-" for c in COLUMNS]
            met = sum(1 for w in ok if meets_targets(w))
            imu = sum(1 for w in ok if w["imu_scale"])
            print(f"| {config} | {key[1]:g} | {key[2]} | {len(ok)}/{len(runs)} | "
                  + " | ".join(medians) + f" | {met}/{len(runs)} | {imu}/{len(ok)} |")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
