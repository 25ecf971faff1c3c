#!/usr/bin/env bash
# Regenerates the README's pictures: docs/images/demo_frame.png (a 640×360 frame of the comparison video of
# the sample walk with a watch on the left wrist, a phone in the right pocket and earbuds, lw_rp_h, refined —
# rendered by `imuposer render` as the demo renders it, at the report's poster time, 37.5 % of the clip) and
# docs/images/group_figure.png (the demo's figures/accuracy_by_group.png, as it is).
# Usage: bash scripts/make_readme_images.sh [DEMO_DIR]
#   DEMO_DIR holding a finished demo (its index.html) is reused as it is; otherwise
#   `build/bin/imuposer demo --out DEMO_DIR` runs into it (resuming what is there), or, without DEMO_DIR,
#   into a temporary folder removed at exit (about 3 minutes on 2 cores).
# Exit status: 1 bad input (no build/bin/imuposer, the demo failed, a file missing), 2 bad usage.
set -euo pipefail
usage="usage: bash scripts/make_readme_images.sh [DEMO_DIR]"
die() { echo "make_readme_images.sh: $1" >&2; exit "${2:-1}"; }
case "${1:-}" in
  -h | --help) echo "$usage"; exit 0 ;;
  -*) die "unknown option '$1' ($usage)" 2 ;;
esac
[ $# -le 1 ] || die "at most one DEMO_DIR ($usage)" 2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
if [ $# -eq 1 ]; then
  [ -n "$1" ] || die "DEMO_DIR is empty ($usage)" 2
  demo=$(realpath -m -- "$1")
else
  demo=$work/demo
fi
cd "$(dirname "$0")/.."
bin=build/bin/imuposer
[ -x "$bin" ] || die "$bin not found: build first (bash scripts/setup.sh)"

if [ ! -f "$demo/index.html" ]; then
  "$bin" demo --out "$demo" >&2 || die "imuposer demo --out $demo failed"
fi
figure=$demo/figures/accuracy_by_group.png
[ -s "$figure" ] || die "$figure: missing or empty (not a demo folder?)"
mkdir -p docs/images
cp "$figure" docs/images/group_figure.png

walk=samples/mocap/walk.npz
"$bin" predict --motion "$walk" --combo lw_rp_h --refine --out "$work/pred.npz" >/dev/null ||
  die "imuposer predict on $walk failed"
"$bin" render --truth "$walk" --pred "$work/pred.npz" --combo lw_rp_h --title walk --size 640x360 \
  --out "$work/frames/" >/dev/null 2>&1 || die "imuposer render of $walk failed"
frames=$(find "$work/frames" -name 'frame_*.png' | wc -l)
[ "$frames" -gt 0 ] || die "imuposer render wrote no frames"
n=$(( (3 * (frames - 1) + 4) / 8 ))  # the poster's frame: round(0.375 × (frames − 1))
cp "$(printf '%s/frames/frame_%06d.png' "$work" "$n")" docs/images/demo_frame.png
echo "docs/images/demo_frame.png (frame $n of $frames), docs/images/group_figure.png written"
