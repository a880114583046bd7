// bench/models/plate.geo - the 2D benchmark model: the demo plate of data/plate.geo
// (10 x 6 units: sharp corners, a 1 x 1 chamfer, a 36.9 deg V notch, a round hole of
// radius 1.25), gmsh built-in kernel, one Plane Surface. Every point has the size h;
// scripts/bench scales it with `gmsh -clscale S` to reach each benchmark size
// (h = 0.15, S = 1: about 5.9k triangles; the count grows as 1/S^2).
h = 0.15;
// Outer outline, counter-clockwise: sharp corners, a chamfer, a V notch.
Point(1) = {0, 0, 0, h};
Point(2) = {10, 0, 0, h};
Point(3) = {10, 5, 0, h};      // chamfer 1 x 1 at the top right corner
Point(4) = {9, 6, 0, h};
Point(5) = {6, 6, 0, h};       // V notch in the top side: 1 wide, 1.5 deep,
Point(6) = {5.5, 4.5, 0, h};   // opening angle about 36.9 degrees
Point(7) = {5, 6, 0, h};
Point(8) = {0, 6, 0, h};
Line(1) = {1, 2};
Line(2) = {2, 3};
Line(3) = {3, 4};
Line(4) = {4, 5};
Line(5) = {5, 6};
Line(6) = {6, 7};
Line(7) = {7, 8};
Line(8) = {8, 1};
Curve Loop(1) = {1, 2, 3, 4, 5, 6, 7, 8};

// Round hole of radius 1.25 centred at (3, 3), as four arcs.
Point(9) = {3, 3, 0, h};
Point(10) = {4.25, 3, 0, h};
Point(11) = {3, 4.25, 0, h};
Point(12) = {1.75, 3, 0, h};
Point(13) = {3, 1.75, 0, h};
Circle(9) = {10, 9, 11};
Circle(10) = {11, 9, 12};
Circle(11) = {12, 9, 13};
Circle(12) = {13, 9, 10};
Curve Loop(2) = {9, 10, 11, 12};

Plane Surface(1) = {1, 2};
