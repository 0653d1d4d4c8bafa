#!/usr/bin/env bash
# Checks afm's sources: their formatting with the committed .clang-format, that no string
# of the library names a command-line flag, and clang-tidy with the committed .clang-tidy
# over the library and the command (their headers through the sources that include them).
# Exits 1 when a file needs formatting, a library string names a flag or clang-tidy has a
# finding, and prints how many of each.
#   scripts/lint.sh              check everything (clang-tidy takes about 6 minutes on 2 cores)
#   scripts/lint.sh --fix        reformat the files in place (clang-tidy's findings are left to you)
#   AFM_TIDY=0 scripts/lint.sh   formatting and flags only
#   AFM_LINT_REPORT=FILE         also write clang-tidy's findings there, one a line
#   AFM_BUILD_DIR=DIR            the build whose compile_commands.json clang-tidy reads (default
#                                build-tidy, configured here when missing: clang-tidy needs each
#                                source's own command, so a unity build of apps/ will not do)
#   AFM_JOBS=N                   clang-tidy processes at once (default: the number of cores)
#   AFM_TIDY_BATCH=N             sources a clang-tidy run (default 8): one library's sources are
#                                joined into one file (scripts/tidy-batches.py), so CGAL's, GDAL's
#                                and json's headers are parsed once a batch, not once a source;
#                                findings still name the source and line. 1: each source alone
#                                (10 minutes), which alone finds a using-declaration that only a
#                                later source of the same batch uses
#   AFM_TIDY_CHECKS=LIST         change the committed checks for this run, as clang-tidy's --checks
#                                takes them: '-clang-analyzer-*' skips the static analyser, which
#                                takes a third of the time
set -euo pipefail
cd "$(dirname "$0")/.."
root=$(pwd)
build=${AFM_BUILD_DIR:-build-tidy}
jobs=${AFM_JOBS:-$(nproc)}
status=0

mapfile -t files < <(git ls-files 'lib/*.cpp' 'lib/*.hpp' 'apps/*.cpp' 'apps/*.hpp' 'tests/*.cpp' 'tests/*.hpp')
if [ "${1:-}" = --fix ]; then
  clang-format -i "${files[@]}"
  echo "lint: formatted ${#files[@]} files" >&2
else
  unformatted=$({ clang-format --dry-run --Werror "${files[@]}" 2>&1 || true; } |
    sed -n 's/^\([^:]*\):[0-9]*:[0-9]*: error: code should be clang-formatted.*/\1/p' | sort -u)
  if [ -n "$unformatted" ]; then
    echo "$unformatted" | sed 's/^/needs formatting: /'
    echo "lint: $(echo "$unformatted" | wc -l) files need formatting; scripts/lint.sh --fix formats them" >&2
    status=1
  fi
fi

# The library names an option by its key (afm::option("band"), docs/architecture.md); only the
# command spells it as a flag. A string literal in lib/ that names a --flag is an error, but for
# these, each with its reason:
#   RunEvaluation.cpp: the afm command lines to run instead on a run imported from a log, a
#     workflow of afm's commands (afm contour, afm contour-compare) rather than an option
flag_exceptions=(
  'lib/analysis/src/RunEvaluation.cpp:" -o mapped.gpkg, then afm contour-compare mapped.gpkg --truth SURVEY"'
)
flagged=$(git ls-files 'lib/*.cpp' 'lib/*.hpp' | xargs grep -nHE '"' |
  grep -vE '^[^:]+:[0-9]+:[[:space:]]*(//|\*)' |
  grep -oE '^[^:]+:[0-9]+:|"([^"\\]|\\.)*"' |
  awk '/^[^"].*:[0-9]+:$/ { loc = $0; next } /--[a-z]/ { print loc $0 }' |
  grep -E '"([^"]*[^A-Za-z0-9-])?--[a-z]' || true)
for e in "${flag_exceptions[@]}"; do
  flagged=$(printf '%s\n' "$flagged" | awk -v e="$e" '{ f = $0; sub(/:[0-9]+:/, ":", f); if (f != e) print }')
done
flagged=$(printf '%s\n' "$flagged" | sed '/^$/d')
if [ -n "$flagged" ]; then
  echo "$flagged" | sed 's/^/names a command-line flag: /'
  echo "lint: $(echo "$flagged" | wc -l) strings in lib/ name a --flag; name the option by its key with afm::option()" >&2
  status=1
fi

if [ "${AFM_TIDY:-1}" != 0 ]; then
  [ -f "$build/compile_commands.json" ] ||
    cmake -S . -B "$build" -G Ninja -DAFM_UNITY_BUILD=OFF -DAFM_WITH_MPI=ON -DAFM_BUILD_TESTS=OFF -DAFM_BUILD_BENCHMARKS=OFF >/dev/null
  # Every source with its own command; a source of the other configuration (SweepNoMpi.cpp
  # beside SweepMpi.cpp) has none and is named. A command's source missing means a unity build.
  mapfile -t all < <(git ls-files 'lib/*.cpp' 'apps/*.cpp')
  srcs=()
  for f in "${all[@]}"; do
    if grep -qF "\"file\": \"$root/$f\"" "$build/compile_commands.json"; then
      srcs+=("$f")
    elif [[ $f == apps/* ]]; then
      echo "lint: $build/compile_commands.json has no command for $f; configure $build with -DAFM_UNITY_BUILD=OFF, or remove it" >&2
      exit 2
    else
      echo "lint: $f is not compiled in $build's configuration; clang-tidy skips it" >&2
    fi
  done
  checks=()
  [ -n "${AFM_TIDY_CHECKS:-}" ] && checks=(--checks="$AFM_TIDY_CHECKS")
  out=$(mktemp -d)
  trap 'rm -rf "$out"' EXIT
  batch=${AFM_TIDY_BATCH:-8}
  db=$build
  units=("${srcs[@]}")
  if [ "$batch" -gt 1 ]; then
    db=$build/tidy-batches
    mapfile -t units < <(python3 scripts/tidy-batches.py "$build" "$db" "$batch" "${srcs[@]}")
  fi
  # One clang-tidy process per unit, each writing its own file, so parallel output never interleaves.
  printf '%s\n' "${units[@]}" |
    xargs -P "$jobs" -I{} sh -c \
      'f=$1; d=$2; b=$3; c=$4; shift 4; clang-tidy -p "$b" --config-file="$c" --quiet \
         --extra-arg=-Wno-unknown-warning-option "$@" "$f" > "$d/$(echo "$f" | tr / _).txt" 2>/dev/null || true' \
      sh {} "$out" "$db" "$root/.clang-tidy" "${checks[@]}"
  # A header's finding is reported once per source that includes it: keep one of each.
  findings=$(cat "$out"/*.txt | grep -E '^[^ ].*:[0-9]+:[0-9]+: (warning|error):' |
    { if [ "$batch" -gt 1 ]; then python3 scripts/tidy-batches.py --map "$db"; else cat; fi; } |
    sed "s|^$root/||" | sort -u || true)
  if [ -n "${AFM_LINT_REPORT:-}" ]; then printf '%s\n' "$findings" | sed '/^$/d' > "$AFM_LINT_REPORT"; fi
  if [ -n "$findings" ]; then
    echo "$findings"
    count=$(echo "$findings" | wc -l)
    echo "lint: $count clang-tidy findings:" >&2
    echo "$findings" | sed -n 's/.*\[\([^]]*\)\]$/\1/p' | sort | uniq -c | sort -rn >&2
    status=1
  fi
fi

[ "$status" = 0 ] && echo "lint: clean" >&2
exit "$status"
