#!/usr/bin/env bash
# README command (a): install dependencies, build in Release, run the main job.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
"$root/scripts/install-deps.sh"
"$root/scripts/build.sh" build
"$root/scripts/run-planets.sh"
