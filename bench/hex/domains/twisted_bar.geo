SetFactory("OpenCASCADE");
n = 8;
For i In {0:n}
  For j In {0:3}
    b = Pi / 2 * i / n + Pi / 4 + j * Pi / 2;
    pt[j] = newp;
    Point(pt[j]) = {Sqrt(0.5) * Cos(b), Sqrt(0.5) * Sin(b), 4 * i / n};
  EndFor
  For j In {0:3}
    ln[j] = newl;
    Line(ln[j]) = {pt[j], pt[(j + 1) % 4]};
  EndFor
  w[i] = newll;
  Curve Loop(w[i]) = {ln[0], ln[1], ln[2], ln[3]};
EndFor
ThruSections(1) = {w[]};
