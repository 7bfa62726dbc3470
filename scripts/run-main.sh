#!/usr/bin/env bash
# Sets everything up and runs the main job: the embedded default pipeline.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
build/bin/mcdt run "${1:-pipelines/two_drones_moving.yaml}"
