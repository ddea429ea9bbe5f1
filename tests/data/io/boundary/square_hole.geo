// A square [0,3]^2 with a square hole [1,2]^2: the boundary for `evomesh mesh` (curves only).
// gmsh -1 square_hole.geo -o square_hole.msh; also -format msh22 and -bin.
lc = 1.0;
Point(1) = {0, 0, 0, lc}; Point(2) = {3, 0, 0, lc}; Point(3) = {3, 3, 0, lc}; Point(4) = {0, 3, 0, lc};
Point(5) = {1, 1, 0, lc}; Point(6) = {2, 1, 0, lc}; Point(7) = {2, 2, 0, lc}; Point(8) = {1, 2, 0, lc};
Line(1) = {1, 2}; Line(2) = {2, 3}; Line(3) = {3, 4}; Line(4) = {4, 1};
Line(5) = {5, 6}; Line(6) = {6, 7}; Line(7) = {7, 8}; Line(8) = {8, 5};
Curve Loop(1) = {1, 2, 3, 4}; Curve Loop(2) = {5, 6, 7, 8};
Plane Surface(1) = {1, 2};
Physical Curve("outer", 1) = {1, 2, 3, 4};
Physical Curve("inner", 2) = {5, 6, 7, 8};
