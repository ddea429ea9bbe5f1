// A channel [0,4]x[0,1] cut at x = 2 into two regions, 10 "upstream" (with an elliptic hole of
// semi-axes 0.3, 0.15 centred at (1, 0.5)) and 11 "downstream"; the cut is an untagged interface
// (the regions alone make it one). Boundary tags: 1 inlet, 2 outlet, 3 walls, 4 ellipse.
// The input of the interface tests (tests/core2d/interface_test.cpp). Written as Msh 4.1:
//     gmsh -2 two_regions.geo -o two_regions.msh -format msh41
SetFactory("OpenCASCADE");
Rectangle(1) = {0, 0, 0, 2, 1};
Rectangle(2) = {2, 0, 0, 2, 1};
Disk(3) = {1, 0.5, 0, 0.3, 0.15};
BooleanDifference{ Surface{1}; Delete; }{ Surface{3}; Delete; }
Coherence;
e = 1e-6;
walls() = Curve In BoundingBox{-e, -e, -e, 4+e, e, e};
walls() += Curve In BoundingBox{-e, 1-e, -e, 4+e, 1+e, e};
Physical Curve("inlet", 1) = {Curve In BoundingBox{-e, -e, -e, e, 1+e, e}};
Physical Curve("outlet", 2) = {Curve In BoundingBox{4-e, -e, -e, 4+e, 1+e, e}};
Physical Curve("walls", 3) = {walls()};
Physical Curve("ellipse", 4) = {Curve In BoundingBox{0.7-e, 0.35-e, -e, 1.3+e, 0.65+e, e}};
Physical Surface("upstream", 10) = {1};
Physical Surface("downstream", 11) = {2};
Mesh.MeshSizeMax = 0.08;
