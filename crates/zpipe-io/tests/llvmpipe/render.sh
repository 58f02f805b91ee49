#!/usr/bin/env bash
# Renders every scene here with Mesa llvmpipe into NAME.png. The PNGs are committed; the tests
# (../llvmpipe.rs) compare zpipe's images with them (PSNR >= 40 dB, < 0.5% of covered pixels off
# by > 2, unless a scene's test says why it allows more).
#   - Scenes with shader = "texture": textured.py beside this file (our own moderngl script; the
#     shared reference draws no textures), in the shared reference's venv. A scene that says
#     filter = "trilinear" is also rendered into NAME.exact_lod.png with --lod exact: llvmpipe
#     given the level of detail the GL specification defines (see textured.py).
#   - Every other scene: the llvmpipe reference, ../shared/reference/ref beside the checkout.
# Regenerate all: bash crates/zpipe-io/tests/llvmpipe/render.sh  (ZPIPE_REFERENCE names another
# ref launcher, ZPIPE_REF_VENV another venv; the reference's setup.sh installs the venv.)
# meshes/{sphere,cube,plane}.obj are zpipe's built-ins written by
#   cargo run -p zpipe-io --example write_obj -- NAME meshes/NAME.obj
set -euo pipefail
cd "$(dirname "$0")"
ref="${ZPIPE_REFERENCE:-../../../../../shared/reference/ref}"
python="${ZPIPE_REF_VENV:-$HOME/.cache/zpipe-reference/venv}/bin/python"
[ -x "$python" ] || bash "$(dirname "$ref")/setup.sh" >&2
export LP_NUM_THREADS=2
for scene in *.toml; do
  name="${scene%.toml}"
  if grep -q '^shader = "texture"' "$scene"; then
    "$python" textured.py "$scene" "$name.png"
    if grep -q '^filter = "trilinear"' "$scene"; then
      "$python" textured.py "$scene" "$name.exact_lod.png" --lod exact
    fi
  else
    "$ref" --scene "$scene" --out "$name.png" --threads 2 >/dev/null
    echo "rendered $name.png"
  fi
done
