#!/usr/bin/env bash
# gui_bench.sh - prints the IDE's cold start time, frame rate and CPU use at 1x (trail and plots on).
# usage: gui_bench.sh KOBUKI_STUDIO_BINARY [SECONDS]   (runs under a private Xvfb; figures only, no pass/fail)
set -euo pipefail
bin="$1"; seconds="${2:-10}"
tmp="$(mktemp -d)"; xvfb_pid=""
cleanup() { [ -n "$xvfb_pid" ] && kill "$xvfb_pid" 2>/dev/null; wait 2>/dev/null || true; rm -rf "$tmp"; }
trap cleanup EXIT
export HOME="$tmp/home" XDG_CONFIG_HOME="$tmp/config" XDG_RUNTIME_DIR="$tmp/run"
mkdir -p "$HOME" "$XDG_CONFIG_HOME" "$XDG_RUNTIME_DIR" && chmod 700 "$XDG_RUNTIME_DIR"
unset QT_QPA_PLATFORM
Xvfb -displayfd 3 -screen 0 1440x900x24 -nolisten tcp 3>"$tmp/display" 2>/dev/null &
xvfb_pid=$!
for _ in $(seq 100); do [ -s "$tmp/display" ] && break; sleep 0.05; done
export DISPLAY=":$(head -n1 "$tmp/display")"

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
