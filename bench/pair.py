#!/usr/bin/env python3
"""Time two zpipe builds in pairs, back to back, and print the median of the pairs' ratios.

Usage: bench/pair.py [--rounds 21] OLD_ZPIPE NEW_ZPIPE -- RENDER_ARGS...
Example: bench/pair.py /tmp/zpipe-old target/release/zpipe -- --frames 100 --threads 1

Each round runs `zpipe render RENDER_ARGS -o /dev/null --json` with both binaries, the order
alternating from round to round, and takes the ratio new / old of the two runs' median frame
times (and of their fastest frames). This host switches between speeds over seconds: a
ratio of two runs made a moment apart survives that where a ratio of two medians over all
rounds does not, so a change of 2 % shows in 15–21 rounds. Compare the printed ratio, not
the absolute times.
"""
import argparse
import statistics

from zpipe_run import frame_ms


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--rounds", type=int, default=21)
    ap.add_argument("old")
    ap.add_argument("new")
    ap.add_argument("render_args", nargs=argparse.REMAINDER, help="after --: the scene and options")
    a = ap.parse_args()
    args = [x for x in a.render_args if x != "--"]
    medians, minimums, old_ms, new_ms = [], [], [], []
    for r in range(a.rounds):
        runs = [None, None]
        for i in ((0, 1) if r % 2 == 0 else (1, 0)):
            runs[i] = frame_ms((a.old, a.new)[i], args)
        old, new = runs
        old_ms.append(old[0])
        new_ms.append(new[0])
        medians.append(new[0] / old[0])
        minimums.append(new[1] / old[1])
    print(f"old {statistics.median(old_ms):.3f} ms, new {statistics.median(new_ms):.3f} ms (medians of "
          f"{a.rounds} runs each)")
    print(f"new / old, median of the rounds' ratios: {statistics.median(medians):.3f} (median frames), "
          f"{statistics.median(minimums):.3f} (fastest frames)")


if __name__ == "__main__":
    main()
