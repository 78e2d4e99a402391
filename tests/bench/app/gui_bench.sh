#!/usr/bin/env bash
# gui_bench.sh - prints the IDE's cold start time, frame rate and CPU use at 1x (trail and plots on).
# usage: gui_bench.sh KOBUKI_STUDIO_BINARY [SECONDS]   (runs under a private Xvfb; figures only, no pass/fail)
set -euo pipefail
bin="$1"; seconds="${2:-10}"
source "$(dirname "${BASH_SOURCE[0]}")/../../app/xvfb_env.sh"
trap xvfb_cleanup EXIT
xvfb_start

echo "== cold start (process start to first painted window, 3 runs)"
"$bin" --no-session --new-workspace "$tmp/ws0" --quit-after-first-frame >/dev/null 2>&1 || true  # warm the disk cache once
for i in 1 2 3; do
  t0=$(date +%s%N)
  inproc=$("$bin" --no-session --new-workspace "$tmp/ws$i" --quit-after-first-frame 2>/dev/null | grep start-up || true)
  t1=$(date +%s%N)
  echo "run $i: $(( (t1 - t0) / 1000000 )) ms wall including exit; ${inproc:-no in-process figure}"
done

echo "== running the template at x1 with trail and plots for ${seconds} s (Play pressed at 0.5 s)"
"$bin" --no-session --new-workspace "$tmp/wsrun" --world obstacle-course --run --press-play-at 0.5 \
  --fps-report "$seconds" --quit-after "$(( seconds + 3 ))" 2>/dev/null | grep -E "fps:" || echo "no fps figure (did the run start?)"
echo "(CPU is the IDE process only; the controller runs in its own worker process)"
