// bench/models/twisted_bar.geo - 3D benchmark model: a square bar, section 1 x 1
// centred on the z axis, z in [0, 4], twisted by 90 deg about z along its length
// (OpenCASCADE ThruSections of nine rotated squares, as tests/support/tet_domains.cpp
// twisted_bar). Its four long faces are curved and its long edges helical: the frames
// must turn along the bar. Every point has the size h; scripts/bench scales it with
// `gmsh -clscale S` (the tet count grows as 1/S^3).
SetFactory("OpenCASCADE");
h = 0.1;
n = 8;
For i In {0:n}
  For j In {0:3}
    b = Pi / 2 * i / n + Pi / 4 + j * Pi / 2;
    pt[j] = newp;
    Point(pt[j]) = {Sqrt(0.5) * Cos(b), Sqrt(0.5) * Sin(b), 4 * i / n};
  EndFor
  For j In {0:3}
    ln[j] = newl;
    Line(ln[j]) = {pt[j], pt[(j + 1) % 4]};
  EndFor
  w[i] = newll;
  Curve Loop(w[i]) = {ln[0], ln[1], ln[2], ln[3]};
EndFor
ThruSections(1) = {w[]};
MeshSize{ PointsOf{ Volume{1}; } } = h;
