// Two squares side by side, [0,1]x[0,1] (region 1 "left") and [1,2]x[0,1] (region 2 "right"), with
// graded sizes (0.03 at the origin growing to 0.15): straight boundaries and a straight interface,
// where the element-field rules must be exact (tests/core2d/element_fields_test.cpp).
//     gmsh -2 two_squares.geo -o two_squares.msh -format msh41
SetFactory("OpenCASCADE");
Rectangle(1) = {0, 0, 0, 1, 1};
Rectangle(2) = {1, 0, 0, 1, 1};
BooleanFragments{ Surface{1}; Delete; }{ Surface{2}; Delete; }
e = 1e-6;
Physical Curve("walls", 1) = {Curve In BoundingBox{-e, -e, -e, 2+e, e, e}, Curve In BoundingBox{-e, 1-e, -e, 2+e, 1+e, e},
                              Curve In BoundingBox{-e, -e, -e, e, 1+e, e}, Curve In BoundingBox{2-e, -e, -e, 2+e, 1+e, e}};
Physical Surface("left", 1) = {Surface In BoundingBox{-e, -e, -e, 1+e, 1+e, e}};
Physical Surface("right", 2) = {Surface In BoundingBox{1-e, -e, -e, 2+e, 1+e, e}};
Mesh.MeshSizeFromPoints = 0;
Mesh.MeshSizeExtendFromBoundary = 0;
Field[1] = MathEval;
Field[1].F = "0.03 + 0.06 * Sqrt(x * x + y * y)";
Background Field = 1;
