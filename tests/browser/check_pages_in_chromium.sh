#!/usr/bin/env bash
# Issue 17: the pages in headless Chromium, as a user opens them. DIR/flight.html of `run --out`:
# from a copied directory, no network address in it, no script error, the scene drawn (an
# obstacle, a trajectory and a field contour in their colours inside the scene), screenshots at two
# times differing where the members moved, and `e2coop view DIR` rebuilding the same file; a Fig. 16
# flight's file is under 2 MB. D/report.html of `bench --out D` (Fig. 16, obstacle in front): no
# script error, every metric plotted (each planner's colour drawn), the savings table filled.
#   bash tests/browser/check_pages_in_chromium.sh BUILD_DIR [SCREENSHOT_DIR]
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
build="$(cd "${1:?usage: check_pages_in_chromium.sh BUILD_DIR [SCREENSHOT_DIR]}" && pwd)"
keep="${2:-}"
e2coop="$build/bin/e2coop"
browser="$(command -v chromium || command -v chromium-browser || true)"
[ -n "$browser" ] || { echo "chromium not found (Debian: apt-get install chromium; scripts/dev.sh installs it)" >&2; exit 1; }
python=/usr/bin/python3  # Debian's, with PIL (a dependency of python3-matplotlib)
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT

"$e2coop" run "$here/benchmarks/scenarios/demo_double.yaml" --planner E2Coop --out "$work/run" >/dev/null
cp -r "$work/run" "$work/copied"  # it must open from anywhere
page="$work/copied/flight.html"
[ -s "$page" ] || { echo "no flight.html" >&2; exit 1; }
# Matches are captured, not piped into head: with pipefail a grep cut off by head makes the test
# false, and the check would pass on the very page it must refuse.
addresses="$(grep -Eo "(https?|wss?|ftp)://[^\"' )]*|//cdn[^\"' )]*" "$page" || true)"
if [ -n "$addresses" ]; then
  echo "flight.html names a network address: ${addresses%%$'\n'*}" >&2; exit 1
fi

chrome() {  # chrome URL ARGS...: headless, no sandbox (root), fixed window
  timeout 120 "$browser" --headless --no-sandbox --disable-gpu --hide-scrollbars --mute-audio \
    --no-first-run --window-size=1280,1000 --enable-logging=stderr --v=0 "${@:2}" "$1"
}
for t in 2 35; do
  chrome "file://$page#t=$t" --dump-dom >"$work/dom_$t.html" 2>"$work/log_$t.txt"
  status="$(grep -o 'data-status="[^"]*"' "$work/dom_$t.html" || echo 'data-status="none"')"
  [ "$status" = 'data-status="ok"' ] || { echo "t=$t: the page says $status" >&2; cat "$work/log_$t.txt" >&2; exit 1; }
  if grep -E "Uncaught|CONSOLE.*(rror|ERROR)" "$work/log_$t.txt"; then
    echo "t=$t: a script error on the console" >&2; exit 1
  fi
  chrome "file://$page#t=$t" --screenshot="$work/shot_$t.png" >/dev/null 2>&1
  [ -s "$work/shot_$t.png" ] || { echo "t=$t: no screenshot" >&2; exit 1; }
done
scene="$(grep -o 'data-scene="[^"]*"' "$work/dom_35.html" | cut -d'"' -f2)"
"$python" - "$work/shot_2.png" "$work/shot_35.png" "$scene" <<'PYEOF'
import sys
from PIL import Image
early, late = (Image.open(p).convert("RGB") for p in sys.argv[1:3])
x, y, w, h = (int(v) for v in sys.argv[3].split(","))
box = (x + 2, y + 2, x + w - 2, y + h - 2)
a, b = early.crop(box), late.crop(box)
pa, pb = list(a.getdata()), list(b.getdata())
moved = sum(1 for p, q in zip(pa, pb) if p != q)
def near(pixels, rgb, tol=40):
    return sum(1 for p in pixels if sum(abs(p[i] - rgb[i]) for i in range(3)) <= tol)
found = {"obstacle": near(pb, (0xd6, 0x27, 0x28)), "trajectory": near(pb, (0x1f, 0x77, 0xb4)),
         "contour": near(pb, (0x17, 0xbe, 0xcf))}
print("scene", box, "pixels that differ between t=2 and t=35:", moved, "colours at t=35:", found)
need = {"obstacle": 30, "trajectory": 200, "contour": 100}
bad = [k for k in need if found[k] < need[k]]
if moved < 1000 or bad:
    sys.exit("the scene is not drawn as expected: differing %d, too few pixels of %s" % (moved, bad))
PYEOF

# e2coop view rebuilds the same page from the flight's files.
rm "$work/run/flight.html"
"$e2coop" view "$work/run" >/dev/null
cmp "$work/run/flight.html" "$page" || { echo "e2coop view wrote another page" >&2; exit 1; }
# A Fig. 16 flight's page is under 2 MB.
"$e2coop" run "$here/benchmarks/scenarios/obstacle_in_front.yaml" --planner E2Coop --out "$work/fig16" >/dev/null
size="$(stat -c %s "$work/fig16/flight.html")"
echo "Fig. 16 flight.html: $size bytes"
[ "$size" -lt 2000000 ] || { echo "the Fig. 16 page is $size bytes (limit 2 MB)" >&2; exit 1; }
echo "flight.html check: OK"

# A 3-D flight's page (issue 19): no script error, the altitude profile shown (hidden for 2-D
# flights) and drawn in the members' altitude green.
"$e2coop" run "$here/benchmarks/scenarios/obstacle_in_front_3d.yaml" --planner E2Coop \
  --set swarm.destination_altitude=80 --out "$work/three_d" >/dev/null
page3="$work/three_d/flight.html"
chrome "file://$page3#t=30" --dump-dom >"$work/dom_3d.html" 2>"$work/log_3d.txt"
status="$(grep -o 'data-status="[^"]*"' "$work/dom_3d.html" || echo 'data-status="none"')"
[ "$status" = 'data-status="ok"' ] || { echo "3-D: the page says $status" >&2; cat "$work/log_3d.txt" >&2; exit 1; }
if grep -E "Uncaught|CONSOLE.*(rror|ERROR)" "$work/log_3d.txt"; then
  echo "3-D: a script error on the console" >&2; exit 1
fi
altitude="$(grep -o '<canvas id="altitude"[^>]*>' "$work/dom_3d.html" || true)"
case "$altitude" in
  ""|*display:*none*) echo "3-D: no altitude profile shown: ${altitude:-no canvas}" >&2; exit 1 ;;
esac
if grep -o '<canvas id="altitude"[^>]*>' "$work/dom_35.html" | grep -qv 'display: *none'; then
  echo "2-D: the altitude profile is shown" >&2; exit 1
fi
chrome "file://$page3#t=30" --screenshot="$work/shot_3d.png" >/dev/null 2>&1
"$python" - "$work/shot_3d.png" <<'PYEOF'
import sys
from PIL import Image
pixels = list(Image.open(sys.argv[1]).convert("RGB").getdata())
green = sum(1 for p in pixels if abs(p[0] - 0x2c) + abs(p[1] - 0xa0) + abs(p[2] - 0x2c) <= 40)
print("3-D page: pixels of the altitude green:", green)
if green < 400:
    sys.exit("the altitude profile is not drawn (%d green pixels)" % green)
PYEOF
echo "3-D flight.html check: OK"

# The bench report of Fig. 16 (obstacle in front), two runs per point.
"$e2coop" bench "$here/benchmarks/paper/fig16_front.yaml" --out "$work/bench_run" --runs 2 >/dev/null 2>&1
cp -r "$work/bench_run" "$work/bench"  # opened from a copy, links and all
report="$work/bench/report.html"
[ -s "$report" ] || { echo "no report.html" >&2; exit 1; }
addresses="$(grep -Eo "(https?|wss?|ftp)://[^\"' )]*" "$report" || true)"
if [ -n "$addresses" ]; then
  echo "report.html names a network address: ${addresses%%$'\n'*}" >&2; exit 1
fi
chrome "file://$report" --dump-dom >"$work/report_dom.html" 2>"$work/report_log.txt"
grep -q 'data-status="ok"' "$work/report_dom.html" ||
  { echo "the report says $(grep -o 'data-status="[^"]*"' "$work/report_dom.html")" >&2; exit 1; }
if grep -E "Uncaught|CONSOLE.*(rror|ERROR)" "$work/report_log.txt"; then echo "a script error in the report" >&2; exit 1; fi
plots="$(grep -o 'data-plots="[0-9]*"' "$work/report_dom.html" | grep -o '[0-9]*')"
[ "${plots:-0}" -ge 6 ] || { echo "the report plots ${plots:-0} metrics (expected 6 or more)" >&2; exit 1; }
savings="$(grep -o '[0-9.-]* %' "$work/report_dom.html" | wc -l)"
[ "$savings" -ge 40 ] || { echo "the savings table has $savings figures (expected 2 x 22)" >&2; exit 1; }
chrome "file://$report" --screenshot="$work/report.png" >/dev/null 2>&1
"$python" - "$work/report.png" <<'PYEOF'
import sys
from PIL import Image
pixels = list(Image.open(sys.argv[1]).convert("RGB").getdata())
def near(rgb, tol=40):
    return sum(1 for p in pixels if sum(abs(p[i] - rgb[i]) for i in range(3)) <= tol)
found = {"E2Coop": near((0x1f, 0x77, 0xb4)), "FFPSO-paper": near((0xff, 0x7f, 0x0e)),
         "PPSO-paper": near((0x2c, 0xa0, 0x2c))}
print("report: pixels of each planner's colour:", found)
if min(found.values()) < 500:
    sys.exit("a planner's lines are missing from the report's plots")
PYEOF
links="$(grep -o 'data-links="[0-9]*"' "$work/report_dom.html" | grep -o '[0-9]*')"
[ "${links:-0}" = 33 ] || { echo "the report links ${links:-0} flights (expected 11 points x 3 planners)" >&2; exit 1; }
view="$work/bench/flights/0005_E2Coop/flight.html"
{ chrome "file://$view" --dump-dom >"$work/view_dom.html" 2>/dev/null &&
  grep -q 'data-status="ok"' "$work/view_dom.html"; } ||
  { echo "the view of point 5 does not open" >&2; exit 1; }
echo "report.html check: $plots plots, $savings savings figures, $links flight views: OK"
if [ -n "$keep" ]; then
  mkdir -p "$keep" && cp "$work/shot_2.png" "$work/shot_35.png" "$work/report.png" "$keep/"
fi

