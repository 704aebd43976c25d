#!/usr/bin/env bash
# Shows that scripts/check_layering.sh catches each kind of violation: one small tree per bad
# case must fail with a message naming its file, and a tree using every allowed direction must
# pass. Without this, a check that silently matched nothing would look like a clean tree.
#
#   tests/apps/layering_test.sh [path/to/check_layering.sh]
set -euo pipefail

check=${1:-"$(dirname "$0")/../../scripts/check_layering.sh"}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
failures=0

# write TREE FILE LINE...: the file FILE of tree TREE, one argument a line.
write() {
  local file="$work/$1/$2"
  shift 2
  mkdir -p "$(dirname "$file")"
  printf '%s\n' "$@" >"$file"
}

# bad TREE FILE LINE...: a tree whose only file breaks a rule; the check must name that file.
bad() {
  local tree=$1 file=$2 output
  write "$@"
  if output=$(bash "$check" "$work/$tree" 2>&1); then
    echo "FAIL: $tree passed the check; it should not:"; echo "$output"
    failures=$((failures + 1))
  elif ! grep -q "^$file:[0-9]*: " <<<"$output"; then
    echo "FAIL: $tree failed without naming $file:"; echo "$output"
    failures=$((failures + 1))
  else
    echo "ok: $tree fails: $(head -n 1 <<<"$output")"
  fi
}

bad lightmesh_up   lightmesh/bad.cpp '#include "integrators/lmm.h"'
bad core_up        core/x.h '#pragma once' '#include "accel/ray_tracer.h"'
bad sibling        integrators/light_paths/p.cpp '#include "lightmesh/light_mesh.h"'
bad sibling_up     integrators/light_paths/q.cpp '#include "integrators/lmm.h"'
bad embree         integrators/y.cpp '#include <embree3/rtcore.h>'
bad embree_quoted  apps/e.cpp '#include "embree3/rtcore.h"'
bad prints         lightmesh/z.cpp 'void f() { std::fprintf(stderr, "x"); }'
bad cout           core/c.cpp 'void f() { std::cout << 1; }'
bad after_comment  accel/a.cpp '/* a block comment */ void f() { puts("x"); }'

# Every allowed direction, and text that only looks like printing (comments, strings, snprintf).
write good core/a.h '#pragma once' '#include "core/b.h"' '// reports nothing on stderr; callers print'
write good core/b.cpp 'int n = std::snprintf(buf, 8, "%d", 1);  // formatting, not printing'
write good accel/t.cpp '#include <embree3/rtcore.h>' '#include "core/a.h"'
write good lightmesh/m.cpp '#include "accel/ray_tracer.h"' '#include "core/a.h"'
write good lightmesh/s.cpp 'const char* kHelp = "goes to stderr";' 'int stderr_lines = 0;'
write good lightmesh/c.cpp '/* stdout is the' '   apps business */ int x = 0;'
write good integrators/light_paths/p.cpp '#include "accel/ray_tracer.h"' '#include "core/a.h"'
write good integrators/i.cpp '#include "lightmesh/light_mesh.h"'
write good integrators/j.cpp '#include "integrators/light_paths/light_paths.h"' \
  '#include "integrators/i.h"'
write good apps/main.cpp '#include "integrators/lmm.h"' '#include "lightmesh/light_mesh.h"'
write good apps/bench/b.cpp '#include "integrators/light_paths/p.h"' '#include "apps/x.h"'
write good apps/print.cpp 'int main() { std::fprintf(stderr, "x"); std::cout << 1; }'
if output=$(bash "$check" "$work/good" 2>&1); then
  echo "ok: good tree passes: $output"
else
  echo "FAIL: the good tree failed the check:"; echo "$output"
  failures=$((failures + 1))
fi

((failures == 0)) || { echo "$failures case(s) failed"; exit 1; }
