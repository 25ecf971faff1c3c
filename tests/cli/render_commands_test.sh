#!/usr/bin/env bash
# End-to-end checks of `imuposer snapshot` and `imuposer imgdiff` as a user runs them: outputs,
# determinism across llvmpipe thread counts, exit codes and one-line errors for bad input.
# Usage: render_commands_test.sh IMUPOSER_BINARY SOURCE_DIR
bin=$1
src=$2
source "$(dirname "$0")/lib.sh"

# PNG header fields: width and height (big-endian at bytes 16–23), colour type (byte 25; 6 = RGBA).
png_size() { local b; b=($(od -An -tu1 -j16 -N8 "$1")); echo "$(( (b[2] << 8) | b[3] ))x$(( (b[6] << 8) | b[7] ))"; }
png_colour_type() { od -An -tu1 -j25 -N1 "$1" | tr -d ' '; }

"$bin" snapshot --size 320x240 --out "$tmp/rest.png" >"$tmp/log"
check "snapshot exits 0" test $? -eq 0
check "snapshot logs the GL renderer" grep -q '^gl: ' "$tmp/log"
check "snapshot size" test "$(png_size "$tmp/rest.png")" = "320x240"
"$bin" snapshot --size 320x240 --pose "$src/samples/poses/bent.json" --view side --out "$tmp/bent.png" >/dev/null
"$bin" snapshot --size 320x240 --compare "$src/samples/poses/bent.json" --colour-map turbo --view top --out "$tmp/err.png" >/dev/null
check "compare snapshot" test -s "$tmp/err.png"
"$bin" snapshot --size 320x240 --background transparent --no-floor --out "$tmp/alpha.png" >/dev/null
check "transparent is RGBA" test "$(png_colour_type "$tmp/alpha.png")" = "6"
check "opaque is RGB" test "$(png_colour_type "$tmp/rest.png")" = "2"

# Determinism: the same bytes twice; across llvmpipe thread counts within imgdiff's default tolerance.
"$bin" snapshot --size 320x240 --out "$tmp/rest2.png" >/dev/null
check "same inputs, same bytes" cmp -s "$tmp/rest.png" "$tmp/rest2.png"
LP_NUM_THREADS=1 "$bin" snapshot --size 320x240 --out "$tmp/rest1t.png" >/dev/null
expect_exit "one thread vs default within tolerance" 0 "" "$bin" imgdiff "$tmp/rest.png" "$tmp/rest1t.png"
"$bin" snapshot --size 320x240 --gl egl --out "$tmp/egl.png" >/dev/null 2>&1 && \
  expect_exit "EGL matches OSMesa within tolerance" 0 "" "$bin" imgdiff "$tmp/rest.png" "$tmp/egl.png"

# imgdiff: same → 0, different → 1 (+ diff image), unreadable or different sizes → 2.
expect_exit "imgdiff same" 0 "" "$bin" imgdiff "$tmp/rest.png" "$tmp/rest2.png"
expect_exit "imgdiff different" 1 "" "$bin" imgdiff "$tmp/rest.png" "$tmp/bent.png" --diff "$tmp/diff.png"
check "imgdiff prints the fraction and largest difference" grep -q "differing .*% of pixels.*largest difference" "$tmp/out"
check "imgdiff wrote the diff image" test -s "$tmp/diff.png"
expect_exit "imgdiff lenient threshold" 0 "" "$bin" imgdiff "$tmp/rest.png" "$tmp/bent.png" --max-fraction 1
printf '\x89PNG\r\n\x1a\nbroken' >"$tmp/corrupt.png"
expect_exit "imgdiff corrupt PNG" 2 "$tmp/corrupt.png: not a readable image" "$bin" imgdiff "$tmp/rest.png" "$tmp/corrupt.png"
expect_exit "imgdiff missing file" 2 "$tmp/none.png: no such file" "$bin" imgdiff "$tmp/none.png" "$tmp/rest.png"
"$bin" snapshot --size 200x100 --out "$tmp/small.png" >/dev/null
expect_exit "imgdiff different sizes" 2 "sizes differ" "$bin" imgdiff "$tmp/rest.png" "$tmp/small.png"

# Bad snapshot input: one line naming it, non-zero exit, no output file.
expect_exit "missing body" 1 "$tmp/nobody.npz: no such file" "$bin" snapshot --body "$tmp/nobody.npz" --out "$tmp/x.png"
{ printf '{"pose": [[0,0,0]'; for i in $(seq 22); do printf ',[0,0,0]'; done; printf ']}'; } >"$tmp/p23.json"
expect_exit "pose with 23 joints" 1 "has 23 joints (expected 24" "$bin" snapshot --pose "$tmp/p23.json" --out "$tmp/x.png"
expect_exit "size 0x0" 2 "image size 0×0 is out of range" "$bin" snapshot --size 0x0 --out "$tmp/x.png"
expect_exit "size 100000x100000" 2 "image size 100000×100000 is out of range" "$bin" snapshot --size 100000x100000 --out "$tmp/x.png"
expect_exit "size not WxH" 2 "--size: 'big': expected WIDTHxHEIGHT" "$bin" snapshot --size big --out "$tmp/x.png"
# Issue 28: a size the anti-aliasing cannot allocate is refused before work (it ended in std::bad_alloc).
expect_exit "8192x8192 with ssaa2" 2 "image size 8192×8192 with ssaa2 anti-aliasing renders 4 samples a pixel" \
  "$bin" render --truth "$src/samples/mocap/walk.npz" --pred "$src/samples/mocap/walk.npz" --size 8192x8192 --aa ssaa2 --out "$tmp/x.mp4"
expect_exit "8192x4096 with msaa4 (a snapshot)" 2 "with msaa4 anti-aliasing" "$bin" snapshot --size 8192x4096 --aa msaa4 --out "$tmp/x.png"
check "… nothing written" test ! -e "$tmp/x.mp4" -a ! -e "$tmp/x.png"
# Issue 28: a legal 244-byte output name (libzip's temporary beside ours was too long; a staging folder too).
long=$(printf 'n%.0s' $(seq 240))
"$bin" predict --motion "$src/samples/mocap/walk.npz" --combo lw --out "$tmp/$long.npz" >/dev/null 2>"$tmp/long.err"
check "a 244-byte .npz name" test -s "$tmp/$long.npz"
"$bin" render --truth "$src/samples/mocap/walk.npz" --pred "$tmp/$long.npz" --size 160x90 --out "$tmp/$long.mp4" >/dev/null 2>&1
check "a 244-byte .mp4 name" test -s "$tmp/$long.mp4"
expect_exit "unknown view" 2 "unknown view 'back'" "$bin" snapshot --view back --out "$tmp/x.png"
expect_exit "unknown GL back end" 2 "unknown GL back end 'glx'" "$bin" snapshot --gl glx --out "$tmp/x.png"
expect_exit "unknown colour map" 2 "unknown colour map 'jet'" "$bin" snapshot --colour-map jet --out "$tmp/x.png"
expect_exit "motion frame out of range" 1 "no such file" "$bin" snapshot --motion "$tmp/none.npz" --out "$tmp/x.png"
check "no output written on errors" test ! -e "$tmp/x.png"
# render and figure run in `imuposer` itself, which must not load libtorch (issue 12: start-up).
check "imuposer links no libtorch" test "$(ldd "$bin" | grep -c -E 'libtorch|libc10')" -eq 0
check "imuposer-model does" test "$(ldd "$(dirname "$bin")/imuposer-model" | grep -c -E 'libtorch|libc10')" -gt 0

finish
