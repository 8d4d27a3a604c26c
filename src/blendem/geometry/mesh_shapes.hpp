#pragma once
// Closed triangle meshes of simple solids, with outward-facing triangles: the
// parts of the ribbon mixer and the shapes the SDF tests compare against their
// exact distances. Lengths in m.
#include <vector>

#include "blendem/geometry/triangle_mesh.hpp"

namespace blendem {

struct Point2 {
  double u = 0, v = 0;
};

TriangleMesh box_mesh(Vec3 lo, Vec3 hi);
// Icosahedron refined `refinements` times (20·4^n triangles), projected onto the sphere.
TriangleMesh sphere_mesh(Vec3 centre, double radius, int refinements);
// Solid cylinder from a to b with flat caps, `segments` sides.
TriangleMesh cylinder_mesh(Vec3 a, Vec3 b, double radius, int segments);
// A convex polygon in the (x, y) plane, counter-clockwise, extruded over z0..z1.
TriangleMesh extrude_convex(const std::vector<Point2>& profile, double z0, double z1);
// A convex section in the meridian plane (u = distance from the z axis, v = axial
// offset), counter-clockwise in (u, v), screwed about the z axis from angle θ0
// through `turn` rad while advancing `lead` (m per rad) along z: a helical ribbon.
// The section's v = 0 lies at z = z0 for θ = θ0. Flat end caps.
TriangleMesh helical_sweep(const std::vector<Point2>& section, double theta0, double turn, double z0, double lead,
                           int steps);

// Adds the faces of `part` to `mesh` as a separate closed shell.
void append_mesh(TriangleMesh& mesh, const TriangleMesh& part);
// Moves every vertex by `offset`.
void translate_mesh(TriangleMesh& mesh, Vec3 offset);

// A stadium (a rectangle with semicircular ends) centred at (u_c, 0), `length`
// long along u including the ends, `thickness` across, `arc_points` per end;
// counter-clockwise. Its area is (length − thickness)·thickness + π·thickness²/4.
std::vector<Point2> stadium(double u_c, double length, double thickness, int arc_points);

}  // namespace blendem
