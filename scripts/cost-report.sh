#!/usr/bin/env bash
# What accuracy costs: the bench table and the accuracy–cost frontier plot,
# from criterion's output of benches/peers.rs, a campaign report, and the
# peers' accuracy measured on that campaign's cases.
#
#   scripts/cost-report.sh           # full run (22 minutes on 2 cores, build included):
#                                    # cargo bench --features peers --bench peers,
#                                    # the default campaign, the peers run on its
#                                    # cases, then writes docs/bench/estimates.json,
#                                    # docs/bench/table.md, docs/bench/peers.json,
#                                    # docs/frontier.svg
#   scripts/cost-report.sh --picture # no bench: the committed docs/bench/estimates.json,
#                                    # a fresh default campaign and the peers run on its
#                                    # cases -> docs/bench/peers.json, docs/frontier.svg
#   scripts/cost-report.sh --ci      # CI: the committed docs/bench/estimates.json and
#                                    # docs/bench/peers.json and a fresh campaign ->
#                                    # target/ci-frontier.svg; fails if a form of the
#                                    # registry has no point, if peers.json was measured
#                                    # on other cases, or if a label finds no room
#
# The bench profile builds with codegen-units = 1 (Cargo.toml): the peers'
# inlining, and so their speed, changes by up to 3x otherwise.
set -euo pipefail
cd "$(dirname "$0")/.."
# Where cargo builds (CARGO_TARGET_DIR when set, as for a shared target).
target="${CARGO_TARGET_DIR:-target}"
if [ "${1:-}" = "--ci" ]; then
  # The debug build `cargo test` made: drawing needs no speed, and CI skips
  # a release build of plotters.
  cargo build -q --example cost_report
  report="$target/debug/examples/cost_report"
  cargo run --release -q -- campaign --out "$target/cost-campaign" > /dev/null
  "$report" --from-summary docs/bench/estimates.json --peers docs/bench/peers.json \
    --campaign "$target/cost-campaign/report.json" --svg "$target/ci-frontier.svg" > /dev/null
  exit 0
fi
cargo build --release -q --features peers --example cost_report
report="$target/release/examples/cost_report"
if [ "${1:-}" = "--picture" ]; then
  cargo run --release -q -- campaign --out "$target/cost-campaign" > /dev/null
  "$report" --from-summary docs/bench/estimates.json \
    --campaign "$target/cost-campaign/report.json" \
    --measure-peers docs/bench/peers.json --peers docs/bench/peers.json \
    --svg docs/frontier.svg > /dev/null
  exit 0
fi
cargo bench --features peers --bench peers
cargo run --release -q -- campaign --out "$target/cost-campaign" > /dev/null
"$report" --criterion "$target/criterion" --campaign "$target/cost-campaign/report.json" \
  --measure-peers docs/bench/peers.json --peers docs/bench/peers.json \
  --summary docs/bench/estimates.json --table docs/bench/table.md --svg docs/frontier.svg
date -u '+%Y-%m-%d %H:%M UTC' > docs/bench/date.txt
