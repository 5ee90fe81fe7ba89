#!/usr/bin/env bash
# The pictures of docs/interactive/: scripted sessions of examples/interactive under Xvfb, the
# same drag on the modal-derivative and the linear-modes cantilever at r = 10, saved mid-drag.
#   scripts/interactive_pictures.sh APP      (APP: a built examples/interactive program, e.g. the
#                                            one `ctest -R interactive_app` leaves in
#                                            build/interactive_app/build/interactive)
set -euo pipefail
cd "$(dirname "$0")/.."
app="${1:?usage: scripts/interactive_pictures.sh APP}"
out=docs/interactive
mkdir -p "$out"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
for model in cantilever_r10 cantilever_lma_r10; do
  mkdir -p "$tmp/$model"
  LIBGL_ALWAYS_SOFTWARE=1 xvfb-run -a -s "-screen 0 1280x720x24" "$app" --model "$model" \
    --frames 360 --drag 1.0,0.5,0.85,2.5 --drag-frames 240,300,360 --screenshot 330 \
    --out "$tmp/$model"
  cp "$tmp/$model/frame_0330.png" "$out/${model}_drag.png"
done
echo "wrote $out/cantilever_r10_drag.png and $out/cantilever_lma_r10_drag.png"
