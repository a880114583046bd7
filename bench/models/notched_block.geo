// bench/models/notched_block.geo - 3D benchmark model: a block 4 x 2 x 2 with a V
// notch (1 wide, 1 deep, about 53 deg opening) across its top face, a 30 deg skewed
// end face and a 0.4 x 0.4 chamfer along one bottom edge. The outline in the xz plane
// is extruded along y (gmsh built-in kernel), so the model has sharp straight feature
// edges at several dihedral angles. Every point has the size h; scripts/bench scales it
// with `gmsh -clscale S` (the tet count grows as 1/S^3).
h = 0.25;
Point(1) = {0.4, 0, 0, h};           // chamfer 0.4 x 0.4 at the bottom left edge
Point(2) = {4 - 2 * Tan(Pi / 6), 0, 0, h};  // skewed right end face: 30 deg from vertical
Point(3) = {4, 0, 2, h};
Point(4) = {2.5, 0, 2, h};           // V notch in the top face
Point(5) = {2, 0, 1, h};
Point(6) = {1.5, 0, 2, h};
Point(7) = {0, 0, 2, h};
Point(8) = {0, 0, 0.4, h};
Line(1) = {1, 2};
Line(2) = {2, 3};
Line(3) = {3, 4};
Line(4) = {4, 5};
Line(5) = {5, 6};
Line(6) = {6, 7};
Line(7) = {7, 8};
Line(8) = {8, 1};
Curve Loop(1) = {1, 2, 3, 4, 5, 6, 7, 8};
Plane Surface(1) = {1};
Extrude {0, 2, 0} { Surface{1}; }
