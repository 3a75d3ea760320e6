#!/usr/bin/env bash
# Writes REPORT_DIR/index.html from the case folders run_case.sh left in
# CASES_DIR: for every case and frame the new render, the reference and the
# heatmap of each comparison side by side, with smear diff's report beneath;
# failed cases first. Colour is shown with the sRGB transfer at exposure 0.
#   make_report.sh CASES_DIR REPORT_DIR
set -uo pipefail
[ $# -eq 2 ] || { echo "usage: make_report.sh CASES_DIR REPORT_DIR" >&2; exit 1; }
cases_dir=${1%/} report_dir=${2%/}
rm -rf "$report_dir"
mkdir -p "$report_dir/img"

# to_png EXR PNG [EXR PNG ...]: display PNGs of the colour channels, in one
# oiiotool run (each start-up costs ~0.4 s of CPU); missing EXRs are skipped.
to_png() {
  local commands=()
  while [ $# -ge 2 ]; do
    [ -f "$1" ] && commands+=(-i "$1" --ch "R,G,B" --colorconvert linear sRGB -d uint8 -o "$2")
    shift 2
  done
  [ ${#commands[@]} -eq 0 ] || oiiotool --nosoftwareattrib "${commands[@]}" >/dev/null 2>&1
}
escape() { sed -e 's/&/\&amp;/g' -e 's/</\&lt;/g' -e 's/>/\&gt;/g' "$@"; }
# A PNG's width: the big-endian 32-bit number at byte 16 (IHDR).
png_width() { od -An -tu1 -j16 -N4 "$1" | awk '{ print (($1 * 256 + $2) * 256 + $3) * 256 + $4 }'; }
# Shown at twice their size, pixels kept square.
img() {  # img FILE ALT
  if [ -f "$report_dir/img/$1" ]; then
    echo "<img src=\"img/$1\" alt=\"$2\" width=\"$((2 * $(png_width "$report_dir/img/$1")))\">"
  else
    echo "<span class=missing>no $2</span>"
  fi
}

shopt -s nullglob
# Every PNG first, in one oiiotool run.
conversions=()
for work in "$cases_dir"/*/; do
  work=${work%/}
  for new in "$work"/new/*.exr; do
    frame=$(basename "$new" .exr)
    conversions+=("$new" "$report_dir/img/$(basename "$work").$frame.new.png"
      "$work/reference/$frame.exr" "$report_dir/img/$(basename "$work").$frame.ref.png")
  done
done
to_png "${conversions[@]}"

rows_fail="" rows_pass="" summary="" total=0 failed=0
for work in "$cases_dir"/*/; do
  work=${work%/}
  name=$(basename "$work")
  status=$(cat "$work/status" 2>/dev/null || echo "NOT RUN (no status: killed or timed out?)")
  when=$(date -r "$work" '+%Y-%m-%d %H:%M:%S' 2>/dev/null)
  total=$((total + 1))
  ok=0
  [ "$status" = PASS ] || [ "$status" = UPDATED ] && ok=1
  [ $ok = 1 ] || failed=$((failed + 1))
  class=$([ $ok = 1 ] && echo pass || echo fail)
  summary+="<tr class=$class><td><a href=\"#$name\">$name</a></td><td>$(escape <<<"$status")</td><td>$when</td></tr>"
  row="<tr class=$class id=\"$name\"><th colspan=3>$name: $(escape <<<"$status") <small>($when)</small></th></tr>"
  frames=("$work"/new/*.exr)
  if [ ${#frames[@]} -eq 0 ]; then
    row+="<tr><td colspan=3>no frames rendered; see $(escape <<<"$work")/render.log</td></tr>"
  fi
  for new in "${frames[@]}"; do
    frame=$(basename "$new" .exr)
    row+="<tr><td>$frame new<br>$(img "$name.$frame.new.png" render)</td>"
    row+="<td>reference<br>$(img "$name.$frame.ref.png" reference)</td><td>"
    for txt in "$work/$frame".*.txt; do
      label=${txt#"$work/$frame."}
      label=${label%.txt}
      code=$(cat "$work/$frame.$label.code" 2>/dev/null || echo "?")
      [ -f "$work/$frame.$label.heatmap.png" ] && cp "$work/$frame.$label.heatmap.png" "$report_dir/img/$name.$frame.$label.heat.png"
      case $code in 0) verdict=pass ;; 1) verdict=warn ;; *) verdict="FAIL (exit $code)" ;; esac
      row+="<div class=cmp>$label: <b>$verdict</b><br>$(img "$name.$frame.$label.heat.png" "$label heatmap")"
      row+="<details$([ "$code" = 0 ] || echo ' open')><summary>smear diff report</summary><pre>$(escape "$txt")</pre></details></div>"
    done
    row+="</td></tr>"
  done
  if [ $ok = 1 ]; then rows_pass+="$row"; else rows_fail+="$row"; fi
done
shopt -u nullglob

cat >"$report_dir/index.html" <<HTML
<!doctype html><meta charset="utf-8"><title>smear render report</title>
<style>
body{font-family:sans-serif;margin:1em}td,th{vertical-align:top;padding:4px;text-align:left}
img{image-rendering:pixelated;display:block}pre{font-size:11px}.cmp{display:inline-block;margin-right:1em}
tr.fail th,tr.fail td:first-child{color:#b00}.missing{color:#888}
</style>
<h1>smear render regression: $failed of $total cases failed</h1>
<p>Written $(date '+%Y-%m-%d %H:%M:%S') from $(escape <<<"$cases_dir"). Heatmaps show each pixel's
largest error over the compared channels (see docs/diff.md); the case folders keep the EXRs.</p>
<table><tr><th>case</th><th>status</th><th>run</th></tr>$summary</table>
<table>$rows_fail$rows_pass</table>
HTML
echo "render report: $report_dir/index.html ($failed of $total cases failed)"
