#!/usr/bin/env bash
# Every test of the workspace: unit, property, doc, integration (tests/), binaries, GUI.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/ci-deps.sh
cargo test --workspace
