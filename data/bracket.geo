// bracket.geo - the skewframe demo 3D model: an L-shaped bracket with a chamfered
// edge, a skewed end face and a through hole (OpenCASCADE kernel): the kind of part
// where the frames at skewed features cannot stay orthogonal.
//
// Mesh size: `h` below; `skewframe field data/bracket.geo --size S` overrides it
// (S may be a percentage of the bounding box diagonal, e.g. 3%).
SetFactory("OpenCASCADE");
h = 0.35;
Mesh.MeshSizeMax = h;
Mesh.MeshSizeMin = h / 4;

Box(1) = {0, 0, 0, 6, 3, 1};           // base plate
Box(2) = {0, 0, 1, 1.2, 3, 3};          // upright flange
BooleanUnion(3) = { Volume{1}; Delete; }{ Volume{2}; Delete; };

// Skewed end face: cut the far end of the plate by a plane at 30 deg to x.
Box(4) = {0, 0, 0, 4, 6, 3};
Rotate {{0, 0, 1}, {6, 0, 0}, Pi/6} { Volume{4}; }
Translate {0.5, -2.2, -1} { Volume{4}; }
BooleanDifference(5) = { Volume{3}; Delete; }{ Volume{4}; Delete; };

// Through hole in the plate.
Cylinder(6) = {3.2, 1.5, -1, 0, 0, 3, 0.6};
BooleanDifference(7) = { Volume{5}; Delete; }{ Volume{6}; Delete; };

// Chamfer on the flange's top outer edge.
f() = Abs(Boundary{ Volume{7}; });
e() = Unique(Abs(Boundary{ Surface{f()}; }));
top() = Curve In BoundingBox{-0.1, -0.1, 3.9, 0.1, 3.1, 4.1};
Chamfer{7}{top(0)}{f(0)}{0.4}
