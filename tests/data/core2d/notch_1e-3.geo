// The unit square with a square notch of side s = 1e-3 cut into its bottom edge at x = 0.77, meshed
// by gmsh at 0.1: `evomesh refine` of it looped in Enricher::step before issue 27's fix (a triangle
// whose circumcenter lay beyond a notch edge too short to split was queued again at once).
//     gmsh -2 notch_1e-3.geo -o notch_1e-3.msh -format msh41
s = 1e-3; x = 0.77; lc = 0.1;
Point(1) = {0, 0, 0, lc};
Point(2) = {x - s/2, 0, 0, lc};
Point(3) = {x - s/2, s, 0, lc};
Point(4) = {x + s/2, s, 0, lc};
Point(5) = {x + s/2, 0, 0, lc};
Point(6) = {1, 0, 0, lc};
Point(7) = {1, 1, 0, lc};
Point(8) = {0, 1, 0, lc};
For i In {1:7}
  Line(i) = {i, i+1};
EndFor
Line(8) = {8, 1};
Curve Loop(1) = {1:8};
Plane Surface(1) = {1};
Physical Curve("walls", 1) = {1:8};
Physical Surface("square", 2) = {1};
