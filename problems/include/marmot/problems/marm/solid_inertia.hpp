#pragma once
// Mass properties of the solids the MARM model is built from (solid cylinders, boxes, spheres and
// the hexagonal tile), and of a rigid body made of several of them (parallel-axis theorem).
// Every solid is uniform. Inertias are about the solid's centre of mass, in its own axes: a
// cylinder's and a prism's axis is z.

#include "marmot/dynamics/spatial.hpp"

namespace marmot::marm {

/// Principal moments (Ixx, Iyy, Izz) of a solid cylinder of radius r and length h along z:
/// Izz = m r^2 / 2, Ixx = Iyy = m (3 r^2 + h^2) / 12.
Vec3<double> solidCylinderInertia(double mass, double radius, double length);
/// A solid box of edges (sx, sy, sz): Ixx = m (sy^2 + sz^2) / 12, and so on.
Vec3<double> solidBoxInertia(double mass, const Vec3<double>& size);
/// A solid sphere: 2 m r^2 / 5 about every axis.
Vec3<double> solidSphereInertia(double mass, double radius);

/// Side a of a regular hexagon from its across-flats width w: a = w / sqrt(3).
double hexagonSide(double across_flats);
/// A regular hexagonal prism (side a, thickness t along z): Izz = 5 m a^2 / 12,
/// Ixx = Iyy = m (5 a^2 / 24 + t^2 / 12) (the hexagon's second moments are isotropic in its plane).
Vec3<double> hexagonalPrismInertia(double mass, double across_flats, double thickness);

/// Mass, centre of mass and inertia about the centre of mass of a rigid body, in its frame.
struct MassProperties {
  double mass = 0.0;
  Vec3<double> com = Vec3<double>::Zero();
  Mat3<double> inertia = Mat3<double>::Zero();  ///< about com, body axes (symmetric)
};

/// Adds a part (mass m, centre c, inertia Ic about c in body axes) to an accumulated body:
/// the new centre is the mass-weighted mean, inertias move to it by the parallel-axis theorem
/// I_O = I_c + m (|d|^2 1 - d d^T).
void addPart(MassProperties& body, double mass, const Vec3<double>& com, const Mat3<double>& inertia_about_com);

}  // namespace marmot::marm
