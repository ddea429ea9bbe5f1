// A box [0,2] x [0,1] x [0,1] (region 10 "matrix") with a spherical inclusion of radius 0.25 at
// (0.75, 0.5, 0.5) (region 11 "inclusion"), two volumes sharing the sphere (tag 5 "interface").
// The interface is held through every operator: tests/core3d/interface_test.cpp, tests/apps/cli_test.cpp.
//     gmsh -3 two_volumes.geo -o two_volumes.msh -format msh41
SetFactory("OpenCASCADE");
Box(1) = {0, 0, 0, 2, 1, 1};
Sphere(2) = {0.75, 0.5, 0.5, 0.25};
BooleanFragments{ Volume{1}; Delete; }{ Volume{2}; Delete; }
e = 1e-6;
inner() = Volume In BoundingBox{0.5-e,0.25-e,0.25-e,1+e,0.75+e,0.75+e};
outer() = Volume{:};
outer() -= inner();
Physical Surface("outer", 1) = {Surface In BoundingBox{-e,-e,-e,2+e,1+e,e}, Surface In BoundingBox{-e,-e,1-e,2+e,1+e,1+e}, Surface In BoundingBox{-e,-e,-e,2+e,e,1+e}, Surface In BoundingBox{-e,1-e,-e,2+e,1+e,1+e}, Surface In BoundingBox{-e,-e,-e,e,1+e,1+e}, Surface In BoundingBox{2-e,-e,-e,2+e,1+e,1+e}};
Physical Surface("interface", 5) = {Surface In BoundingBox{0.5-e,0.25-e,0.25-e,1+e,0.75+e,0.75+e}};
Physical Volume("matrix", 10) = {outer()};
Physical Volume("inclusion", 11) = {inner()};
Mesh.MeshSizeMax = 0.12;
