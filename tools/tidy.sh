#!/usr/bin/env bash
# Runs clang-tidy 14 with the repository's .clang-tidy over Throng's own .cpp
# files, 2 at a time, and exits non-zero on any warning or error.
# Usage: tools/tidy.sh [--all] [BUILD_DIR]   (default build/ci, configured first:
#        it needs BUILD_DIR/compile_commands.json and the generated headers)
#
# What it checks (CI: tools/test.sh, after the ci build):
#   the libraries whose headers are light (core, planning, crowd, runtime,
#   output, scenario, render, validation) and apps/: ~7 min on 2 cores. The
#   whole tree (libs/, apps/, tools/, tests/) takes ~14 min, too long for every
#   CI run; --all checks it (the .clang-tidy checks are met there too).
# Skipped translation units:
#   libs/core/src/predicates.cpp, libs/crowd/src/delaunay_build.cpp
#                        include CGAL, the slowest to parse and match (--all checks them)
#   tests/navmesh/cells_test.cpp
#                        clang 14 cannot compile it (a lambda captures structured
#                        bindings, C++20, clang 16+), also skipped by --all
# A file compiled by several targets (the planning sources, the test helpers) is
# checked once.
set -euo pipefail
cd "$(dirname "$0")/.."
root=$PWD

scope=(libs/core libs/planning libs/crowd libs/runtime libs/output libs/scenario libs/render libs/validation apps)
skip=(libs/core/src/predicates.cpp libs/crowd/src/delaunay_build.cpp tests/navmesh/cells_test.cpp)
if [[ ${1:-} == --all ]]; then
  shift
  scope=(libs apps tools tests)
  skip=(tests/navmesh/cells_test.cpp)
fi
build=${1:-build/ci}

[[ -f $build/compile_commands.json ]] || {
  echo "tidy: $build/compile_commands.json is missing: configure $build first" >&2; exit 1; }
runner=$(command -v run-clang-tidy-14 || command -v run-clang-tidy) || {
  echo "tidy: run-clang-tidy not found (bash tools/setup.sh installs clang-tidy)" >&2; exit 1; }

work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

# The compile database of the files to check, one entry per file.
count=$(python3 - "$root" "$build/compile_commands.json" "$work/compile_commands.json" \
          "${scope[*]}" "${skip[*]}" <<'EOF'
import json, os, sys
root, src, dst, scope, skip = sys.argv[1:]
scope, skip = scope.split(), set(skip.split())
seen, out = set(), []
for e in json.load(open(src)):
    rel = os.path.relpath(os.path.normpath(os.path.join(e["directory"], e["file"])), root)
    if rel.endswith(".cpp") and any(rel.startswith(d + "/") for d in scope) \
            and rel not in skip and rel not in seen:
        seen.add(rel)
        out.append(e)
json.dump(out, open(dst, "w"), indent=1)
print(len(out))
EOF
)

start=$SECONDS
rc=0
# -Wno-error: with the ci preset's -Werror clang would make its own warnings
# errors, which clang-tidy reports even when .clang-tidy turns them off.
"$runner" -quiet -j 2 -extra-arg=-Wno-error -p "$work" >"$work/log" 2>&1 || rc=$?
# Only the diagnostics: drop the invocations, the colour codes and clang's counts.
sed -e 's/\x1b\[[0-9;]*m//g' "$work/log" |
  grep -v -E '^(\S*clang-tidy(-14)? |[0-9]+ warnings?( and [0-9]+ errors?)? generated\.$|$)' || true
findings=$(sed -e 's/\x1b\[[0-9;]*m//g' "$work/log" | grep -c -E '(warning|error):' || true)
echo "tidy: $count files, $findings finding(s), $((SECONDS - start)) s ($build)" >&2
((rc == 0 && findings == 0))
