#!/usr/bin/env python3
"""Time zpipe at 1 and at N samples per pixel, interleaved, and print the cost ratio.

Usage: bench/msaa-cost.py [--rounds 11] [--frames 300] [--threads 2] [--samples 4]
                          [--binary OTHER_ZPIPE ...] [SCENE.toml]

Each round runs `zpipe render S --samples 1` and then `--samples N` (`--frames F --threads T
--json`) for this checkout's release binary and for every `--binary` given (an older build,
say), so all runs see the same machine load; the table gives, per binary, the median over
rounds of each run's median frame time and their ratio (issue 4's target: at most 1.6 for 4×
MSAA on the default scene). The machine is shared and noisy: compare ratios from one run.
"""
import argparse
import json
import pathlib
import statistics
import subprocess
import sys

ROOT = pathlib.Path(__file__).resolve().parent.parent
ZPIPE = ROOT / "target" / "release" / "zpipe"


def median_ms(binary, scene, samples, frames, threads):
    command = [binary, "render", *([scene] if scene else []), "-o", "/dev/null", "--samples", str(samples),
               "--frames", str(frames), "--threads", str(threads), "--json"]
    out = subprocess.run(command, check=True, capture_output=True, text=True).stdout
    return json.loads([line for line in out.splitlines() if line.startswith("{")][-1])["median_ms"]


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
    for r in range(a.rounds):
        for b in binaries:
            for n in (1, a.samples):
                times[(b, n)].append(median_ms(b, a.scene, n, a.frames, a.threads))
        print(f"round {r + 1}/{a.rounds} done", file=sys.stderr)
    print(f"| binary | 1 sample ms | {a.samples} samples ms | ratio |  ({a.threads} threads, "
          f"{a.frames} frames, median of {a.rounds} rounds)")
    print("| --- | --- | --- | --- |")
    for b in binaries:
        one, many = statistics.median(times[(b, 1)]), statistics.median(times[(b, a.samples)])
        print(f"| {b} | {one:.3f} | {many:.3f} | {many / one:.2f} |")


if __name__ == "__main__":
    main()
