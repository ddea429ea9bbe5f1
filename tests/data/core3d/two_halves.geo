// A box [0,2]x[0,1]x[0,1] cut by the plane x = 1 into two volumes (regions 21 "left", 22 "right"),
// the cut tagged 7 "cut": a flat interface that meets the outer walls (tag 1).
//     gmsh -3 two_halves.geo -o two_halves.msh -format msh41
SetFactory("OpenCASCADE");
Box(1) = {0, 0, 0, 1, 1, 1};
Box(2) = {1, 0, 0, 1, 1, 1};
BooleanFragments{ Volume{1}; Delete; }{ Volume{2}; Delete; }
e = 1e-6;
Physical Surface("cut", 7) = {Surface In BoundingBox{1-e,-e,-e,1+e,1+e,1+e}};
all() = Surface{:};
all() -= {Surface In BoundingBox{1-e,-e,-e,1+e,1+e,1+e}};
Physical Surface("walls", 1) = {all()};
Physical Volume("left", 21) = {Volume In BoundingBox{-e,-e,-e,1+e,1+e,1+e}};
Physical Volume("right", 22) = {Volume In BoundingBox{1-e,-e,-e,2+e,1+e,1+e}};
Mesh.MeshSizeMax = 0.15;
