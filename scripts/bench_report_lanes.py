# The SIMD-lanes section of docs/benchmarks.md (issue 13), called by scripts/bench-report with
# the median results of the -march=native run (native) and of the default, portable build's run
# (portable): {benchmark name: Google Benchmark record with cpu_ns}; w appends a line; raw is the
# results directory. Returns the targets it checks as (label, value, limit, better, unit) for the
# report's target table.
import os


def _evals_per_s(b):
    return b["evaluations"] / (b["cpu_ns"] / 1e9)


def _lane_tick_us(b):
    return b["cpu_ns"] / (b["evaluations"] * b["ticks"]) / 1e3


def lanes_section(native, portable, w, raw):
    w("## SIMD lanes (issue 13)")
    w("")
    w("Whole 20 s paper-scenario evaluations (`configs/paper.toml`: RBF-IITSMC, refined Oustaloup, analytic ode3 "
      "plant, 200 000 ticks; 8 θ within ±20 % of the hand-set gains, so every run covers the horizon), one after "
      "another through `ClosedLoop::run` (*scalar*) and side by side in a `LaneBatch` of W lanes "
      "(`toolkit/include/armtune/toolkit/lanes/lane_batch.hpp`), in the same binary. Rates are per CPU second, one "
      "core. *default build* is the portable build users run (`ARMTUNE_NATIVE` off: baseline x86-64, the lane "
      "kernels chosen at run time); *native* is the `-march=native` bench build. Every target computes the same bits.")
    w("")
    w("| build | path | lanes | evaluations/s per core | × scalar | µs per lane-tick | ÷ MuJoCo RK4 step |")
    w("|---|---|---|---|---|---|---|")
    targets = []
    for label, res in (("default build", portable), ("native", native)):
        scalar = res.get("lanes/paper_20s/scalar")
        mj = res.get("plant_step/mujoco_rk4")
        if not scalar:
            continue
        base = _evals_per_s(scalar)
        mj_us = mj["cpu_ns"] / 1e3 if mj else None
        rows = [("scalar", "1", scalar)]
        order = {"sse2": 0, "avx2": 1, "avx512": 2}
        found = [name.split("/") for name in res if name.startswith("lanes/paper_20s/") and name.count("/") == 3]
        for parts in sorted(found, key=lambda p: (order.get(p[2], 9), int(p[3]))):
            rows.append((parts[2], parts[3], res["/".join(parts)]))
        best = None
        for path, lanes, b in rows:
            eps = _evals_per_s(b)
            tick = _lane_tick_us(b)
            mj_ratio = f"{tick / mj_us:.3g}" if mj_us else "—"
            w(f"| {label} | {path} | {lanes} | {eps:.2f} | {eps / base:.2f} | {tick:.3f} | {mj_ratio} |")
            if path != "scalar" and (best is None or eps > best[0]):
                best = (eps, path, lanes, tick)
        if best:
            targets.append((f"{label}: batched ({best[1]}, {best[2]} lanes) ≥ 3× scalar evaluations/s (aim 5×)",
                            best[0] / base, 3.0, "ge", "×"))
    w("")
    idle = [(r, native.get(f"lanes/idle/refill:{r}")) for r in (0, 1)]
    if all(b for _, b in idle):
        w("Lanes idling after early stops: 60 random θ of the paper's tuning space (one 60-particle swarm "
          "iteration's worth), each bounded by the hand-set J = 33.5 so that most stop early (truncated or "
          "diverged), through 8 lanes (native build). Without refilling a new wave of 8 starts only when the "
          "whole vector has ended; with refilling an ended lane takes the next θ at once. *idle* is the fraction "
          "of simulated lane-ticks in lanes without a run.")
        w("")
        w("| refill | idle lane-ticks | CPU per population | evaluations/s per core |")
        w("|---|---|---|---|")
        for refill, b in idle:
            w(f"| {'yes' if refill else 'no'} | {100 * b['idle']:.0f} % | {b['cpu_ns'] / 1e9:.2f} s | "
              f"{_evals_per_s(b):.1f} |")
        w("")
        w("What refilling cannot recover is the tail: the last lanes of a population run alone while the rest of "
          "the vector idles, and on a vector a lone lane costs as much as a full one (the kernels are bound by "
          "instructions, not lanes), so the population's time is at least its longest run. Feeding the lanes "
          "from more than one population at a time (overlapping swarm iterations) is what would remove it.")
        w("")
    prof = os.path.join(raw, "profile_lanes.txt")
    if os.path.exists(prof) and open(prof).read().strip():
        w("`perf record` of `lanes/paper_20s/avx512/8` (native build), top symbols by self time:")
        w("")
        w("```")
        for line in open(prof).read().strip().splitlines():
            w(line.strip()[:110])
        w("```")
        w("")
    return targets
