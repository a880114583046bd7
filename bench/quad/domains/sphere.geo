// The unit sphere (OpenCASCADE), gmsh's side of the sphere row of bench/quad: its seam
// and poles would be feature curves and corners for skewframe, which meshes the cube
// sphere compare.sh writes instead (the same surface).
SetFactory("OpenCASCADE");
Sphere(1) = {0, 0, 0, 1};
