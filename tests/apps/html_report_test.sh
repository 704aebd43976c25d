#!/usr/bin/env bash
# The HTML report in a real browser: `lmm bench --preset test` and `lmm report`, then Debian's
# Chromium, headless, loads out/report/index.html from file:// (as a reader opens it). The page's
# script records on <body> what it loaded: every <img> (plots, sheets) loaded, every render of the
# image viewer decoded, the RGBE probe decoded to the values lmm encoded, and no script error.
# A screenshot is kept in $LMM_ARTIFACTS (default: the build's test_artifacts/). Exit 77 (ctest:
# skipped) where Chromium is absent.
set -u
browser=$(command -v chromium || command -v chromium-browser || true)
if [ -z "$browser" ]; then
  echo "SKIPPED: Chromium is not installed (apt-get install chromium; .ci/run installs it)"
  exit 77
fi
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$work"
artifacts=${LMM_ARTIFACTS:-$PWD/artifacts}
mkdir -p "$artifacts"
failures=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }

"$LMM" bench --preset test -o bench -q --scenes "$LMM_SOURCE_DIR/scenes/paper" || fail "bench"
"$LMM" report -i bench -q || fail "report"
page="$work/out/report/index.html"
[ -s "$page" ] || { echo "FAIL: no $page"; exit 1; }

# Every relative link and image of the page names a file beside it.
for target in $(grep -o -E '(href|src)="[^"#:]+"' "$page" | sed -E 's/^(href|src)="//; s/"$//'); do
  [ -e "$work/out/report/$target" ] || fail "the page links to $target, which is not there"
done

flags=(--headless --no-sandbox --disable-gpu --disable-quic --no-first-run
       --disable-background-networking --disable-component-update --disable-sync
       --hide-scrollbars --virtual-time-budget=20000)
timeout 120 "$browser" "${flags[@]}" --user-data-dir="$work/profile" --enable-logging=stderr --dump-dom \
  "file://$page" > dom.html 2> browser.log || fail "chromium --dump-dom exited with $?"
body=$(grep -o '<body[^>]*>' dom.html | head -1)
echo "$body"
attribute() { printf '%s' "$body" | sed -n -E "s/.* data-lmm-$1=\"([^\"]*)\".*/\1/p"; }
[ "$(attribute status)" = ok ] || fail "status '$(attribute status)', errors: $(attribute errors)"
[ "$(attribute probe)" = ok ] || fail "the RGBE probe decoded wrong"
[ -z "$(attribute broken)" ] || fail "images that did not load: $(attribute broken)"
[ -z "$(attribute errors)" ] || fail "script errors: $(attribute errors)"
# The test preset keeps RRTA and LMM renders of two configurations (the contact sheets' ones)
# and RRTA, LMM and the sampling baseline of its one compared configuration: seven layers.
[ "$(attribute layers)" = 7 ] || fail "decoded $(attribute layers) renders, expected 7"
[ "$(attribute images)" -ge 2 ] 2>/dev/null || fail "only '$(attribute images)' <img> on the page"
if grep -E 'Uncaught|CONSOLE.*(Error|error)' browser.log; then fail "the console logged errors"; fi

timeout 120 "$browser" "${flags[@]}" --user-data-dir="$work/profile" --window-size=1100,2400 \
  --screenshot="$artifacts/report_index.png" "file://$page" > /dev/null 2>&1 ||
  fail "chromium --screenshot exited with $?"
[ -s "$artifacts/report_index.png" ] || fail "no screenshot"
echo "screenshot: $artifacts/report_index.png"
if [ "$failures" -ne 0 ]; then
  echo "--- the browser's log (last 30 lines) ---"
  tail -30 browser.log
  exit 1
fi
echo "PASS"
