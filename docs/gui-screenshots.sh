#!/bin/bash
# The GUI screenshots in docs/ (README, `conescope gui`): each 3D view on demo and cornell with the
# 3D views panel enlarged, and the default layout as docs/gui.png. 20 GI frames at 320x180 each,
# under Xvfb; each run gets a fresh config folder (XDG_CONFIG_HOME), so the user's remembered
# layout changes nothing, and the pointer is moved off the window once it opens (no tooltip in the
# shot). Needs xvfb-run and xdotool.
# Run from the repository root: bash docs/gui-screenshots.sh [path/to/conescope]
set -euo pipefail
EXE=${1:-build/conescope}
shot() {  # name layout-file-text conescope-gui-args...
  local name=$1 layout=$2
  shift 2
  local config
  config=$(mktemp -d)
  if [ -n "$layout" ]; then
    mkdir -p "$config/conescope"
    echo "$layout" > "$config/conescope/gui-layout.json"
  fi
  XDG_CONFIG_HOME=$config xvfb-run -a -s "-screen 0 1280x1024x24" sh -c \
    '"$0" "$@" & pid=$!; w=$(xdotool search --sync --name ConeScope | head -1); xdotool mousemove --window "$w" 1279 1020; wait $pid' \
    "$EXE" gui "$@" --frames 20 --screenshot "docs/$name.png" --force
  rm -rf "$config"
}
ENLARGED='{"schema": "conescope-gui-window/1", "enlarged": "3D views"}'
shot gui "" --scene demo
shot gui-cascades-demo "$ENLARGED" --scene demo --view cascades
shot gui-cascades-all-levels-demo "$ENLARGED" --scene demo --view cascades --all-levels
shot gui-cascades-cornell "$ENLARGED" --scene cornell --view cascades
shot gui-cones-demo "$ENLARGED" --scene demo --view cones --pick 120,140
shot gui-cones-cornell "$ENLARGED" --scene cornell --view cones --pick 160,150
shot gui-cones-cornell-radiance "$ENLARGED" --scene cornell --view cones --pick 160,150 --cone-colour radiance
OCCLUSION="--set ssdo.enabled=true --set capsules.occlusion=true --set dynamic.occlusion=true"
# shellcheck disable=SC2086
shot gui-lobes-demo "$ENLARGED" --scene demo --view lobes --pick 168,88 $OCCLUSION
# shellcheck disable=SC2086
shot gui-lobes-object-demo "$ENLARGED" --scene demo --view lobes --lobe-mode object --eye -55,4,5 --target -60,0.3,-1.5 $OCCLUSION
