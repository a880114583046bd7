SetFactory("OpenCASCADE");
Box(1) = {0, 0, 0, 1, 1, 1};
Affine{1, 0.5, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0} { Volume{1}; }
