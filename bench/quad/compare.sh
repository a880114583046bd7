#!/usr/bin/env bash
# bench/quad/compare.sh [OUTDIR]: skewframe's quad meshes against gmsh's own quad meshing
# on the demo plate and the test domains, both measured by the same code (quad_quality.h).
# gmsh: Mesh.Algorithm 8 (Frontal-Delaunay for quads), Mesh.RecombinationAlgorithm 2
# (blossom full-quad), Mesh.RecombineAll 1, target size H; Debian's gmsh 4.8.4 segfaults in
# algorithm 8, so when it fails the same recombination runs after Mesh.Algorithm 6
# (Frontal-Delaunay) and the table's method column says "alg 6". gmsh meshes twice, the
# second time at the size that makes its mean edge length H. Writes OUTDIR/comparison.md
# and one side-by-side PNG per domain (default OUTDIR: out/bench_quad).
set -euo pipefail
cd "$(dirname "$0")/../.."
out="${1:-out/bench_quad}"
mkdir -p "$out"
[ -d build ] || scripts/build >/dev/null
cmake --build build --target quad_compare -j2 >/dev/null
d=bench/quad/domains
args=()
for spec in data/plate.geo=0.45 "$d/square.geo=0.1" "$d/parallelogram60.geo=0.1" "$d/rhombus30.geo=0.1" \
            "$d/lshape.geo=0.1" "$d/triangle.geo=0.12"; do
  geo="${spec%%=*}"; H="${spec##*=}"; name="$(basename "$geo" .geo)"
  msh="$out/${name}_gmsh_raw.msh"
  label=""
  gmsh_mesh() {  # ALG SIZE
    gmsh -2 -setnumber Mesh.Algorithm "$1" -setnumber Mesh.RecombinationAlgorithm 2 \
      -setnumber Mesh.RecombineAll 1 -setnumber Mesh.MeshSizeFromPoints 0 \
      -setnumber Mesh.MeshSizeMax "$2" -setnumber Mesh.MeshSizeMin "$2" \
      "$geo" -o "$msh" >"$out/${name}_gmsh.log" 2>&1
  }
  for alg in 8 6; do
    if gmsh_mesh "$alg" "$H"; then
      # Second pass: scale the size so that gmsh's mean edge length is H.
      mean="$(build/bench/quad_compare --mean-edge "$msh")"
      size="$(awk -v h="$H" -v m="$mean" 'BEGIN { printf "%.6g", h * h / m }')"
      gmsh_mesh "$alg" "$size"
      label="(alg $alg, blossom full-quad, size $size)"; break
    fi
    echo "bench/quad: gmsh Mesh.Algorithm $alg failed on $geo, see $out/${name}_gmsh.log" >&2
  done
  args+=("$geo=$H=$msh=$label")
done
build/bench/quad_compare "$out" "${args[@]}"
echo "bench/quad: $out/comparison.md and $out/*_side_by_side.png" >&2
