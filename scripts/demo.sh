#!/usr/bin/env bash
# Installs what rfidslam needs, builds it, and runs the demo: simulate, estimate, evaluate,
# and write out/demo/report.html.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
cmake --preset release
cmake --build --preset release -j "$(nproc)"
build/release/apps/rfidslam/rfidslam demo --out out/demo
echo "report: $(pwd)/out/demo/report.html"
