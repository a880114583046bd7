#!/usr/bin/env bash
# bench/hex/fig11.sh [OUTDIR]: the situation of Desobry et al.'s Fig. 11 in 3D: a block
# with a 30 deg corner (bench/hex/domains/acute30_block.geo). The orthogonal cross field
# (the smooth start of Ray et al. 2016, kept as it is: --init smooth --max-iterations 0 --continuation 0)
# cannot hold both faces at the corner and makes singular lines, so there is no hex mesh
# without them; the non-orthogonal field (lambda 0.3) skews the frames there and gives a
# valid hex mesh with no irregular edge. Writes OUTDIR/cross (field only, with its
# singular edges in field.png), OUTDIR/skewed (hex mesh) and OUTDIR/fig11.md.
set -uo pipefail
cd "$(dirname "$0")/../.."
out="${1:-out/bench_hex_fig11}"
mkdir -p "$out"
[ -x build/skewframe ] || { echo "bench/hex: build/skewframe missing (scripts/build)" >&2; exit 2; }
geo=bench/hex/domains/acute30_block.geo
common=(--size 0.1 --edge-length 0.2 -q --force)
build/skewframe hex "$geo" "${common[@]}" --init smooth --max-iterations 0 --continuation 0 -o "$out/cross_hex" 2>"$out/cross_hex.err"
cross_code=$?
build/skewframe field "$geo" --size 0.1 -q --force --init smooth --max-iterations 0 --continuation 0 -o "$out/cross"
build/skewframe hex "$geo" "${common[@]}" --lambda 0.3 -o "$out/skewed" 2>"$out/skewed.err"
skewed_code=$?
{
  echo "# Fig. 11 situation: a block with a 30 deg corner"
  echo
  echo "| field | exit | result |"
  echo "|---|---|---|"
  echo "| orthogonal cross field | $cross_code | $(tr -d '\n' <"$out/cross_hex.err") |"
  if [ "$skewed_code" = 0 ]; then
    echo "| non-orthogonal, lambda 0.3 | 0 | $(/usr/bin/python3 -c "import json,sys; h=json.load(open(sys.argv[1]))['hex']; print('%d hexes, scaled Jacobian min %.3f mean %.3f, %d irregular interior edges, volume error %.2g' % (h['counts']['hexes'], h['quality']['scaled_jacobian']['min'], h['quality']['scaled_jacobian']['mean'], h['counts']['irregular_edges']['interior'], h['fit']['volume_error']))" "$out/skewed/report.json") |"
  else
    echo "| non-orthogonal, lambda 0.3 | $skewed_code | $(tr -d '\n' <"$out/skewed.err") |"
  fi
  echo
  echo "| cross field (its singular edges) | non-orthogonal field's hex mesh |"
  echo "|---|---|"
  echo "| ![](cross/field.png) | ![](skewed/hex.png) |"
} >"$out/fig11.md"
echo "bench/hex: $out/fig11.md" >&2
