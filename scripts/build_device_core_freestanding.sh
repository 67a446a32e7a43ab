#!/usr/bin/env bash
# Builds the device core (src/device_core/) as a microcontroller firmware would: C++20,
# freestanding, no exceptions, no RTTI, for a Cortex-M7 with its FPU, warnings as errors; then
# checks that the objects need nothing from a library but what every firmware has (memcpy,
# memset; the compiler's floating-point helpers) — no heap, no C++ runtime.
# Usage: scripts/build_device_core_freestanding.sh ARM_GXX OUT_DIR   (exit 77: no compiler)
set -euo pipefail
cd "$(dirname "$0")/.."
gxx=${1:-arm-none-eabi-g++}
out=${2:-build/device_core_cortex_m7}
if ! command -v "$gxx" >/dev/null 2>&1; then
  echo "no $gxx: install Debian's gcc-arm-none-eabi (scripts/setup.sh does)" >&2
  exit 77
fi
mkdir -p "$out"
flags=(-std=c++20 -mcpu=cortex-m7 -mthumb -mfloat-abi=hard -mfpu=fpv5-d16 -ffreestanding -fno-exceptions -fno-rtti
       -Os -Wall -Wextra -Werror -Iinclude)
for f in protocol device_core; do
  "$gxx" "${flags[@]}" -c "src/device_core/$f.cpp" -o "$out/$f.o"
done
nm=${gxx%g++}nm
undefined=$("$nm" -u "$out"/protocol.o "$out"/device_core.o | awk 'NF == 2 { print $2 }' | sort -u)
# Its own functions (the two objects call each other) and what a firmware always has.
unexpected=$(echo "$undefined" | grep -v -E '^(_ZN5videt11device_core|memcpy$|memset$|__aeabi_)' || true)
if [ -n "$unexpected" ]; then
  echo "the device core needs more than a freestanding firmware has: $unexpected" >&2
  exit 1
fi
size=${gxx%g++}size
"$size" "$out"/protocol.o "$out"/device_core.o
echo "device core: built freestanding for Cortex-M7"
