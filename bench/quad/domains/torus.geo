// A torus of radii 2 and 0.7 (OpenCASCADE): chi 0, no singularity needed.
SetFactory("OpenCASCADE");
Torus(1) = {0, 0, 0, 2, 0.7};
Mesh.MeshSizeMax = 0.07;
