#!/usr/bin/env bash
# How the thresholds were chosen: renders a case with other sampler seeds and
# compares each render with the committed references through the case's own
# thresholds, as run_case.sh does. An unbiased render with a different seed is
# what a harmless change to the sampler looks like, so every seed should pass;
# the noise-aware test should fail about alpha of them (it is calibrated so),
# and a threshold line that fails more often is too tight.
#
#   measure_noise.sh SMEAR CASE_DIR REFERENCE_DIR [SEEDS...]   (default seeds 201..216)
#
# Prints, per seed and comparison: the smear diff exit code, and for the
# noise-aware comparisons the smallest p-value against its Sidak level and
# the family-wise p-value 1 - (1 - min_p)^tests (uniform on [0, 1] if the
# renderer's variance were exact; a comparison fails when it is below alpha);
# for the others the largest error and the share of pixels over the fail
# threshold. Then, per noise-aware comparison, the smallest p-value P over the
# N seeds and the alpha whose Sidak level is P * N / 1000: the smallest of N
# draws estimates the 1/N quantile of the minimum p-value, and extrapolating
# linearly, a render that is only re-seeded then fails about 1 run in 1000
# (capped at 0.5, the largest alpha smear diff takes).
# Writes nothing but a scratch folder under ${TMPDIR:-/tmp}.
set -uo pipefail
[ $# -ge 3 ] || { echo "usage: measure_noise.sh SMEAR CASE_DIR REFERENCE_DIR [SEEDS...]" >&2; exit 2; }
smear=$1 case_dir=${2%/} reference_dir=${3%/}
shift 3
seeds=("$@")
[ ${#seeds[@]} -gt 0 ] || mapfile -t seeds < <(seq 201 216)
here=$(cd "$(dirname "$0")" && pwd)
scratch=$(mktemp -d "${TMPDIR:-/tmp}/smear-noise.XXXXXX")
trap 'rm -rf "$scratch"' EXIT
name=$(basename "$case_dir")

fails=0 runs=0
for seed in "${seeds[@]}"; do
  SMEAR_RENDER_EXTRA_ARGS="--seed $seed" bash "$here/run_case.sh" "$smear" "$case_dir" \
    "$reference_dir" "$scratch/work" >/dev/null 2>&1
  for txt in "$scratch"/work/*.txt; do
    comparison=$(basename "$txt" .txt)
    code=$(cat "${txt%.txt}.code")
    runs=$((runs + 1))
    [ "$code" -ge 2 ] && fails=$((fails + 1))
    noise=$(grep -m1 'noise-aware:' "$txt")
    if [ -n "$noise" ]; then
      min_p=$(sed -n 's/.*min p \([^ ]*\) .*/\1/p' <<<"$noise")
      tests=$(sed -n 's/.*variance [^,]*, \([0-9]*\) pixel + \([0-9]*\) mean tests.*/\1 \2/p' <<<"$noise")
      level=$(sed -n 's/.*Sidak level \([^ ]*\) .*/\1/p' <<<"$noise")
      family=$(awk -v p="$min_p" -v t="$tests" 'BEGIN { split(t, n, " "); m = n[1] + n[2];
        printf "%.3g", 1 - exp(m * log(1 - p)) }')
      printf '%s seed %-4s %-18s exit %s  min p %-10s level %-10s family-wise p %s\n' \
        "$name" "$seed" "$comparison" "$code" "$min_p" "$level" "$family"
      echo "$comparison $min_p $tests" >>"$scratch/minima"
    else
      worst=$(grep -m1 '^  all ' "$txt" | awk '{ print $5 }')
      over=$(sed -n 's/.*over fail: \([0-9]*\) pixels (\([^)]*\)).*/\1 (\2)/p' "$txt" | head -n 1)
      printf '%s seed %-4s %-18s exit %s  max error %-10s pixels over fail %s\n' \
        "$name" "$seed" "$comparison" "$code" "$worst" "$over"
    fi
  done
done
echo "$name: $fails of $runs comparisons failed over ${#seeds[@]} seeds"
[ -f "$scratch/minima" ] && awk -v seeds=${#seeds[@]} '
  { key = $1; p = $2 + 0; m[key] = $3 + $4
    if (!(key in low) || p < low[key]) low[key] = p }
  END {
    for (key in low) {
      level = low[key] * seeds / 1000
      alpha = 1 - exp(m[key] * log(1 - level))
      if (alpha > 0.5) alpha = 0.5
      printf "  %-18s smallest min p %-10.3g over %d seeds, %d tests: alpha %.3g\n", key, low[key], seeds, m[key], alpha
    }
  }' "$scratch/minima" | sort
