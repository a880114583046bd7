#!/usr/bin/env bash
# bench/hex/compare.sh [OUTDIR]: skewframe's hex meshes against gmsh's on the models of
# bench/hex/domains, all measured by the same code (hex_quality.h). gmsh (the command, in
# child processes: Debian's gmsh 4.8.4 may crash):
#  - subdivision: the tet mesh split into 4 hexes per tet (Mesh.SubdivisionAlgorithm 2),
#    meshed a second time at the size that makes its mean hex edge H;
#  - recombination: Mesh.Recombine3DAll 1 with Mesh.Algorithm3D 9 (R-tree, the
#    hex-dominant route), then with the default Delaunay if that crashes.
# Writes OUTDIR/comparison.md and one side-by-side PNG per model (default OUTDIR:
# out/bench_hex).
set -euo pipefail
cd "$(dirname "$0")/../.."
out="${1:-out/bench_hex}"
mkdir -p "$out"
[ -d build ] || scripts/build >/dev/null
cmake --build build --target hex_compare -j2 >/dev/null
d=bench/hex/domains
args=()
# model=H=tet size of our tet mesh
for spec in "$d/box.geo=0.2=0.1" "$d/sheared_box.geo=0.2=0.1" "$d/rhombus_prism.geo=0.2=0.1" \
            "$d/twisted_bar.geo=0.2=0.1" "$d/acute_block.geo=0.2=0.1" "$d/triangle_prism.geo=0.125=0.1"; do
  IFS== read -r geo H size <<<"$spec"
  name="$(basename "$geo" .geo)"
  sub="$out/${name}_gmsh_subdivision.msh"
  rec="$out/${name}_gmsh_recombination.msh"
  rm -f "$sub" "$rec"
  gmsh_sub() {  # SIZE
    gmsh -3 -setnumber Mesh.SubdivisionAlgorithm 2 -setnumber Mesh.MeshSizeFromPoints 0 \
      -setnumber Mesh.MeshSizeMax "$1" -setnumber Mesh.MeshSizeMin "$1" "$geo" -o "$sub" \
      >"$out/${name}_gmsh_subdivision.log" 2>&1
  }
  if gmsh_sub "$(awk -v h="$H" 'BEGIN { printf "%.6g", 2 * h }')"; then
    mean="$(build/bench/hex_compare --mean-edge "$sub")"
    gmsh_sub "$(awk -v h="$H" -v m="$mean" 'BEGIN { printf "%.6g", 2 * h * h / m }')" || rm -f "$sub"
  else
    rm -f "$sub"; echo "bench/hex: gmsh subdivision failed on $geo" >&2
  fi
  for alg3d in 9 1; do
    if gmsh -3 -setnumber Mesh.Recombine3DAll 1 -setnumber Mesh.Algorithm3D "$alg3d" -setnumber Mesh.RecombineAll 1 \
         -setnumber Mesh.MeshSizeFromPoints 0 -setnumber Mesh.MeshSizeMax "$H" -setnumber Mesh.MeshSizeMin "$H" \
         "$geo" -o "$rec" >"$out/${name}_gmsh_recombination.log" 2>&1; then
      break
    fi
    rm -f "$rec"; echo "bench/hex: gmsh recombination (Algorithm3D $alg3d) failed on $geo" >&2
  done
  args+=("$geo=$H=$size=$sub=$rec")
done
build/bench/hex_compare "$out" "${args[@]}"
echo "bench/hex: $out/comparison.md and $out/*_side_by_side.png" >&2
