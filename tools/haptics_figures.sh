#!/usr/bin/env bash
# Reproduces the figures of docs/haptics.md: 20 s of raster exploration of teddy's relief and
# of the baby1 doll's upper body, each device at its defaults, seed 1. Prints a Markdown table
# and writes traces and pictures under OUT (default out/haptics).
# Usage: tools/haptics_figures.sh [BUILD_DIR] [OUT]
set -euo pipefail
build=${1:-build}
out=${2:-out/haptics}
data=$(realpath --relative-to="$PWD" "$(dirname "$0")/../data/stereo")  # relative: it appears in the plot titles
mkdir -p "$out"
scenes=("teddy|$data/teddy/gt.png --disparity-scale 4"
        "baby1 upper body|$data/baby1/gt.png --disparity-scale 3 --crop-px 85,0,240,180")
echo "| scene | device | contact | RMS(z−surface) mm | max abs mm | RMS dist. to surface mm | max penetration mm | clipped (all / contact) | sensed tension N | true tension N | set-points N | ticks | sim s / wall s |"
echo "|---|---|---|---|---|---|---|---|---|---|---|---|---|"
for entry in "${scenes[@]}"; do
  name=${entry%%|*}
  args=${entry#*|}
  tag=$(echo "$name" | cut -d' ' -f1)
  for device in one-wire three-wire four-wire; do
    # shellcheck disable=SC2086
    "$build/videt" explore $args --device "$device" --path raster --seconds 20 --seed 1 \
      --trace "$out/${tag}_${device}.csv" --plot "$out/${tag}_${device}.svg" --json > "$out/${tag}_${device}.json"
    python3 - "$name" "$device" "$out/${tag}_${device}.json" <<'PY'
import json, sys
name, device, path = sys.argv[1:4]
j = json.load(open(path))
print("| %s | %s | %.1f%% | %.3f | %.2f | %.3f | %.2f | %.1f%% / %.1f%% | %.3f–%.3f | %.3f–%.3f | %.2f–%.2f | %d | %.0f |" % (
    name, device, 100 * j["contact_share"], j["rms_z_minus_surface_in_contact_mm"],
    j["max_abs_z_minus_surface_in_contact_mm"], j["rms_distance_to_surface_in_contact_mm"], j["max_penetration_mm"],
    100 * j["clipped_share"], 100 * j["clipped_share_in_contact"], j["tension_min_n"], j["tension_max_n"],
    j["true_tension_min_n"], j["true_tension_max_n"], j["setpoint_min_n"], j["setpoint_max_n"], j["ticks"],
    j["simulated_s_per_wall_s"]))
PY
  done
done
