#!/usr/bin/env python3
"""Records the light ConeScope reaches today against the reference: runs `conescope quality` on
every probe scene and the Cornell box (64 frames, so the ctz schedule has filled every level)
and writes one JSON file (schema conescope-quality-baseline/1, README "Quality"), which the
tests read and the light-transport work compares its after with.

usage: record_baseline.py CONESCOPE OUT.json [--size WxH] [--spp N] [--frames N] [--scenes a,b,...]
"""
import argparse
import datetime
import json
import os
import subprocess
import sys
import tempfile

SCENES = ["probe:sun", "probe:sky", "probe:area-light", "probe:point-light", "probe:furnace",
          "probe:sealed-box-0.5", "probe:sealed-box-1", "probe:sealed-box-2", "probe:sealed-box-4", "probe:courtyard",
          "cornell"]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("conescope")
    ap.add_argument("out")
    ap.add_argument("--size", default="160x90")
    ap.add_argument("--spp", default="256")
    ap.add_argument("--frames", default="64")
    ap.add_argument("--scenes", default=",".join(SCENES))
    args = ap.parse_args()
    if os.path.exists(args.out):
        sys.exit(f"record_baseline: {args.out}: exists; remove it first (it is never overwritten)")
    results = []
    scenes = args.scenes.split(",")
    with tempfile.TemporaryDirectory() as tmp:
        for i, scene in enumerate(scenes):
            print(f"record_baseline: [{i + 1}/{len(scenes)}] {scene}", flush=True)
            out = os.path.join(tmp, str(i))
            r = subprocess.run([args.conescope, "quality", "--scene", scene, "--size", args.size, "--frames", args.frames,
                                "--spp", args.spp, "--out", out], capture_output=True, text=True)
            if r.returncode != 0:
                sys.exit(f"record_baseline: {scene}: conescope quality exited {r.returncode}\n{r.stderr}")
            with open(os.path.join(out, "quality.json")) as f:
                q = json.load(f)
            results.append({k: q[k] for k in ("scene", "size", "frames", "stages", "probe") if k in q})
            device = q["device"]
    doc = {"schema": "conescope-quality-baseline/1",
           "recorded": datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%d"),
           "device": device, "size": args.size, "frames": int(args.frames), "spp": int(args.spp),
           "results": results}
    tmp_out = args.out + ".tmp"
    with open(tmp_out, "w") as f:
        json.dump(doc, f, indent=1)
        f.write("\n")
    os.replace(tmp_out, args.out)
    print(f"record_baseline: wrote {args.out}")


if __name__ == "__main__":
    main()
