#!/usr/bin/env bash
# scripts/check-layering.sh must refuse an include that runs back up the layers: a copy of the
# layering table with a core/ header that includes method/ fails, naming the file and line.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
mkdir -p "$work/docs" "$work/src"
cp "$root/docs/architecture.md" "$work/docs/"
for d in "$root"/src/*/; do mkdir -p "$work/src/$(basename "$d")"; done
printf '#pragma once\n#include "core/config.hpp"\n' >"$work/src/method/fine.hpp"
bash "$root/scripts/check-layering.sh" "$work" >/dev/null
printf '#pragma once\n\n#include "method/pipeline.hpp"\n' >"$work/src/core/upward.hpp"
if out=$(bash "$root/scripts/check-layering.sh" "$work" 2>&1); then
  echo "check-layering accepted core/ including method/:"; echo "$out"; exit 1
fi
grep -q "src/core/upward.hpp:3: core/ includes method/" <<<"$out" || { echo "unexpected: $out"; exit 1; }
echo "ok: $out"
