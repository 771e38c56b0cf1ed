#!/usr/bin/env bash
# Prints the library targets and what each links, from `cmake --graphviz` (the block in
# docs/design.md). Configures into a temporary folder; nothing in the tree changes.
#   scripts/dependency-graph.sh
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
cmake -S "$root" -B "$tmp/build" -DGEOREG_BUILD_TESTS=OFF -DGEOREG_BUILD_BENCH=OFF --graphviz="$tmp/g.dot" > /dev/null
# Edges are written as: "nodeA" -> "nodeB" [ style = dotted ] // from -> to  (dotted: private)
grep -- '->' "$tmp/g.dot" | grep '// georeg' | sed -E 's/.*\[ style = dotted \] \/\/ (.*)/\1 (private)/; s/.*\/\/ (.*)/\1/' |
  sed -E 's@/[^ ]*/lib([a-z_0-9]+)\.so@\1 (private)@g' | awk -F' -> ' '{ deps[$1] = deps[$1] " " $2 } END { for (t in deps) printf "%-20s ->%s\n", t, deps[t] }' | sort
