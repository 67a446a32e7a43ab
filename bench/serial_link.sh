#!/bin/bash
# The wire device's serial link, timed (docs/device-protocol.md, "Timing"): SECONDS of the live
# synthetic scene through `videt device-emulator` over a pseudo-terminal, then SECONDS with the
# in-process simulated device, one after the other; prints the timing and rendering figures of
# both as a Markdown table, with the CPU they ran on. Real-time priority as `videt run` asks for
# it (run as root for SCHED_FIFO).
#   bench/serial_link.sh [BUILD_DIR (build)] [SECONDS (60)] [DEVICE_TIMEOUT_MS (10)]
set -euo pipefail
build=${1:-build}
seconds=${2:-60}
timeout_ms=${3:-10}
videt=$build/videt
[ -x "$videt" ] || { echo "bench/serial_link.sh: $videt: not built (cmake --build $build)" >&2; exit 1; }
work=$(mktemp -d)
trap 'kill "$emulator" 2>/dev/null || true; rm -rf "$work"' EXIT

steal() { awk '/^cpu / { print $9 }' /proc/stat; }  # jiffies the hypervisor gave to others
steal0=$(steal)
"$videt" device-emulator --link "$work/dev" --json >"$work/emulator.json" 2>"$work/emulator.err" &
emulator=$!
for _ in $(seq 100); do [ -L "$work/dev" ] && break; sleep 0.05; done
[ -L "$work/dev" ] || { cat "$work/emulator.err" >&2; exit 1; }
echo "serial: $seconds s through the emulator ..." >&2
"$videt" run --source synthetic:person --seconds "$seconds" --device "serial:$work/dev" \
  --device-timeout-ms "$timeout_ms" --json >"$work/serial.json" || true  # device_lost: in the table
kill -TERM "$emulator"
wait "$emulator" || true
steal1=$(steal)
echo "in-process: $seconds s ..." >&2
"$videt" run --source synthetic:person --seconds "$seconds" --json >"$work/in-process.json"
steal2=$(steal)
hz=$(getconf CLK_TCK)

cpu=$(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2- | sed 's/^ //')
python3 - "$work" "$cpu" "$(nproc)" $(( (steal1 - steal0) * 1000 / hz )) $(( (steal2 - steal1) * 1000 / hz )) <<'PY'
import json, sys
work, cpu, cores, steal_serial_ms, steal_local_ms = sys.argv[1:6]
s = json.load(open(f"{work}/serial.json"))
i = json.load(open(f"{work}/in-process.json"))
e = json.load(open(f"{work}/emulator.json"))
print(f"{cpu}, {cores} cores; {s['seconds']:.1f} s serial, {i['seconds']:.1f} s in-process\n")
print("| metric | serial (emulator, pseudo-terminal) | in-process |")
print("|---|---|---|")
rows = [
    ("round trip command → state, p50 / p99 (ms)", f"{s['device_round_trip_ms_p50']:.2f} / {s['device_round_trip_ms_p99']:.2f}", "–"),
    ("frames received / CRC errors / missed states", f"{s['device_frames_received']} / {s['device_crc_errors']} / {s['device_missed_states']}", "–"),
    ("ticks that found the newest state > 2 periods old", f"{s['device_stale_reads']}", "–"),
    ("longest time between two states (ms)", f"{s['device_longest_gap_ms']:.2f}", "–"),
    ("emulator periods begun > 1 period late / the latest (ms)", f"{e['late_periods']} of {e['periods']} / {e['latest_period_ms']:.2f}", "–"),
    ("emulator: one period's work, mean / max (µs)", f"{e['period_work_us_mean']:.1f} / {e['period_work_us_max']:.0f}", "–"),
    ("haptic rate (Hz)", f"{s['haptic_rate_hz']:.1f}", f"{i['haptic_rate_hz']:.1f}"),
    ("haptic period deviation p99 / max (ms)", f"{s['haptic_period_p99_dev_ms']:.3f} / {s['haptic_period_max_dev_ms']:.3f}",
     f"{i['haptic_period_p99_dev_ms']:.3f} / {i['haptic_period_max_dev_ms']:.3f}"),
    ("haptic overruns > 1 ms / missed ticks", f"{s['haptic_overruns_over_1ms']} / {s['haptic_missed_ticks']}",
     f"{i['haptic_overruns_over_1ms']} / {i['haptic_missed_ticks']}"),
    ("contact share", f"{s['contact_share']:.3f}", f"{i['contact_share']:.3f}"),
    ("RMS(z − surface) in contact (mm)", f"{s['rms_z_error_mm']:.2f}", f"{i['rms_z_error_mm']:.2f}"),
    ("measured tension mean / max (N)", f"{s['tension_mean_n']:.3f} / {s['tension_max_n']:.2f}", f"{i['tension_mean_n']:.3f} / {i['tension_max_n']:.2f}"),
    ("CPU time the hypervisor took (steal, ms)", steal_serial_ms, steal_local_ms),
    ("end", s["end_reason"], i["end_reason"]),
]
for r in rows:
    print("| " + " | ".join(r) + " |")
print(f"\ndevice side: largest torque applied {e['largest_applied_torque_nm']:.4f} N·m (limit {e['torque_limit_nm']:.4f}), "
      f"largest set-point {e['largest_commanded_tension_n']:.3f} N (t_max {e['tension_max_n']:.1f})")
PY
