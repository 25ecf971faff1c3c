#!/usr/bin/env bash
# Regenerates the README's pictures from a demo run: docs/images/demo_frame.png (a frame of the comparison
# video walk/lw_rp_h) and docs/images/group_figure.png (figures/accuracy_by_group.png), each ~640 px wide.
# Usage: bash scripts/make_readme_images.sh [DEMO_DIR]
#   DEMO_DIR holding a finished demo (its index.html) is reused as it is; otherwise
#   `build/bin/imuposer demo --out DEMO_DIR` runs into it (resuming what is there), or, without DEMO_DIR,
#   into a temporary folder removed at exit (about 2 minutes on 2 cores).
# The frame: with ffmpeg on PATH, the video's own frame at the report's poster time (37.5 % of the clip),
# scaled to 640 px wide; without it, the report's poster of that video (the same frame, 320×180).
# The figure (1800×960) is box-filtered by an integer factor to ~640 px wide by python3's standard library.
# Exit status: 1 bad input (no build/bin/imuposer, the demo failed, a file missing), 2 bad usage.
set -euo pipefail
usage="usage: bash scripts/make_readme_images.sh [DEMO_DIR]"
die() { echo "make_readme_images.sh: $1" >&2; exit "${2:-1}"; }
case "${1:-}" in
  -h | --help) echo "$usage"; exit 0 ;;
  -*) die "unknown option '$1' ($usage)" 2 ;;
esac
[ $# -le 1 ] || die "at most one DEMO_DIR ($usage)" 2
if [ $# -eq 1 ]; then
  [ -n "$1" ] || die "DEMO_DIR is empty ($usage)" 2
  demo=$(realpath -m -- "$1")
else
  demo=$(mktemp -d)
  trap 'rm -rf "$demo"' EXIT
fi
cd "$(dirname "$0")/.."
seq=walk combo=lw_rp_h width=640

if [ ! -f "$demo/index.html" ]; then
  [ -x build/bin/imuposer ] || die "build/bin/imuposer not found: build first (bash scripts/setup.sh)"
  build/bin/imuposer demo --out "$demo" >&2 || die "imuposer demo --out $demo failed"
fi
video=$demo/videos/$seq/$combo.mp4 poster=$demo/thumbs/$seq/$combo.png item=$demo/items/$seq/$combo.json
figure=$demo/figures/accuracy_by_group.png
for f in "$video" "$poster" "$item" "$figure"; do [ -s "$f" ] || die "$f: missing or empty (not a demo folder?)"; done
mkdir -p docs/images

if command -v ffmpeg >/dev/null; then
  frames=$(grep -o '"frames": *[0-9]*' "$item" | grep -o '[0-9]*$' | head -n 1)
  [ -n "$frames" ] || die "$item: no \"frames\""
  n=$(( (3 * (frames - 1) + 4) / 8 ))  # the poster's frame: round(0.375 × (frames − 1))
  ffmpeg -v error -y -i "$video" -vf "select=eq(n\\,$n),scale=$width:-2" -frames:v 1 docs/images/demo_frame.png ||
    die "$video: ffmpeg could not take frame $n"
else
  echo "make_readme_images.sh: no ffmpeg: using the video's 320×180 poster (apt-get install ffmpeg for $width px)" >&2
  cp "$poster" docs/images/demo_frame.png
fi

python3 - "$figure" docs/images/group_figure.png "$width" <<'EOF' || die "$figure: cannot downscale"
import struct, sys, zlib
src, dst, target = sys.argv[1], sys.argv[2], int(sys.argv[3])
data = open(src, "rb").read()
if data[:8] != b"\x89PNG\r\n\x1a\n": sys.exit(f"{src}: not a PNG")
pos, idat, hdr = 8, [], None
while pos + 8 <= len(data):
    n, kind = struct.unpack(">I4s", data[pos:pos + 8])
    if kind == b"IHDR": hdr = struct.unpack(">IIBBBBB", data[pos + 8:pos + 21])
    elif kind == b"IDAT": idat.append(data[pos + 8:pos + 8 + n])
    pos += 12 + n
w, h, depth, ctype, _, _, interlace = hdr or (0,) * 7
ch = {0: 1, 2: 3, 4: 2, 6: 4}.get(ctype)
if depth != 8 or not ch or interlace: sys.exit(f"{src}: only 8-bit non-interlaced PNGs are read")
raw, stride, rows = zlib.decompress(b"".join(idat)), w * ch, []
prev = bytearray(stride)
for y in range(h):
    f, line = raw[y * (stride + 1)], bytearray(raw[y * (stride + 1) + 1:(y + 1) * (stride + 1)])
    if f == 1:
        for i in range(ch, stride): line[i] = (line[i] + line[i - ch]) & 255
    elif f == 2: line = bytearray((u + v) & 255 for u, v in zip(line, prev))
    elif f == 3:
        for i in range(stride): line[i] = (line[i] + ((line[i - ch] if i >= ch else 0) + prev[i]) // 2) & 255
    elif f == 4:
        for i in range(stride):
            a, b, c = (line[i - ch], prev[i], prev[i - ch]) if i >= ch else (0, prev[i], 0)
            p = a + b - c; pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
            line[i] = (line[i] + (a if pa <= pb and pa <= pc else b if pb <= pc else c)) & 255
    rows.append(line); prev = line
k = max(1, round(w / target)); W, H = w // k, h // k
out = bytearray()
for Y in range(H):
    cols = [sum(t) for t in zip(*rows[Y * k:(Y + 1) * k])]
    out.append(0)
    out += bytes((sum(cols[X * k * ch + c:(X + 1) * k * ch:ch]) + k * k // 2) // (k * k)
                 for X in range(W) for c in range(ch))
chunk = lambda t, d: struct.pack(">I", len(d)) + t + d + struct.pack(">I", zlib.crc32(t + d))
png = b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", W, H, 8, ctype, 0, 0, 0))
open(dst, "wb").write(png + chunk(b"IDAT", zlib.compress(bytes(out), 9)) + chunk(b"IEND", b""))
print(f"{dst}: {W}x{H} (from {w}x{h})")
EOF
echo "docs/images/demo_frame.png, docs/images/group_figure.png written from $demo"
