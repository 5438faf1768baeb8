#!/usr/bin/env python3
"""Soak: render many GI frames of a scene headless and watch the resident memory (RSS) of
`conescope run` for growth. Not part of `make test` (1000 frames take a while on lavapipe).

    python3 tests/soak/soak.py                      # 1000 frames of demo at 160x90, build/conescope
    python3 tests/soak/soak.py --frames 200 --exe build-sanitize/conescope --max-growth-mib 0

`conescope run --progress N` prints a line every N frames; each is shown here with the RSS this
script sampled from /proc/PID/status (every 0.5 s, independently of the program). At the end it
prints RSS at the first progress line, at the end, the minimum and maximum, and the trend: a
least-squares slope over the second half of the run (after the warm-up, when the cascades,
pipelines and driver caches have filled), in MiB per 100 frames, and the growth that slope
extrapolates to over that half. Exit 0 when that growth is within --max-growth-mib (0: do not
judge), 1 when it is more, 2 when conescope itself failed.
"""
import argparse
import os
import re
import statistics
import subprocess
import sys
import tempfile
import threading
import time

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
PROGRESS = re.compile(r"run: frame (\d+)/(\d+), ([\d.]+) s, rss ([\d.-]+) MiB")


def rss_mib(pid):
    try:
        with open(f"/proc/{pid}/status") as f:
            for line in f:
                if line.startswith("VmRSS:"):
                    return int(line.split()[1]) / 1024.0
    except OSError:
        pass
    return None


def slope(points):
    """Least-squares slope of y over x for [(x, y)], or 0 for fewer than 2 points."""
    if len(points) < 2:
        return 0.0
    mx = statistics.fmean(x for x, _ in points)
    my = statistics.fmean(y for _, y in points)
    sxx = sum((x - mx) ** 2 for x, _ in points)
    return sum((x - mx) * (y - my) for x, y in points) / sxx if sxx else 0.0


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--exe", default=os.path.join(ROOT, "build", "conescope"))
    ap.add_argument("--scene", default="demo")
    ap.add_argument("--frames", type=int, default=1000)
    ap.add_argument("--size", default="160x90")
    ap.add_argument("--every", type=int, default=25, help="frames between progress lines")
    ap.add_argument("--max-growth-mib", type=float, default=64.0,
                    help="fail when the second half's trend grows RSS by more than this (0: report only)")
    ap.add_argument("--csv", help="also write every RSS sample (seconds, MiB) to this file")
    args = ap.parse_args()

    if not os.access(args.exe, os.X_OK):
        print(f"soak: {args.exe}: not an executable (build first: make build)", file=sys.stderr)
        return 2
    with tempfile.TemporaryDirectory(prefix="conescope-soak-") as tmp:
        cmd = [args.exe, "run", "--scene", args.scene, "--size", args.size, "--frames", str(args.frames),
               "--progress", str(args.every), "--out", os.path.join(tmp, "out")]
        print("soak: " + " ".join(cmd), flush=True)
        start = time.monotonic()
        proc = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
        samples = []  # (seconds, MiB), sampled from outside
        done = threading.Event()

        def sample():
            while not done.is_set():
                m = rss_mib(proc.pid)
                if m is not None:
                    samples.append((time.monotonic() - start, m))
                done.wait(0.5)

        sampler = threading.Thread(target=sample, daemon=True)
        sampler.start()
        per_frame = []  # (frame, MiB) at each progress line
        other = []
        for line in proc.stderr:
            m = PROGRESS.search(line)
            if not m:
                other.append(line)
                sys.stderr.write(line)
                continue
            frame, total = int(m.group(1)), int(m.group(2))
            rss = samples[-1][1] if samples else float(m.group(4))
            per_frame.append((frame, rss))
            print(f"soak: frame {frame:5d}/{total}  {time.monotonic() - start:7.1f} s  rss {rss:7.1f} MiB"
                  f"  (own count {m.group(4)} MiB)", flush=True)
        rc = proc.wait()
        done.set()
        sampler.join()

    if args.csv:
        with open(args.csv, "w") as f:
            f.write("seconds,rss_mib\n")
            f.writelines(f"{t:.2f},{m:.1f}\n" for t, m in samples)
    if rc != 0 or not per_frame:
        print(f"soak: conescope exited {rc}" + ("" if per_frame else " before any progress line"), file=sys.stderr)
        return 2

    values = [m for _, m in per_frame]
    second_half = [(f, m) for f, m in per_frame if f > args.frames / 2]
    trend = slope(second_half) * 100.0  # MiB per 100 frames
    span = (second_half[-1][0] - second_half[0][0]) if len(second_half) > 1 else 0
    growth = trend * span / 100.0
    peak = max(m for _, m in samples) if samples else max(values)
    print(f"soak: {args.frames} frames of {args.scene} at {args.size} in {time.monotonic() - start:.0f} s")
    print(f"soak: rss at frame {per_frame[0][0]}: {values[0]:.1f} MiB, at the end: {values[-1]:.1f} MiB, "
          f"min {min(values):.1f}, max {peak:.1f} MiB (peak of {len(samples)} samples)")
    print(f"soak: trend over frames {second_half[0][0] if second_half else '-'}-{args.frames}: "
          f"{trend:+.2f} MiB per 100 frames ({growth:+.1f} MiB over that half)")
    if args.max_growth_mib > 0 and growth > args.max_growth_mib:
        print(f"soak: FAIL: RSS grows {growth:.1f} MiB over the second half (allowed {args.max_growth_mib} MiB)",
              file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
