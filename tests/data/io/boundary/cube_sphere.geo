// The unit cube with a spherical hole (radius 0.25 at the centre), surfaces only:
// gmsh -2 cube_sphere.geo -o cube_sphere.msh
SetFactory("OpenCASCADE");
Mesh.MeshSizeMin = 0.3;
Mesh.MeshSizeMax = 0.3;
Box(1) = {0, 0, 0, 1, 1, 1};
Sphere(2) = {0.5, 0.5, 0.5, 0.25};
BooleanDifference(3) = {Volume{1}; Delete;}{Volume{2}; Delete;};
Physical Surface("box", 1) = {1, 2, 3, 4, 5, 6};
Physical Surface("sphere", 2) = {7};
