#!/usr/bin/env bash
# ks.sh - the README's commands: `bash ks.sh start` (install, build, open the IDE or run headless),
# `bash ks.sh test` (install, build, run every test), `bash ks.sh package` (the release build and its
# .deb) and `bash ks.sh test-install` (the package and the autograder recipes on a clean Debian 12
# root; slow). Idempotent; run as root or with sudo.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
cd "$here"
# ccache keys on paths relative to the checkout, so a fresh clone elsewhere reuses the cache.
export CCACHE_BASEDIR="$here"
export CCACHE_NOHASHDIR=1   # debug info keeps relative paths; the cwd must not split the cache

PACKAGES=(qt6-base-dev qt6-base-dev-tools libqscintilla2-qt6-dev libqcustomplot-dev libbox2d-dev libeigen3-dev
  libssh-dev libgtest-dev libgmock-dev ninja-build ccache cmake g++ clang libclang-rt-14-dev
  gcc-arm-linux-gnueabi libc6-dev-armel-cross qemu-user openssh-server openssh-client
  xvfb xauth imagemagick gdb qt6-svg-dev libseccomp-dev pkg-config
  help2man   # man pages from --help (cmake/KsPackage.cmake)
  libgraphviz-dev)   # the statechart auto layout: Graphviz dot through libgvc (editor/ui/chart)
# Only for `test-install`: the clean root (debootstrap), unpacking the Gradescope zip, reading the
# workflow's steps, measuring (GNU time), checking the desktop files.
INSTALL_TEST_PACKAGES=(debootstrap zip unzip python3-yaml time desktop-file-utils appstream)

install_deps() { # install_deps [PACKAGE...] (default: PACKAGES)
  local missing=() want=("$@")
  [ ${#want[@]} -gt 0 ] || want=("${PACKAGES[@]}")
  for p in "${want[@]}"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
  done
  [ ${#missing[@]} -eq 0 ] && return 0
  echo "ks.sh: installing ${missing[*]}"
  local sudo=""
  [ "$(id -u)" -eq 0 ] || sudo="sudo"
  $sudo apt-get update -q
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y --no-install-recommends "${missing[@]}"
}

jobs() { nproc 2>/dev/null || echo 2; }

build() { # build PRESET
  cmake --preset "$1" >/dev/null
  cmake --build --preset "$1" -j "$(jobs)"
}

case "${1:-}" in
  start)
    install_deps
    build dev
    exec ./build/dev/bin/kobuki-studio "${@:2}"
    ;;
  test)
    install_deps
    export CCACHE_DIR="${CCACHE_DIR:-$HOME/.cache/ccache}"
    start=$(date +%s)
    build ci
    ctest --preset ci -j "$(jobs)"
    build asan
    ctest --preset asan -j "$(jobs)"
    echo "ks.sh test: all suites passed in $(( $(date +%s) - start )) s"
    ;;
  package)
    install_deps
    build release
    (cd build/release && cpack -G DEB)
    ls -l build/release/kobuki-studio_*.deb
    ;;
  test-install)
    install_deps
    install_deps "${INSTALL_TEST_PACKAGES[@]}"
    start=$(date +%s)
    [ -n "${KS_DEB:-}" ] || { build release; (cd build/release && cpack -G DEB >/dev/null); }
    deb=${KS_DEB:-$(ls -t build/release/kobuki-studio_*_amd64.deb | head -n 1)}
    bash tests/install/autograder_clean_root_test.sh all
    bash tests/install/package_clean_root_test.sh "$deb"
    echo "ks.sh test-install: all passed in $(( $(date +%s) - start )) s"
    ;;
  *)
    echo "usage: bash ks.sh start|test|package|test-install" >&2
    exit 2
    ;;
esac
