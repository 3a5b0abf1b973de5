#!/usr/bin/env python3
"""BENCHMARKS.md tables from a `cargo bench -p symdyn-benches --bench peers` run and
`scripts/callgrind.sh`.

    python3 scripts/bench_table.py [CRITERION_DIR] [CALLGRIND_TSV]

Defaults: target/criterion and benches/results/callgrind.tsv. For every
robot, prints a markdown table of ns per call (median of criterion's samples,
with the interquartile range of the per-sample means in brackets) and the
ratio to the fastest library of that row, and one of instructions per call
(callgrind, the `overhead/loop` case subtracted).
"""
import json
import os
import statistics
import sys

CRIT = sys.argv[1] if len(sys.argv) > 1 else "target/criterion"
CG = sys.argv[2] if len(sys.argv) > 2 else "benches/results/callgrind.tsv"
ROBOTS = ["ur5e", "panda"]
FUNCS = [
    ("fk", "FK"),
    ("jacobian", "Jacobian"),
    ("mass_matrix", "M (CRBA)"),
    ("gravity", "g"),
    ("inverse_dynamics", "ID (RNE)"),
    ("forward_dynamics", "FD"),
    ("coriolis_matrix", "Coriolis matrix C"),
    ("christoffel", "Christoffel Γ"),
    ("coriolis_times_qd", "C(q,q̇)·q̇ (dynibo only)"),
]
LIBS = ["generated", "generic", "dynibo", "k"]


def samples(robot, func, lib):
    path = os.path.join(CRIT, f"{robot}_{func}", lib, "new", "sample.json")
    if not os.path.exists(path):
        return None
    with open(path) as f:
        s = json.load(f)
    per = sorted(t / i for t, i in zip(s["times"], s["iters"]))
    q = statistics.quantiles(per, n=4)
    return statistics.median(per), q[0], q[2]


def callgrind():
    out = {}
    if not os.path.exists(CG):
        return out
    with open(CG) as f:
        next(f)
        for line in f:
            case, ir = line.split("\t")
            out[case] = float(ir)
    return out


def fmt_ns(x):
    return f"{x:.0f}" if x >= 100 else f"{x:.1f}"


def main():
    cg = callgrind()
    for robot in ROBOTS:
        print(f"\n#### {robot}: ns per call (median [IQR]) and ratio to the fastest\n")
        print("| function | " + " | ".join(LIBS) + " | generated vs fastest peer |")
        print("|---|" + "---|" * (len(LIBS) + 1))
        for func, label in FUNCS:
            row = {lib: samples(robot, func, lib) for lib in LIBS}
            have = {k: v for k, v in row.items() if v}
            if not have:
                continue
            best = min(v[0] for v in have.values())
            cells = []
            for lib in LIBS:
                v = row[lib]
                if v is None:
                    cells.append("–")
                else:
                    cells.append(f"{fmt_ns(v[0])} [{fmt_ns(v[1])}–{fmt_ns(v[2])}] ({v[0] / best:.2f}×)")
            peers = [have[l][0] for l in ("dynibo", "k") if l in have]
            if "generated" in have and peers:
                vs = f"{min(peers) / have['generated'][0]:.1f}× faster"
            elif "generated" in have and "generic" in have:
                vs = f"(no peer; {have['generic'][0] / have['generated'][0]:.1f}× generic)"
            else:
                vs = ""
            print(f"| {label} | " + " | ".join(cells) + f" | {vs} |")
        loop = cg.get(f"{robot}/overhead/loop")
        if loop is None:
            continue
        print(f"\n#### {robot}: instructions per call (callgrind, loop overhead of {loop:.0f} subtracted)\n")
        print("| function | " + " | ".join(LIBS) + " |")
        print("|---|" + "---|" * len(LIBS))
        for func, label in FUNCS:
            cells = []
            for lib in LIBS:
                v = cg.get(f"{robot}/{func}/{lib}")
                cells.append("–" if v is None else f"{v - loop:.0f}")
            if all(c == "–" for c in cells):
                continue
            print(f"| {label} | " + " | ".join(cells) + " |")


main()
