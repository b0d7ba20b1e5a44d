# Whole-process timings of docs/benchmarks.md (issue 13): the binary users run (the default,
# portable build) against a whole MuJoCo RK4 process on the same arm, and whole tuning runs with and
# without the lane kernel. Two parts:
#   python3 scripts/bench_report_processes.py measure RAW BIN_DIR REPS   (run by scripts/bench-report)
#       times each process REPS times, interleaved, and writes RAW/processes.json;
#   processes_section(raw, w)   renders the section and returns the targets it checks.
# Times are wall seconds and CPU seconds (user + sys of the child, from wait4) per process.
import json
import os
import random
import statistics
import subprocess
import sys
import tempfile
import time


def _run(cmd):
    """Wall and CPU seconds of one child process; raises when it fails."""
    start = time.perf_counter()
    proc = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    _, status, usage = os.wait4(proc.pid, 0)
    wall = time.perf_counter() - start
    if os.waitstatus_to_exitcode(status) != 0:
        raise RuntimeError(f"{' '.join(cmd)}: exit {os.waitstatus_to_exitcode(status)}")
    return wall, usage.ru_utime + usage.ru_stime


def measure(raw, bin_dir, reps):
    armtune = os.path.join(bin_dir, "armtune")
    mujoco = os.path.join(bin_dir, "armtune_mujoco_process")
    tmp = tempfile.mkdtemp(prefix="armtune-bench-")
    model, full = os.path.join(tmp, "ur3-bare.xml"), os.path.join(tmp, "ur3-full.xml")
    export = [armtune, "export-mjcf", "--arm", "configs/arms/ur3.toml", "--timestep", "1e-4", "--integrator", "rk4"]
    subprocess.run(export + ["--bare", "--out", model], check=True, stdout=subprocess.DEVNULL)
    subprocess.run(export + ["--out", full], check=True, stdout=subprocess.DEVNULL)
    paper = ["--config", "configs/paper.toml", "--plant", "analytic"]
    short = [armtune, "tune", *paper, "--threads", "1", "--budget", "120", "--set", "scenario.horizon=5",
             "--set", "metrics.t_ss=2"]
    # 16 random normalised points of the paper's 15 tuned coordinates (fixed seed): evaluate's rows
    points = os.path.join(tmp, "points16.csv")
    rng = random.Random(4)
    with open(points, "w") as f:
        for _ in range(16):
            f.write(",".join(f"{rng.random():.6f}" for _ in range(15)) + "\n")
    evaluate = [armtune, "evaluate", *paper, "--normalised", "--points", points, "--threads", "1"]
    procs = {
        "simulate": [armtune, "simulate", *paper, "--out", os.path.join(tmp, "sim")],
        "simulate_lanes1": [armtune, "simulate", *paper, "--lanes", "1", "--out", os.path.join(tmp, "sim1")],
        "simulate_rk4": [armtune, "simulate", *paper, "--set", 'plant.integrator="rk4"', "--out",
                         os.path.join(tmp, "sim_rk4")],
        "mujoco_rk4": [mujoco, model, os.path.join(tmp, "mujoco.csv")],
        "mujoco_rk4_no_output": [mujoco, model, os.path.join(tmp, "mujoco.csv"), "--no-output"],
        "mujoco_rk4_full": [mujoco, full, os.path.join(tmp, "mujoco.csv")],
        "evaluate16": evaluate,
        "evaluate16_lanes1": evaluate + ["--lanes", "1"],
        "tune_short": short + ["--out", os.path.join(tmp, "tune_short")],
        "tune_short_lanes1": short + ["--lanes", "1", "--out", os.path.join(tmp, "tune_short1")],
    }
    results = {name: {"wall": [], "cpu": []} for name in procs}
    for rep in range(reps):
        for name, cmd in procs.items():
            print(f"bench-report: process {name} ({rep + 1}/{reps})", file=sys.stderr)
            wall, cpu = _run(cmd)
            results[name]["wall"].append(wall)
            results[name]["cpu"].append(cpu)
    if os.environ.get("BENCH_PAPER_TUNE", "1") == "1":
        print("bench-report: process tune_paper (the paper-budget tune, ~1-2 min on 2 cores)", file=sys.stderr)
        wall, cpu = _run([armtune, "tune", *paper, "--threads", "2", "--out", os.path.join(tmp, "tune_paper")])
        results["tune_paper"] = {"wall": [wall], "cpu": [cpu]}
    with open(os.path.join(raw, "processes.json"), "w") as f:
        json.dump({"reps": reps, "results": results}, f, indent=1)


def processes_section(raw, w):
    path = os.path.join(raw, "processes.json")
    if not os.path.exists(path):
        return []
    doc = json.load(open(path))
    res = doc["results"]

    def med(name, key="wall"):
        return statistics.median(res[name][key]) if name in res else None

    w("## Whole processes (issue 13)")
    w("")
    w(f"The default (portable) build, each process started {doc['reps']} times, interleaved; medians of wall and "
      "CPU (user + sys) seconds. *simulate*: `armtune simulate --config configs/paper.toml --plant analytic` (20 s, "
      "200 000 ticks, writing `timeseries.csv` at 1 ms and `record.json`) through the lane kernel's recorded run; "
      "*--lanes 1* the scalar path; the paper config integrates with ode3 (3 stages a step), so the RK4 row "
      "(`--set plant.integrator=\"rk4\"`, 4 stages, as MuJoCo) is the like-for-like one. *MuJoCo RK4*: `bench/mujoco_process.cpp`, a plain MuJoCo program on the same "
      "UR3 for 20 s with a PD + bias-force law, logging the same signals at 1 ms with fprintf (and without any "
      "output); *bare* is `armtune export-mjcf --bare --timestep 1e-4 --integrator rk4` (bodies, joints and "
      "inertials: the rigid-body dynamics alone, the model of the per-step peer rows above), *full* the default "
      "export (joint damping and frictionloss — MuJoCo's friction is a constraint —, ranges, motors, collision "
      "boxes), which is what a MuJoCo user simulating this arm with friction gets. *tune, short*: 120 evaluations of a 5 s "
      "horizon on one thread, the batched kernel against `--lanes 1`. *evaluate*: 16 random normalised rows "
      "(seed 4) of the paper scenario on one thread; random θ often diverge early, so a row costs less than a "
      "whole run.")
    w("")
    w("| process | wall s | CPU s | ÷ MuJoCo RK4 bare, logging (wall) | (CPU) |")
    w("|---|---|---|---|---|")
    mj = med("mujoco_rk4")
    labels = [("simulate", "armtune simulate"), ("simulate_lanes1", "armtune simulate --lanes 1"),
              ("simulate_rk4", "armtune simulate, RK4 plant (MuJoCo's integrator)"),
              ("mujoco_rk4", "MuJoCo RK4, bare model, logging"),
              ("mujoco_rk4_no_output", "MuJoCo RK4, bare model, no output"),
              ("mujoco_rk4_full", "MuJoCo RK4, full export, logging"),
              ("evaluate16", "armtune evaluate, 16 random rows, 1 thread"),
              ("evaluate16_lanes1", "armtune evaluate, 16 random rows, 1 thread, --lanes 1"),
              ("tune_short", "armtune tune, short"), ("tune_short_lanes1", "armtune tune, short, --lanes 1"),
              ("tune_paper", "armtune tune, paper budget (1860 evaluations, 2 threads)")]
    for name, label in labels:
        if name not in res:
            continue
        peer = mj and name.startswith(("simulate", "mujoco"))
        ratio = f"{med(name) / mj:.3f}" if peer else ""
        cpu_ratio = f"{med(name, 'cpu') / med('mujoco_rk4', 'cpu'):.3f}" if peer else ""
        w(f"| {label} | {med(name):.3f} | {med(name, 'cpu'):.3f} | {ratio} | {cpu_ratio} |")
    w("")
    targets = []
    if mj:
        targets.append(("whole `armtune simulate` process ≤ 0.35× a whole MuJoCo RK4 process (bare model, wall)",
                        med("simulate") / mj, 0.35, "le", "×"))
        targets.append(("the same in CPU seconds", med("simulate", "cpu") / med("mujoco_rk4", "cpu"), 0.35, "le", "×"))
        if "simulate_rk4" in res:
            targets.append(("the same with armtune's RK4 plant (like for like, wall)", med("simulate_rk4") / mj, 0.35,
                            "le", "×"))
        targets.append(("the same against MuJoCo without output", med("simulate") / med("mujoco_rk4_no_output"),
                        0.35, "le", "×"))
        if "mujoco_rk4_full" in res:
            targets.append(("the same against MuJoCo's full export (friction as constraints, geoms)",
                            med("simulate") / med("mujoco_rk4_full"), 0.35, "le", "×"))
    if "tune_short" in res:
        targets.append(("tune, batched vs --lanes 1 (CPU)", med("tune_short_lanes1", "cpu") / med("tune_short", "cpu"),
                        3.0, "ge", "×"))
    if "evaluate16" in res:
        targets.append(("evaluate, batched vs --lanes 1 (CPU; not a target of the issue)",
                        med("evaluate16_lanes1", "cpu") / med("evaluate16", "cpu"), 3.0, "ge", "×"))
    if "tune_paper" in res:
        targets.append(("paper-budget tune on 2 cores ≤ 180 s (aim 100 s)", med("tune_paper"), 180.0, "le", "s"))
    return targets


if __name__ == "__main__":
    if len(sys.argv) != 5 or sys.argv[1] != "measure":
        sys.exit("usage: bench_report_processes.py measure RAW BIN_DIR REPS")
    measure(sys.argv[2], sys.argv[3], int(sys.argv[4]))
