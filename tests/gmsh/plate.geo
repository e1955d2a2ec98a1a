// Table 1 plate (1 m x 0.5 m) as a Gmsh geometry: one transfinite,
// recombined surface of 8 x 4 rectangles; the root edge x = 0 is the
// physical curve "root", the surface the physical surface "plate".
Point(1) = {0, 0, 0};
Point(2) = {1, 0, 0};
Point(3) = {1, 0.5, 0};
Point(4) = {0, 0.5, 0};
Line(1) = {1, 2};
Line(2) = {2, 3};
Line(3) = {3, 4};
Line(4) = {4, 1};
Curve Loop(1) = {1, 2, 3, 4};
Plane Surface(1) = {1};
Transfinite Curve {1, 3} = 9;
Transfinite Curve {2, 4} = 5;
Transfinite Surface {1};
Recombine Surface {1};
Physical Surface("plate") = {1};
Physical Curve("root") = {4};
Physical Point("tip_corner") = {3};
