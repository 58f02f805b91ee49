#!/usr/bin/env bash
# Renders every scene here with the llvmpipe reference (Mesa llvmpipe through moderngl,
# ../shared/reference/ref beside the checkout) into NAME.png. The PNGs are committed; the
# tests compare zpipe's images with them (PSNR >= 40 dB, < 0.5% of covered pixels off by > 2).
# meshes/{sphere,cube,plane}.obj are zpipe's built-ins written by
#   cargo run -p zpipe-io --example write_obj -- NAME meshes/NAME.obj
set -euo pipefail
cd "$(dirname "$0")"
ref="${ZPIPE_REFERENCE:-../../../../../shared/reference/ref}"
for scene in *.toml; do
  "$ref" --scene "$scene" --out "${scene%.toml}.png" --threads 2 >/dev/null
  echo "rendered ${scene%.toml}.png"
done
