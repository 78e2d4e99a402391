#!/usr/bin/env bash
# setup.sh - Gradescope autograder image setup for Kobuki Studio (runs once, as root, Ubuntu base).
# Zip this folder with run_autograder and a copy of the Kobuki Studio sources as kobuki-studio/
# (or change KS_SRC), and upload it as the autograder of a "Programming Assignment".
set -euo pipefail
KS_SRC=${KS_SRC:-/autograder/source/kobuki-studio}

apt-get update
DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends \
  build-essential cmake ninja-build libbox2d-dev libeigen3-dev libgtest-dev libgmock-dev ca-certificates

# Headless build: no Qt, no tests; the grader needs only the CLI, the worker and the resources.
cmake -S "$KS_SRC" -B /opt/kobuki-studio-build -G Ninja \
  -DCMAKE_BUILD_TYPE=Release -DKS_BUILD_GUI=OFF -DKS_BUILD_TESTS=OFF -DKS_BUILD_ARM=OFF
cmake --build /opt/kobuki-studio-build
ln -sf /opt/kobuki-studio-build/bin/kobuki-studio /usr/local/bin/kobuki-studio
kobuki-studio --version
