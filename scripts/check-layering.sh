#!/usr/bin/env bash
# Checks that every `#include "folder/file.hpp"` under src/ follows the layering table of
# docs/architecture.md: a folder may include itself and the folders its row's last column names
# ("all" for cli/; a program's main in <folder>/app/ also cli/option_errors.hpp). The table is the one statement of the layering; this keeps the code to it.
# Usage: scripts/check-layering.sh [repo root]. Exit 1 listing each include that breaks it.
set -euo pipefail
root=${1:-$(cd "$(dirname "$0")/.." && pwd)}
python3 - "$root" <<'PY'
import pathlib, re, sys
root = pathlib.Path(sys.argv[1])
doc = (root / "docs/architecture.md").read_text()
folders = sorted(p.name for p in (root / "src").iterdir() if p.is_dir())
allowed = {}
for line in doc.splitlines():
    m = re.match(r"\|\s*`(\w+)/`\s*\|.*\|([^|]*)\|\s*$", line)
    if not m:
        continue
    folder, may = m.group(1), m.group(2)
    words = set(re.findall(r"\w+", may))
    allowed[folder] = set(folders) if "all" in words else {f for f in folders if f in words}
missing = [f for f in folders if f not in allowed]
if missing:
    sys.exit(f"docs/architecture.md: no layering row for src/{', src/'.join(missing)}: add one")
bad = []
for path in sorted((root / "src").rglob("*.[ch]pp")):
    parts = path.relative_to(root / "src").parts
    folder = parts[0]
    program = len(parts) > 2 and parts[1] == "app"  # a program's main: may use cli/'s option errors
    for n, line in enumerate(path.read_text().splitlines(), 1):
        m = re.match(r'\s*#\s*include\s+"(\w+)/', line)
        if program and line.strip() == '#include "cli/option_errors.hpp"':
            continue
        if m and m.group(1) in folders and m.group(1) != folder and m.group(1) not in allowed[folder]:
            bad.append(f"{path.relative_to(root)}:{n}: {folder}/ includes {m.group(1)}/, "
                       f"which docs/architecture.md does not let it include")
for b in bad:
    print(b)
if bad:
    sys.exit(1)
print(f"layering: {len(folders)} folders, every include follows docs/architecture.md")
PY
