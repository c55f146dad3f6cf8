#!/usr/bin/env python3
"""The optimizer's second round against the first, per input, in one run on one machine.

For each input (a TetGen mesh .1.ele or a volume mesh): `tetmesh optimize` with this round's
defaults, the same binary with the first round's behaviour (objective=1 composite_moves=0:
max cost only, no composite moves), and TetGen's flip/smooth pass `tetgen -rYO9/7` on the
same input. Prints one Markdown row per run: max, median and p80 WCN, min dihedral, wall
time and the time as a ratio to the first-round run (the baseline of the same bench).

usage: compare_rounds.py CLI WORK_DIR NAME=INPUT [NAME=INPUT ...]
"""
import json
import os
import shutil
import subprocess
import sys
import time


def stats(cli, path):
    out = subprocess.run([cli, "stats", path, "--json"], check=True, capture_output=True,
                         text=True).stdout
    return json.loads(out)["quality"]


def optimize(cli, src, dst, report, sets):
    args = [cli, "optimize", src, "-o", dst, "--report", report, "--quiet"]
    for s in sets:
        args += ["--set", s]
    start = time.monotonic()
    subprocess.run(args, check=True, capture_output=True)
    wall = time.monotonic() - start
    with open(report) as f:
        return json.load(f), wall


def row(name, label, q, wall, base, extra=""):
    w = q["wcn"]
    ratio = "%.2f" % (wall / base) if base else "-"
    return "| %s | %s | %.3f | %.4f | %.4f | %.2f | %.2f | %s | %s |" % (
        name, label, w["max"], w["median"], w["p80"], q["min_dihedral_deg"], wall, ratio, extra)


def main():
    if len(sys.argv) < 4:
        sys.exit(__doc__)
    cli, work = sys.argv[1], sys.argv[2]
    os.makedirs(work, exist_ok=True)
    print("| input | run | max WCN | median | p80 | min dih | wall s | time / first round | notes |")
    print("|---|---|---|---|---|---|---|---|---|")
    for spec in sys.argv[3:]:
        name, src = spec.split("=", 1)
        q0 = stats(cli, src)
        print(row(name, "input", q0, 0, 0))
        # The first round's run is the time baseline; the two 'set's of this round are the
        # keys, so one binary runs both and the comparison is not across builds.
        sets_first = ["objective=1", "composite_moves=0"]
        first, t_first = optimize(cli, src, os.path.join(work, name + ".r1.mesh"),
                                  os.path.join(work, name + ".r1.json"), sets_first)
        second, t_second = optimize(cli, src, os.path.join(work, name + ".r2.mesh"),
                                    os.path.join(work, name + ".r2.json"), [])
        r = second["report"]
        print(row(name, "first round (max only)", first["after"], t_first, t_first))
        print(row(name, "this round", second["after"], t_second, t_first,
                  "composite %d, distribution moves %d, flips %d, fallback %d, last: %s" % (
                      r["node_move_flips"], r["distribution_moves"], r["distribution_flips"],
                      r["distribution_fallback"],
                      ["none", "flip", "smoothing", "node move + flip"][r["last_improvement"]])))
        if src.endswith(".1.ele") and shutil.which("tetgen"):
            stem = src[:-len(".1.ele")]
            tg = os.path.join(work, name + ".tg")
            for ext in ("node", "ele", "face"):
                if os.path.exists(stem + ".1." + ext):
                    shutil.copy(stem + ".1." + ext, tg + "." + ext)
            start = time.monotonic()
            subprocess.run(["tetgen", "-rYO9/7Q", tg], check=True, capture_output=True)
            t_tg = time.monotonic() - start
            print(row(name, "tetgen -rYO9/7", stats(cli, tg + ".1.ele"), t_tg, t_first))


if __name__ == "__main__":
    main()
