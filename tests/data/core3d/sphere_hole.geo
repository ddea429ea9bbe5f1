// The box [0,4] x [0,1] x [0,1] with a spherical hole of radius 0.25 at (0.75, 0.5, 0.5), as the
// built-in sphere-in-box, meshed by gmsh: 0.06 on the sphere growing to 0.25 at 0.8 from it.
// The input of the 3D move tests (tests/apps/cli_test.cpp). Written as Msh 4.1:
//     gmsh -3 sphere_hole.geo -o sphere_hole.msh -format msh41
SetFactory("OpenCASCADE");
Box(1) = {0, 0, 0, 4, 1, 1};
Sphere(2) = {0.75, 0.5, 0.5, 0.25};
BooleanDifference{ Volume{1}; Delete; }{ Volume{2}; Delete; }
e = 1e-6;
Physical Surface("x0", 1) = {Surface In BoundingBox{-e,-e,-e,e,1+e,1+e}};
Physical Surface("x1", 2) = {Surface In BoundingBox{4-e,-e,-e,4+e,1+e,1+e}};
Physical Surface("walls", 3) = {Surface In BoundingBox{-e,-e,-e,4+e,e,1+e}, Surface In BoundingBox{-e,1-e,-e,4+e,1+e,1+e},
                                 Surface In BoundingBox{-e,-e,-e,4+e,1+e,e}, Surface In BoundingBox{-e,-e,1-e,4+e,1+e,1+e}};
sphere() = Surface In BoundingBox{0.5-e,0.25-e,0.25-e,1+e,0.75+e,0.75+e};
Physical Surface("body", 4) = {sphere()};
Physical Volume("solid", 10) = {1};
Field[1] = Distance; Field[1].SurfacesList = {sphere()};
Field[2] = Threshold; Field[2].InField = 1; Field[2].SizeMin = 0.06; Field[2].SizeMax = 0.25; Field[2].DistMin = 0.0; Field[2].DistMax = 0.8;
Background Field = 2;
Mesh.MeshSizeExtendFromBoundary = 0; Mesh.MeshSizeFromPoints = 0; Mesh.MeshSizeFromCurvature = 0;
