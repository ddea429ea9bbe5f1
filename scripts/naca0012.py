#!/usr/bin/env python3
"""Writes a gmsh .geo of a NACA 0012 airfoil (chord 1, leading edge at the origin, closed trailing
edge) as two splines in the box [-2, 3] x [-1.5, 1.5], with the physical tags the endurance soak moves:
1 inflow (x = -2), 2 outflow (x = 3), 3 walls (y = +-1.5), 4 airfoil, and the surface 10 fluid.

usage: naca0012.py OUT.geo [--points N] [--size-airfoil H] [--size-box H]"""
import argparse
import math

parser = argparse.ArgumentParser()
parser.add_argument("out")
parser.add_argument("--points", type=int, default=60, help="spline points per side")
parser.add_argument("--size-airfoil", type=float, default=0.02)
parser.add_argument("--size-box", type=float, default=0.25)
a = parser.parse_args()


def thickness(x):  # the NACA 4-digit half-thickness at 12%, closed trailing edge (-0.1036 x^4)
    return 0.6 * (0.2969 * math.sqrt(x) - 0.1260 * x - 0.3516 * x**2 + 0.2843 * x**3 - 0.1036 * x**4)


lines = ["// NACA 0012 in a box: written by scripts/naca0012.py for scripts/soak.sh",
         "ha = %.17g;" % a.size_airfoil, "hb = %.17g;" % a.size_box]
# Cosine spacing: points cluster at the leading and trailing edges.
xs = [0.5 * (1 - math.cos(math.pi * i / a.points)) for i in range(a.points + 1)]
lines.append("Point(1) = {1, 0, 0, ha};  // trailing edge")
lines.append("Point(2) = {0, 0, 0, ha};  // leading edge")
upper, lower, p = [], [], 10
for x in reversed(xs[1:-1]):  # upper side, trailing edge to leading edge
    lines.append("Point(%d) = {%.17g, %.17g, 0, ha};" % (p, x, thickness(x)))
    upper.append(p)
    p += 1
for x in xs[1:-1]:  # lower side, leading edge to trailing edge
    lines.append("Point(%d) = {%.17g, %.17g, 0, ha};" % (p, x, -thickness(x)))
    lower.append(p)
    p += 1
lines.append("Spline(1) = {%s};" % ", ".join(map(str, [1] + upper + [2])))
lines.append("Spline(2) = {%s};" % ", ".join(map(str, [2] + lower + [1])))
lines += ["Point(3) = {-2, -1.5, 0, hb};", "Point(4) = {3, -1.5, 0, hb};", "Point(5) = {3, 1.5, 0, hb};", "Point(6) = {-2, 1.5, 0, hb};",
          "Line(3) = {3, 4};", "Line(4) = {4, 5};", "Line(5) = {5, 6};", "Line(6) = {6, 3};",
          "Curve Loop(1) = {3, 4, 5, 6};", "Curve Loop(2) = {1, 2};", "Plane Surface(1) = {1, 2};",
          'Physical Curve("inflow", 1) = {6};', 'Physical Curve("outflow", 2) = {4};', 'Physical Curve("walls", 3) = {3, 5};',
          'Physical Curve("airfoil", 4) = {1, 2};', 'Physical Surface("fluid", 10) = {1};']
open(a.out, "w").write("\n".join(lines) + "\n")
