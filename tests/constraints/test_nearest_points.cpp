// The Newton polish of GJK's nearest points (constraints/src/shape_geometry.hpp) on box and
// cylinder pairs: hand-computed distances and points (side to side, rim to rim, cap to box face),
// the distance's gradient in B's pose against central differences with the polish and with FCL's
// GJK alone (the error it removes), and how often a separated pair certifies. Also the far-field
// cull's geometry: segment distances and the bounding capsules' lower bound on shape distances.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/narrowphase/distance.h>
#include <limits>
#include <random>

#include "../../constraints/src/shape_geometry.hpp"
#include "marmot/constraints/collision_model.hpp"

namespace marmot::constraints {
namespace {

using Vec3d = Vec3<double>;

SE3<double> pose(const Vec3d& p, const Vec3d& rpy = Vec3d::Zero()) {
  const Mat3<double> R = (Eigen::AngleAxisd(rpy.z(), Vec3d::UnitZ()) * Eigen::AngleAxisd(rpy.y(), Vec3d::UnitY()) *
                          Eigen::AngleAxisd(rpy.x(), Vec3d::UnitX()))
                             .toRotationMatrix();
  return SE3<double>(R, p);
}

std::shared_ptr<fcl::CollisionGeometryd> fclShape(const Shape& s) {
  if (s.type == ShapeType::Box) return std::make_shared<fcl::Boxd>(s.size.x(), s.size.y(), s.size.z());
  return std::make_shared<fcl::Cylinderd>(s.size.x(), s.size.y());
}

// FCL's GJK alone (libccd, 1e-15), as CollisionModel calls it before the polish.
SignedDistance gjkOnly(const Shape& a, const SE3<double>& oMa, const Shape& b, const SE3<double>& oMb) {
  auto transform = [](const SE3<double>& m) {
    fcl::Transform3d t = fcl::Transform3d::Identity();
    t.linear() = m.R;
    t.translation() = m.p;
    return t;
  };
  const fcl::CollisionObjectd oa(fclShape(a), transform(oMa)), ob(fclShape(b), transform(oMb));
  fcl::DistanceResultd r;
  fcl::distance(&oa, &ob, fcl::DistanceRequestd(true, false, 0.0, 0.0, 1e-15, fcl::GST_LIBCCD), r);
  SignedDistance out{r.min_distance, r.nearest_points[0], r.nearest_points[1], Vec3d::Zero()};
  out.normal = (out.point_b - out.point_a).normalized();
  return out;
}

// The distance's derivative in B's pose (translation, then rotation about B's origin), by
// central differences of `distance`, against what a term builds from the normal and point_b.
double gradientError(const Shape& a, const SE3<double>& oMa, const Shape& b, const SE3<double>& oMb,
                     const SignedDistance& d) {
  // 1e-6: the truncation error of 1e-5 reaches 6e-6 on rim-to-rim pairs 8 mm apart (d'' ~ 1/d);
  // the polished distances are exact to ~1e-16 m, so the rounding stays ~1e-10.
  const double h = 1e-6;
  double worst = 0.0;
  for (int i = 0; i < 6; ++i) {
    auto moved = [&](double t) {
      SE3<double> m = oMb;  // translated, or rotated about its own origin (world axes)
      if (i < 3)
        m.p[i] += t;
      else
        m.R = Eigen::AngleAxisd(t, Vec3d::Unit(i - 3)).toRotationMatrix() * oMb.R;
      return signedDistance(a, oMa, b, m).distance;
    };
    const double fd = (moved(h) - moved(-h)) / (2 * h);
    const double analytic = i < 3 ? d.normal[i] : (d.point_b - oMb.p).cross(d.normal)[i - 3];
    worst = std::max(worst, std::abs(fd - analytic));
  }
  return worst;
}

TEST(NearestPoints, CrossedCylindersSideToSide) {
  // Axes along x (at z = 0) and along y (at z = 0.5): nearest points on the axes' common normal.
  const Shape a = Shape::cylinder(0.05, 0.6), b = Shape::cylinder(0.08, 0.4);
  const SE3<double> oMa = pose({0, 0, 0}, {0, M_PI / 2, 0}), oMb = pose({0.1, -0.05, 0.5}, {M_PI / 2, 0, 0});
  const SignedDistance d = signedDistance(a, oMa, b, oMb);
  EXPECT_NEAR(d.distance, 0.5 - 0.05 - 0.08, 1e-13);
  EXPECT_LT((d.point_a - Vec3d(0.1, 0, 0.05)).norm(), 1e-12);
  EXPECT_LT((d.point_b - Vec3d(0.1, 0, 0.42)).norm(), 1e-12);
  EXPECT_LT((d.normal - Vec3d::UnitZ()).norm(), 1e-12);
}

TEST(NearestPoints, ParallelTubesCertifyOnTheirFlatSetOfNearestPairs) {
  // Two parallel tubes side by side (axes along x, 0.2 apart in y, overlapping over x in [0, 0.3]):
  // every pair facing each other across that overlap is nearest, and the Newton matrix of the
  // polish is singular along it (its eigenvalue branch). The polish corrects GJK's points across
  // the set, to the exact distance and normal, and keeps them on it.
  // The pair is turned by a generic rotation W, so that rounding leaves a residual gradient along
  // the flat set (axis-aligned, it is exactly zero there).
  const Shape a = Shape::cylinder(0.05, 0.6), b = Shape::cylinder(0.05, 0.6);
  const SE3<double> W = pose({0.1, -0.2, 0.3}, {0.3, -0.7, 1.1});
  const SE3<double> oMa = W * pose({0, 0, 0}, {0, M_PI / 2, 0}), oMb = W * pose({0.3, 0.2, 0}, {0, M_PI / 2, 0.0});
  const SignedDistance gjk = gjkOnly(a, oMa, b, oMb);
  const auto polished = detail::polishNearestPoints(a, oMa, b, oMb, gjk);
  ASSERT_TRUE(polished.has_value());
  EXPECT_NEAR(polished->distance, 0.2 - 0.1, 1e-15);
  EXPECT_LT((polished->normal - W.R * Vec3d::UnitY()).norm(), 1e-14);
  const Vec3d la = W.actInv(polished->point_a), lb = W.actInv(polished->point_b), lg = W.actInv(gjk.point_a);
  EXPECT_NEAR(la.x(), lb.x(), 1e-14);
  EXPECT_NEAR(la.x(), lg.x(), 1e-6) << "GJK put it at x = " << lg.x();
  EXPECT_GT(la.x(), 0.0);
  EXPECT_LT(la.x(), 0.3);
}

TEST(NearestPoints, CoaxialDiscsRimToRimAndCapToCap) {
  // Two coaxial discs of different radii, one above the other, tilted apart about x: rim to rim.
  const Shape a = Shape::cylinder(0.3, 0.02), b = Shape::cylinder(0.3, 0.02);
  // b is a copy of a shifted sideways by more than the diameter: the rims face each other.
  const SignedDistance d = signedDistance(a, pose({0, 0, 0}), b, pose({0.7, 0, 0.05}));
  // Nearest points: the rim points facing each other, (0.3, 0, 0.01) and (0.4, 0, 0.04).
  EXPECT_NEAR(d.distance, std::hypot(0.1, 0.03), 1e-13);
  EXPECT_LT((d.point_a - Vec3d(0.3, 0, 0.01)).norm(), 1e-12);
  EXPECT_LT((d.point_b - Vec3d(0.4, 0, 0.04)).norm(), 1e-12);
  // Stacked: cap to cap (the pair is not unique; any nearest pair has the vertical normal).
  const SignedDistance s = signedDistance(a, pose({0, 0, 0}), b, pose({0.1, 0.05, 0.07}));
  EXPECT_NEAR(s.distance, 0.05, 1e-13);
  EXPECT_LT((s.normal - Vec3d::UnitZ()).norm(), 1e-12);
}

TEST(NearestPoints, CylinderRimAboveABoxFace) {
  // A cylinder tilted 30 degrees about x above a box's top face: its lowest rim point.
  const Shape box = Shape::box(2.0, 2.0, 0.2), cyl = Shape::cylinder(0.1, 0.4);
  const double tilt = M_PI / 6, zc = 0.5;
  const SignedDistance d = signedDistance(box, pose({0, 0, 0}), cyl, pose({0.2, 0.1, zc}, {tilt, 0, 0}));
  const double lowest = zc - 0.2 * std::cos(tilt) - 0.1 * std::sin(tilt);
  EXPECT_NEAR(d.distance, lowest - 0.1, 1e-13);
  EXPECT_LT((d.normal - Vec3d::UnitZ()).norm(), 1e-12);
}

TEST(NearestPoints, PolishedGradientsMatchFiniteDifferencesWhereGjkDoesNot) {
  // Random separated cylinder/cylinder and box/cylinder pairs at 1 mm .. 0.1 m (a collision
  // margin's range). Measured (seed 7, 400 pairs): every pair certified; gradient error 5.4e-10
  // polished (central differences' own), 6.2e-4 with GJK's points; GJK's distance up to 1.6e-8 m
  // above the polished one.
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> U(-1.0, 1.0), size(0.03, 0.3), gap(1e-3, 0.1);
  int certified = 0, trials = 0;
  double worst_polished = 0.0, worst_gjk = 0.0, worst_distance_gap = 0.0;
  for (int i = 0; i < 400; ++i) {
    const Shape a = i % 3 == 2 ? Shape::box(size(rng), size(rng), size(rng)) : Shape::cylinder(size(rng), 2 * size(rng));
    const Shape b = Shape::cylinder(size(rng), 2 * size(rng));
    const SE3<double> oMa = pose({0, 0, 0}, {U(rng) * M_PI, U(rng) * M_PI, U(rng) * M_PI});
    const Vec3d dir = Vec3d(U(rng), U(rng), U(rng)).normalized();
    SE3<double> oMb = pose(Vec3d::Zero(), {U(rng) * M_PI, U(rng) * M_PI, U(rng) * M_PI});
    // Slide b along dir until it is `gap` away from a (the distance is monotone along dir once
    // separated: bisection on the GJK distance).
    const double target = gap(rng);
    double lo = 0.0, hi = 2.0;
    for (int k = 0; k < 60; ++k) {
      oMb.p = 0.5 * (lo + hi) * dir;
      (gjkOnly(a, oMa, b, oMb).distance > target ? hi : lo) = 0.5 * (lo + hi);
    }
    oMb.p = hi * dir;
    const SignedDistance raw = gjkOnly(a, oMa, b, oMb);
    if (!(raw.distance > 1e-4)) continue;
    ++trials;
    const auto polished = detail::polishNearestPoints(a, oMa, b, oMb, raw);
    if (!polished) continue;
    ++certified;
    // Any pair of surface points bounds the distance from above: the polish may only lower GJK's
    // (measured: by up to 1.6e-8 m, GJK's distance error at its 1e-15 tolerance on curved shapes).
    EXPECT_LE(polished->distance, raw.distance + 1e-14) << "pair " << i;
    EXPECT_GT(polished->distance, raw.distance - 1e-7) << "pair " << i;
    worst_distance_gap = std::max(worst_distance_gap, raw.distance - polished->distance);
    worst_polished = std::max(worst_polished, gradientError(a, oMa, b, oMb, *polished));
    worst_gjk = std::max(worst_gjk, gradientError(a, oMa, b, oMb, raw));
  }
  RecordProperty("worst_polished", std::to_string(worst_polished));
  RecordProperty("worst_gjk", std::to_string(worst_gjk));
  std::cout << "certified " << certified << " / " << trials << ", gradient error polished " << worst_polished
            << ", GJK alone " << worst_gjk << ", GJK distance above the polished by up to " << worst_distance_gap
            << "\n";
  EXPECT_GE(trials, 380);
  EXPECT_EQ(certified, trials);
  EXPECT_LT(worst_polished, 1e-8);
  EXPECT_GT(worst_gjk, 1000 * worst_polished);  // what the polish is for
}

TEST(NearestPoints, LeavesOverlappingAndSpherePairsToTheirOwnMethods) {
  const Shape a = Shape::cylinder(0.1, 0.4), s = Shape::sphere(0.1);
  SignedDistance overlapping{-0.01, Vec3d::Zero(), Vec3d::UnitX(), Vec3d::UnitX()};
  EXPECT_FALSE(detail::polishNearestPoints(a, pose({0, 0, 0}), a, pose({0.19, 0, 0}), overlapping));
  const SignedDistance d = gjkOnly(a, pose({0, 0, 0}), a, pose({0.5, 0, 0}));
  EXPECT_FALSE(detail::polishNearestPoints(a, pose({0, 0, 0}), s, pose({0.5, 0, 0}), d));
}

// --- the far-field cull of CollisionModel: bounding capsules and segment distances ---------------

TEST(BoundingCapsule, SegmentDistanceMatchesHandCasesAndDenseSampling) {
  // Crossed at right angles 1 apart; parallel and overlapping; end to end; point to segment.
  EXPECT_NEAR(detail::segmentDistance({-1, 0, 0}, {1, 0, 0}, {0, -1, 1}, {0, 1, 1}), 1.0, 1e-15);
  EXPECT_NEAR(detail::segmentDistance({0, 0, 0}, {2, 0, 0}, {1, 0.5, 0}, {3, 0.5, 0}), 0.5, 1e-15);
  EXPECT_NEAR(detail::segmentDistance({0, 0, 0}, {1, 0, 0}, {3, 0, 0}, {4, 0, 0}), 2.0, 1e-15);
  EXPECT_NEAR(detail::segmentDistance({0, 0, 0}, {0, 0, 0}, {1, -1, 1}, {1, 1, 1}), std::sqrt(2.0), 1e-15);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  auto point = [&] { return Vec3d(U(rng), U(rng), U(rng)); };
  for (int trial = 0; trial < 200; ++trial) {
    const Vec3d p0 = point(), p1 = point(), q0 = point(), q1 = trial % 10 == 0 ? q0 : point();
    const double d = detail::segmentDistance(p0, p1, q0, q1);
    double sampled = std::numeric_limits<double>::infinity();
    const int n = 400;
    for (int i = 0; i <= n; ++i)
      for (int j = 0; j <= n; ++j)
        sampled = std::min(sampled, (p0 + (p1 - p0) * (double(i) / n) - q0 - (q1 - q0) * (double(j) / n)).norm());
    // Sampling can only be above the minimum, and within half a sample step of each segment.
    EXPECT_LE(d, sampled + 1e-12) << "trial " << trial;
    EXPECT_GE(d, sampled - 0.5 * ((p1 - p0).norm() + (q1 - q0).norm()) / n - 1e-12) << "trial " << trial;
  }
}

TEST(BoundingCapsule, BoundsTheDistanceOfEveryShapePairFromBelow) {
  // capsule distance = segment distance - radii <= the shapes' distance (FCL with the polish), and
  // equal for two parallel cylinders side by side (their capsules touch the cylinders there).
  auto bound = [](const Shape& a, const SE3<double>& oMa, const Shape& b, const SE3<double>& oMb) {
    const BoundingCapsule ca = detail::boundingCapsule(a), cb = detail::boundingCapsule(b);
    const Vec3d ha = oMa.R * ca.half_axis, hb = oMb.R * cb.half_axis;
    return detail::segmentDistance(oMa.p - ha, oMa.p + ha, oMb.p - hb, oMb.p + hb) - ca.radius - cb.radius;
  };
  const Shape tube = Shape::cylinder(0.05, 0.55);
  EXPECT_NEAR(bound(tube, pose({0, 0, 0}), tube, pose({0.3, 0, 0.1})), 0.2, 1e-15);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> U(-1.0, 1.0), L(0.02, 0.6);
  auto shape = [&](int kind) {
    if (kind == 0) return Shape::box(L(rng), L(rng), L(rng));
    if (kind == 1) return Shape::cylinder(0.5 * L(rng), L(rng));
    return Shape::sphere(0.5 * L(rng));
  };
  int separated = 0;
  double tightest = std::numeric_limits<double>::infinity();
  for (int trial = 0; trial < 600; ++trial) {
    const Shape a = shape(trial % 3), b = shape((trial / 3) % 3);
    const SE3<double> oMa = pose(0.3 * Vec3d(U(rng), U(rng), U(rng)), 3.0 * Vec3d(U(rng), U(rng), U(rng)));
    const SE3<double> oMb = pose(Vec3d(U(rng), U(rng), U(rng)), 3.0 * Vec3d(U(rng), U(rng), U(rng)));
    const SignedDistance d = signedDistance(a, oMa, b, oMb, 1e-15, 1e-6);
    const double lower = bound(a, oMa, b, oMb);
    EXPECT_LE(lower, d.distance + 1e-9) << "trial " << trial << ": " << toString(a.type) << " / " << toString(b.type);
    if (d.distance > 0.0) ++separated, tightest = std::min(tightest, d.distance - lower);
  }
  EXPECT_GT(separated, 300);
  EXPECT_GE(tightest, -1e-9);
}

}  // namespace
}  // namespace marmot::constraints
