#!/usr/bin/env bash
# screenshot_test.sh - runs the real IDE window under Xvfb: template, Build & Run, Play, then checks a
# root-window screenshot: not blank, and the robot's colour where the simulation says the robot is.
# usage: screenshot_test.sh KOBUKI_STUDIO_BINARY [OUTPUT_PNG]
set -euo pipefail
bin="$1"
out="${2:-}"
source "$(dirname "${BASH_SOURCE[0]}")/xvfb_env.sh"
app_pid=""
cleanup() {
  [ -n "$app_pid" ] && kill "$app_pid" 2>/dev/null && wait "$app_pid" 2>/dev/null || true
  xvfb_cleanup
}
trap cleanup EXIT
fail() { echo "screenshot test FAILED: $*" >&2; exit 1; }
xvfb_start || fail "no X server"

"$bin" --no-session --new-workspace "$tmp/ws" --world "${KS_SCREENSHOT_WORLD:-obstacle-front}" --run \
  --press-play-at 0.5 --probe "$tmp/probe.json" --probe-at 4 --quit-after 30 >"$tmp/app.log" 2>&1 &
app_pid=$!
for _ in $(seq 400); do [ -s "$tmp/probe.json" ] && break; sleep 0.05; done
[ -s "$tmp/probe.json" ] || fail "the IDE wrote no probe within 20 s; its log: $(cat "$tmp/app.log")"
sleep 0.3
/usr/bin/import -display "$DISPLAY" -window root "$tmp/shot.png"
[ -n "$out" ] && cp "$tmp/shot.png" "$out"

val() { python3 -c "import json,sys; print(json.load(open('$tmp/probe.json'))['$1'])"; }
pixel() { /usr/bin/convert "$tmp/shot.png" -format "%[fx:int(255*p{$1,$2}.r)] %[fx:int(255*p{$1,$2}.g)] %[fx:int(255*p{$1,$2}.b)]" info:; }
sx=$(val screen_x); sy=$(val screen_y); radius=$(val radius_px)
want="$(val robot_r) $(val robot_g) $(val robot_b)"
rows=$(val rows); px=$(val pose_x_m); py=$(val pose_y_m)
echo "probe: robot at ($px, $py) m after $rows ticks, drawn at pixel ($sx, $sy), radius $radius px, colour $want"

stddev=$(/usr/bin/convert "$tmp/shot.png" -colorspace Gray -format "%[fx:standard_deviation]" info:)
python3 -c "import sys; sys.exit(0 if $stddev > 0.05 else 1)" || fail "the screenshot is blank (grey-level standard deviation $stddev)"
[ "$rows" -gt 10 ] || fail "the simulation produced only $rows ticks"
got="$(pixel "$sx" "$sy")"
far_x=$(python3 -c "print(int($sx + 2.5 * $radius))")
far="$(pixel "$far_x" "$sy")"
python3 - "$want" "$got" "$far" <<'PY' || fail "the robot is not drawn where the simulation says (want $want at ($sx,$sy), got $got; 2.5 radii away $far)"
import sys
want, got, far = ([int(v) for v in s.split()] for s in sys.argv[1:4])
close = lambda a, b: all(abs(x - y) <= 40 for x, y in zip(a, b))
sys.exit(0 if close(want, got) and not close(want, far) else 1)
PY
echo "screenshot test passed: the robot's colour $got is at its simulated position; elsewhere $far"
