// Mass properties of the MARM model: the hexagonal tile's inertia against an independent quadrature
// over the hexagon, the parallel-axis composition against whole solids, and the URDF's tile and
// link inertias.
#include <gtest/gtest.h>

#include <urdf_parser/urdf_parser.h>

#include <Eigen/Eigenvalues>
#include <array>
#include <cmath>
#include <numbers>

#include "marmot/problems/marm/marm_urdf.hpp"
#include "marmot/problems/marm/solid_inertia.hpp"

namespace marmot::marm {
namespace {

/// Second moments of a regular hexagonal prism (across flats w, thickness t, mass m) by quadrature,
/// without the closed form: the hexagon is cut into 6 triangles (centre, vertex k, vertex k + 1),
/// each integrated with the edge-midpoint rule (exact for quadratic integrands); the thickness with
/// 2-point Gauss-Legendre (exact for cubics). Returns (Ixx, Iyy, Izz, area).
std::array<double, 4> prismInertiaByQuadrature(double m, double w, double t) {
  const double circumradius = w / std::sqrt(3.0);  // the vertices; w is the distance between flats
  double area = 0.0, xx = 0.0, yy = 0.0;           // integrals of 1, x^2, y^2 over the hexagon
  for (int k = 0; k < 6; ++k) {
    const double a0 = std::numbers::pi / 3 * k, a1 = std::numbers::pi / 3 * (k + 1);
    const Eigen::Vector2d p0(0, 0), p1(circumradius * std::cos(a0), circumradius * std::sin(a0)),
        p2(circumradius * std::cos(a1), circumradius * std::sin(a1));
    const double tri = 0.5 * std::abs((p1 - p0).x() * (p2 - p0).y() - (p1 - p0).y() * (p2 - p0).x());
    for (const Eigen::Vector2d& mid : {Eigen::Vector2d(0.5 * (p0 + p1)), Eigen::Vector2d(0.5 * (p1 + p2)),
                                       Eigen::Vector2d(0.5 * (p2 + p0))}) {
      xx += tri / 3 * mid.x() * mid.x();
      yy += tri / 3 * mid.y() * mid.y();
    }
    area += tri;
  }
  double zz = 0.0;  // integral of z^2 over [-t/2, t/2], divided by t
  for (double s : {-1 / std::sqrt(3.0), 1 / std::sqrt(3.0)}) zz += 0.5 * std::pow(s * t / 2, 2);
  const double density_area = m / area;  // mass per unit area of the hexagon (thickness folded in)
  return {density_area * (yy + zz * area), density_area * (xx + zz * area), density_area * (xx + yy), area};
}

TEST(MarmInertia, HexagonalTileMatchesQuadrature) {
  const double m = 12.0, w = 1.2, t = 0.2;
  const auto [ixx, iyy, izz, area] = prismInertiaByQuadrature(m, w, t);
  const Vec3<double> closed = hexagonalPrismInertia(m, w, t);
  EXPECT_NEAR(area, 1.5 * std::sqrt(3.0) * std::pow(w / std::sqrt(3.0), 2), 1e-15);  // (3 sqrt3 / 2) a^2
  EXPECT_NEAR(closed.x(), ixx, 1e-13 * ixx);
  EXPECT_NEAR(closed.y(), iyy, 1e-13 * iyy);
  EXPECT_NEAR(closed.z(), izz, 1e-13 * izz);
  // The numbers: a = 0.69282 m, Izz = 5/12 m a^2 = 2.4 kg m^2, Ixx = m (5 a^2/24 + t^2/12) = 1.24 kg m^2.
  EXPECT_NEAR(hexagonSide(w), 0.6928203230275509, 1e-15);
  EXPECT_NEAR(closed.z(), 2.4, 1e-12);
  EXPECT_NEAR(closed.x(), 1.24, 1e-12);
}

TEST(MarmInertia, TileInTheUrdfHasThePrismInertiaAtItsCentre) {
  MarmParameters p;
  p.tile_on_arm = 2;
  const urdf::ModelInterfaceSharedPtr robot = urdf::parseURDF(marmUrdf(p));
  ASSERT_TRUE(robot);
  const auto tile = robot->getLink("tile");
  ASSERT_TRUE(tile && tile->inertial);
  const auto [ixx, iyy, izz, area] = prismInertiaByQuadrature(12.0, 1.2, 0.2);
  EXPECT_DOUBLE_EQ(tile->inertial->mass, 12.0);
  EXPECT_NEAR(tile->inertial->ixx, ixx, 1e-13 * ixx);
  EXPECT_NEAR(tile->inertial->iyy, iyy, 1e-13 * iyy);
  EXPECT_NEAR(tile->inertial->izz, izz, 1e-13 * izz);
  EXPECT_EQ(tile->inertial->ixy, 0.0);
  EXPECT_EQ(tile->inertial->origin.position.z, 0.0);
  // Its centre is half a thickness beyond the SIROM face, along the approach axis.
  const auto joint = robot->getJoint("tile_joint");
  EXPECT_DOUBLE_EQ(joint->parent_to_joint_origin_transform.position.z, 0.1);
  // Collision: the circumscribed cylinder (radius = hexagon side), 0.2 m thick.
  ASSERT_EQ(tile->collision_array.size(), 1u);
  const auto cylinder = std::dynamic_pointer_cast<urdf::Cylinder>(tile->collision_array[0]->geometry);
  ASSERT_TRUE(cylinder);
  EXPECT_NEAR(cylinder->radius, 1.2 / std::sqrt(3.0), 1e-15);
  EXPECT_DOUBLE_EQ(cylinder->length, 0.2);
}

TEST(MarmInertia, ParallelAxisCompositionRebuildsWholeSolids) {
  // Two halves of a cylinder along z, side by side along z, make the whole cylinder.
  const double m = 3.0, r = 0.05, h = 0.4;
  MassProperties body;
  const Vec3<double> half = solidCylinderInertia(m / 2, r, h / 2);
  addPart(body, m / 2, {0.1, -0.2, 0.3 + h / 4}, half.asDiagonal());
  addPart(body, m / 2, {0.1, -0.2, 0.3 - h / 4}, half.asDiagonal());
  EXPECT_NEAR(body.mass, m, 1e-15);
  EXPECT_LT((body.com - Vec3<double>(0.1, -0.2, 0.3)).norm(), 1e-15);
  EXPECT_LT((body.inertia - Mat3<double>(solidCylinderInertia(m, r, h).asDiagonal())).norm(), 1e-15);
  // Eight boxes make a box twice as large.
  MassProperties box;
  const Vec3<double> small(0.1, 0.2, 0.3);
  for (int i = 0; i < 8; ++i) {
    const Vec3<double> c(((i & 1) ? 0.5 : -0.5) * small.x(), ((i & 2) ? 0.5 : -0.5) * small.y(),
                         ((i & 4) ? 0.5 : -0.5) * small.z());
    addPart(box, 1.0, c, solidBoxInertia(1.0, small).asDiagonal());
  }
  EXPECT_LT((box.inertia - Mat3<double>(solidBoxInertia(8.0, 2 * small).asDiagonal())).norm(), 1e-14);
  // An off-axis part gives the products of inertia of the parallel-axis theorem.
  MassProperties pair;
  addPart(pair, 1.0, {1, 1, 0}, Mat3<double>::Zero());
  addPart(pair, 1.0, {-1, -1, 0}, Mat3<double>::Zero());
  EXPECT_NEAR(pair.inertia(0, 1), -2.0, 1e-15);
  EXPECT_NEAR(pair.inertia(2, 2), 4.0, 1e-15);
  EXPECT_THROW(solidCylinderInertia(-1.0, r, h), std::invalid_argument);
}

TEST(MarmInertia, EveryLinkInertiaIsPhysical) {
  for (MarmVariant variant : allMarmVariants()) {
    MarmParameters p = MarmParameters::preset(MarmPreset::Final, variant);
    p.tile_on_arm = 1;
    const urdf::ModelInterfaceSharedPtr robot = urdf::parseURDF(marmUrdf(p));
    ASSERT_TRUE(robot);
    for (const auto& [name, link] : robot->links_) {
      const auto& in = *link->inertial;
      Mat3<double> I;
      I << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
      const Vec3<double> moments = Eigen::SelfAdjointEigenSolver<Mat3<double>>(I).eigenvalues();
      EXPECT_GT(moments.minCoeff(), 0.0) << name;
      EXPECT_GE(moments[0] + moments[1], moments[2] * (1 + 1e-12)) << name << ": triangle inequality";
      // The centre of mass lies within the link's reach (a metre of its frame).
      const auto& c = in.origin.position;
      EXPECT_LT(std::sqrt(c.x * c.x + c.y * c.y + c.z * c.z), 1.0) << name;
    }
  }
}

}  // namespace
}  // namespace marmot::marm
