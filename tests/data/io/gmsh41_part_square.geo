// Made with gmsh 4.8: gmsh -2 gmsh41_part_square.geo -format msh41 [-part N] [-part_ghosts] [-part_no_topo] [-part_physicals] [-bin]
// (the _whole file without -part); tests/io/test_reader_limits.cpp reads each back as the whole mesh.
Point(1) = {0, 0, 0, 0.5};
Point(2) = {1, 0, 0, 0.5};
Point(3) = {1, 1, 0, 0.5};
Point(4) = {0, 1, 0, 0.5};
Line(1) = {1, 2};
Line(2) = {2, 3};
Line(3) = {3, 4};
Line(4) = {4, 1};
Curve Loop(1) = {1, 2, 3, 4};
Plane Surface(1) = {1};
Physical Curve("bottom", 11) = {1};
Physical Curve("walls", 12) = {2, 3, 4};
Physical Surface("plate", 21) = {1};
