#!/usr/bin/env python3
"""Time zpipe and Mesa llvmpipe on the same scene files, back to back, and print the ratios.

Usage: bench/vs-llvmpipe.py [--rounds 5] [--frames 40] [--threads 2] [--native]
                            [--binary OTHER_ZPIPE ...] [SCENE.toml ...]

Each round runs `zpipe render S --frames F --threads T --json` and then the shared llvmpipe
reference (`../shared/reference/ref --scene S --frames F --threads T`) on every scene, so the
two see the same machine load; the table gives the median over rounds of each run's median
frame time, and the range of the rounds' own ratios (zpipe's run over llvmpipe's, back to
back). The machine is shared and noisy: read the ratio, not the absolute numbers.

`--native` also times zpipe built for this CPU (`RUSTFLAGS="-C target-cpu=native"`, into
target/native), as llvmpipe compiles its shaders for the CPU it runs on; the default build
uses only the x86-64 baseline (SSE2). `--binary` times another zpipe build in the same rounds
(an older one, say), one more pair of columns each.
"""
import argparse
import os
import pathlib
import statistics
import subprocess
import sys

from zpipe_run import frame_ms, last_json_line

ROOT = pathlib.Path(__file__).resolve().parent.parent
REF = ROOT.parent / "shared" / "reference" / "ref"
ZPIPE = ROOT / "target" / "release" / "zpipe"
NATIVE_DIR = ROOT / "target" / "native"
DEFAULT_SCENES = ["games101", "bunny_1080p", "igea_1080p", "igea_2160p"]


def time_zpipe(binary, scene, frames, threads):
    return frame_ms(binary, [scene, "--frames", frames, "--threads", threads])[0]


def time_llvmpipe(scene, frames, threads):
    out = subprocess.run([REF, "--scene", scene, "--frames", str(frames), "--threads", str(threads)],
                         check=True, capture_output=True, text=True).stdout
    return last_json_line(out)["median_ms"]


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("scenes", nargs="*")
    ap.add_argument("--rounds", type=int, default=5)
    ap.add_argument("--frames", type=int, default=40)
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--native", action="store_true", help="also time a build for this CPU")
    ap.add_argument("--binary", action="append", default=[], help="another zpipe build to time beside this one")
    a = ap.parse_args()
    scenes = a.scenes or [str(ROOT / "bench" / "scenes" / f"{s}.toml") for s in DEFAULT_SCENES]
    subprocess.run(["cargo", "build", "--release", "-q", "-p", "zpipe-cli"], check=True, cwd=ROOT)
    binaries = [ZPIPE]
    if a.native:
        env = {**os.environ, "RUSTFLAGS": "-C target-cpu=native"}
        subprocess.run(["cargo", "build", "--release", "-q", "-p", "zpipe-cli", "--target-dir", NATIVE_DIR],
                       check=True, cwd=ROOT, env=env)
        binaries.append(NATIVE_DIR / "release" / "zpipe")
    binaries += [pathlib.Path(b) for b in a.binary]
    labels = ["zpipe", *(["zpipe native"] if a.native else []), *a.binary]
    times = {s: [[] for _ in range(len(binaries) + 1)] for s in scenes}
    for r in range(a.rounds):
        for s in scenes:
            for b, binary in enumerate(binaries):
                times[s][b].append(time_zpipe(binary, s, a.frames, a.threads))
            times[s][-1].append(time_llvmpipe(s, a.frames, a.threads))
        print(f"round {r + 1}/{a.rounds} done", file=sys.stderr)
    columns = "".join(f" {label} ms | ratio |" for label in labels)
    print(f"| scene | llvmpipe ms |{columns} zpipe ratio by round |"
          f"  ({a.threads} threads, {a.frames} frames, median of {a.rounds} rounds)")
    print("| --- | --- |" + " --- | --- |" * len(labels) + " --- |")
    for s in scenes:
        *z, l = (statistics.median(t) for t in times[s])
        # Each round's own ratio, its two runs back to back: how far the host moves it.
        by_round = sorted(zt / lt for zt, lt in zip(times[s][0], times[s][-1]))
        spread = f"{by_round[0]:.2f}–{by_round[-1]:.2f}"
        print(f"| {pathlib.Path(s).stem} | {l:.2f} |" + "".join(f" {t:.2f} | {t / l:.2f} |" for t in z) + f" {spread} |")


if __name__ == "__main__":
    main()
