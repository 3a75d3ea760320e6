#!/usr/bin/env bash
# One render regression case: render the case's scene, compare every frame with
# reference_images/<case>/ through `smear diff` at the thresholds written beside
# the case, and keep everything a person needs to look at a failure.
#
#   run_case.sh SMEAR CASE_DIR REFERENCE_DIR WORK_DIR
#
# The case folder holds (see tests/render/README.md):
#   scene.toml   the scene
#   render_args  one `smear render` invocation per line (e.g. `--frame 6`); each
#                renders into WORK_DIR/new/frame.####.exr, always with --variance
#   thresholds   one comparison per line, `LABEL: smear diff options`; every
#                frame is compared once per line and must pass every line.
#                `--pool K` among the options (run_case.sh's, not smear
#                diff's) compares K x K-pixel block means of R, G, B (K = 1:
#                the pixels) with their variance floored: see pool_images.
# Lines starting with # are comments; blank lines are ignored.
#
# Environment:
#   SMEAR_UPDATE_REFERENCES=1  write the new frames into REFERENCE_DIR instead
#                              of comparing: the one way references change.
#   SMEAR_RENDER_EXTRA_ARGS    appended to every render (the bite test and
#                              measure_noise.sh use it for --seed); refused
#                              together with SMEAR_UPDATE_REFERENCES.
#
# Exit status: 0 when every comparison passes (a smear diff warning, exit 1,
# is printed and passes); otherwise the worst smear diff exit code (2 fail,
# 3 size or channel mismatch, 4 file error, e.g. a missing reference frame);
# 10 when the case is malformed or the render fails.
# WORK_DIR keeps new/ (the render), reference/ (copies of the references) and,
# per frame and comparison, the report (.txt), heatmap (.png) and absolute
# difference (.diff.exr); WORK_DIR/status says PASS, FAIL ... or UPDATED.
set -uo pipefail

if [ $# -ne 4 ]; then
  echo "usage: run_case.sh SMEAR CASE_DIR REFERENCE_DIR WORK_DIR" >&2
  exit 10
fi
smear=$1 case_dir=${2%/} reference_dir=${3%/} work_dir=${4%/}
name=$(basename "$case_dir")

rm -rf "$work_dir"
mkdir -p "$work_dir/new" "$work_dir/reference"

malformed() {
  echo "$name: $*" >&2
  echo "FAIL case" >"$work_dir/status"
  exit 10
}

# Non-comment, non-blank lines of a case file, leading blanks removed.
case_lines() { sed -e 's/^[[:space:]]*//' -e '/^#/d' -e '/^$/d' "$1"; }

[ -f "$case_dir/scene.toml" ] || malformed "no scene.toml in $case_dir"
for file in render_args thresholds; do
  [ -f "$case_dir/$file" ] || malformed "$case_dir/$file is missing"
  [ -n "$(case_lines "$case_dir/$file")" ] || malformed "$case_dir/$file has no lines besides comments"
done
mapfile -t render_lines < <(case_lines "$case_dir/render_args")
mapfile -t threshold_lines < <(case_lines "$case_dir/thresholds")
labels=()
for line in "${threshold_lines[@]}"; do
  label=${line%%:*}
  [[ $line == *:* && $label =~ ^[A-Za-z0-9_-]+$ ]] ||
    malformed "$case_dir/thresholds: \"$line\" is not LABEL: smear diff options"
  labels+=("$label")
done

updating=${SMEAR_UPDATE_REFERENCES:-0}
extra_args=${SMEAR_RENDER_EXTRA_ARGS:-}
if [ "$updating" = 1 ] && [ -n "$extra_args" ]; then
  malformed "SMEAR_RENDER_EXTRA_ARGS=\"$extra_args\" with SMEAR_UPDATE_REFERENCES=1 would store a render that is not the case's"
fi

# `smear render --quiet` (no progress output) where this smear has it: an
# older smear rejects the option (CLI11 exits 105-109 naming it), and then
# the render runs again without it. Cheaper than asking `--help` every time:
# each smear start-up costs about 0.4 s of CPU.
quiet=(--quiet)
render() {  # render ARGS...: one `smear render` of the case into new/
  # shellcheck disable=SC2086  # the lines are option lists, split on purpose
  "$smear" render "$case_dir/scene.toml" --out "$work_dir/new/frame.####.exr" --variance \
    "${quiet[@]}" $1 $extra_args >"$work_dir/render.last.log" 2>&1
  local code=$?
  if [ ${#quiet[@]} -gt 0 ] && [ $code -ge 105 ] && [ $code -le 109 ] &&
      grep -q -- '--quiet' "$work_dir/render.last.log"; then
    quiet=()
    render "$1"
    return
  fi
  cat "$work_dir/render.last.log" >>"$work_dir/render.log"
  return $code
}
for args in "${render_lines[@]}"; do
  if ! render "$args"; then
    echo "$name: smear render $args $extra_args failed:" >&2
    cat "$work_dir/render.log" >&2
    echo "FAIL render" >"$work_dir/status"
    exit 10
  fi
done
rm -f "$work_dir/render.last.log"
shopt -s nullglob
frames=("$work_dir"/new/*.exr)
shopt -u nullglob
[ ${#frames[@]} -gt 0 ] || malformed "render_args rendered no frames into $work_dir/new"

if [ "$updating" = 1 ]; then
  mkdir -p "$reference_dir"
  rm -f "$reference_dir"/*.exr
  cp "${frames[@]}" "$reference_dir"/
  echo "$name: ${#frames[@]} reference frame(s) written to $reference_dir"
  echo "UPDATED" >"$work_dir/status"
  exit 0
fi

worst=0
failures=()
# A reference frame the render did not produce fails, as a frame missing from
# one side does in `smear diff refdir/ testdir/` (exit 2).
shopt -s nullglob
for ref in "$reference_dir"/*.exr; do
  if [ ! -f "$work_dir/new/$(basename "$ref")" ]; then
    echo "$name: reference $(basename "$ref") was not rendered (render_args changed? regenerate the references)" >&2
    worst=2
    failures+=("$(basename "$ref" .exr) not-rendered")
  fi
done
shopt -u nullglob

# pool_images K IN OUT [K IN OUT ...]: writes each IN's K x K-pixel block
# means of R, G, B with the variance of each block mean, mean(C.variance) / K^2
# (pixels are independent: smear's pixel filter is a box), as 32-bit float;
# K = 1 keeps the pixels. Rows and columns beyond a multiple of K are left
# out; OIIO's box filter at an integer ratio averages each block exactly.
# Noiseless values (a block that saw only sky) are left to smear diff, which
# adds its storage precision to every variance (docs/diff.md).
# One oiiotool run for everything: each start-up costs ~0.4 s of CPU.
pool_images() {
  local commands=() block k
  while [ $# -ge 3 ]; do
    k=$1 block=()
    if [ "$k" -gt 1 ]; then
      block=(--cut "{TOP.width//$k*$k}x{TOP.height//$k*$k}+0+0"
        --resize:filter=box "{TOP.width//$k}x{TOP.height//$k}")
    fi
    commands+=(-i "$2" --ch "R,G,B" "${block[@]}"
      -i "$2" --ch "R.variance,G.variance,B.variance" "${block[@]}"
      --mulc "$(awk -v k="$k" 'BEGIN { printf "%.17g", 1 / (k * k) }')"
      --chappend -d float -o "$3")
    shift 3
  done
  [ ${#commands[@]} -eq 0 ] || oiiotool --nosoftwareattrib "${commands[@]}" >/dev/null
}

# Each comparison's smear diff options and block size (0: no pooling).
options_of=() pool_of=()
for line in "${threshold_lines[@]}"; do
  options=" ${line#*:} " k=0
  if [[ $options =~ \ --pool\ +([0-9]+)\  ]]; then
    k=${BASH_REMATCH[1]}
    options=${options/"${BASH_REMATCH[0]}"/ }
    [ "$k" -ge 1 ] || malformed "$case_dir/thresholds: --pool needs a block size of at least 1"
  fi
  options_of+=("$options")
  pool_of+=("$k")
done

for new in "${frames[@]}"; do
  frame=$(basename "$new" .exr)
  ref="$reference_dir/$frame.exr"
  [ -f "$ref" ] && cp "$ref" "$work_dir/reference/"
  # Pooled images of this frame, one per block size: pooled/frame.K.{new,ref}.exr.
  jobs=()
  for k in $(printf '%s\n' "${pool_of[@]}" | sort -un); do
    [ "$k" -gt 0 ] || continue
    jobs+=("$k" "$new" "$work_dir/pooled/$frame.$k.new.exr")
    [ -f "$ref" ] && jobs+=("$k" "$ref" "$work_dir/pooled/$frame.$k.ref.exr")
  done
  if [ ${#jobs[@]} -gt 0 ]; then
    mkdir -p "$work_dir/pooled"
    pool_images "${jobs[@]}" || malformed "oiiotool cannot pool $new and $ref"
  fi
  for i in "${!threshold_lines[@]}"; do
    label=${labels[$i]} options=${options_of[$i]} k=${pool_of[$i]}
    out="$work_dir/$frame.$label"
    diff_ref=$ref diff_new=$new
    if [ "$k" -gt 0 ]; then
      diff_new="$work_dir/pooled/$frame.$k.new.exr"
      [ -f "$ref" ] && diff_ref="$work_dir/pooled/$frame.$k.ref.exr"
    fi
    # shellcheck disable=SC2086  # the options are a list, split on purpose
    "$smear" diff "$diff_ref" "$diff_new" $options --heatmap "$out.heatmap.png" \
      --diff-image "$out.diff.exr" >"$out.txt" 2>&1
    code=$?
    echo "$code" >"$out.code"
    [ $code -eq 1 ] && echo "$name: $frame $label: warning (smear diff exit 1), see $out.txt" >&2
    if [ $code -ge 2 ]; then
      [ $code -gt $worst ] && worst=$code
      failures+=("$frame $label")
      echo "$name: $frame fails comparison \"$label\" (smear diff exit $code):" >&2
      sed 's/^/  | /' "$out.txt" >&2
      echo "  new render: $new" >&2
      echo "  reference:  $ref" >&2
      [ "$k" -gt 0 ] && echo "  compared ($k x $k-pixel blocks, floored variance): $diff_new, $diff_ref" >&2
      echo "  heatmap:    $out.heatmap.png" >&2
      echo "  difference: $out.diff.exr" >&2
      [ -f "$ref" ] || echo "  no reference: SMEAR_UPDATE_REFERENCES=1 ctest -R '^render_case_$name\$' writes it" >&2
    fi
  done
done

if [ $worst -eq 0 ]; then
  echo "PASS" >"$work_dir/status"
  echo "$name: ${#frames[@]} frame(s) x ${#threshold_lines[@]} comparison(s) pass"
else
  echo "FAIL ${failures[*]}" >"$work_dir/status"
  echo "$name: FAILED (${failures[*]}); everything is kept in $work_dir" >&2
fi
exit $worst
