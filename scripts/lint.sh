#!/usr/bin/env bash
# Formats afm's sources with the committed .clang-format and runs clang-tidy
# with the committed .clang-tidy over the library and the command.
#   scripts/lint.sh          check only (exit 1 when a file needs formatting)
#   scripts/lint.sh --fix    rewrite files in place
set -euo pipefail
cd "$(dirname "$0")/.."
mapfile -t files < <(git ls-files 'lib/*.cpp' 'lib/*.hpp' 'apps/*.cpp' 'apps/*.hpp' 'tests/*.cpp' 'tests/*.hpp')
if [ "${1:-}" = --fix ]; then
  clang-format -i "${files[@]}"
else
  clang-format --dry-run --Werror "${files[@]}"
fi
if [ "${AFM_TIDY:-1}" != 0 ]; then
  [ -f build/compile_commands.json ] || cmake -S . -B build -G Ninja >/dev/null
  mapfile -t srcs < <(git ls-files 'lib/*.cpp' 'apps/*.cpp')
  clang-tidy -p build --quiet "${srcs[@]}" 2>/dev/null | grep -E 'warning:|error:' || true
fi
