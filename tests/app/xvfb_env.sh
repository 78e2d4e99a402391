# xvfb_env.sh - sourced by the GUI scripts: private HOME/XDG dirs and an Xvfb on a free display.
# Sets $tmp (removed on exit) and DISPLAY; call xvfb_start first. Kills only the Xvfb it started.
tmp="$(mktemp -d)"
xvfb_pid=""
xvfb_cleanup() {
  [ -n "$xvfb_pid" ] && kill "$xvfb_pid" 2>/dev/null && wait "$xvfb_pid" 2>/dev/null || true
  rm -rf "$tmp"
}
xvfb_start() {
  export HOME="$tmp/home" XDG_CONFIG_HOME="$tmp/config" XDG_RUNTIME_DIR="$tmp/run"
  mkdir -p "$HOME" "$XDG_CONFIG_HOME" "$XDG_RUNTIME_DIR" && chmod 700 "$XDG_RUNTIME_DIR"
  unset QT_QPA_PLATFORM
  # -displayfd picks a free display number and writes it to fd 3.
  Xvfb -displayfd 3 -screen 0 1440x900x24 -nolisten tcp 3>"$tmp/display" 2>"$tmp/xvfb.log" &
  xvfb_pid=$!
  for _ in $(seq 100); do [ -s "$tmp/display" ] && break; sleep 0.05; done
  [ -s "$tmp/display" ] || { echo "Xvfb did not start: $(cat "$tmp/xvfb.log")" >&2; return 1; }
  export DISPLAY=":$(head -n1 "$tmp/display")"
}
