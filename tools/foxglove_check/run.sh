#!/usr/bin/env bash
# Open one recording in Foxglove Studio 1.48 in headless Chromium and take screenshots.
#   tools/foxglove_check/run.sh recordings/task1_g06.mcap /tmp/foxglove [ROBOT]
# ROBOT names the layout recordings/ROBOT.layout.json (default: baxter; panda, ur5),
# or is the path of a layout file (one a run wrote beside its recordings).
# Needs Node.js and npm (the npm registry) and Debian's chromium (apt-get install chromium).
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
mcap="$(realpath "$1")"
out="${2:-/tmp/foxglove}"
work="$(mktemp -d)"
cd "$here" && npm install --no-audit --no-fund --silent
mkdir -p "$work/site"
cp -r node_modules/@foxglove/studio-base/assets "$work/site/assets"
cp node_modules/react/umd/react.production.min.js node_modules/react-dom/umd/react-dom.production.min.js index.html "$work/site/"
layout="${3:-baxter}"
[[ -f "$layout" ]] || layout="$here/../../recordings/$layout.layout.json"
cp "$layout" "$work/site/layout.json"
cp "$mcap" "$work/site/run.mcap"
node server.js "$work/site" 8123 & server=$!
trap 'kill $server' EXIT
sleep 1
node shot.js "http://127.0.0.1:8123/index.html?robot_geometry=1&ds=remote-file&ds.url=http://127.0.0.1:8123/run.mcap" "$out"
echo "screenshots: ${out}_start.png ${out}_t4.png ${out}_t8.png"
