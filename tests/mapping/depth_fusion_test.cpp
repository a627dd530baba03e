#include "the_sean/mapping/depth_fusion.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "representation/identity_maps.hpp"
#include "the_sean/util/rng.hpp"
#include "the_sean/util/thread_pool.hpp"

namespace the_sean {
namespace {

RectifiedCamera Camera() { return RectifiedCamera::FromRig(testing::IdealRig(64, 48, 50.0, 0.1)); }

DepthPoint Student(const RectifiedCamera& cam, Vec2 x, double rho, double s2, double nu, double residual = 1.0) {
  DepthPoint p;
  p.x = x;
  p.inv_depth = rho;
  p.scale2 = s2;
  p.nu = nu;
  p.variance = nu / (nu - 2.0) * s2;
  p.residual = residual;
  p.p_cam = cam.Backproject(x, rho);
  return p;
}

TEST(StudentT, FusionMatchesHandComputedValues) {
  DepthPoint a;
  a.inv_depth = 1.0;
  a.scale2 = 0.01;
  a.nu = 3.0;
  a.age = 4;
  StudentTUpdate(1.1, 0.04, 5.0, &a);
  // nu' = min(3, 5) = 3; mu = (0.04 * 1.0 + 0.01 * 1.1) / 0.05 = 1.02;
  // s^2 = (3 + 0.1^2 / 0.05) / 4 * (0.01 * 0.04 / 0.05) = 0.8 * 0.008 = 0.0064; nu = 4; var = 2 s^2.
  EXPECT_NEAR(a.inv_depth, 1.02, 1e-15);
  EXPECT_NEAR(a.scale2, 0.0064, 1e-15);
  EXPECT_EQ(a.nu, 4.0);
  EXPECT_NEAR(a.variance, 0.0128, 1e-15);
  EXPECT_EQ(a.age, 5);
}

TEST(StudentT, CompatibilityIsTwoSigmaEitherWay) {
  EXPECT_TRUE(StudentTCompatible(1.0, 0.01, 1.19, 1e-6));   // within 2 sigma_a = 0.2
  EXPECT_TRUE(StudentTCompatible(1.0, 1e-6, 1.19, 0.01));   // within 2 sigma_b
  EXPECT_FALSE(StudentTCompatible(1.0, 0.01, 1.21, 0.01));  // outside both
}

TEST(Propagation, ForwardMotionAndScalarJacobian) {
  const RectifiedCamera cam = Camera();
  DepthPoint p = Student(cam, Vec2(40.0, 30.0), 0.5, 1e-4, 3.0);  // depth 2 m
  SE3 T_frame_cam = SE3::Identity();
  T_frame_cam.translation() = Vec3(0, 0, -0.5);  // the frame camera is 0.5 m further forward
  DepthPoint q;
  ASSERT_TRUE(PropagatePoint(p, T_frame_cam, cam, true, &q));
  EXPECT_NEAR(q.inv_depth, 1.0 / 1.5, 1e-12);
  // Pixel moves away from the principal point by the depth ratio.
  EXPECT_NEAR(q.x.x() - cam.cx, (40.0 - cam.cx) * 2.0 / 1.5, 1e-9);
  // d rho' / d rho = 1 / (1 + t_z rho)^2 at fixed bearing (exact for R = I).
  const double J = 1.0 / std::pow(1.0 - 0.5 * 0.5, 2);
  EXPECT_NEAR(q.scale2, J * J * 1e-4, 1e-15);
  EXPECT_NEAR(q.variance, 3.0 * q.scale2, 1e-15);
  const double h = 1e-6;
  DepthPoint ph = Student(cam, Vec2(40.0, 30.0), 0.5 + h, 1e-4, 3.0), qh;
  ASSERT_TRUE(PropagatePoint(ph, T_frame_cam, cam, true, &qh));
  EXPECT_NEAR((qh.inv_depth - q.inv_depth) / h, J, 1e-5);
  // Behind the camera / outside the image.
  T_frame_cam.translation() = Vec3(0, 0, -3.0);
  EXPECT_FALSE(PropagatePoint(p, T_frame_cam, cam, true, &q));
  T_frame_cam.translation() = Vec3(5.0, 0, 0);
  EXPECT_FALSE(PropagatePoint(p, T_frame_cam, cam, true, &q));
}

TEST(FuseSet, TargetsInsertFuseOcclusionReplace) {
  const RectifiedCamera cam = Camera();
  PointSet set;
  set.T_world_cam.push_back(SE3::Identity());
  set.points.push_back(Student(cam, Vec2(10.3, 20.6), 1.0, 1e-4, 3.0));
  DepthMap map(cam.width, cam.height);
  // Empty map: the 2x2 block {10, 11} x {20, 21} is filled at pixel centres, age 0.
  EXPECT_EQ(FuseSet(set, SE3::Identity(), cam, 0, &map), 0);
  ASSERT_EQ(map.size(), 4u);
  for (int r : {20, 21}) {
    for (int c : {10, 11}) {
      const DepthPoint* p = map.at(r, c);
      ASSERT_NE(p, nullptr);
      EXPECT_EQ(p->x, Vec2(c, r));
      EXPECT_EQ(p->age, 0);
      EXPECT_NEAR(p->p_cam.z(), 1.0, 1e-12);
    }
  }
  // Fusing a compatible estimate: 4 fusions, Student-t posterior, age + 2 (ESVO counts twice).
  EXPECT_EQ(FuseSet(set, SE3::Identity(), cam, 0, &map), 4);
  DepthPoint expect = Student(cam, Vec2(10.3, 20.6), 1.0, 1e-4, 3.0);
  StudentTUpdate(1.0, 1e-4, 3.0, &expect);
  EXPECT_NEAR(map.at(20, 10)->scale2, expect.scale2, 1e-18);
  EXPECT_EQ(map.at(20, 10)->nu, 4.0);
  EXPECT_EQ(map.at(20, 10)->age, 2);
  // Radius > 0: 3x3 block.
  DepthMap map3(cam.width, cam.height);
  FuseSet(set, SE3::Identity(), cam, 1, &map3);
  EXPECT_EQ(map3.size(), 9u);
  EXPECT_NE(map3.at(19, 9), nullptr);
  EXPECT_NE(map3.at(21, 11), nullptr);

  // Occlusion: a farther, incompatible estimate does not overwrite a clearly nearer one.
  PointSet far = set;
  far.points[0] = Student(cam, Vec2(10.3, 20.6), 0.5, 1e-6, 3.0, 0.1);
  const double before = map.at(20, 10)->inv_depth;
  EXPECT_EQ(FuseSet(far, SE3::Identity(), cam, 0, &map), 0);
  EXPECT_EQ(map.at(20, 10)->inv_depth, before);
  // Incompatible, not occluded, with smaller variance and residual: replaces.
  PointSet near = set;
  near.points[0] = Student(cam, Vec2(10.3, 20.6), 1.5, 1e-6, 3.0, 0.1);
  EXPECT_EQ(FuseSet(near, SE3::Identity(), cam, 0, &map), 0);
  EXPECT_NEAR(map.at(20, 10)->inv_depth, 1.5, 1e-12);
  EXPECT_EQ(map.at(20, 10)->x, Vec2(10.3, 20.6));
}

TEST(DepthMap, CleanKeepsValidOnly) {
  const RectifiedCamera cam = Camera();
  DepthMap map(cam.width, cam.height);
  DepthPoint good = Student(cam, Vec2(5, 5), 1.0, 1e-5, 3.0);
  good.age = 2;
  DepthPoint young = good, noisy = good, far = good;
  young.age = 0;
  noisy.variance = 1.0;
  far.inv_depth = 0.01;
  map.Insert(5, 5, good);
  map.Insert(5, 6, young);
  map.Insert(5, 7, noisy);
  map.Insert(5, 8, far);
  CleanMap(0.015 * 0.015, 1, 0.2, 2.0, &map);
  ASSERT_EQ(map.size(), 1u);
  EXPECT_NE(map.at(5, 5), nullptr);
  EXPECT_EQ(map.at(5, 6), nullptr);
  EXPECT_EQ(map.at(5, 8), nullptr);
}

TEST(Regularization, SmoothsClustersRemovesIsolatedPoints) {
  const RectifiedCamera cam = Camera();
  for (bool update : {true, false}) {
    DepthMap map(cam.width, cam.height);
    for (int r = 20; r < 25; ++r) {
      for (int c = 20; c < 25; ++c) {
        map.Insert(r, c, Student(cam, Vec2(c, r), 1.0 + 0.001 * ((r + c) % 3), 1e-4, 3.0));
      }
    }
    map.Insert(5, 50, Student(cam, Vec2(50, 5), 0.7, 1e-4, 3.0));  // isolated
    RegularizationParams p;
    p.update_map = update;
    ThreadPool pool(2);
    RegularizeMap(p, cam, &pool, &map);
    if (update) {
      EXPECT_EQ(map.size(), 25u);
      EXPECT_EQ(map.at(5, 50), nullptr);
    } else {
      EXPECT_EQ(map.size(), 26u);
      EXPECT_FALSE(map.at(5, 50)->valid());  // ESVO: invalidated but kept
    }
    // Cluster points take the fused mean of their compatible neighbourhood (within the spread).
    const DepthPoint* c = map.at(22, 22);
    ASSERT_NE(c, nullptr);
    EXPECT_GT(c->inv_depth, 1.0);
    EXPECT_LT(c->inv_depth, 1.002);
    if (update) {
      EXPECT_NEAR(c->p_cam.z(), 1.0 / c->inv_depth, 1e-12);
    }
  }
}

/// ESVO DepthRegularization::apply written densely (every pixel of the window, raster order):
/// the reference the windowed/vectorised RegularizeMap must reproduce bit for bit.
std::vector<double> DenseRegularization(const RegularizationParams& p, const DepthMap& m) {
  std::vector<double> out(m.size());
  const int W = m.width(), H = m.height(), R = p.radius;
  for (std::size_t i = 0; i < m.size(); ++i) {
    const DepthPoint& c = m.points()[i];
    out[i] = c.inv_depth;
    if (!c.valid()) continue;
    const int row = m.pixel(i) / W, col = m.pixel(i) % W;
    int n_valid = 0;
    for (int r = std::max(0, row - R); r <= std::min(H - 1, row + R); ++r) {
      for (int cc = std::max(0, col - R); cc <= std::min(W - 1, col + R); ++cc) {
        const DepthPoint* q = m.at(r, cc);
        n_valid += q != nullptr && q->valid();
      }
    }
    if (n_valid <= p.min_neighbours) {
      out[i] = -1.0;
      continue;
    }
    int n_close = 0;
    DepthPoint post;
    for (int r = std::max(0, row - R); r <= std::min(H - 1, row + R); ++r) {
      for (int cc = std::max(0, col - R); cc <= std::min(W - 1, col + R); ++cc) {
        const DepthPoint* q = m.at(r, cc);
        if (q == nullptr || !q->valid() || !StudentTCompatible(c.inv_depth, c.variance, q->inv_depth, q->variance)) {
          continue;
        }
        if (n_close++ == 0) {
          post = *q;
          continue;
        }
        const double nu = std::min(post.nu, q->nu);
        const double s2_sum = post.scale2 + q->scale2;
        const double mu = (q->scale2 * post.inv_depth + post.scale2 * q->inv_depth) / s2_sum;
        const double d = post.inv_depth - q->inv_depth;
        post.scale2 = (nu + d * d / s2_sum) / (nu + 1.0) * (post.scale2 * q->scale2) / s2_sum;
        post.nu = nu;
        post.inv_depth = mu;
      }
    }
    out[i] = n_close > p.min_close ? post.inv_depth : -1.0;
  }
  return out;
}

TEST(Regularization, BitIdenticalToDenseScanForAnyThreadCount) {
  const RectifiedCamera cam = Camera();
  // Two depth layers with noise, varied nu/scale, holes and invalid points: every branch
  // (invalid, too few neighbours, too few close, fused) and close sets of many lengths.
  std::vector<DepthPoint> pts;
  Rng rng(11);
  for (int r = 0; r < cam.height; ++r) {
    for (int c = 0; c < cam.width; ++c) {
      const double density = c < 40 ? 0.7 : 0.15;
      if (rng.Uniform() > density) continue;
      const double rho = (c + r < 50 ? 1.0 : 1.4) + 0.02 * rng.Normal();
      DepthPoint q = Student(cam, Vec2(c, r), rho, std::pow(10.0, rng.Uniform(-5.0, -3.0)), rng.Uniform(2.2, 6.0));
      if (rng.Uniform() < 0.05) q.inv_depth = -1.0;
      pts.push_back(q);
    }
  }
  // Inserted out of raster order (as fusion does).
  DepthMap map(cam.width, cam.height);
  for (std::size_t k = 0; k < pts.size(); ++k) {
    const DepthPoint& q = pts[(k * 7919) % pts.size()];
    map.Insert(static_cast<int>(q.x.y()), static_cast<int>(q.x.x()), q);
  }
  ASSERT_GT(map.size(), 1000u);
  RegularizationParams p;
  p.radius = 5;
  p.min_neighbours = 12;
  p.min_close = 10;
  p.update_map = false;
  const std::vector<double> want = DenseRegularization(p, map);
  int fused = 0, removed = 0;
  for (std::size_t i = 0; i < want.size(); ++i) {
    fused += want[i] > 0.0 && want[i] != map.points()[i].inv_depth;
    removed += want[i] == -1.0 && map.points()[i].valid();
  }
  EXPECT_GT(fused, 500);
  EXPECT_GT(removed, 20);
  for (int threads : {0, 1, 2, 3}) {
    DepthMap m = map;
    ThreadPool pool(std::max(1, threads));
    RegularizeMap(p, cam, threads == 0 ? nullptr : &pool, &m);
    ASSERT_EQ(m.size(), want.size());
    for (std::size_t i = 0; i < want.size(); ++i) {
      ASSERT_EQ(m.points()[i].inv_depth, want[i]) << "point " << i << " threads " << threads;
    }
  }
}

}  // namespace
}  // namespace the_sean
