#!/usr/bin/env bash
# Lengths of the functions in src/ and apps/, in lines from the line that names the function to
# its closing brace (end - start + 1), as universal-ctags finds them (a lambda is listed on its
# own and counts in the function around it too).
# Usage: scripts/function_lengths.sh [N]              the N longest (default 10), longest first
#        scripts/function_lengths.sh --check LIMIT    each function outside src/stereo/kernels/
#                                                     (the SIMD kernels) longer than LIMIT lines;
#                                                     exit 1 if there is one, 77 without universal-ctags
# Output: one function a line, "LENGTH NAME FILE:START-END".
set -euo pipefail
cd "$(dirname "$0")/.."

limit=""
count=10
case "${1:-}" in
  --check) limit=${2:?"--check needs a line count"} ;;
  "") ;;
  *) count=$1 ;;
esac

ctags=""
for candidate in ctags-universal universal-ctags ctags; do
  if command -v "$candidate" >/dev/null 2>&1 && "$candidate" --version 2>/dev/null | grep -q "Universal Ctags"; then
    ctags=$candidate
    break
  fi
done
if [ -z "$ctags" ]; then
  echo "function_lengths: universal-ctags is not installed (Debian: apt-get install universal-ctags)" >&2
  exit 77
fi

# ctags: end, start, scope kind, scope, name, file (tab-separated; a name may hold a space,
# as in "operator ()"). Namespaces are dropped from the name, a class or struct is kept, and a
# lambda is named for the function it stands in.
functions() {
  "$ctags" -x --_xformat=$'%{end}\t%n\t%{scopeKind}\t%{scope}\t%N\t%F' --languages=C++ --kinds-c++=f \
    --fields=+ne -R src apps |
    awk -F'\t' '
      function last_named(scope,    parts, n, i) {
        n = split(scope, parts, "::")
        for (i = n; i > 0; --i) if (parts[i] !~ /^__anon/) return parts[i]
        return "?"
      }
      $1 == "" { printf "function_lengths: no end line for %s in %s:%s\n", $5, $6, $2 > "/dev/stderr"; next }
      {
        name = $5
        if (name ~ /^__anon/) name = "lambda in " last_named($4)
        else if ($3 == "class" || $3 == "struct") name = last_named($4) "::" name
        printf "%d\t%s\t%s:%d-%d\n", $1 - $2 + 1, name, $6, $2, $1
      }' |
    sort -t$'\t' -k1,1nr -k3,3 | tr '\t' ' '
}

if [ -z "$limit" ]; then
  functions | awk -v count="$count" 'NR <= count'  # reads it all: no broken pipe
  exit 0
fi

offenders=$(functions | awk -v limit="$limit" '$1 > limit && $NF !~ /^src\/stereo\/kernels\//')
if [ -n "$offenders" ]; then
  echo "functions longer than $limit lines (outside src/stereo/kernels/):"
  echo "$offenders"
  exit 1
fi
echo "no function outside src/stereo/kernels/ is longer than $limit lines"
