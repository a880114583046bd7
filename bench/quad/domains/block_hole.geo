// A 2 x 1 x 0.6 block with a round through-hole (tests/cli/cli_surface_test.cpp's part):
// its boundary surface, genus 1, 8 sharp corners, feature curves.
SetFactory("OpenCASCADE");
Box(1) = {0, 0, 0, 2, 1, 0.6};
Cylinder(2) = {1, 0.5, -0.5, 0, 0, 1.6, 0.25};
BooleanDifference{ Volume{1}; Delete; }{ Volume{2}; Delete; }
Mesh.MeshSizeMax = 0.1;
