#!/usr/bin/env bash
# End-to-end comparison of `ashlight render` with f3d (an OpenGL viewer on the same Mesa
# llvmpipe) at 1280×720: median wall time, CPU time (user + system) and peak resident memory of
# each process, runs interleaved so that both see the same machine state.
#
#   tools/peer-bench.sh [RUNS]          # default 5 runs per renderer and model
#
# Needs: f3d, xvfb (Xvfb) and GNU time (`apt-get install f3d xvfb time`), and a release build
# of the CLI (`cargo build --release -p ashlight-cli`; the script builds it when missing).
# ashlight renders each model with glTF shading, a shadow map and 4× MSAA; f3d uses its
# defaults. f3d needs an X server, so the script starts one Xvfb for all runs (its start-up is
# not counted). Results go to stdout as a table; raw samples to $OUT_DIR (default a temp dir).
set -euo pipefail

RUNS="${1:-5}"
ROOT="$(cd "$(dirname "$0")/.." && pwd)"
ASSETS="$ROOT/tests/assets"
MODELS=("FlightHelmet/FlightHelmet.gltf" "CornellBox/CornellBox.glb" "Fox/Fox.glb")
OUT_DIR="${OUT_DIR:-$(mktemp -d)}"
mkdir -p "$OUT_DIR"
ASHLIGHT="$ROOT/target/release/ashlight"

for tool in f3d Xvfb /usr/bin/time; do
    command -v "$tool" >/dev/null || { echo "peer-bench: $tool not found (apt-get install f3d xvfb time)" >&2; exit 2; }
done
[[ -x "$ASHLIGHT" ]] || cargo build --release -p ashlight-cli --manifest-path "$ROOT/Cargo.toml"

DISPLAY_NUM=":$((90 + RANDOM % 9))"
Xvfb "$DISPLAY_NUM" -screen 0 1920x1080x24 -nolisten tcp >/dev/null 2>&1 &
XVFB_PID=$!
trap 'kill $XVFB_PID 2>/dev/null || true' EXIT
sleep 1
export DISPLAY="$DISPLAY_NUM"

# measure NAME LOG -- COMMAND...: appends "wall cpu rss_kib" for one run of COMMAND to LOG.
measure() {
    local log="$1"
    shift
    /usr/bin/time -f "%e %U %S %M" -o "$log.tmp" "$@" >/dev/null 2>"$log.err" \
        || { echo "peer-bench: failed: $* (see $log.err)" >&2; exit 1; }
    awk '{ printf "%s %.2f %s\n", $1, $2 + $3, $4 }' "$log.tmp" >>"$log"
}

# median COLUMN LOG: the median of one column of a log.
median() {
    sort -g -k"$1","$1" "$2" | awk -v c="$1" '{ v[NR] = $c } END { m = int((NR + 1) / 2); print (NR % 2) ? v[m] : (v[m] + v[m + 1]) / 2 }'
}

printf '%-14s %-9s %9s %9s %10s\n' model renderer "wall s" "cpu s" "peak MiB"
for model in "${MODELS[@]}"; do
    name="$(basename "${model%.*}")"
    a_log="$OUT_DIR/$name.ashlight.log"
    f_log="$OUT_DIR/$name.f3d.log"
    : >"$a_log"
    : >"$f_log"
    for _ in $(seq "$RUNS"); do
        measure "$a_log" "$ASHLIGHT" render "$ASSETS/$model" --size 1280x720 --shading gltf \
            --shadows map --msaa 4 -q -o "$OUT_DIR/$name.ashlight.png"
        measure "$f_log" f3d "$ASSETS/$model" --resolution 1280,720 --output "$OUT_DIR/$name.f3d.png"
    done
    for r in ashlight f3d; do
        log="$OUT_DIR/$name.$r.log"
        printf '%-14s %-9s %9s %9s %10.0f\n' "$name" "$r" "$(median 1 "$log")" "$(median 2 "$log")" \
            "$(awk -v k="$(median 3 "$log")" 'BEGIN { print k / 1024 }')"
    done
    awk -v a="$(median 1 "$a_log")" -v f="$(median 1 "$f_log")" -v ac="$(median 2 "$a_log")" \
        -v fc="$(median 2 "$f_log")" -v am="$(median 3 "$a_log")" -v fm="$(median 3 "$f_log")" \
        -v n="$name" 'BEGIN { printf "%-14s %-9s %9.2f %9.2f %10.2f\n", n, "ratio", a / f, ac / fc, am / fm }'
done
echo "samples and images: $OUT_DIR"
