#!/usr/bin/env python3
"""Time zpipe at 1 and at N samples per pixel, interleaved, and print the cost ratio.

Usage: bench/msaa-cost.py [--rounds 11] [--frames 300] [--threads 2] [--samples 4]
                          [--binary OTHER_ZPIPE ...] [SCENE.toml]

Each round runs `zpipe render S --samples 1` and `--samples N` (`--frames F --threads T
--json`) back to back, in alternating order, for this checkout's release binary and for every
`--binary` given (an older build, say), so all runs see the same machine load. The table
gives, per binary, the median over rounds of each run's median frame time, and the median
and range of the rounds' own ratios (the N-sample run over the 1-sample run beside it, of
their median frames and of their fastest). This host changes speed over seconds, which a
ratio of two runs a moment apart survives and a ratio of medians over all rounds does not.
Issue 4's target: at most 1.6 for 4× MSAA on the default scene. Compare ratios from one run.
"""
import argparse
import pathlib
import statistics
import subprocess
import sys

from zpipe_run import frame_ms

ROOT = pathlib.Path(__file__).resolve().parent.parent
ZPIPE = ROOT / "target" / "release" / "zpipe"


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("scene", nargs="?", help="a scene file; the built-in default scene if none")
    ap.add_argument("--rounds", type=int, default=11)
    ap.add_argument("--frames", type=int, default=300)
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--samples", type=int, default=4)
    ap.add_argument("--binary", action="append", default=[], help="another zpipe build to time beside this one")
    a = ap.parse_args()
    subprocess.run(["cargo", "build", "--release", "-q", "-p", "zpipe-cli"], check=True, cwd=ROOT)
    binaries = [str(ZPIPE), *a.binary]
    times = {(b, n): [] for b in binaries for n in (1, a.samples)}
    ratios = {b: [] for b in binaries}
    fastest = {b: [] for b in binaries}
    for r in range(a.rounds):
        for b in binaries:
            order = (1, a.samples) if r % 2 == 0 else (a.samples, 1)
            args = [*([a.scene] if a.scene else []), "--frames", a.frames, "--threads", a.threads]
            run = {n: frame_ms(b, [*args, "--samples", n]) for n in order}
            for n, (ms, _) in run.items():
                times[(b, n)].append(ms)
            ratios[b].append(run[a.samples][0] / run[1][0])
            fastest[b].append(run[a.samples][1] / run[1][1])
        print(f"round {r + 1}/{a.rounds} done", file=sys.stderr)
    print(f"| binary | 1 sample ms | {a.samples} samples ms | ratio of medians | ratio, median of rounds "
          f"(range) | fastest frames' ratio, median of rounds |  ({a.threads} threads, {a.frames} frames, {a.rounds} rounds)")
    print("| --- | --- | --- | --- | --- | --- |")
    for b in binaries:
        one, many = statistics.median(times[(b, 1)]), statistics.median(times[(b, a.samples)])
        by_round = ratios[b]
        print(f"| {b} | {one:.3f} | {many:.3f} | {many / one:.2f} | **{statistics.median(by_round):.2f}** "
              f"({min(by_round):.2f}–{max(by_round):.2f}) | {statistics.median(fastest[b]):.2f} |")


if __name__ == "__main__":
    main()
