#!/usr/bin/env bash
# Checks the library layering of the source tree; exits 1 listing every violation.
#
#   scripts/check_layering.sh [ROOT]     (ROOT defaults to the repository this script is in)
#
# Layers, each including only itself and lower ones (tests/ may include anything, so it is not
# scanned; nothing scanned may include it):
#   0 core/   1 accel/   2 lightmesh/ and integrators/light_paths/ (siblings: neither includes
#   the other)   3 integrators/ (the rest)   4 apps/
# Rules:
#   1. no include of a higher layer's header or a sibling's;
#   2. Embree (<embree3/...>) only in accel/, so that no other layer depends on its types;
#   3. no printing to stdout/stderr in the libraries (layers 0-3): they report through return
#      values, stats and exceptions, and only apps/ decides what the user sees.
# Written for bash and POSIX awk (Debian's default awk is mawk), so it needs nothing installed.
set -euo pipefail

root=${1:-"$(dirname "$0")/.."}
[[ -d $root ]] || { echo "check_layering: no directory $root" >&2; exit 2; }
cd "$root"

# The scanned rooms that exist here (a test tree may hold only a few), and their sources.
dirs=()
for d in core accel lightmesh integrators apps; do [[ -d $d ]] && dirs+=("$d"); done
files=()
if ((${#dirs[@]})); then
  mapfile -d '' files < <(find "${dirs[@]}" -type f \( -name '*.h' -o -name '*.hpp' \
                            -o -name '*.cpp' -o -name '*.cc' \) -print0 | sort -z)
fi
if ((${#files[@]} == 0)); then
  echo "check_layering: no sources under $root" >&2
  exit 2
fi

awk -v nfiles="${#files[@]}" '
# The room of a repository path: integrators/light_paths/ is a room of its own inside
# integrators/; otherwise the top directory. "" when the path is in no known room.
function room_of(path,    top) {
  if (path ~ /^integrators\/light_paths\//) return "integrators/light_paths"
  top = path; sub(/\/.*/, "", top)
  return (path ~ /\// && top in layer) ? top : ""
}

# The line with string and character literals emptied and comments removed, so that a
# comment or a message text that mentions stderr is no violation. Block comments may span
# lines (in_block carries over); raw strings are not used in this code base.
function code_of(line,    out, i, c, n, quote) {
  out = ""; n = length(line)
  for (i = 1; i <= n; i++) {
    c = substr(line, i, 1)
    if (in_block) {
      if (c == "*" && substr(line, i + 1, 1) == "/") { in_block = 0; i++ }
    } else if (c == "/" && substr(line, i + 1, 1) == "/") {
      break
    } else if (c == "/" && substr(line, i + 1, 1) == "*") {
      in_block = 1; i++
    } else if (c == "\"" || c == "\047") {
      quote = c; out = out c
      for (i++; i <= n && substr(line, i, 1) != quote; i++)
        if (substr(line, i, 1) == "\\") i++
      out = out quote
    } else {
      out = out c
    }
  }
  return out
}

function report(rule, line) {
  sub(/^[ \t]+/, "", line)
  printf "%s:%d: %s : %s\n", FILENAME, FNR, rule, line
  violations++
}

BEGIN {
  layer["core"] = 0; layer["accel"] = 1; layer["lightmesh"] = 2
  layer["integrators/light_paths"] = 2; layer["integrators"] = 3; layer["apps"] = 4
  layer["tests"] = 5
  # Identifier boundaries, spelled out: mawk has no \< or \b.
  before = "(^|[^A-Za-z0-9_])"; after = "([^A-Za-z0-9_]|$)"
  printing = before "(printf|vprintf|fprintf|vfprintf|puts|fputs|putchar|perror|" \
             "fmt::print|fmt::println|std::print|std::println)[ \t]*\\("
  streams = before "(w?cout|w?cerr|w?clog|stdout|stderr)" after
}

FNR == 1 { room = room_of(FILENAME); in_block = 0 }

/^[ \t]*#[ \t]*include[ \t]*["<]/ {
  target = $0
  sub(/^[ \t]*#[ \t]*include[ \t]*["<]/, "", target); sub(/[">].*/, "", target)
  to = room_of(target)
  if (target ~ /^embree3\// && room != "accel")
    report("Embree outside accel/", $0)
  else if (target ~ /(^|\/)\.\.\//)
    report("relative include out of its directory (include from the repository root)", $0)
  else if (to != "" && to != room && layer[to] == layer[room])
    report("sibling include (" room " must not include " to ")", $0)
  else if (to != "" && layer[to] > layer[room])
    report("higher-layer include (" room " is layer " layer[room] ", " to " is layer " \
           layer[to] ")", $0)
  next
}

room != "apps" {
  code = code_of($0)
  if (code ~ printing || code ~ streams)
    report("library code prints to stdout/stderr (only apps/ may)", $0)
}

END {
  if (violations) {
    printf "check_layering: %d violation(s) in %d files\n", violations, nfiles
    exit 1
  }
  printf "check_layering: OK, %d files checked\n", nfiles
}
' "${files[@]}"
