# Shared by the end-to-end scripts (cli_test.sh, cli_outputs_test.sh, mpi_test.sh): a scratch folder to run
# in, ok/fail counters, and expect_error. Sourced; LMM and LMM_SOURCE_DIR come from ctest.
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$work"
passed=0
failed=0
ok() { passed=$((passed + 1)); echo "ok - $1"; }
fail() { failed=$((failed + 1)); echo "FAIL - $1"; }

scenes="$LMM_SOURCE_DIR/scenes"

# expect_error NAME PATTERN -- command...: non-zero exit, a single-line message matching PATTERN.
expect_error() {
  local name=$1 pattern=$2
  shift 3
  local out rc
  out=$("$@" 2>&1 >/dev/null)
  rc=$?
  if [ "$rc" -ne 0 ] && [ "$(printf '%s\n' "$out" | wc -l)" -eq 1 ] && printf '%s' "$out" | grep -Eq -- "$pattern"; then
    ok "$name"
  else
    fail "$name (rc=$rc, message: $out)"
  fi
}

bad_scene() {  # bad_scene NAME JSON: writes bad_NAME.json
  printf '%s\n' "$2" > "bad_$1.json"
}

# finish: the summary line and the exit status.
finish() {
  echo "$passed passed, $failed failed"
  [ "$failed" -eq 0 ]
}
