#!/usr/bin/env bash
# Writes sky.exr, the 64 x 32 lat-long map of the materials case: a blue-to-
# haze sky over a dark ground, a bright 8-unit "window" (the key light the
# metal and glass spheres reflect) and a green strip on the horizon, so that
# a reflection or refraction that looks the wrong way is plain to see.
set -euo pipefail
cd "$(dirname "$0")"
oiiotool --pattern fill:top=0.25,0.45,1.0:bottom=0.9,0.8,0.6 64x16 3 \
  --pattern fill:top=0.35,0.3,0.25:bottom=0.05,0.05,0.05 64x16 3 --mosaic 1x2 \
  --box:color=8,7,6:fill=1 40,4,46,9 --box:color=0.1,0.9,0.2:fill=1 8,12,20,15 \
  --nosoftwareattrib -d half -o sky.exr
