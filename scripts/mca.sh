#!/usr/bin/env bash
# Predicted cost of the VSA's match kernel on CPUs this machine may not be: llvm-mca (Debian
# llvm-15) over the per-pixel loop of the kernel each SIMD level runs at 64 disparities, compiled
# by the build's own compiler with the build's own flags.
# Usage: bash scripts/mca.sh [BUILD_DIR] [--json FILE]   (BUILD_DIR: default build/, configured)
#
# How: each kernels_<level>.cpp is compiled to assembly as the build compiles it, with line tables
# (-g1, which changes no code) and VIDET_MCA_ANALYSIS (each kernel of one vector count a function of
# its own, kernels.hpp). In the functions a level runs for 64 disparities, the loops the match runs
# once per pixel (or once per column of the running sums) — the `for`s tagged `mca: match loop` —
# are cut out of the control-flow graph (scripts/mca_loops.py) and llvm-mca simulates each on each
# modelled core (-iterations 200). The table gives cycles per pixel-disparity: the cycles of one
# iteration over the 64 disparities, summed over a level's loops. Not modelled: the row starts, the
# memory system, and which way branches go — a loop with branches inside (the generic SSE2 / AVX2
# kernels' left-border pixels) is simulated with every side of them, an upper bound; the AVX-512
# loop has none. AVX-512 is modelled on the cores that have it; llvm-15 has no Zen 4 or Zen 5
# model, so the AMD column is Zen 3 (no AVX-512). Needs llvm-15 and python3 (installed here when
# run as root).
set -euo pipefail
cd "$(dirname "$0")/.."
build=build
json=
while [ $# -gt 0 ]; do
  case "$1" in
    --json) json=${2:?--json needs a file}; shift 2 ;;
    -*) echo "usage: bash scripts/mca.sh [BUILD_DIR] [--json FILE]" >&2; exit 2 ;;
    *) build=$1; shift ;;
  esac
done
mca=/usr/lib/llvm-15/bin/llvm-mca
if [ ! -x "$mca" ] || ! command -v python3 >/dev/null; then
  if [ "$(id -u)" = 0 ] && command -v apt-get >/dev/null; then
    echo "scripts/mca.sh: installing llvm-15 and python3 (Debian) ..." >&2
    DEBIAN_FRONTEND=noninteractive apt-get install -y -q llvm-15 python3 >/dev/null
  else
    echo "scripts/mca.sh: needs $mca and python3: install Debian's llvm-15 and python3 (apt-get install llvm-15 python3)" >&2
    exit 1
  fi
fi
[ -f "$build/build.ninja" ] || { echo "scripts/mca.sh: $build/build.ninja not found: configure $build first (scripts/setup.sh)" >&2; exit 1; }

work=$(mktemp -d)
trap '[ -n "${VIDET_MCA_KEEP:-}" ] || rm -rf "$work"' EXIT

# level;file;then for each kernel the match runs at 64 disparities: the demangled function (a
# regular expression) = the pixel-disparities one iteration of its loops does. SSE2 and AVX2 step
# the disparity planes (SSE2 in four loops over stored runs; AVX2 in one with the window sums in
# registers, two planes to a vector, the rows entering and leaving the window read as byte pairs,
# two vectors an iteration: 32) and take the left winners (with
# the sub-pixel neighbours) and the right winners, blocks of 4 vectors of pixels a plane
# (kernels/plane_kernels.inc). avx2-u8 is AVX2 on the byte planes, which it takes where every cost
# fits a byte (the default window and truncation; kernels/byte_plane_kernels.inc): two vectors of
# 16 pixels in each of two planes an iteration of the step (64), blocks of 4 vectors of 32 pixels
# for the winners; `avx2` is then its 16-bit planes, for the other windows and truncations.
# AVX-512 runs the fused pass over the disparity lanes, a pixel an iteration (kernels_avx512.cpp).
levels=(
  "sse2;kernels_sse2.cpp;plane_step_chunk<.*OpsSse2, 4, true>=8;left_block<.*OpsSse2, 4, false>=32;winner_neighbours=64;right_block<.*OpsSse2, 4, false>=32"
  "avx2;kernels_avx2.cpp;plane_step_groups<.*::OpsAvx2, 4, true>=32;[^_]left_block<.*::OpsAvx2, 4, false>=64;::OpsAvx2::neighbours=512;[^_]right_block<.*::OpsAvx2, 4, false>=64"
  "avx2-u8;kernels_avx2.cpp;byte_plane_step<.*ByteOpsAvx2, 4, true>=64;byte_left_block<.*ByteOpsAvx2, 4, false>=128;ByteOpsAvx2::neighbours=512;byte_right_block<.*ByteOpsAvx2, 4, false>=128"
  "avx512;kernels_avx512.cpp;fused_sad_winners<2, false, true, true>=64"
  "avx512-u8;kernels_avx512.cpp;byte_plane_step<.*ByteOpsAvx512, 4, true>=128;byte_left_block<.*ByteOpsAvx512, 4, false>=256;ByteOpsAvx512::neighbours=1024;byte_right_block<.*ByteOpsAvx512, 4, false>=256"
)
cpus=(sapphirerapids icelake-server alderlake skylake znver3)
has_avx512() { case "$1" in sapphirerapids|icelake-server) return 0 ;; *) return 1 ;; esac; }

# Compiles kernels/$1 to assembly $2: the build's own command (ninja's) with its object and
# dependency outputs replaced, line tables on (-g1 changes no code) and VIDET_MCA_ANALYSIS.
assembly() {
  local file=$1 out=$2 command
  command=$(ninja -C "$build" -t commands "src/CMakeFiles/videt.dir/stereo/kernels/$file.o" | tail -1)
  command=$(sed -E 's/ -MD//; s/ -MT [^ ]+//; s/ -MF [^ ]+//; s/ -o [^ ]+//; s/ -c / /' <<<"$command")
  (cd "$build" && eval "$command -DVIDET_MCA_ANALYSIS -g1 -S -o '$out'")
}

# Writes to $3 the match loops of the functions of assembly $1 whose demangled name matches $2,
# each one llvm-mca region (scripts/mca_loops.py: the natural loops of the control-flow graph
# that hold a line of a `for` tagged `mca: match loop`).
match_loops() {
  local tagged
  tagged=$(grep -n "mca: match loop" src/stereo/kernels/*.cpp src/stereo/kernels/*.inc | awk -F: '{n = split($1, p, "/"); print p[n] ":" $2}')
  # shellcheck disable=SC2086
  python3 scripts/mca_loops.py "$1" "$2" $tagged > "$3"
}

# Each region of $1 on core $2: its loop (the tagged line) and its cycles per iteration (Total
# Cycles / Iterations), one line each.
region_cycles() {
  "$mca" -mtriple=x86_64-unknown-linux-gnu -mcpu="$2" -iterations=200 -all-stats=false -resource-pressure=false \
    -instruction-info=false "$1" 2>/dev/null |
    awk '/Code Region - / {name = $NF} /^Iterations:/ {it = $2} /^Total Cycles:/ {printf "%s %.3f\n", name, $3 / it}'
}

mca_version=$("$mca" --version | sed -n 's/.*LLVM version \([0-9.]*\).*/\1/p')
printf '%s\n' "CPU cores modelled by llvm-mca $mca_version: cycles per pixel-disparity of the match loop (64 disparities)"
printf '%-10s' level
for c in "${cpus[@]}"; do printf ' %15s' "$c"; done
printf '\n'
rows=()
for entry in "${levels[@]}"; do
  IFS=';' read -r level file patterns <<<"$entry"
  assembly "$file" "$work/$level.s"
  IFS=';' read -r -a kernels <<<"$patterns"
  i=0
  for entry_k in "${kernels[@]}"; do
    match_loops "$work/$level.s" "${entry_k%=*}" "$work/$level.$i.s" ||
      { echo "scripts/mca.sh: no marked loop in the $level function matching '${entry_k%=*}' ($file)" >&2; exit 1; }
    i=$((i + 1))
  done
  printf '%-10s' "$level"
  row="\"$level\": {"
  for c in "${cpus[@]}"; do
    if [ "${level#avx512}" != "$level" ] && ! has_avx512 "$c"; then
      printf ' %15s' "-"
      row+="\"$c\": null, "
      continue
    fi
    per=0
    for ((k = 0; k < i; k++)); do
      kernel=${kernels[$k]}
      # Each loop of the kernel runs once per iteration's pixel-disparities; a loop the compiler
      # made more than one version of counts at its costliest.
      cyc=$(region_cycles "$work/$level.$k.s" "$c" | awk '{if (!($1 in m) || $2 > m[$1]) m[$1] = $2} END {for (l in m) s += m[l]; print s}')
      [ -n "$cyc" ] && [ "$cyc" != 0 ] || { echo "scripts/mca.sh: llvm-mca gave nothing for $level on $c" >&2; exit 1; }
      per=$(awk -v a="$per" -v b="$cyc" -v pd="${kernel##*=}" 'BEGIN {print a + b / pd}')
    done
    printf ' %15.3f' "$per"
    row+="\"$c\": $(printf '%.4f' "$per"), "
  done
  printf '\n'
  rows+=("${row%, }}")
done
if [ -n "$json" ]; then
  { printf '{"llvm_mca": "%s", "unit": "cycles per pixel-disparity, 64 disparities", ' "$mca_version"
    printf '"levels": {%s}}\n' "$(IFS=,; echo "${rows[*]}")"; } > "$json"
fi
