// A plate with a notch (a sharp corner), a circular hole and a circular inclusion (a second
// region), graded: fine at the hole. `gmsh -1 plate.geo -o plate.msh` gives the boundary lines
// that `evomesh mesh plate.msh` meshes (tests/apps/cli_test.cpp).
SetFactory("Built-in");
h = 0.12; hf = 0.03;
Point(1) = {0, 0, 0, h}; Point(2) = {2, 0, 0, h}; Point(3) = {2, 1, 0, h};
Point(4) = {1.1, 1, 0, h}; Point(5) = {1.0, 0.8, 0, hf}; Point(6) = {0.9, 1, 0, h}; Point(7) = {0, 1, 0, h};
Line(1) = {1, 2}; Line(2) = {2, 3}; Line(3) = {3, 4}; Line(4) = {4, 5}; Line(5) = {5, 6}; Line(6) = {6, 7}; Line(7) = {7, 1};
// the hole, centre (0.5, 0.5), radius 0.2
Point(10) = {0.5, 0.5, 0, hf}; Point(11) = {0.7, 0.5, 0, hf}; Point(12) = {0.5, 0.7, 0, hf}; Point(13) = {0.3, 0.5, 0, hf}; Point(14) = {0.5, 0.3, 0, hf};
Circle(11) = {11, 10, 12}; Circle(12) = {12, 10, 13}; Circle(13) = {13, 10, 14}; Circle(14) = {14, 10, 11};
// the inclusion, centre (1.5, 0.5), radius 0.25
Point(20) = {1.5, 0.5, 0, h}; Point(21) = {1.75, 0.5, 0, h}; Point(22) = {1.5, 0.75, 0, h}; Point(23) = {1.25, 0.5, 0, h}; Point(24) = {1.5, 0.25, 0, h};
Circle(21) = {21, 20, 22}; Circle(22) = {22, 20, 23}; Circle(23) = {23, 20, 24}; Circle(24) = {24, 20, 21};
Physical Curve("outer", 1) = {1, 2, 3, 6, 7};
Physical Curve("notch", 2) = {4, 5};
Physical Curve("hole", 3) = {11, 12, 13, 14};
Physical Curve("inclusion", 4) = {21, 22, 23, 24};
