#!/usr/bin/env bash
# take_deploy_screenshots.sh - regenerates docs/images/deploy_*.png (offscreen) from the Deploy dock's tests.
# usage: take_deploy_screenshots.sh BUILD_DIR [OUTPUT_DIR]   (default output: docs/images)
set -euo pipefail
build="$1"; src="$(cd "$(dirname "${BASH_SOURCE[0]}")/../../.." && pwd)"; out="${2:-$src/docs/images}"
tmp="$(mktemp -d)"; trap 'rm -rf "$tmp"' EXIT
KS_RESOURCES_DIR="$src/resources" KS_DEPLOY_SCREENSHOTS="$tmp" QT_QPA_PLATFORM=offscreen \
  "$build/tests/app/deploy/test_app_deploy" --gtest_filter='*Streams*:*VirtualKobukiButton*'
cp "$tmp/deploy_running.png" "$out/deploy_running.png"
cp "$tmp/deploy_running_panel.png" "$out/deploy_panel.png"
cp "$tmp/deploy_virtual_kobuki_panel.png" "$out/deploy_virtual_kobuki.png"
ls -l "$out"/deploy_*.png
