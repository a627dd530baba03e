// Ray casting: exact depth of planes, nearest hit, ray tables of the real calibrations.

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "events/sim_test_util.hpp"
#include "testing/test_utils.hpp"
#include "the_sean/geometry/calibration_io.hpp"
#include "the_sean/util/rng.hpp"

namespace the_sean {
namespace {

TEST(RenderDepth, FrontoParallelPlaneDepthIsExact) {
  const RayTable rays = RayTable::Pinhole(40, 30, 35.0, 35.0, 19.5, 14.5);
  const double z0 = 2.5;
  const Scene scene = testing::FrontoParallelPlane(z0, 10.0, 0.01);
  std::vector<double> depth;
  std::vector<int> plane;
  RenderDepth(scene, rays, SE3::Identity(), &depth, &plane);
  for (std::size_t i = 0; i < depth.size(); ++i) {
    ASSERT_EQ(depth[i], z0) << "pixel " << i;  // bit-exact: n . r = 1, d = z0
    ASSERT_EQ(plane[i], 0);
  }
}

TEST(RenderDepth, PlaneFacingARotatedCameraHasConstantDepth) {
  // Camera rotated and translated; plane parallel to its image plane at depth z0 in its frame.
  const RayTable rays = RayTable::Pinhole(40, 30, 35.0, 35.0, 19.5, 14.5);
  const SE3 T_world_cam = MakeSE3(Eigen::Quaterniond(Eigen::AngleAxisd(0.7, Vec3(0.2, 1.0, 0.4).normalized())),
                                  Vec3(12.0, -3.0, 40.0));
  const double z0 = 3.75;
  Scene scene;
  ScenePlane p = MakeRect(T_world_cam * Vec3(-8, -8, z0), T_world_cam.linear() * Vec3::UnitX(),
                          T_world_cam.linear() * Vec3::UnitY(), 16, 16, 0, "facing");
  scene.planes.push_back(p);
  std::vector<double> depth;
  RenderDepth(scene, rays, T_world_cam, &depth);
  for (double z : depth) ASSERT_NEAR(z, z0, 1e-12 * z0);
}

TEST(RenderDepth, NearestPlaneWinsAndHolesAreZero) {
  const RayTable rays = RayTable::Pinhole(40, 30, 35.0, 35.0, 19.5, 14.5);
  Scene scene = testing::FrontoParallelPlane(4.0, 10.0, 0.01);
  // A small square at 1.5 m covering the centre, and a region with nothing (far right).
  scene.planes.push_back(MakeRect(Vec3(-0.1, -0.1, 1.5), Vec3::UnitX(), Vec3::UnitY(), 0.2, 0.2, 0, "near"));
  scene.planes[0].size_u = 10.0 + 4.0 * 10.0 / 35.0;  // the wall ends 10 px right of the centre
  std::vector<double> depth;
  std::vector<int> plane;
  RenderDepth(scene, rays, SE3::Identity(), &depth, &plane);
  const auto at = [&](int x, int y) { return depth[static_cast<std::size_t>(y) * 40 + x]; };
  EXPECT_EQ(at(20, 15), 1.5);    // centre: the near square occludes the wall
  EXPECT_EQ(at(5, 15), 4.0);     // wall
  EXPECT_EQ(at(35, 15), 0.0);    // beyond the wall's edge: no hit
  // The square spans +-0.1 m at 1.5 m: +-2.33 px around the centre 19.5.
  EXPECT_EQ(at(18, 15), 1.5);
  EXPECT_EQ(at(17, 15), 4.0);
}

TEST(RenderDepth, GroundPlaneEndingJustBehindTheCameraIsHitEverywhereBelowTheHorizon) {
  // Regression (DSEC twin flood): a road rectangle whose near edge is close to the camera's z = 0
  // plane is clipped at z_clip into a polygon with vertices ~1e4 ray units away; its culling
  // polygon must still contain every ray that hits it. Camera 1.6 m above a 26 m wide road,
  // looking along it, turned by `yaw`; the near-left corner of the road lies at depth zc, around
  // the clip plane z = 1e-3 (the culling of the old code lost ~1000 pixels in most of these cases).
  const RayTable rays = RayTable::Pinhole(64, 48, 40.0, 40.0, 31.5, 23.5);
  const double h = 1.6;
  for (double yaw : {0.05, 0.1, 0.2, -0.05, -0.1, -0.2})
  for (double zc : {2e-2, 3e-3, 1.5e-3, 1.1e-3, 1.0001e-3, 9e-4, 5e-4, 1e-4, -1e-3, -0.1}) {
    Scene scene;
    // Camera frame: x right, y down, z forward; the road is the plane y = h.
    const Vec3 ex(std::sin(yaw), 0.0, std::cos(yaw)), ey(std::cos(yaw), 0.0, -std::sin(yaw));
    const double s = (13.0 * std::sin(yaw) - zc) / std::cos(yaw);  // road start behind the camera along ex
    const Vec3 origin = Vec3(0.0, h, 0.0) - s * ex - 13.0 * ey;
    scene.planes.push_back(MakeRect(origin, ex, ey, 20.0 + s, 26.0, 0, "road"));
    std::vector<double> depth;
    RenderDepth(scene, rays, SE3::Identity(), &depth);
    std::vector<CameraPlane<float>> planes;
    CameraPlanes<float>(scene, SE3::Identity(), 1e-3, rays.x_min, rays.x_max, rays.y_min, rays.y_max, &planes);
    const TileGrid grid = TileGrid::Build(rays, 16);
    std::vector<int32_t> cand;
    for (int y = 0; y < rays.height; ++y) {
      for (int x = 0; x < rays.width; ++x) {
        const std::size_t i = static_cast<std::size_t>(y) * rays.width + x;
        const double ry = rays.y[i], rx = rays.x[i];
        const double z = h / ry;  // analytic depth of the plane y = h along (rx, ry, 1)
        const Vec3 pt(rx * z, h, z);
        const double along = pt.dot(ex) + s, lateral = pt.dot(ey) + 13.0;
        const bool inside = ry > 0 && along > 0.05 && along < 20.0 + s - 0.05 && lateral > 0.05 && lateral < 25.95 &&
                            z > 1e-3;
        if (!inside) continue;
        ASSERT_NEAR(depth[i], z, 1e-9 * z) << "yaw " << yaw << " zc " << zc << ", pixel " << x << "," << y;
        const int t = (y / 16) * grid.nx + x / 16;
        TileCandidates(planes, grid, t, &cand);
        ASSERT_EQ(cand.size(), 1u) << "yaw " << yaw << " zc " << zc << ": tile " << t << " lost the road";
      }
    }
  }
}

// n rectangles with origins uniform in the box [lo, hi], random orientations and sides uniform in
// [side_lo, side_hi].
Scene RandomRects(Rng* rng, int n, const Vec3& lo, const Vec3& hi, double side_lo, double side_hi) {
  Scene scene;
  for (int k = 0; k < n; ++k) {
    const Vec3 o(rng->Uniform(lo.x(), hi.x()), rng->Uniform(lo.y(), hi.y()), rng->Uniform(lo.z(), hi.z()));
    const double a = rng->Uniform(0.0, 6.283185307179586);
    const Vec3 u(std::cos(a), std::sin(a), rng->Uniform(-0.5, 0.5));
    const Vec3 w = u.cross(Vec3(rng->Uniform(-1.0, 1.0), rng->Uniform(-1.0, 1.0), 1.0)).normalized();
    scene.planes.push_back(
        MakeRect(o, u.normalized(), w, rng->Uniform(side_lo, side_hi), rng->Uniform(side_lo, side_hi), 0, "p"));
  }
  return scene;
}

TEST(TileCandidates, CompactBoxesAndPrecomputedSpheresGiveTheSameCulling) {
  // The renderer's fast paths (bounding spheres precomputed, boxes read from a compact array and
  // compared in float lanes) must select exactly the planes of the reference code, including
  // tiles whose box edge lies exactly on, or one double step beside, a plane's float box edge.
  const RayTable rays = RayTable::Pinhole(96, 64, 60.0, 60.0, 47.5, 31.5);
  Rng rng(7);
  const Scene scene = RandomRects(&rng, 60, Vec3(-4.0, -3.0, 0.5), Vec3(4.0, 3.0, 8.0), 0.1, 3.0);
  const std::vector<double> spheres = PlaneSpheres(scene);
  TileGrid grid = TileGrid::Build(rays, 16);
  int exact_edges = 0, tested = 0;
  for (int f = 0; f < 20; ++f) {
    const SE3 T = MakeSE3(Mat3(Eigen::AngleAxisd(0.05 * f, Vec3(0.2, 1.0, 0.1).normalized())),
                          Vec3(0.1 * f - 1.0, 0.05 * f, -0.5));
    std::vector<CameraPlane<float>> ref, fast;
    CameraPlanes<float>(scene, T, 1e-3, rays.x_min, rays.x_max, rays.y_min, rays.y_max, &ref);
    CameraPlanes<float>(scene, T, 1e-3, rays.x_min, rays.x_max, rays.y_min, rays.y_max, &fast, &spheres);
    ASSERT_EQ(ref.size(), fast.size());
    ASSERT_GT(ref.size(), 3u);
    for (std::size_t i = 0; i < ref.size(); ++i) {
      ASSERT_EQ(ref[i].plane, fast[i].plane);
      ASSERT_EQ(ref[i].zmin, fast[i].zmin);
    }
    std::vector<float> boxes;
    CompactBoxes(ref, &boxes);
    // Move some tile boxes onto (or one double step beside) a plane's box edge.
    TileGrid g = grid;
    for (std::size_t t = 0; t < g.size(); ++t) {
      const auto& p = ref[(t / 12) % ref.size()];
      const double step = std::nextafter(1.0, 2.0) - 1.0;
      const int side = static_cast<int>(t % 4), kind = static_cast<int>((t / 4) % 3);  // kind: on, beyond, inside
      const double e = side == 0 ? p.bx1 : side == 1 ? p.bx0 : side == 2 ? p.by1 : p.by0;
      const double d = (kind == 0 ? 0.0 : kind == 1 ? 1.0 : -1.0) * step * std::max(1.0, std::abs(e));
      // The other axis covers the plane's box; this axis starts at the edge, beyond (d > 0) or inside it.
      if (side < 2) {
        g.by0[t] = p.by0 - 1.0;
        g.by1[t] = p.by1 + 1.0;
        g.bx0[t] = side == 0 ? e + d : e - d - 0.01;
        g.bx1[t] = side == 0 ? e + d + 0.01 : e - d;
      } else {
        g.bx0[t] = p.bx0 - 1.0;
        g.bx1[t] = p.bx1 + 1.0;
        g.by0[t] = side == 2 ? e + d : e - d - 0.01;
        g.by1[t] = side == 2 ? e + d + 0.01 : e - d;
      }
      ++exact_edges;
    }
    std::vector<int32_t> a, b, c, d;
    // Binned over the modified grid (bins of 1, 2 and 3 tiles), in by-depth and in scene order
    // (whose candidate lists SortCandidates puts nearest first).
    std::vector<CameraPlane<float>> scene_order;
    CameraPlanes<float>(scene, T, 1e-3, rays.x_min, rays.x_max, rays.y_min, rays.y_max, &scene_order, &spheres,
                        PlaneOrder::kScene);
    ASSERT_EQ(scene_order.size(), ref.size());
    std::vector<float> scene_boxes, scene_zmin;
    CompactBoxes(scene_order, &scene_boxes, &scene_zmin);
    PlaneBins bins[3], scene_bins;
    for (int k = 0; k < 3; ++k) {
      bins[k].Init(g, k + 1);
      bins[k].Build(boxes.data(), ref.size());
    }
    scene_bins.Init(g, 2);
    scene_bins.Build(scene_boxes.data(), scene_order.size());
    for (int t = 0; t < static_cast<int>(g.size()); ++t) {
      TileCandidates(ref, g, t, &a);
      TileCandidates(ref, boxes.data(), g, t, &b);
      ASSERT_EQ(a, b) << "frame " << f << " tile " << t;
      for (int k = 0; k < 3; ++k) {
        TileCandidates(ref, boxes.data(), bins[k], g, t, &c);
        ASSERT_EQ(a, c) << "frame " << f << " tile " << t << " bins of " << k + 1 << " tiles";
      }
      TileCandidates(scene_order, scene_boxes.data(), scene_bins, g, t, &d);
      SortCandidates(scene_zmin.data(), d.data(), static_cast<int>(d.size()));
      ASSERT_EQ(a.size(), d.size()) << "frame " << f << " tile " << t;
      for (std::size_t i = 0; i < a.size(); ++i) ASSERT_EQ(ref[a[i]].plane, scene_order[d[i]].plane) << "tile " << t;
      tested += !a.empty();
    }
  }
  EXPECT_GT(exact_edges, 100);
  EXPECT_GT(tested, 100);
}

TEST(TileMask, PreCulledPlanesGiveTheMarkedTilesTheSameCandidates) {
  // CameraPlanes with a mask of some tiles leaves out planes (here: 200 small planes scattered up
  // to 60 m, most of them far and small, as a street's) while every marked tile keeps exactly the
  // candidate planes, in the same order, that it has with all planes.
  const RayTable rays = RayTable::Pinhole(160, 120, 100.0, 100.0, 79.5, 59.5);
  Rng rng(11);
  const Scene scene = RandomRects(&rng, 200, Vec3(-6.0, -4.0, 1.0), Vec3(6.0, 4.0, 60.0), 0.05, 1.5);
  const std::vector<double> spheres = PlaneSpheres(scene);
  const TileGrid grid = TileGrid::Build(rays, 16);
  TileMask mask;
  mask.Init(grid);
  int dropped = 0, compared = 0;
  for (int f = 0; f < 20; ++f) {
    const SE3 T = MakeSE3(Mat3(Eigen::AngleAxisd(0.03 * f, Vec3(0.1, 1.0, 0.2).normalized())), Vec3(0.2 * f, 0.0, -0.3 * f));
    std::vector<char> marked(grid.size());
    for (auto& m : marked) m = rng.Uniform(0.0, 1.0) < 0.2;
    mask.Mark(static_cast<int>(grid.size()), [&](int t) { return marked[static_cast<std::size_t>(t)] != 0; });
    std::vector<CameraPlane<float>> all, some;
    CameraPlanes<float>(scene, T, 1e-3, rays.x_min, rays.x_max, rays.y_min, rays.y_max, &all, &spheres, PlaneOrder::kScene);
    CameraPlanes<float>(scene, T, 1e-3, rays.x_min, rays.x_max, rays.y_min, rays.y_max, &some, &spheres, PlaneOrder::kScene,
                        &mask);
    dropped += static_cast<int>(all.size() - some.size());
    auto lists = [&](const std::vector<CameraPlane<float>>& planes, int t) {
      std::vector<float> boxes;
      CompactBoxes(planes, &boxes);
      std::vector<int32_t> cand;
      TileCandidates(planes, boxes.data(), grid, t, &cand);
      std::vector<int32_t> ids;
      for (int32_t c : cand) ids.push_back(planes[static_cast<std::size_t>(c)].plane);
      return ids;
    };
    for (int t = 0; t < static_cast<int>(grid.size()); ++t) {
      if (!marked[static_cast<std::size_t>(t)]) continue;
      ASSERT_EQ(lists(all, t), lists(some, t)) << "frame " << f << " tile " << t;
      compared += !lists(all, t).empty();
    }
  }
  EXPECT_GT(dropped, 200);  // the pre-cull is not vacuous
  EXPECT_GT(compared, 50);
}

TEST(PlaneSpheres, GroupCullsLeaveOutOnlyPlanesTheirOwnCullsLeaveOut) {
  // Groups of kSphereGroup consecutive planes, each group a cluster of nearby rectangles (as a
  // street segment's), the clusters scattered around, behind and far in front of the camera. With
  // the group spheres, CameraPlanes must give exactly the planes of its reference without them
  // (own spheres only), with and without a tile mask; the same spheres with the group radii shrunk
  // lose planes, so the group culls are exercised.
  const RayTable rays = RayTable::Pinhole(160, 120, 100.0, 100.0, 79.5, 59.5);
  Rng rng(5);
  Scene scene;
  for (int g = 0; g < 48; ++g) {
    const Vec3 lo(rng.Uniform(-20.0, 20.0), rng.Uniform(-6.0, 6.0), rng.Uniform(-10.0, 40.0));
    const Scene cluster = RandomRects(&rng, kSphereGroup, lo, lo + Vec3(3.0, 3.0, 3.0), 0.3, 2.0);
    scene.planes.insert(scene.planes.end(), cluster.planes.begin(), cluster.planes.end());
  }
  scene.planes.push_back(MakeRect(Vec3(-1.0, -1.0, 5.0), Vec3::UnitX(), Vec3::UnitY(), 2.0, 2.0, 0, "last"));  // a group of one
  const std::vector<double> spheres = PlaneSpheres(scene);
  ASSERT_EQ(spheres.size(), PlaneSpheresSize(scene.planes.size()));
  std::vector<double> shrunk = spheres;
  for (std::size_t k = 4 * scene.planes.size() + 3; k < shrunk.size(); k += 4) shrunk[k] *= 0.3;
  const TileGrid grid = TileGrid::Build(rays, 16);
  TileMask mask;
  mask.Init(grid);
  auto ids = [](const std::vector<CameraPlane<float>>& planes) {
    std::vector<int32_t> v;
    for (const auto& p : planes) v.push_back(p.plane);
    return v;
  };
  int visible = 0, lost_when_shrunk[2] = {0, 0};  // without, with mask
  for (int f = 0; f < 48; ++f) {
    const SE3 T = MakeSE3(Mat3(Eigen::AngleAxisd(0.13 * f, Vec3(0.1, 1.0, 0.1).normalized())), Vec3(0.25 * f - 6.0, 0.0, 0.2 * f));
    std::vector<char> marked(grid.size());
    for (auto& m : marked) m = rng.Uniform(0.0, 1.0) < 0.2;
    mask.Mark(static_cast<int>(grid.size()), [&](int t) { return marked[static_cast<std::size_t>(t)] != 0; });
    for (const TileMask* m : {static_cast<const TileMask*>(nullptr), static_cast<const TileMask*>(&mask)}) {
      std::vector<CameraPlane<float>> ref, grouped, wrong;
      CameraPlanes<float>(scene, T, 1e-3, rays.x_min, rays.x_max, rays.y_min, rays.y_max, &ref, nullptr, PlaneOrder::kScene, m);
      CameraPlanes<float>(scene, T, 1e-3, rays.x_min, rays.x_max, rays.y_min, rays.y_max, &grouped, &spheres, PlaneOrder::kScene, m);
      CameraPlanes<float>(scene, T, 1e-3, rays.x_min, rays.x_max, rays.y_min, rays.y_max, &wrong, &shrunk, PlaneOrder::kScene, m);
      ASSERT_EQ(ids(ref), ids(grouped)) << "frame " << f << (m != nullptr ? " with mask" : "");
      for (std::size_t i = 0; i < ref.size(); ++i) {
        ASSERT_EQ(ref[i].zmin, grouped[i].zmin);
        ASSERT_EQ(ref[i].bx0, grouped[i].bx0);
        ASSERT_EQ(ref[i].by1, grouped[i].by1);
      }
      visible += static_cast<int>(ref.size());
      lost_when_shrunk[m != nullptr] += static_cast<int>(ref.size() - wrong.size());
    }
  }
  EXPECT_GT(visible, 200);
  EXPECT_GT(lost_when_shrunk[0], 20);  // the cone cull of groups
  EXPECT_GT(lost_when_shrunk[1], 20);  // and their mask cull
}

TEST(PlaneBins, ATileVisitsOnlyThePlanesOfItsBinsAndEveryPlaneItsBoxMeets) {
  // Analytic boxes on a 8 x 6 grid of unit tiles (tile (i, j) = [i, i+1] x [j, j+1]), bins of 2 x 2
  // tiles: a small box inside tile (1, 1) is visited by the tiles of bin (0, 0) only; a box over
  // the whole grid and a box with a NaN corner by every tile; a box on the shared edge x = 2 by the
  // tiles on both sides.
  TileGrid g;
  g.nx = 8;
  g.ny = 6;
  for (int j = 0; j < g.ny; ++j) {
    for (int i = 0; i < g.nx; ++i) {
      g.bx0.push_back(i);
      g.bx1.push_back(i + 1);
      g.by0.push_back(j);
      g.by1.push_back(j + 1);
    }
  }
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const std::vector<float> boxes = {1.2f, 1.8f, 1.2f, 1.8f,  -5.0f, 50.0f, -5.0f, 50.0f,
                                    nan,  1.0f, 2.0f, 3.0f,  2.0f,  2.0f,  0.5f,  0.5f};
  PlaneBins bins;
  bins.Init(g, 2);
  bins.Build(boxes.data(), 4);
  EXPECT_EQ(bins.bins_x(), 4);
  EXPECT_EQ(bins.bins_y(), 3);
  for (int t = 0; t < static_cast<int>(g.size()); ++t) {
    std::vector<std::size_t> seen;
    bins.ForTile(t, [&](std::size_t i) { seen.push_back(i); });
    const int i = t % g.nx, j = t / g.nx;
    std::vector<std::size_t> want;
    // Tile i spans bins floor(i / 2) .. floor((i + 1) / 2) (its right edge i + 1 lies in the next bin
    // for odd i); the small box is in bin (0, 0), reached by tiles 0-1 in each axis.
    const int bx_lo = std::min(3, i / 2), bx_hi = std::min(3, (i + 1) / 2);
    const int by_lo = std::min(2, j / 2);
    if (bx_lo == 0 && by_lo == 0) want.push_back(0);
    want.push_back(1);
    want.push_back(2);
    if (bx_lo <= 1 && bx_hi >= 1 && by_lo == 0) want.push_back(3);
    EXPECT_EQ(seen, want) << "tile " << i << "," << j;
  }
}

TEST(RayTable, RealCalibrationsReprojectToTheirPixels) {
  const StereoRig rigs[] = {
      LoadEsvoCalibration(testing::SharedData("calib/rpg/left.yaml"), testing::SharedData("calib/rpg/right.yaml")),
      LoadKalibrCamchain(testing::SharedData("calib/mvsec/camchain-imucam-indoor_flying.yaml")),
      LoadDsecCamToCam(testing::SharedData("calib/dsec/zurich_city_04_a/cam_to_cam.yaml"))};
  for (const auto& rig : rigs) {
    for (const CameraIntrinsics* cam : {&rig.left, &rig.right}) {
      const RayTable r = RayTable::FromCamera(*cam);
      double worst = 0.0;
      for (int y = 0; y < r.height; y += 3) {
        for (int x = 0; x < r.width; x += 3) {
          const std::size_t i = static_cast<std::size_t>(y) * r.width + x;
          Vec2 px;
          ASSERT_TRUE(cam->Project(Vec3(r.x[i], r.y[i], 1.0), &px));
          worst = std::max(worst, (px - Vec2(x, y)).norm());
        }
      }
      EXPECT_LT(worst, 1e-6) << rig.source;
      // The magnification bound is at least the focal length near the centre.
      EXPECT_GT(r.mag_max, 0.95 * std::min(cam->fx, cam->fy)) << rig.source;
      EXPECT_LT(r.alpha_min, 1.0 / (0.9 * std::max(cam->fx, cam->fy))) << rig.source;
    }
  }
}

TEST(Survey, NearestDistanceAndDepthRangeOfAPlane) {
  testing::PinholeSpec spec;
  const SimCamera cam = testing::PinholeCamera(spec);
  const Scene scene = testing::FrontoParallelPlane(2.0, 10.0, 0.01);
  const Se3Spline still = testing::ConstantVelocity(0, 1.0, Vec3::Zero());
  const SurveyResult r = SurveyScene(scene, {cam}, still, 0, kNsPerSec / 2, 100 * kNsPerMs, 1);
  // The principal point is between pixels: the closest ray is 0.5 px off axis.
  EXPECT_NEAR(r.plane_near_m[0], 2.0, 2.0 * 1e-4);
  EXPECT_NEAR(r.min_depth_m, 2.0, 1e-12);
  EXPECT_NEAR(r.max_depth_m, 2.0, 1e-12);
  EXPECT_EQ(r.max_nohit_fraction, 0.0);
  EXPECT_EQ(r.max_flow_px_s, 0.0);
}

}  // namespace
}  // namespace the_sean
