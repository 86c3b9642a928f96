#!/usr/bin/env bash
# Regenerates docs/renderers.md: the ray casters people use, each judged
# exactly on the repository's meshes (scenes/bunny.obj, scenes/torus.obj).
#
# Usage: bash scripts/renderers-scoreboard.sh [N] [OUT]
#   N    cases per closest_hit class and mesh (default 200; 6 classes)
#   OUT  where the boards are written (default target/renderers-board)
# Environment:
#   RAYPROOF_BIN     the rayproof binary (default target/release/rayproof)
#   RENDERERS_VENV   the virtualenv (default target/renderers-venv)
#   PYTHON           the Python that creates it (default python3)
#   RENDERERS        comma-separated renderers (default: every one installed)
#   SEED             seed of the cases (default 1)
#   DOC              the page written (default docs/renderers.md; pictures
#                    under its folder's renderers/)
#
# What it installs, once (these are the documented install lines; each
# renderer is optional, and one that fails to install is a skipped row):
#
#   python3 -m venv target/renderers-venv
#   target/renderers-venv/bin/pip install maturin                        # builds rayproof's wheel
#   target/renderers-venv/bin/maturin build --release -m bindings/python/Cargo.toml -o target/renderers-wheels
#   target/renderers-venv/bin/pip install --no-index --find-links target/renderers-wheels rayproof
#   target/renderers-venv/bin/pip install embreex==4.4.0.post1 trimesh==5.2.5 rtree==1.4.1 \
#       libigl==2.6.3 gpytoolbox==0.3.8 vtk==9.7.2 open3d==0.20.0 mitsuba==3.9.1 warp-lang==1.20.1
#   apt-get install -y libusb-1.0-0                                      # Open3D's wheel links it
#   (cd bindings/js && npm install --no-audit --no-fund)                 # three.js, three-mesh-bvh (optional)
#
# Then, per mesh, `python -m rayproof.scoreboard MESH --count N --out OUT/MESH`
# (cases -> each renderer -> judge), and scripts/renderers-doc.py writes the
# page from the boards. The seconds from the renderers' pip install to the
# page are printed at the end.
set -euo pipefail
cd "$(dirname "$0")/.."

N=${1:-200}
OUT=${2:-target/renderers-board}
RAYPROOF=${RAYPROOF_BIN:-target/release/rayproof}
VENV=${RENDERERS_VENV:-target/renderers-venv}
PY=${PYTHON:-python3}
SEED=${SEED:-1}
DOC=${DOC:-docs/renderers.md}
PINS=(embreex==4.4.0.post1 trimesh==5.2.5 rtree==1.4.1 libigl==2.6.3 gpytoolbox==0.3.8
      vtk==9.7.2 open3d==0.20.0 mitsuba==3.9.1 warp-lang==1.20.1)

case "$N" in '' | *[!0-9]*) echo "renderers-scoreboard: N must be a count, got '$N'" >&2; exit 2 ;; esac
if [ ! -x "$RAYPROOF" ]; then
    echo "renderers-scoreboard: no rayproof binary at $RAYPROOF: run 'cargo build --release' or set RAYPROOF_BIN" >&2
    exit 2
fi
RAYPROOF=$(cd "$(dirname "$RAYPROOF")" && pwd)/$(basename "$RAYPROOF")

if [ ! -x "$VENV/bin/python" ]; then
    "$PY" -m venv "$VENV"
fi
if ! "$VENV/bin/python" -c 'import rayproof.scoreboard' 2>/dev/null; then
    echo "renderers-scoreboard: building rayproof's wheel into $VENV" >&2
    "$VENV/bin/pip" install -q maturin
    rm -rf target/renderers-wheels
    "$VENV/bin/maturin" build -q --release -m bindings/python/Cargo.toml -o target/renderers-wheels
    "$VENV/bin/pip" install -q --force-reinstall --no-index --find-links target/renderers-wheels rayproof
fi

start=$SECONDS
echo "renderers-scoreboard: pip install ${PINS[*]}" >&2
# One at a time, so that a renderer with no wheel for this platform is a
# skipped row rather than the end of the run.
for pin in "${PINS[@]}"; do
    "$VENV/bin/pip" install -q "$pin" || echo "renderers-scoreboard: $pin did not install: skipped" >&2
done
if command -v apt-get >/dev/null && ! ldconfig -p | grep -q 'libusb-1.0.so.0'; then
    apt-get install -y -qq libusb-1.0-0 >/dev/null 2>&1 ||
        { apt-get update -qq && apt-get install -y -qq libusb-1.0-0 >/dev/null; } ||
        echo "renderers-scoreboard: libusb-1.0-0 did not install: open3d will be skipped" >&2
fi
if command -v npm >/dev/null && [ -f bindings/js/package.json ] && [ ! -d bindings/js/node_modules/three ]; then
    (cd bindings/js && npm install --no-audit --no-fund --silent) ||
        echo "renderers-scoreboard: npm install failed: the JavaScript adapters are skipped" >&2
fi
installed=$SECONDS
"$VENV/bin/python" -m rayproof.renderers --list >&2

renderers=()
if [ -n "${RENDERERS:-}" ]; then renderers=(--renderers "$RENDERERS"); fi
status=0
for mesh in scenes/bunny.obj scenes/torus.obj; do
    name=$(basename "$mesh" .obj)
    rm -rf "${OUT:?}/$name"
    "$VENV/bin/python" -m rayproof.scoreboard "$mesh" --count "$N" --seed "$SEED" \
        --rayproof "$RAYPROOF" --out "$OUT/$name" "${renderers[@]}" || status=1
done
"$VENV/bin/python" scripts/renderers-doc.py --doc "$DOC" "$OUT/bunny" "$OUT/torus"
done_at=$SECONDS
echo "renderers-scoreboard: pip install $((installed - start)) s, boards and page $((done_at - installed)) s," \
     "pip install -> page $((done_at - start)) s; wrote $DOC" >&2
exit $status
