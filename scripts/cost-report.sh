#!/usr/bin/env bash
# What accuracy costs: the bench table and the accuracy–cost frontier plot,
# from criterion's output of benches/peers.rs and a campaign report.
#
#   scripts/cost-report.sh          # full run (about 10 minutes on 2 cores):
#                                   # cargo bench --features peers --bench peers,
#                                   # the default campaign, then writes
#                                   # docs/bench/estimates.json, docs/bench/table.md,
#                                   # docs/frontier.svg
#   scripts/cost-report.sh --ci     # CI: the committed docs/bench/estimates.json and a
#                                   # fresh campaign -> target/ci-frontier.svg; fails if
#                                   # a form of the registry has no point
#
# The bench profile builds with codegen-units = 1 (Cargo.toml): the peers'
# inlining, and so their speed, changes by up to 3x otherwise.
set -euo pipefail
cd "$(dirname "$0")/.."
if [ "${1:-}" = "--ci" ]; then
  # The debug build `cargo test` made: drawing needs no speed, and CI skips
  # a release build of plotters.
  cargo build -q --example cost_report
  report=target/debug/examples/cost_report
  cargo run --release -q -- campaign --out target/cost-campaign > /dev/null
  "$report" --from-summary docs/bench/estimates.json \
    --campaign target/cost-campaign/report.json --svg target/ci-frontier.svg > /dev/null
  exit 0
fi
cargo build --release -q --example cost_report
report=target/release/examples/cost_report
cargo bench --features peers --bench peers
cargo run --release -q -- campaign --out target/cost-campaign > /dev/null
"$report" --criterion target/criterion --campaign target/cost-campaign/report.json \
  --summary docs/bench/estimates.json --table docs/bench/table.md --svg docs/frontier.svg
date -u '+%Y-%m-%d %H:%M UTC' > docs/bench/date.txt
