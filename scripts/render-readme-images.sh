#!/usr/bin/env bash
# Renders the pictures the README shows (docs/images/). Run after `make build`.
set -euo pipefail
cd "$(dirname "$0")/.."
bolyai=build/bolyai
out=docs/images
mkdir -p "$out"
render() { "$bolyai" render "$1" --out "$out/$2.png" --size 400x300 --spp 4 --pose "$3" >/dev/null; }
render scenes/thesis/1-3d-portal.json portal-cube "-150 0 450 0 0"
render scenes/thesis/2-simple-portal.json simple-portal "0 0 -250 0 0"
render scenes/thesis/3-infinite-tunnel.json infinite-tunnel "0 0 0 0 0"
render scenes/thesis/4-compressed-tunnel.json compressed-inside "650 0 -100 0 0"
render scenes/thesis/5-expanded-tunnel.json stretched-inside "650 0 -100 0 0"
render scenes/thesis/6-shrinking-tunnel.json shrinking-tunnel "650 0 350 0 0"
render scenes/showcase/door-onto-ceiling.json door-onto-ceiling "0 0 300 0 0"
render scenes/showcase/small-door-giant-room.json small-door "0 0 -200 0 0"
render scenes/showcase/bigger-inside.json bigger-inside "0 0 -450 0 0"
render scenes/showcase/spot-through-the-door.json spot-through-the-door "-120 -60 -250 0 -10"
render scenes/showcase/gltf-portal-room.json gltf-portal-room "0 0 300 0 0"
render scenes/showcase/round-the-corner.json round-the-corner "0 0 700 0 0"
render scenes/showcase/round-the-corner.json round-the-corner-above "-400 1400 600 20 -60"
echo "wrote $out"
