// Made with gmsh 4.8: gmsh -3 gmsh41_part_cube.geo -clmin 0.5 -clmax 1 -format msh41 [-part N] [-part_ghosts] [-part_physicals] [-bin]
// (the _whole file without -part); tests/io/test_reader_limits.cpp reads each back as the whole mesh.
SetFactory("OpenCASCADE");
Box(1) = {0, 0, 0, 1, 1, 1};
Physical Volume("solid", 31) = {1};
Physical Surface("sides", 41) = {1, 2, 3, 4};
Physical Surface("caps", 42) = {5, 6};
Mesh.CharacteristicLengthMax = 1.0;
