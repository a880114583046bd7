#!/usr/bin/env bash
# bench/quad/compare.sh [OUTDIR]: skewframe's quad meshes against gmsh's own quad meshing
# on the demo plate and the test domains, both measured by the same code (quad_quality.h).
# gmsh: Mesh.Algorithm 8 (Frontal-Delaunay for quads), Mesh.RecombinationAlgorithm 2
# (blossom full-quad), Mesh.RecombineAll 1, target size H; Debian's gmsh 4.8.4 segfaults in
# algorithm 8, so when it fails the same recombination runs after Mesh.Algorithm 6
# (Frontal-Delaunay) and the table's method column says "alg 6". gmsh meshes twice, the
# second time at the size that makes its mean edge length H. Writes OUTDIR/comparison.md
# and one side-by-side PNG per domain (default OUTDIR: out/bench_quad). Then the same on
# three curved surfaces (sphere, torus, a CAD block with a hole), see below.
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
# Curved surfaces: skewframe's quads (`quad --surface`) against gmsh's blossom
# recombination (Mesh.RecombinationAlgorithm 1; its full-quad ones refuse periodic
# surfaces: "Full-quad recombination not ready yet for periodic surfaces"), same
# algorithm fallback and size matching. The sphere is the cube sphere (n 24, written here)
# on our side, the OpenCASCADE sphere on gmsh's.
/usr/bin/python3 - "$out/cube_sphere.obj" <<'PY'
import math, sys
n = 24; ids = {}; pts = []; tris = []
def point(g):
    k = tuple(g)
    if k not in ids:
        p = [2.0 * x / n - 1 for x in g]; l = math.sqrt(sum(x * x for x in p))
        ids[k] = len(pts); pts.append([x / l for x in p])
    return ids[k]
for axis in range(3):
    for side in range(2):
        a, b = (axis + 1) % 3, (axis + 2) % 3
        for i in range(n):
            for j in range(n):
                def g(di, dj):
                    q = [0, 0, 0]; q[axis] = side * n; q[a] = i + di; q[b] = j + dj
                    return point(q)
                p00, p10, p11, p01 = g(0, 0), g(1, 0), g(1, 1), g(0, 1)
                tris += [[p00, p10, p11], [p00, p11, p01]] if side else [[p00, p11, p10], [p00, p01, p11]]
with open(sys.argv[1], "w") as f:
    for p in pts: f.write("v %r %r %r\n" % tuple(p))
    for t in tris: f.write("f %d %d %d\n" % tuple(x + 1 for x in t))
PY
for spec in "$out/cube_sphere.obj:$d/sphere.geo=0.15=10" "$d/torus.geo:$d/torus.geo=0.2=" \
            "$d/block_hole.geo:$d/block_hole.geo=0.15="; do
  files="${spec%%=*}"; rest="${spec#*=}"; H="${rest%%=*}"; lambda="${rest#*=}"
  ours="${files%%:*}"; name="$(basename "${files#*:}" .geo)"
  # gmsh's copy without the file's own size (a file setting overrides -setnumber).
  geo="$out/${name}_gmsh.geo"
  grep -v MeshSizeMax "${files#*:}" >"$geo"
  msh="$out/${name}_gmsh_raw.msh"
  label=""
  gmsh_surface() {  # ALG SIZE
    gmsh -2 -setnumber Mesh.Algorithm "$1" -setnumber Mesh.RecombinationAlgorithm 1 \
      -setnumber Mesh.RecombineAll 1 -setnumber Mesh.MeshSizeFromPoints 0 \
      -setnumber Mesh.MeshSizeMax "$2" -setnumber Mesh.MeshSizeMin "$2" \
      "$geo" -o "$msh" -format msh22 >"$out/${name}_gmsh.log" 2>&1
  }
  for alg in 8 6; do
    if gmsh_surface "$alg" "$H"; then
      mean="$(build/bench/quad_compare --mean-edge "$msh")"
      size="$(awk -v h="$H" -v m="$mean" 'BEGIN { printf "%.6g", h * h / m }')"
      gmsh_surface "$alg" "$size"
      label="(alg $alg, blossom, size $size)"; break
    fi
    echo "bench/quad: gmsh Mesh.Algorithm $alg failed on $geo, see $out/${name}_gmsh.log" >&2
  done
  args+=("$ours=$H=$msh=$label${lambda:+=$lambda}")
done
build/bench/quad_compare "$out" "${args[@]}"
echo "bench/quad: $out/comparison.md and $out/*_side_by_side.png" >&2
