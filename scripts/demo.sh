#!/usr/bin/env bash
# Opens the um2as app on its built-in demo trial (a gait-like motion of the whole body).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/ci-deps.sh
cargo run --release --bin um2as "$@"
