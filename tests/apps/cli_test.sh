#!/usr/bin/env bash
# End-to-end checks of the rfidslam tool: cli_test.sh RFIDSLAM CASE.
# Exit 0 = pass, 77 = skipped (ctest SKIP_RETURN_CODE), anything else = fail.
set -u
rfidslam=$1
case_name=$2
tmp=$(mktemp -d "${TMPDIR:-/tmp}/rfidslam-app-test.XXXXXX")
trap 'rm -rf "$tmp"' EXIT

fail() { echo "FAIL: $*" >&2; exit 1; }

# A 4 m x 3 m map (0.1 m cells): a P2 PGM with a black border and a map_server YAML.
write_map() {
  local w=40 h=30
  {
    echo "P2"; echo "$w $h"; echo 255
    for ((y = 0; y < h; ++y)); do
      row=""
      for ((x = 0; x < w; ++x)); do
        if ((x == 0 || y == 0 || x == w - 1 || y == h - 1)); then row+="0 "; else row+="254 "; fi
      done
      echo "$row"
    done
  } > "$tmp/map.pgm"
  cat > "$tmp/map.yaml" <<YAML
image: map.pgm
resolution: 0.1
origin: [0.0, 0.0, 0.0]
negate: 0
occupied_thresh: 0.65
free_thresh: 0.196
YAML
  printf '# t x y z qx qy qz qw\n0 0.5 0.5 0 0 0 0 1\n1 3.5 0.5 0 0 0 0 1\n2 3.5 2.5 0 0 0 0.7071067811865476 0.7071067811865476\n' \
    > "$tmp/truth.tum"
}

case "$case_name" in
  version)
    out=$("$rfidslam" --version) || fail "--version exited $?"
    [[ $out =~ ^rfidslam\ [0-9]+\.[0-9]+ ]] || fail "--version printed '$out'"
    ;;
  unknown_command)
    "$rfidslam" no-such-command > "$tmp/out" 2>&1
    code=$?
    [[ $code -eq 2 ]] || fail "unknown subcommand exited $code, expected 2: $(cat "$tmp/out")"
    ;;
  draw)
    write_map
    "$rfidslam" draw "$tmp/map.yaml" --trajectory "$tmp/truth.tum" --out "$tmp/map.png" \
      || fail "draw exited $?"
    "$rfidslam" draw "$tmp/map.yaml" --trajectory "$tmp/truth.tum" --out "$tmp/map.svg" \
      || fail "draw svg exited $?"
    [[ $(head -c 8 "$tmp/map.png" | od -An -tx1 | tr -d ' \n') == 89504e470d0a1a0a ]] \
      || fail "map.png is not a PNG"
    grep -q "<svg" "$tmp/map.svg" || fail "map.svg is not an SVG"
    ;;
  draw_bad_input)
    write_map
    echo "1 2 3" > "$tmp/bad.tum"
    "$rfidslam" draw "$tmp/map.yaml" --trajectory "$tmp/bad.tum" --out "$tmp/x.png" \
      2> "$tmp/err"
    code=$?
    [[ $code -eq 2 ]] || fail "bad TUM file exited $code, expected 2"
    grep -q "bad.tum:1" "$tmp/err" || fail "error does not name file:line: $(cat "$tmp/err")"
    [[ $(wc -l < "$tmp/err") -eq 1 ]] || fail "error is not one line: $(cat "$tmp/err")"
    [[ ! -e "$tmp/x.png" ]] || fail "output left behind after an error"
    "$rfidslam" draw "$tmp/map.yaml" --out "$tmp/x.jpg" 2> "$tmp/err"
    [[ $? -eq 2 && ! -e "$tmp/x.jpg" ]] || fail "unknown image extension not rejected"
    ;;
  demo_report)
    "$rfidslam" demo --out "$tmp/demo" > "$tmp/stdout" 2> "$tmp/stderr" \
      || fail "demo exited $?: $(cat "$tmp/stderr")"
    [[ -s "$tmp/demo/report.html" && -s "$tmp/demo/metrics.json" ]] \
      || fail "demo wrote no report.html / metrics.json"
    [[ ! -s "$tmp/stderr" ]] || fail "demo printed to stderr without a terminal: $(cat "$tmp/stderr")"
    images=$(grep -o '<img ' "$tmp/demo/report.html" | wc -l)
    ((images > 0)) || fail "the report shows no image"
    chromium=${CHROMIUM:-/usr/bin/chromium}
    if [[ ! -x $chromium ]]; then
      echo "SKIP: $chromium is absent (scripts/install-deps.sh --test installs it); the report was written but not opened"
      exit 77
    fi
    mkdir "$tmp/profile"
    timeout 90 "$chromium" --headless --no-sandbox --disable-gpu --disable-quic --no-first-run \
      --disable-background-networking --disable-component-update --disable-sync \
      --user-data-dir="$tmp/profile" --dump-dom "file://$tmp/demo/report.html" \
      > "$tmp/dom.html" 2> "$tmp/chromium.log" || fail "chromium exited $?: $(tail -5 "$tmp/chromium.log")"
    title=$(grep -o '<title>[^<]*</title>' "$tmp/dom.html")
    expected="<title>report ok $images/$images images"
    [[ $title == "$expected"* ]] || fail "rendered title is '$title', expected '$expected ...'"
    grep -q '<h2>World</h2>' "$tmp/dom.html" || fail "the rendered page has no World section"
    ;;
  *)
    fail "unknown case $case_name"
    ;;
esac
echo "PASS: $case_name"
