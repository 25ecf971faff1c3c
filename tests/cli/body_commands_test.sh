#!/usr/bin/env bash
# End-to-end checks of `imuposer body ...` as a user runs it: outputs, JSON keys, exit codes and
# one-line errors for bad input, and that a failed command leaves nothing behind.
# Usage: body_commands_test.sh IMUPOSER_BINARY SOURCE_DIR
bin=$1
src=$2
source "$(dirname "$0")/lib.sh"

# body info --json: the keys scripts rely on.
"$bin" body info --json >"$tmp/info.json"
check "info exits 0" test $? -eq 0
for key in '"vertices"' '"faces"' '"joints": 24' '"joint_names"' '"height_m"' '"sites"' '"lw"' '"rw"' '"lp"' '"rp"' '"h"' '"left_elbow"'; do
  check "info has $key" grep -qF -- "$key" "$tmp/info.json"
done

# generate is deterministic and equals the shipped default body.
"$bin" body generate --out "$tmp/gen1.npz" >/dev/null && "$bin" body generate --out "$tmp/gen2.npz" >/dev/null
check "generate twice: same bytes" cmp -s "$tmp/gen1.npz" "$tmp/gen2.npz"
check "generate equals the shipped asset" cmp -s "$tmp/gen1.npz" "$src/assets/bodies/default_body.npz"
"$bin" body info --body "$tmp/gen1.npz" --json >"$tmp/info2.json"
check "generated body reads back" grep -qF '"joints": 24' "$tmp/info2.json"

# body proportions: another build, 1.08 × as tall (within 1.5 %), feet on the floor; bad factors are usage errors.
"$bin" body proportions --stature 1.08 --girth 1.15 --out "$tmp/tall.npz" >/dev/null
check "body proportions wrote a body" test -s "$tmp/tall.npz"
"$bin" body info --body "$tmp/tall.npz" --json >"$tmp/tall.json"
check "a proportioned body is taller by its stature factor" /usr/bin/python3 -c "
import json, sys
a, b = json.load(open('$tmp/info.json')), json.load(open('$tmp/tall.json'))
sys.exit(0 if abs(b['height_m'] / a['height_m'] - 1.08) < 0.015 else 1)"
expect_exit "body proportions: a factor out of range" 2 "--stature: '3' is not a number in [0.5, 2]" "$bin" body proportions --stature 3 --out "$tmp/x.npz"
expect_exit "body proportions: a missing body" 1 "nope.npz" "$bin" body proportions --body "$tmp/nope.npz" --out "$tmp/x.npz"
check "a refused proportions wrote nothing" test ! -e "$tmp/x.npz"

# export in every format, rest and posed, rigged.
for ext in ply obj glb; do
  "$bin" body export --pose "$src/samples/poses/bent.json" --out "$tmp/bent.$ext" >/dev/null
  check "export .$ext" test -s "$tmp/bent.$ext"
done
"$bin" body export --colour joints --out "$tmp/joints.ply" >/dev/null
check "export --colour joints" test -s "$tmp/joints.ply"
"$bin" body export --rigged --out "$tmp/rig.glb" >/dev/null
check "export --rigged" test -s "$tmp/rig.glb"

# combos --json: the derived device model.
"$bin" combos --json >"$tmp/combos.json"
check "combos exits 0" test $? -eq 0
check "combos: 68 arrangements" test "$(grep -c '"devices"' "$tmp/combos.json")" -eq 68
check "combos: lw_rp_h listed" grep -qF '"lw_rp_h"' "$tmp/combos.json"
check "combos: 12 groups" test "$(grep -c '"name"' "$tmp/combos.json")" -eq 12

# Bad input: one line naming the input, non-zero exit, nothing half-written.
expect_error "missing body" "$tmp/nope.npz: no such file" "$bin" body info --body "$tmp/nope.npz"
printf 'not a zip' >"$tmp/bad.npz"
expect_error "non-zip body" "$tmp/bad.npz: not a valid .npz" "$bin" body info --body "$tmp/bad.npz"
head -c 3000 "$tmp/gen1.npz" >"$tmp/trunc.npz"
expect_error "truncated body" "$tmp/trunc.npz" "$bin" body info --body "$tmp/trunc.npz"
printf '{"pose": [[0,0,0]]}' >"$tmp/short.json"
expect_error "pose with 1 joint" "has 1 joints (expected 24" "$bin" body export --pose "$tmp/short.json" --out "$tmp/x.ply"
check "failed export wrote nothing" test ! -e "$tmp/x.ply"
printf '{"joints": {"left_elbow": [0, NaN, 0]}}' >"$tmp/nan.json"
expect_error "NaN in pose" "$tmp/nan.json: not valid JSON" "$bin" body export --pose "$tmp/nan.json" --out "$tmp/x.ply"
expect_error "unknown mesh format" "unsupported mesh format '.xyz'" "$bin" body export --out "$tmp/x.xyz"
expect_error "missing output folder" "folder does not exist" "$bin" body generate --out "$tmp/no/such/dir/b.npz"
check "no folder created" test ! -e "$tmp/no"
expect_error "motion info of a body file" "$tmp/gen1.npz: missing key 'poses'" "$bin" motion info "$tmp/gen1.npz"
expect_error "synth without motions" "$tmp/nomotions: no such folder" "$bin" synth --motions "$tmp/nomotions" --out "$tmp/shards"
check "failed synth wrote nothing" test ! -e "$tmp/shards"
expect_error "motion info of a missing file" "$tmp/m.npz: no such file" "$bin" motion info "$tmp/m.npz"
expect_error "rigged without map" "--rigged: needs --map" "$bin" body convert --rigged "$tmp/rig.glb" --out "$tmp/r.npz"
expect_error "missing makehuman folder" "$tmp/mh: no such folder" "$bin" body convert --makehuman "$tmp/mh" --out "$tmp/r.npz"
check "failed convert wrote nothing" test ! -e "$tmp/r.npz"
"$bin" body info --bogus >/dev/null 2>&1
check "unknown flag is a usage error (exit 2)" test $? -eq 2
# One command table (cli/command_table.h): --help lists every top-level command, whichever program runs it.
"$bin" --help >"$tmp/help.txt" 2>&1
for c in body snapshot imgdiff combos motion synth train predict eval model render report figure demo; do
  check "--help lists $c" grep -qE "^  $c( |$)" "$tmp/help.txt"
done
"$bin" predict --help >"$tmp/phelp.txt" 2>&1
check "predict --help (from imuposer-model) has the table's description" grep -qF "Estimate full-body pose from IMUs" "$tmp/phelp.txt"
check "--body reads the same everywhere" test "$( { "$bin" synth --help; "$bin" predict --help; "$bin" report --help; } 2>&1 | grep -- '--body TEXT' | sed 's/  */ /g' | sort -u | wc -l)" -eq 1

finish
