# Shared by the CLI tests: sourced after `bin=IMUPOSER_BINARY src=SOURCE_DIR`. Gives a scratch
# folder $tmp (removed at exit, after any background job still running is killed), counters, and
# assertion helpers; `finish` prints the closing line.
set -u
tmp=$(mktemp -d)
trap 'kill $(jobs -p) 2>/dev/null; rm -rf "$tmp"' EXIT
pass=0
fail=0

check() {  # check NAME COMMAND...: COMMAND succeeds
  local name=$1
  shift
  if "$@"; then pass=$((pass + 1)); else fail=$((fail + 1)); echo "FAIL: $name"; fi
}

# expect_exit NAME CODE FRAGMENT COMMAND...: COMMAND exits CODE ("nonzero" = any failure); when
# FRAGMENT is non-empty, stderr is exactly one line containing it.
expect_exit() {
  local name=$1 code=$2 fragment=$3
  shift 3
  "$@" >"$tmp/out" 2>"$tmp/err"
  local rc=$? ok=1
  if [ "$code" = nonzero ]; then [ $rc -ne 0 ] || ok=0; else [ $rc -eq "$code" ] || ok=0; fi
  if [ -n "$fragment" ]; then
    grep -qF -- "$fragment" "$tmp/err" || ok=0
    [ "$(wc -l <"$tmp/err")" -eq 1 ] || ok=0
  fi
  if [ $ok -eq 1 ]; then pass=$((pass + 1)); else
    fail=$((fail + 1))
    echo "FAIL: $name (exit $rc, wanted $code and '$fragment'):"
    cat "$tmp/out" "$tmp/err"
  fi
}

# expect_error NAME FRAGMENT COMMAND...: a failure with one line on stderr containing FRAGMENT.
expect_error() { expect_exit "$1" nonzero "$2" "${@:3}"; }

finish() {
  ls -A "$tmp" | grep -q '^\.' && { fail=$((fail + 1)); echo "FAIL: temporary files left behind: $(ls -A "$tmp" | grep '^\.')"; }
  echo "$pass passed, $fail failed"
  [ "$fail" -eq 0 ]
}
