#!/usr/bin/env bash
# The tree's format, words and the core's static analysis (tools/run.sh lint; tools/run.sh test
# runs it):
#   1. every tracked C++ file is formatted as .clang-format says (clang-format 14, dry run);
#   2. every repository path in a comment or doc exists, and no issue is cited by number
#      (tools/check_words.sh);
#   3. clang-tidy (.clang-tidy: naming, bugprone, performance) passes on firmware/ and hal/,
#      using the compile commands of BUILD_DIR (default build/host).
# Exit 1 with the offending files and diagnostics; `clang-format -i FILE` fixes the first kind.
set -euo pipefail
cd "$(dirname "$0")/.."
build_dir=${1:-build/host}

mapfile -t sources < <(git ls-files '*.cpp' '*.hpp')
echo "lint: clang-format on ${#sources[@]} files"
unformatted=()
for f in "${sources[@]}"; do
  clang-format --dry-run --Werror "$f" >/dev/null 2>&1 || unformatted+=("$f")
done
if ((${#unformatted[@]})); then
  echo "lint: not formatted (clang-format -i to fix):" >&2
  printf '  %s\n' "${unformatted[@]}" >&2
  exit 1
fi

tools/check_words.sh

if [[ ! -f $build_dir/compile_commands.json ]]; then
  echo "lint: $build_dir/compile_commands.json missing (configure the host preset first)" >&2
  exit 1
fi
mapfile -t core < <(git ls-files 'firmware/*.cpp' 'hal/*.cpp')
echo "lint: clang-tidy on ${#core[@]} files of firmware/ and hal/"
log=$(mktemp)
trap 'rm -f "$log"' EXIT
if ! printf '%s\n' "${core[@]}" |
    xargs -P "$(nproc)" -n 1 clang-tidy -p "$build_dir" --quiet >"$log" 2>&1; then
  grep -E '(warning|error):' "$log" | sort -u >&2 || cat "$log" >&2
  echo "lint: clang-tidy failed" >&2
  exit 1
fi
echo "lint: clean"
