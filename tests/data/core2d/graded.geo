// An ellipse (semi-axes 0.3, 0.1, centred at (1.5, 1)) in a channel [0,4] x [0,2], graded by its
// author: 0.02 on the ellipse, growing to 0.2 at 1.0 from it, and a finer wake (0.05) behind it.
SetFactory("OpenCASCADE");
Rectangle(1) = {0, 0, 0, 4, 2};
Disk(2) = {1.5, 1, 0, 0.3, 0.1};
BooleanDifference{ Surface{1}; Delete; }{ Surface{2}; Delete; }
e = 1e-6;
Physical Curve("inflow", 1) = {Curve In BoundingBox{-e,-e,-e,e,2+e,e}};
Physical Curve("outflow", 2) = {Curve In BoundingBox{4-e,-e,-e,4+e,2+e,e}};
Physical Curve("walls", 3) = {Curve In BoundingBox{-e,-e,-e,4+e,e,e}, Curve In BoundingBox{-e,2-e,-e,4+e,2+e,e}};
body() = Curve In BoundingBox{1.2-e,0.9-e,-e,1.8+e,1.1+e,e};
Physical Curve("body", 4) = {body()};
Physical Surface("fluid", 10) = {1};
Field[1] = Distance; Field[1].CurvesList = {body()}; Field[1].Sampling = 200;
Field[2] = Threshold; Field[2].InField = 1; Field[2].SizeMin = 0.02; Field[2].SizeMax = 0.2; Field[2].DistMin = 0.02; Field[2].DistMax = 1.0;
Field[3] = Box; Field[3].VIn = 0.05; Field[3].VOut = 0.2; Field[3].XMin = 1.8; Field[3].XMax = 3.5; Field[3].YMin = 0.8; Field[3].YMax = 1.2; Field[3].Thickness = 0.3;
Field[4] = Min; Field[4].FieldsList = {2, 3};
Background Field = 4;
Mesh.MeshSizeExtendFromBoundary = 0; Mesh.MeshSizeFromPoints = 0; Mesh.MeshSizeFromCurvature = 0;
