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
  optimize)
    # Three poses, odometry 1 m each and a 2.3 m loop: the optimum spreads the 0.3 m evenly.
    cat > "$tmp/line.g2o" <<G2O
VERTEX_SE2 0 0 0 0
VERTEX_SE2 1 0.8 0.1 0.05
VERTEX_SE2 2 2.5 -0.2 -0.1
EDGE_SE2 0 1 1 0 0 1 0 0 1 0 1
EDGE_SE2 1 2 1 0 0 1 0 0 1 0 1
EDGE_SE2 0 2 2.3 0 0 1 0 0 1 0 1
G2O
    for solver in gn lm dogleg; do
      "$rfidslam" optimize "$tmp/line.g2o" --out "$tmp/out.g2o" --solver $solver > "$tmp/json" \
        || fail "optimize --solver $solver exited $?"
      [[ $(wc -l < "$tmp/json") -eq 1 ]] || fail "optimize printed more than one line"
      for key in vertices edges initial_chi2 final_chi2 iterations seconds converged; do
        grep -q "\"$key\":" "$tmp/json" || fail "JSON has no $key: $(cat "$tmp/json")"
      done
      grep -Eq '"vertices":3[,}]' "$tmp/json" && grep -Eq '"edges":3[,}]' "$tmp/json" \
        && grep -q '"converged":true' "$tmp/json" || fail "unexpected JSON: $(cat "$tmp/json")"
      grep -Eq '"final_chi2":0\.0(29999|30000)' "$tmp/json" || fail "final chi2 not 0.03: $(cat "$tmp/json")"
      # Full precision: x of pose 1 is 1.1 to more than 6 significant digits.
      grep -Eq '^VERTEX_SE2 1 1\.(10000000|09999999)' "$tmp/out.g2o" || fail "pose 1: $(grep 'VERTEX_SE2 1 ' "$tmp/out.g2o")"
    done
    "$rfidslam" optimize "$tmp/line.g2o" --out "$tmp/out.g2o" --robust gnc --robust-delta 11.34 \
      > "$tmp/json" || fail "optimize --robust gnc exited $?"
    grep -q '"gnc":{' "$tmp/json" && grep -q '"converged":true' "$tmp/json" \
      || fail "GNC JSON: $(cat "$tmp/json")"
    ;;
  optimize_bad_graph)
    printf 'VERTEX_SE2 0 0 0 0\nVERTEX_SE2 1 1 0 0\nVERTEX_SE2 2 5 0 0\nVERTEX_SE2 3 6 0 0\nEDGE_SE2 0 1 1 0 0 1 0 0 1 0 1\nEDGE_SE2 2 3 1 0 0 1 0 0 1 0 1\n' \
      > "$tmp/two.g2o"
    "$rfidslam" optimize "$tmp/two.g2o" --out "$tmp/out.g2o" > "$tmp/json" 2> "$tmp/err"
    code=$?
    [[ $code -eq 1 ]] || fail "disconnected graph exited $code, expected 1"
    grep -q '"status":"disconnected"' "$tmp/json" || fail "status not disconnected: $(cat "$tmp/json")"
    grep -q "2 connected components" "$tmp/err" || fail "error does not count components: $(cat "$tmp/err")"
    [[ ! -e "$tmp/out.g2o" ]] || fail "output written for a disconnected graph"
    printf 'VERTEX_SE2 0 0 0 0\nEDGE_SE2 0 7 1 0 0 1 0 0 1 0 1\n' > "$tmp/missing.g2o"
    "$rfidslam" optimize "$tmp/missing.g2o" --out "$tmp/out.g2o" > /dev/null 2> "$tmp/err"
    code=$?
    [[ $code -eq 2 ]] || fail "edge to a missing vertex exited $code, expected 2"
    grep -q "7" "$tmp/err" || fail "error does not name the missing vertex: $(cat "$tmp/err")"
    [[ ! -e "$tmp/out.g2o" ]] || fail "output written for a bad graph"
    ;;
  experiment_merge)
    # Shards and cell selections of one sweep merge into the whole sweep's runs (same seeds).
    timing() { "$rfidslam" experiment kleiner-timing --jobs 1 "$@" > /dev/null; }
    timing --runs 2 --only tags=50,500 --out "$tmp/all" || fail "whole sweep exited $?"
    timing --runs 2 --only tags=500 --out "$tmp/b" || fail "selection exited $?"
    timing --runs 2 --only tags=50 --shard 0/2 --out "$tmp/a0" || fail "shard 0 exited $?"
    timing --runs 2 --only tags=50 --shard 1/2 --out "$tmp/a1" || fail "shard 1 exited $?"
    "$rfidslam" experiment merge "$tmp/a0" "$tmp/a1" "$tmp/b" --out "$tmp/m" > /dev/null \
      || fail "merge exited $?"
    # A run without its index and values: its cell, repetition and seed.
    runs() { cat "$1"/runs/*.json | sed -e 's/"index":[0-9]*,//' -e 's/,"values":.*//' | sort; }
    [[ $(runs "$tmp/all" | wc -l) -eq 4 ]] || fail "whole sweep has $(runs "$tmp/all" | wc -l) runs"
    [[ "$(runs "$tmp/all")" == "$(runs "$tmp/m")" ]] \
      || fail "merged runs differ: $(diff <(runs "$tmp/all") <(runs "$tmp/m"))"
    grep -q '"tags"' "$tmp/m/manifest.json" || fail "merged manifest has no cells"
    timing --runs 2 --seed 7 --only tags=500 --out "$tmp/c" || fail "seed-7 selection exited $?"
    "$rfidslam" experiment merge "$tmp/a0" "$tmp/c" --out "$tmp/bad" > /dev/null 2> "$tmp/err" \
      && fail "merge of sweeps with different master seeds succeeded"
    grep -q "another sweep" "$tmp/err" || fail "merge error: $(cat "$tmp/err")"
    # A 2-run sweep extended to 3 runs: merge --runs 3, then resume; equals a 3-run sweep.
    timing --runs 3 --only tags=500 --out "$tmp/b" 2> "$tmp/err" && fail "resume with other --runs succeeded"
    grep -q "merge .* --runs 3" "$tmp/err" || fail "resume error names no merge: $(cat "$tmp/err")"
    "$rfidslam" experiment merge "$tmp/b" --out "$tmp/b3" --runs 3 > "$tmp/out" || fail "merge --runs 3 exited $?"
    grep -q '"runs_missing": 1' "$tmp/out" || fail "merge --runs 3 output: $(cat "$tmp/out")"
    timing --runs 3 --only tags=500 --out "$tmp/b3" || fail "resume of the extended sweep exited $?"
    timing --runs 3 --only tags=500 --out "$tmp/c3" || fail "3-run sweep exited $?"
    [[ "$(runs "$tmp/b3")" == "$(runs "$tmp/c3")" ]] \
      || fail "extended runs differ: $(diff <(runs "$tmp/b3") <(runs "$tmp/c3"))"
    timing --runs 2 --only tags=5000 --out "$tmp/b" 2> "$tmp/err" && fail "resume into another selection succeeded"
    grep -q "another sweep" "$tmp/err" || fail "resume error: $(cat "$tmp/err")"
    ;;
  explore_plan_log)
    # Every target selection as CSV beside the run's folder; a plan log that cannot be written
    # fails before the run, naming the path, and leaves no output.
    "$rfidslam" explore --generate 150 --robots 2 --seed 3 --out "$tmp/run" \
      --plan-log "$tmp/plans.csv" > /dev/null || fail "explore --plan-log exited $?"
    [[ -s "$tmp/run/metrics.json" ]] || fail "no metrics.json"
    header=$(head -1 "$tmp/plans.csv")
    [[ $header == t_s,robot,x_m,y_m,reason,reachable,target_x_m,* ]] || fail "header: $header"
    columns=$(awk -F, '{print NF}' "$tmp/plans.csv" | sort -u)
    [[ $columns == 22 ]] || fail "rows do not all have 22 fields: $columns"
    plans=$(grep -o '"plans": *[0-9]*' "$tmp/run/metrics.json" | head -1 | grep -o '[0-9]*$')
    [[ $(($(wc -l < "$tmp/plans.csv") - 1)) -eq $plans ]] \
      || fail "$(wc -l < "$tmp/plans.csv") lines for $plans plans"
    "$rfidslam" explore --generate 150 --robots 2 --seed 3 --out "$tmp/again" \
      --plan-log "$tmp/again.csv" > /dev/null || fail "second run exited $?"
    cmp -s "$tmp/plans.csv" "$tmp/again.csv" || fail "the same seed gave another plan log"
    "$rfidslam" explore --generate 150 --robots 2 --seed 3 --out "$tmp/bad" \
      --plan-log "$tmp/missing/plans.csv" > /dev/null 2> "$tmp/err"
    code=$?
    [[ $code -eq 2 ]] || fail "unwritable plan log exited $code, expected 2"
    grep -q "missing/plans.csv" "$tmp/err" || fail "error does not name the path: $(cat "$tmp/err")"
    [[ ! -e "$tmp/bad" && ! -e "$tmp/missing" ]] || fail "output left behind after an error"
    ;;
  fingerprints_preset)
    # --preset scale runs the setting the scale bench measures (library scale_config): among
    # others a keyframe graph, so graph.g2o has fewer vertices than the paper's one per
    # inquiry; --search still overrides the preset's; an unknown preset is a usage error.
    "$rfidslam" simulate --generate 150 --seed 3 --out "$tmp/run" > /dev/null \
      || fail "simulate exited $?"
    "$rfidslam" slam fingerprints "$tmp/run" --out "$tmp/paper" > /dev/null \
      || fail "slam fingerprints exited $?"
    "$rfidslam" slam fingerprints "$tmp/run" --preset scale --out "$tmp/scale" > /dev/null \
      || fail "slam fingerprints --preset scale exited $?"
    "$rfidslam" slam fingerprints "$tmp/run" --preset scale --search exhaustive \
      --out "$tmp/scale_exhaustive" > /dev/null \
      || fail "slam fingerprints --preset scale --search exhaustive exited $?"
    paper_v=$(grep -c '^VERTEX_SE2' "$tmp/paper/graph.g2o")
    scale_v=$(grep -c '^VERTEX_SE2' "$tmp/scale/graph.g2o")
    [[ $paper_v -gt 100 && $scale_v -gt 1 && $scale_v -lt $((paper_v / 10)) ]] \
      || fail "vertices: paper $paper_v, scale $scale_v (expected a keyframe graph)"
    cmp -s "$tmp/scale/loop_closures.csv" "$tmp/scale_exhaustive/loop_closures.csv" \
      && fail "--search exhaustive did not change the scale preset's candidates"
    "$rfidslam" slam fingerprints "$tmp/run" --preset warehouse --out "$tmp/bad" > /dev/null 2> "$tmp/err"
    code=$?
    [[ $code -eq 2 ]] || fail "--preset warehouse exited $code, expected 2"
    grep -q -- "--preset" "$tmp/err" || fail "error does not name the flag: $(cat "$tmp/err")"
    [[ ! -e "$tmp/bad" ]] || fail "output left behind for --preset warehouse"
    ;;
  track_normal_angle)
    # --normal-angle-limit reaches the scan matcher (config.json, in radians), 180 deg is the
    # default (off: the same trajectory), 90 deg changes the matches; values outside [0, 180]
    # or not numbers are usage errors that leave no output.
    "$rfidslam" simulate --generate 120 --preset kleiner --tour-length 30 --seed 5 \
      --out "$tmp/run" > /dev/null || fail "simulate exited $?"
    "$rfidslam" track "$tmp/run" --out "$tmp/default" > /dev/null || fail "track exited $?"
    for deg in 180 90; do
      "$rfidslam" track "$tmp/run" --normal-angle-limit $deg --out "$tmp/n$deg" > /dev/null \
        || fail "track --normal-angle-limit $deg exited $?"
    done
    grep -Eq '"normal_angle_limit_rad": *3\.14159' "$tmp/n180/config.json" \
      || fail "180 deg: $(grep -o '"normal_angle_limit_rad": *[^,}]*' "$tmp/n180/config.json")"
    grep -Eq '"normal_angle_limit_rad": *1\.570796' "$tmp/n90/config.json" \
      || fail "90 deg: $(grep -o '"normal_angle_limit_rad": *[^,}]*' "$tmp/n90/config.json")"
    cmp -s "$tmp/default/trajectory.tum" "$tmp/n180/trajectory.tum" \
      || fail "180 deg (off) tracked another trajectory than the default"
    cmp -s "$tmp/default/trajectory.tum" "$tmp/n90/trajectory.tum" \
      && fail "90 deg tracked the same trajectory as off"
    for bad in -1 180.5 nan inf ninety; do
      "$rfidslam" track "$tmp/run" --normal-angle-limit $bad --out "$tmp/bad" > /dev/null 2> "$tmp/err"
      code=$?
      [[ $code -eq 2 ]] || fail "--normal-angle-limit $bad exited $code, expected 2"
      grep -q "normal-angle-limit" "$tmp/err" || fail "error for $bad does not name the flag: $(cat "$tmp/err")"
      # CLI11 adds a --help hint to its own conversion error; the range check is one line.
      [[ $bad == ninety || $(wc -l < "$tmp/err") -eq 1 ]] || fail "error for $bad is not one line: $(cat "$tmp/err")"
      [[ ! -e "$tmp/bad" ]] || fail "output left behind for $bad"
    done
    ;;
  slam_tags_laser_loops)
    # --laser-loops closes loops where the laser revisits a place: metrics.json reports them and
    # the corrected trajectory moves; without the flag there is no laser_loops entry.
    "$rfidslam" simulate --generate 120 --preset kleiner --tour-length 80 --seed 5 \
      --out "$tmp/run" > /dev/null || fail "simulate exited $?"
    "$rfidslam" slam tags "$tmp/run" --out "$tmp/off" > /dev/null || fail "slam tags exited $?"
    "$rfidslam" slam tags "$tmp/run" --laser-loops --out "$tmp/on" > /dev/null \
      || fail "slam tags --laser-loops exited $?"
    grep -q '"laser_loops"' "$tmp/off/metrics.json" && fail "laser_loops reported without the flag"
    accepted=$(grep -o '"accepted": *[0-9]*' "$tmp/on/metrics.json" | grep -o '[0-9]*$')
    [[ -n $accepted && $accepted -gt 0 ]] || fail "no laser loop accepted: $(grep -A6 laser_loops "$tmp/on/metrics.json")"
    cmp -s "$tmp/off/kleiner_0_corrected.tum" "$tmp/on/kleiner_0_corrected.tum" \
      && fail "the laser loops left the corrected trajectory as it was"
    cmp -s "$tmp/off/kleiner_0_tracked.tum" "$tmp/on/kleiner_0_tracked.tum" \
      || fail "the laser loops changed the tracked trajectory"
    ;;
  *)
    fail "unknown case $case_name"
    ;;
esac
echo "PASS: $case_name"
