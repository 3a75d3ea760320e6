#!/usr/bin/env bash
# Proves the render suite bites: renders deliberately wrong versions of real
# cases and checks that run_case.sh, comparing them with the committed
# references at the committed thresholds, fails them with smear diff's exit
# code 2, and that the noise-aware colour comparison is among those that
# fail (not only the exact AOV comparison); while the same cases rendered
# correctly pass.
#
#   bite_test.sh SMEAR CASES_DIR REFERENCE_ROOT WORK_DIR
#
# Every render here uses another sampler seed than the references (BITE_SEED),
# so a pass means "the same picture under independent noise" and a failure
# cannot come from comparing identical noise. On copies of case folders:
#   timing, unperturbed   must pass (exit 0)
#   timing, shutter shift every key moved later by 10 % of the shutter
#                         interval: the same as opening and closing the
#                         shutter 10 % early. Must fail (exit 2).
#   spin, unperturbed     must pass (exit 0)
#   spin, long arc        the turner's quarter turn replaced by the long way
#                         round: a key inserted half-way at -135 degrees, so
#                         it turns 270 degrees clockwise to the same end pose
#                         instead of 90 anticlockwise (what a slerp that
#                         flips onto the long arc draws; slerp itself always
#                         takes the short one). Must fail (exit 2).
# Skipped (exit 77) under SMEAR_UPDATE_REFERENCES=1, when references change.
set -uo pipefail
[ $# -eq 4 ] || { echo "usage: bite_test.sh SMEAR CASES_DIR REFERENCE_ROOT WORK_DIR" >&2; exit 1; }
smear=$1 cases_dir=${2%/} reference_root=${3%/} work_dir=${4%/}
if [ "${SMEAR_UPDATE_REFERENCES:-0}" = 1 ]; then
  echo "bite test skipped while references are being regenerated"
  exit 77
fi
seed=${BITE_SEED:-4242}

rm -rf "$work_dir"
mkdir -p "$work_dir/cases"
# Case folders refer to ../meshes: copy that too.
cp -r "$cases_dir/meshes" "$work_dir/cases/"

failed=0
# check LABEL CASE EXPECTED_EXIT: runs the copy cases/LABEL of CASE against
# CASE's references. A failure must include a colour comparison.
check() {
  local label=$1 case_name=$2 expected=$3 code status
  SMEAR_RENDER_EXTRA_ARGS="--seed $seed" bash "$cases_dir/run_case.sh" "$smear" \
    "$work_dir/cases/$label" "$reference_root/$case_name" "$work_dir/$label" \
    >"$work_dir/$label.log" 2>&1
  code=$?
  status=$(cat "$work_dir/$label/status" 2>/dev/null)
  if [ "$code" -eq "$expected" ] && { [ "$code" -eq 0 ] || [[ $status == *" color"* ]]; }; then
    echo "ok   $label: exit $code as expected ($status)"
  else
    echo "FAIL $label: run_case.sh exit $code ($status); expected $expected$(
      [ "$expected" -eq 0 ] || echo ", with a colour comparison failing"); output:"
    sed 's/^/  | /' "$work_dir/$label.log"
    failed=1
  fi
}

copy_case() {  # copy_case CASE LABEL: prints the copy's scene file
  mkdir -p "$work_dir/cases/$2"
  cp "$cases_dir/$1"/* "$work_dir/cases/$2/"
  echo "$work_dir/cases/$2/scene.toml"
}

# Moves every key later by FRACTION of the shutter interval: `frame = F` keys
# by FRACTION * shutter frames, `time = T` keys by that over fps.
shift_keys() {  # shift_keys SCENE FRACTION
  awk -v fraction="$2" '
    /^[[:space:]]*fps[[:space:]]*=/ { fps = $3 }
    /^[[:space:]]*shutter[[:space:]]*=/ { shutter = $3 }
    { lines[NR] = $0 }
    END {
      if (fps == "" || shutter == "") { print "shift_keys: no fps or shutter" > "/dev/stderr"; exit 1 }
      delta = fraction * shutter
      for (i = 1; i <= NR; ++i) {
        line = lines[i]
        if (match(line, /^[[:space:]]*(frame|time)[[:space:]]*=[[:space:]]*[-+0-9.eE]+[[:space:]]*(#.*)?$/)) {
          split(line, kv, "=")
          value = kv[2] + (kv[1] ~ /frame/ ? delta : delta / fps)
          sub(/=.*/, sprintf("= %.10g", value), line)
          shifted++
        }
        print line
      }
      if (shifted == 0) { print "shift_keys: no keys" > "/dev/stderr"; exit 1 }
    }' "$1" >"$1.new" && mv "$1.new" "$1"
}

# Inserts a key before the turner's second key (frame 6.25): half-way in time,
# rotated -135 degrees about Y, so the turn runs 0 -> -135 -> -270 (= +90).
long_arc() {  # long_arc SCENE
  awk '
    /^\[\[object\]\]/ { in_turner = 0 }
    /^name = "turner"/ { in_turner = 1 }
    in_turner && /^[[:space:]]*\[\[object\.key\]\]/ && ++keys == 2 {
      print "  [[object.key]]"
      print "  frame = 6"
      print "  position = [1.1, 0.3, 0]"
      print "  rotation = { axis = [0, 1, 0], angle_deg = -135 }"
      inserted = 1
    }
    { print }
    END { if (!inserted) { print "long_arc: the turner has no second key" > "/dev/stderr"; exit 1 } }
  ' "$1" >"$1.new" && mv "$1.new" "$1"
}

copy_case timing timing_unperturbed >/dev/null
shifted=$(copy_case timing timing_shutter_shift)
shift_keys "$shifted" 0.1 || exit 1
copy_case spin spin_unperturbed >/dev/null
long=$(copy_case spin spin_long_arc)
long_arc "$long" || exit 1
# The perturbations really are in the copies.
echo "shutter shift: $(diff "$cases_dir/timing/scene.toml" "$shifted" | grep -c '^>') key lines moved"
echo "long arc: $(diff "$cases_dir/spin/scene.toml" "$long" | grep -c '^>') lines inserted"

check timing_unperturbed timing 0
check timing_shutter_shift timing 2
check spin_unperturbed spin 0
check spin_long_arc spin 2
exit $failed
