#!/usr/bin/env bash
# Draws the teaching figures shown in README.md and docs/figures.md into
# docs/figures/ (PNG at 96 dpi: a 960 pt figure is 1280 px wide). The two
# rendered ones take a minute or two on two cores.
#
#   scripts/make_figures.sh                       # builds build/release/bin/smear first
#   SMEAR=build/lead/bin/smear scripts/make_figures.sh
set -euo pipefail
cd "$(dirname "$0")/.."

smear=${SMEAR:-}
if [[ -z "$smear" ]]; then
  cmake --preset release -DSMEAR_BUILD_TESTS=OFF -DSMEAR_BUILD_BENCHMARKS=OFF
  cmake --build --preset release -j "$(nproc)" --target smear
  smear=build/release/bin/smear
fi
out=docs/figures
mkdir -p "$out"

"$smear" figure arclength scenes/flyer.toml --object dart --dpi 96 --out "$out/arclength.png"
"$smear" figure slerp scenes/spinning_top.toml --object top --dpi 96 --out "$out/slerp.png"
# Five instants of a 0.3 s exposure of the demo, beside that exposure blurred:
# the top's stripes average to pink, the dart to a streak, the cube to a smear.
"$smear" figure strobe scenes/demo.toml --span 0.35:0.65 --instants 5 \
  --render-width 400 --spp 16 --dpi 96 --out "$out/strobe.png"
"$smear" figure motion scenes/spinning_top.toml --frame 6 --render-width 400 --spp 16 \
  --grid 12 --dpi 96 --out "$out/motion.png"
