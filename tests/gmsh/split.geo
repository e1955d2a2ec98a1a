// A wing-like plate (0.1 m span, 0.05 m chord) in two materials: a
// leading-edge strip y < 0.01 ("spar") and the rest ("membrane"), both
// transfinite and recombined, sharing their edge; the root x = 0 is the
// physical curve "root" over both surfaces.
Point(1) = {0, 0, 0};
Point(2) = {0.1, 0, 0};
Point(3) = {0.1, 0.01, 0};
Point(4) = {0, 0.01, 0};
Point(5) = {0.1, 0.05, 0};
Point(6) = {0, 0.05, 0};
Line(1) = {1, 2};
Line(2) = {2, 3};
Line(3) = {3, 4};
Line(4) = {4, 1};
Line(5) = {3, 5};
Line(6) = {5, 6};
Line(7) = {6, 4};
Curve Loop(1) = {1, 2, 3, 4};
Plane Surface(1) = {1};
Curve Loop(2) = {-3, 5, 6, 7};
Plane Surface(2) = {2};
Transfinite Curve {1, 3, 6} = 11;
Transfinite Curve {2, 4} = 3;
Transfinite Curve {5, 7} = 5;
Transfinite Surface {1};
Transfinite Surface {2};
Recombine Surface {1, 2};
Physical Surface("spar") = {1};
Physical Surface("membrane") = {2};
Physical Curve("root") = {4, 7};
