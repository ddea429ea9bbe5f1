// A plate [0,2]x[0,1] (region 10 "matrix") with a circular inclusion of radius 0.2 centred at
// (0.7, 0.5) (region 11 "inclusion"); the circle is the tagged interface 5, the plate's edges are 1.
// The input of the interface tests (tests/core2d/interface_test.cpp). Written as Msh 4.1:
//     gmsh -2 inclusion.geo -o inclusion.msh -format msh41
SetFactory("OpenCASCADE");
Rectangle(1) = {0, 0, 0, 2, 1};
Disk(2) = {0.7, 0.5, 0, 0.2, 0.2};
BooleanFragments{ Surface{1}; Delete; }{ Surface{2}; Delete; }
e = 1e-6;
inner() = Surface In BoundingBox{0.5-e, 0.3-e, -e, 0.9+e, 0.7+e, e};
outer() = Surface{:};
outer() -= inner();
Physical Curve("outer", 1) = {Curve In BoundingBox{-e,-e,-e,2+e,e,e}, Curve In BoundingBox{-e,1-e,-e,2+e,1+e,e},
                              Curve In BoundingBox{-e,-e,-e,e,1+e,e}, Curve In BoundingBox{2-e,-e,-e,2+e,1+e,e}};
Physical Curve("interface", 5) = {Curve In BoundingBox{0.5-e, 0.3-e, -e, 0.9+e, 0.7+e, e}};
Physical Surface("matrix", 10) = {outer()};
Physical Surface("inclusion", 11) = {inner()};
Mesh.MeshSizeMax = 0.06;
