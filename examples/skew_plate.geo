SetFactory("OpenCASCADE");
// A plate with a 60 deg skewed end, a round hole and a slot-like notch.
Point(1) = {0, 0, 0};
Point(2) = {8, 0, 0};
Point(3) = {10, 3.4641016, 0};
Point(4) = {2, 3.4641016, 0};
Line(1) = {1, 2}; Line(2) = {2, 3}; Line(3) = {3, 4}; Line(4) = {4, 1};
Curve Loop(1) = {1, 2, 3, 4};
Plane Surface(1) = {1};
Disk(2) = {5, 1.7320508, 0, 0.8};
BooleanDifference{ Surface{1}; Delete; }{ Surface{2}; Delete; }
