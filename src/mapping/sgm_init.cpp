#include "the_sean/mapping/sgm_init.hpp"

#include <opencv2/calib3d.hpp>

#include <cmath>

#include "the_sean/util/error.hpp"

namespace the_sean {

void ComputeSgmDisparity(const cv::Mat& ts_left, const cv::Mat& ts_right, const SgmOptions& options,
                         cv::Mat* disparity) {
  TSB_ASSERT(ts_left.type() == CV_8U && ts_right.type() == CV_8U && ts_left.size() == ts_right.size());
  // ESVO: StereoSGBM::create(0, 48, 11, 8*11^2, 32*11^2, disp12MaxDiff -1, preFilterCap 0,
  // uniquenessRatio 11), speckle filtering off, MODE_SGBM.
  cv::Ptr<cv::StereoSGBM> sgbm =
      cv::StereoSGBM::create(0, options.num_disparities, options.block_size, options.p1, options.p2, -1, 0,
                             options.uniqueness_ratio, 0, 0, cv::StereoSGBM::MODE_SGBM);
  sgbm->compute(ts_left, ts_right, *disparity);
}

int SgmPoints(const cv::Mat& disparity, const std::vector<MappingEvent>& mask_events, const RectifiedCamera& cam,
              const SgmPointParams& params, PointSet* set) {
  TSB_ASSERT(disparity.type() == CV_16S);
  const double fxb = cam.fx * cam.baseline;
  int n = 0;
  for (const MappingEvent& e : mask_events) {
    if (!(e.xr == e.xr && e.yr == e.yr)) continue;  // no rectified coordinate
    const int x = static_cast<int>(std::floor(e.xr)), y = static_cast<int>(std::floor(e.yr));
    if (x < 0 || x >= disparity.cols || y < 0 || y >= disparity.rows) continue;
    const double disp = disparity.at<int16_t>(y, x) / 16.0;
    if (disp < 0.0) continue;
    const double rho = disp / fxb;
    if (rho < params.rho_min || rho > params.rho_max) continue;
    DepthPoint p;
    p.x = Vec2(x, y);
    p.inv_depth = rho;
    p.variance = params.variance;
    p.nu = params.nu;
    p.scale2 = params.variance * (params.nu - 2.0) / params.nu;
    p.residual = 0.0;
    p.age = params.age;
    p.p_cam = cam.Backproject(p.x, rho);
    p.pose = 0;
    set->points.push_back(p);
    ++n;
  }
  return n;
}

}  // namespace the_sean
