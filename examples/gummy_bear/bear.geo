// A gummy bear hanging from its head: an organic outline from the union of ellipsoids.
// gmsh -3 -format msh22 bear.geo -o bear.msh
SetFactory("OpenCASCADE");
Mesh.CharacteristicLengthMax = 0.016;
Mesh.CharacteristicLengthMin = 0.008;
Mesh.Optimize = 1;
// Body (z up), head, ears, arms, legs; metres.
Sphere(1) = {0, 0, 0, 0.04};
Dilate {{0, 0, 0}, {1, 0.8, 1.25}} { Volume{1}; }
Sphere(2) = {0, 0, 0.068, 0.032};
Dilate {{0, 0, 0.068}, {1.1, 0.9, 0.95}} { Volume{2}; }
Sphere(3) = {-0.024, 0, 0.096, 0.011};
Sphere(4) = {0.024, 0, 0.096, 0.011};
Sphere(5) = {-0.038, 0, 0.02, 0.014};
Dilate {{-0.038, 0, 0.02}, {1, 0.9, 1.6}} { Volume{5}; }
Sphere(6) = {0.038, 0, 0.02, 0.014};
Dilate {{0.038, 0, 0.02}, {1, 0.9, 1.6}} { Volume{6}; }
Sphere(7) = {-0.02, 0, -0.045, 0.016};
Dilate {{-0.02, 0, -0.045}, {1, 0.95, 1.3}} { Volume{7}; }
Sphere(8) = {0.02, 0, -0.045, 0.016};
Dilate {{0.02, 0, -0.045}, {1, 0.95, 1.3}} { Volume{8}; }
BooleanUnion{ Volume{1}; Delete; }{ Volume{2:8}; Delete; }
Physical Volume("bear") = Volume{:};
