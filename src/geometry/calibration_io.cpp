#include "the_sean/geometry/calibration_io.hpp"

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstring>
#include <string_view>
#include <vector>

#include "the_sean/util/error.hpp"
#include "the_sean/util/fs.hpp"
#include "the_sean/util/parse.hpp"

namespace the_sean {

namespace {

using MatX = Eigen::MatrixXd;

// ---------------------------------------------------------------------------------------------
// Reading: every accessor names the file and the full key path in its error.
// ---------------------------------------------------------------------------------------------

YAML::Node LoadYaml(const std::string& file) {
  TSB_ENSURE(FileExists(file), IoError, "{}: calibration file not found", file);
  try {
    const YAML::Node root = YAML::LoadFile(file);
    TSB_ENSURE(root.IsMap(), DataError, "{}: not a YAML mapping (expected a calibration file)", file);
    return root;
  } catch (const YAML::BadFile&) {
    TSB_THROW(IoError, "{}: cannot open calibration file", file);
  } catch (const YAML::Exception& e) {
    TSB_THROW(DataError, "{}: invalid YAML: {}", file, e.what());
  }
}

std::string Join(const std::string& path, const std::string& key) { return path.empty() ? key : path + "." + key; }

YAML::Node Child(const YAML::Node& parent, const std::string& key, const std::string& file,
                 const std::string& parent_path) {
  TSB_ENSURE(parent.IsMap(), DataError, "{}: key '{}' must be a mapping", file,
             parent_path.empty() ? "<root>" : parent_path);
  const YAML::Node n = parent[key];
  TSB_ENSURE(n.IsDefined() && !n.IsNull(), DataError, "{}: missing key '{}'", file, Join(parent_path, key));
  return n;
}

bool Has(const YAML::Node& parent, const std::string& key) {
  if (!parent.IsMap()) return false;
  const YAML::Node n = parent[key];
  return n.IsDefined() && !n.IsNull();
}

double AsDouble(const YAML::Node& n, const std::string& file, const std::string& key) {
  double v = 0;
  bool ok = n.IsScalar();
  if (ok) {
    try {
      v = n.as<double>();
    } catch (const YAML::Exception&) {
      ok = false;
    }
  }
  TSB_ENSURE(ok && std::isfinite(v), DataError, "{}: key '{}' must be a finite number, is '{}'", file, key,
             n.IsScalar() ? n.Scalar() : std::string("<not a scalar>"));
  return v;
}

int AsInt(const YAML::Node& n, const std::string& file, const std::string& key) {
  int v = 0;
  bool ok = n.IsScalar();
  if (ok) {
    try {
      v = n.as<int>();
    } catch (const YAML::Exception&) {
      ok = false;
    }
  }
  TSB_ENSURE(ok, DataError, "{}: key '{}' must be an integer, is '{}'", file, key,
             n.IsScalar() ? n.Scalar() : std::string("<not a scalar>"));
  return v;
}

std::string AsString(const YAML::Node& n, const std::string& file, const std::string& key) {
  TSB_ENSURE(n.IsScalar(), DataError, "{}: key '{}' must be a string", file, key);
  return n.Scalar();
}

std::vector<double> AsDoubles(const YAML::Node& n, const std::string& file, const std::string& key) {
  TSB_ENSURE(n.IsSequence(), DataError, "{}: key '{}' must be a list of numbers", file, key);
  std::vector<double> v;
  for (std::size_t i = 0; i < n.size(); ++i) v.push_back(AsDouble(n[i], file, fmt::format("{}[{}]", key, i)));
  return v;
}

std::vector<double> AsDoublesN(const YAML::Node& n, const std::string& file, const std::string& key,
                               std::size_t count) {
  const std::vector<double> v = AsDoubles(n, file, key);
  TSB_ENSURE(v.size() == count, DataError, "{}: key '{}' must list {} numbers, has {}", file, key, count, v.size());
  return v;
}

// Kalibr / DSEC matrix: a list of rows.
MatX AsNestedMatrix(const YAML::Node& n, const std::string& file, const std::string& key, int rows, int cols) {
  TSB_ENSURE(n.IsSequence() && static_cast<int>(n.size()) == rows, DataError,
             "{}: key '{}' must be a {}x{} matrix (list of {} rows), has {}", file, key, rows, cols, rows,
             n.IsSequence() ? fmt::format("{} rows", n.size()) : std::string("no list"));
  MatX m(rows, cols);
  for (int r = 0; r < rows; ++r) {
    const std::string row_key = fmt::format("{}[{}]", key, r);
    const YAML::Node row = n[r];
    TSB_ENSURE(row.IsSequence() && static_cast<int>(row.size()) == cols, DataError,
               "{}: key '{}' must be a {}x{} matrix; row {} has {} entries", file, key, rows, cols, r,
               row.IsSequence() ? row.size() : 0);
    for (int c = 0; c < cols; ++c) m(r, c) = AsDouble(row[c], file, fmt::format("{}[{}]", row_key, c));
  }
  return m;
}

// ROS camera_info matrix: {rows, cols, data[rows*cols] row-major}.
MatX AsRosMatrix(const YAML::Node& parent, const std::string& file, const std::string& key, int rows, int cols) {
  const YAML::Node n = Child(parent, key, file, "");
  TSB_ENSURE(n.IsMap(), DataError, "{}: key '{}' must be a mapping with rows, cols, data", file, key);
  const int r = AsInt(Child(n, "rows", file, key), file, key + ".rows");
  const int c = AsInt(Child(n, "cols", file, key), file, key + ".cols");
  TSB_ENSURE(r == rows && c == cols, DataError, "{}: key '{}' must be a {}x{} matrix, is {}x{}", file, key, rows,
             cols, r, c);
  const std::vector<double> data = AsDoubles(Child(n, "data", file, key), file, key + ".data");
  TSB_ENSURE(static_cast<int>(data.size()) == rows * cols, DataError,
             "{}: key '{}.data' lists {} numbers, a {}x{} matrix needs {}{}", file, key, data.size(), rows, cols,
             rows * cols,
             key == "T_right_left" && data.size() == 9
                 ? " (ESVO2's DSEC calibration files are truncated like this; give the full 3x4 [R|t])"
                 : "");
  MatX m(rows, cols);
  for (int i = 0; i < rows * cols; ++i) m(i / cols, i % cols) = data[static_cast<std::size_t>(i)];
  return m;
}

constexpr double kRotationTol = 1e-4;  // see StereoRig::Validate: 6-digit files are ~1e-6

// Rectification matrices are kept exactly as printed (OpenCV/ESVO use them so); only checked.
Mat3 CheckedRotation(const MatX& R, const std::string& file, const std::string& key) {
  const Mat3 R3 = R.topLeftCorner<3, 3>();
  const double orth = (R3 * R3.transpose() - Mat3::Identity()).cwiseAbs().maxCoeff();
  TSB_ENSURE(orth <= kRotationTol && R3.determinant() > 0, DataError,
             "{}: key '{}' is not a rotation (max |R R^T - I| = {:.3g}, det = {:.6g})", file, key, orth,
             R3.determinant());
  return R3;
}

// Extrinsics become SE3 (an isometry), so their rotation is projected onto SO(3) after the check.
SE3 CheckedTransform34(const MatX& T, const std::string& file, const std::string& key) {
  return MakeSE3(OrthonormalizeRotation(CheckedRotation(T, file, key)), Vec3(T(0, 3), T(1, 3), T(2, 3)));
}

SE3 CheckedTransform44(const MatX& T, const std::string& file, const std::string& key) {
  const double bottom = std::abs(T(3, 0)) + std::abs(T(3, 1)) + std::abs(T(3, 2)) + std::abs(T(3, 3) - 1.0);
  TSB_ENSURE(bottom <= 1e-9, DataError, "{}: key '{}' must have the last row [0, 0, 0, 1]", file, key);
  return CheckedTransform34(T, file, key);
}

void SetDistortion(CameraIntrinsics* cam, const std::vector<double>& d, const std::string& file,
                   const std::string& key) {
  cam->dist.fill(0.0);
  switch (cam->model) {
    case DistortionModel::kRadTan:
      TSB_ENSURE(d.size() == 4 || d.size() == 5, DataError,
                 "{}: key '{}' must list 4 or 5 radtan coefficients (k1 k2 p1 p2 [k3]), has {}", file, key,
                 d.size());
      break;
    case DistortionModel::kEquidistant:
      TSB_ENSURE(d.size() == 4, DataError,
                 "{}: key '{}' must list 4 equidistant coefficients (k1 k2 k3 k4), has {}", file, key, d.size());
      break;
    case DistortionModel::kNone:
      TSB_ENSURE(d.empty(), DataError, "{}: key '{}' must be empty for distortion model none, has {} entries",
                 file, key, d.size());
      break;
  }
  for (std::size_t i = 0; i < d.size(); ++i) cam->dist[i] = d[i];
}

void CheckPinhole(const YAML::Node& cam_node, const std::string& file, const std::string& path) {
  if (!Has(cam_node, "camera_model")) return;
  const std::string m = AsString(cam_node["camera_model"], file, Join(path, "camera_model"));
  TSB_ENSURE(m == "pinhole", DataError, "{}: key '{}' is '{}'; only pinhole cameras are supported", file,
             Join(path, "camera_model"), m);
}

// ESVO / ROS camera_info: one camera per file.
struct EsvoCamera {
  CameraIntrinsics intr;
  Mat3 R_rect;
  Mat34 P;
};

EsvoCamera ReadEsvoCamera(const YAML::Node& root, const std::string& file) {
  EsvoCamera c;
  c.intr.width = AsInt(Child(root, "image_width", file, ""), file, "image_width");
  c.intr.height = AsInt(Child(root, "image_height", file, ""), file, "image_height");
  TSB_ENSURE(c.intr.width > 0 && c.intr.height > 0, DataError, "{}: keys 'image_width'/'image_height' give {}x{}",
             file, c.intr.width, c.intr.height);
  const MatX K = AsRosMatrix(root, file, "camera_matrix", 3, 3);
  TSB_ENSURE(K(0, 1) == 0.0 && K(1, 0) == 0.0 && K(2, 0) == 0.0 && K(2, 1) == 0.0 && K(2, 2) == 1.0, DataError,
             "{}: key 'camera_matrix' must be [fx 0 cx; 0 fy cy; 0 0 1] (no skew)", file);
  c.intr.fx = K(0, 0);
  c.intr.fy = K(1, 1);
  c.intr.cx = K(0, 2);
  c.intr.cy = K(1, 2);
  const std::string model = AsString(Child(root, "distortion_model", file, ""), file, "distortion_model");
  if (model == "plumb_bob") {
    c.intr.model = DistortionModel::kRadTan;
  } else if (model == "equidistant") {
    c.intr.model = DistortionModel::kEquidistant;
  } else {
    TSB_THROW(DataError, "{}: key 'distortion_model' is '{}'; allowed values are plumb_bob|equidistant", file, model);
  }
  const YAML::Node dn = Child(root, "distortion_coefficients", file, "");
  TSB_ENSURE(dn.IsMap(), DataError, "{}: key 'distortion_coefficients' must be a mapping with rows, cols, data",
             file);
  const int drows = AsInt(Child(dn, "rows", file, "distortion_coefficients"), file, "distortion_coefficients.rows");
  const int dcols = AsInt(Child(dn, "cols", file, "distortion_coefficients"), file, "distortion_coefficients.cols");
  const std::vector<double> d =
      AsDoubles(Child(dn, "data", file, "distortion_coefficients"), file, "distortion_coefficients.data");
  TSB_ENSURE(drows == 1 && dcols == static_cast<int>(d.size()), DataError,
             "{}: key 'distortion_coefficients' declares {}x{} but lists {} numbers (must be 1xN)", file, drows,
             dcols, d.size());
  SetDistortion(&c.intr, d, file, "distortion_coefficients.data");
  c.R_rect = CheckedRotation(AsRosMatrix(root, file, "rectification_matrix", 3, 3), file, "rectification_matrix");
  c.P = AsRosMatrix(root, file, "projection_matrix", 3, 4);
  return c;
}

// Kalibr / DSEC camera entry: camera_matrix or intrinsics [fx, fy, cx, cy], distortion_model
// radtan|equidistant|none, distortion_coeffs, resolution [w, h].
CameraIntrinsics ReadKalibrCamera(const YAML::Node& cam_node, const std::string& file, const std::string& path,
                                  const char* k_key) {
  CheckPinhole(cam_node, file, path);
  CameraIntrinsics c;
  const std::vector<double> k = AsDoublesN(Child(cam_node, k_key, file, path), file, Join(path, k_key), 4);
  c.fx = k[0];
  c.fy = k[1];
  c.cx = k[2];
  c.cy = k[3];
  const std::vector<double> res = AsDoublesN(Child(cam_node, "resolution", file, path), file, Join(path, "resolution"), 2);
  c.width = static_cast<int>(res[0]);
  c.height = static_cast<int>(res[1]);
  TSB_ENSURE(res[0] == c.width && res[1] == c.height && c.width > 0 && c.height > 0, DataError,
             "{}: key '{}' must be two positive integers [width, height]", file, Join(path, "resolution"));
  const std::string mkey = Join(path, "distortion_model");
  const std::string model = AsString(Child(cam_node, "distortion_model", file, path), file, mkey);
  c.model = EnumFromString<DistortionModel, DataError>(model, DistortionModelNames(), file + ": key '" + mkey + "'");
  std::vector<double> d;
  if (c.model != DistortionModel::kNone || Has(cam_node, "distortion_coeffs")) {
    d = AsDoubles(Child(cam_node, "distortion_coeffs", file, path), file, Join(path, "distortion_coeffs"));
  }
  SetDistortion(&c, d, file, Join(path, "distortion_coeffs"));
  return c;
}

// DSEC camRectX: camera_matrix [fx, fy, cx, cy] and resolution.
struct RectK {
  double fx, fy, cx, cy;
  int width, height;
};

RectK ReadRectK(const YAML::Node& intr, const std::string& file, const std::string& name) {
  const std::string path = Join("intrinsics", name);
  const YAML::Node n = Child(intr, name, file, "intrinsics");
  const std::vector<double> k = AsDoublesN(Child(n, "camera_matrix", file, path), file, Join(path, "camera_matrix"), 4);
  const std::vector<double> res = AsDoublesN(Child(n, "resolution", file, path), file, Join(path, "resolution"), 2);
  RectK r{k[0], k[1], k[2], k[3], static_cast<int>(res[0]), static_cast<int>(res[1])};
  TSB_ENSURE(res[0] == r.width && res[1] == r.height && r.width > 0 && r.height > 0, DataError,
             "{}: key '{}' must be two positive integers [width, height]", file, Join(path, "resolution"));
  return r;
}

// ---------------------------------------------------------------------------------------------
// Writing: shortest round-trip decimal (fmt "{}"), so the loaders read back the same doubles.
// ---------------------------------------------------------------------------------------------

std::string Num(double v) {
  TSB_ENSURE(std::isfinite(v), DataError, "calibration writer: non-finite value {}", v);
  std::string s = fmt::format("{}", v);
  if (s.find_first_of(".e") == std::string::npos) s += ".0";
  return s;
}

std::string FlowList(const std::vector<double>& v) {
  std::string s = "[";
  for (std::size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + Num(v[i]);
  return s + "]";
}

std::string RosMatrix(const std::string& key, const MatX& m) {
  std::vector<double> data;
  for (int r = 0; r < m.rows(); ++r) {
    for (int c = 0; c < m.cols(); ++c) data.push_back(m(r, c));
  }
  return fmt::format("{}:\n  rows: {}\n  cols: {}\n  data: {}\n", key, m.rows(), m.cols(), FlowList(data));
}

// Kalibr style: "- [a, b, c]" rows at the given indentation.
std::string KalibrMatrix(const std::string& indent, const std::string& key, const MatX& m) {
  std::string s = indent + key + ":\n";
  for (int r = 0; r < m.rows(); ++r) {
    std::vector<double> row;
    for (int c = 0; c < m.cols(); ++c) row.push_back(m(r, c));
    s += indent + "- " + FlowList(row) + "\n";
  }
  return s;
}

// DSEC style: block lists of block lists ("- - a").
std::string DsecMatrix(const std::string& indent, const std::string& key, const MatX& m) {
  std::string s = indent + key + ":\n";
  for (int r = 0; r < m.rows(); ++r) {
    for (int c = 0; c < m.cols(); ++c) s += indent + (c == 0 ? "- - " : "  - ") + Num(m(r, c)) + "\n";
  }
  return s;
}

std::string DsecList(const std::string& indent, const std::string& key, const std::vector<double>& v) {
  std::string s = indent + key + ":\n";
  for (double x : v) s += indent + "- " + Num(x) + "\n";
  return s;
}

std::vector<double> Coefficients(const CameraIntrinsics& c) {
  switch (c.model) {
    case DistortionModel::kRadTan:
      if (c.dist[4] != 0.0) return {c.dist[0], c.dist[1], c.dist[2], c.dist[3], c.dist[4]};
      return {c.dist[0], c.dist[1], c.dist[2], c.dist[3]};
    case DistortionModel::kEquidistant:
      return {c.dist[0], c.dist[1], c.dist[2], c.dist[3]};
    case DistortionModel::kNone:
      break;
  }
  return {};
}

Eigen::Matrix4d Homogeneous(const SE3& T) {
  Eigen::Matrix4d M = Eigen::Matrix4d::Identity();
  M.topLeftCorner<3, 3>() = T.linear();
  M.topRightCorner<3, 1>() = T.translation();
  return M;
}

Mat34 Top34(const SE3& T) { return Homogeneous(T).topRows<3>(); }

std::string EsvoFile(const CameraIntrinsics& c, const std::string& name, const Mat3& R, const Mat34& P,
                     const SE3& T_right_left) {
  Mat3 K = Mat3::Identity();
  K(0, 0) = c.fx;
  K(1, 1) = c.fy;
  K(0, 2) = c.cx;
  K(1, 2) = c.cy;
  // ROS camera_info has no "none": an undistorted camera is plumb_bob with zero coefficients.
  std::vector<double> d = Coefficients(c);
  if (c.model == DistortionModel::kNone) d.assign(5, 0.0);
  MatX D(1, static_cast<int>(d.size()));
  for (std::size_t i = 0; i < d.size(); ++i) D(0, static_cast<int>(i)) = d[i];
  std::string s = fmt::format("image_width: {}\nimage_height: {}\ncamera_name: {}\n", c.width, c.height, name);
  s += RosMatrix("camera_matrix", K);
  s += fmt::format("distortion_model: {}\n", c.model == DistortionModel::kEquidistant ? "equidistant" : "plumb_bob");
  s += RosMatrix("distortion_coefficients", D);
  s += RosMatrix("rectification_matrix", R);
  s += RosMatrix("projection_matrix", P);
  s += RosMatrix("T_right_left", Top34(T_right_left));
  return s;
}

}  // namespace

// ===============================================================================================
// ESVO camera_info pair
// ===============================================================================================

StereoRig LoadEsvoCalibration(const std::string& left_yaml, const std::string& right_yaml) {
  const YAML::Node L = LoadYaml(left_yaml);
  const YAML::Node R = LoadYaml(right_yaml);
  const EsvoCamera lc = ReadEsvoCamera(L, left_yaml);
  const EsvoCamera rc = ReadEsvoCamera(R, right_yaml);

  StereoRig rig;
  rig.left = lc.intr;
  rig.right = rc.intr;
  rig.R_rect_left = lc.R_rect;
  rig.R_rect_right = rc.R_rect;
  rig.P_left = lc.P;
  rig.P_right = rc.P;
  // ESVO reads T_right_left (left point -> right frame) from left.yaml; it cannot be derived from
  // R and P (the rectified baseline fixes only |t|), so it is required.
  const MatX T = AsRosMatrix(L, left_yaml, "T_right_left", 3, 4);
  rig.T_right_left = CheckedTransform34(T, left_yaml, "T_right_left");
  if (Has(R, "T_right_left")) {
    const MatX T_r = AsRosMatrix(R, right_yaml, "T_right_left", 3, 4);
    TSB_ENSURE((T_r - T).cwiseAbs().maxCoeff() <= 1e-9, DataError,
               "{}: key 'T_right_left' differs from the one in {}", right_yaml, left_yaml);
  }
  // ESVO's rectified images have the raw image size.
  rig.rect_width = rig.left.width;
  rig.rect_height = rig.left.height;
  rig.source = "esvo";
  rig.Validate(left_yaml + " + " + right_yaml);
  return rig;
}

void WriteEsvoCalibration(const StereoRig& rig, const std::string& left_yaml, const std::string& right_yaml) {
  rig.Validate(left_yaml);
  TSB_ENSURE(rig.rect_width == rig.left.width && rig.rect_height == rig.left.height && rig.right.width == rig.left.width &&
                 rig.right.height == rig.left.height,
             DataError,
             "{}: the ESVO format has rectified size = raw size for both cameras; rig has raw {}x{} / {}x{}, "
             "rectified {}x{}",
             left_yaml, rig.left.width, rig.left.height, rig.right.width, rig.right.height, rig.rect_width,
             rig.rect_height);
  // Both files carry T_right_left, as ESVO's own calib/<set>/{left,right}.yaml do.
  const std::string l = EsvoFile(rig.left, "left", rig.R_rect_left, rig.P_left, rig.T_right_left);
  const std::string r = EsvoFile(rig.right, "right", rig.R_rect_right, rig.P_right, rig.T_right_left);
  WriteFileAtomic(left_yaml, l);
  WriteFileAtomic(right_yaml, r);
}

// ===============================================================================================
// DSEC cam_to_cam.yaml
// ===============================================================================================

StereoRig LoadDsecCamToCam(const std::string& file) {
  const YAML::Node root = LoadYaml(file);
  const YAML::Node intr = Child(root, "intrinsics", file, "");
  const YAML::Node ext = Child(root, "extrinsics", file, "");

  StereoRig rig;
  rig.left = ReadKalibrCamera(Child(intr, "cam0", file, "intrinsics"), file, "intrinsics.cam0", "camera_matrix");
  rig.right = ReadKalibrCamera(Child(intr, "cam3", file, "intrinsics"), file, "intrinsics.cam3", "camera_matrix");
  const RectK k0 = ReadRectK(intr, file, "camRect0");
  const RectK k3 = ReadRectK(intr, file, "camRect3");
  TSB_ENSURE(k0.fx == k3.fx && k0.fy == k3.fy && k0.cx == k3.cx && k0.cy == k3.cy && k0.width == k3.width &&
                 k0.height == k3.height,
             DataError, "{}: keys 'intrinsics.camRect0' and 'intrinsics.camRect3' must share one K and resolution",
             file);

  // T_XY maps camY points into camX; event left = cam0, event right = cam3.
  const SE3 T_10 = CheckedTransform44(AsNestedMatrix(Child(ext, "T_10", file, "extrinsics"), file, "extrinsics.T_10", 4, 4),
                                      file, "extrinsics.T_10");
  const SE3 T_21 = CheckedTransform44(AsNestedMatrix(Child(ext, "T_21", file, "extrinsics"), file, "extrinsics.T_21", 4, 4),
                                      file, "extrinsics.T_21");
  const SE3 T_32 = CheckedTransform44(AsNestedMatrix(Child(ext, "T_32", file, "extrinsics"), file, "extrinsics.T_32", 4, 4),
                                      file, "extrinsics.T_32");
  rig.T_right_left = T_32 * T_21 * T_10;  // T_30
  rig.R_rect_left = CheckedRotation(
      AsNestedMatrix(Child(ext, "R_rect0", file, "extrinsics"), file, "extrinsics.R_rect0", 3, 3), file,
      "extrinsics.R_rect0");
  rig.R_rect_right = CheckedRotation(
      AsNestedMatrix(Child(ext, "R_rect3", file, "extrinsics"), file, "extrinsics.R_rect3", 3, 3), file,
      "extrinsics.R_rect3");

  // Rectified projections from camRect0/3: in rect frames p_rect3 = p_rect0 + R_rect3 t_30, so the
  // rectified baseline is b = |R_rect3 t_30| (= 1 / Q[3][2] of disparity_to_depth.cams_03).
  const double b = (rig.R_rect_right * rig.T_right_left.translation()).norm();
  rig.P_left << k0.fx, 0, k0.cx, 0, 0, k0.fy, k0.cy, 0, 0, 0, 1, 0;
  rig.P_right = rig.P_left;
  rig.P_right(0, 3) = -k0.fx * b;
  rig.rect_width = k0.width;
  rig.rect_height = k0.height;
  rig.source = "dsec";

  if (Has(root, "disparity_to_depth") && Has(root["disparity_to_depth"], "cams_03")) {
    const MatX Q = AsNestedMatrix(root["disparity_to_depth"]["cams_03"], file, "disparity_to_depth.cams_03", 4, 4);
    const double tol = 1e-6 * k0.fx;
    TSB_ENSURE(std::abs(Q(0, 3) + k0.cx) <= tol && std::abs(Q(1, 3) + k0.cy) <= tol &&
                   std::abs(Q(2, 3) - k0.fx) <= tol && std::abs(Q(3, 2) * b - 1.0) <= 1e-6,
               DataError,
               "{}: key 'disparity_to_depth.cams_03' disagrees with camRect0 and the extrinsics "
               "(Q[3][2] = {} vs 1/baseline = {}, Q[2][3] = {} vs f = {})",
               file, Q(3, 2), 1.0 / b, Q(2, 3), k0.fx);
  }
  rig.Validate(file);
  return rig;
}

void WriteDsecCamToCam(const StereoRig& rig, const std::string& file) {
  rig.Validate(file);
  // The format stores camRect K but no projection: P_right(0,3) is re-derived on load as
  // -fx * |R_rect_right t_right_left|. Rigs whose P disagrees beyond Validate's tolerance are
  // rejected there; within it the written file is the exact DSEC-style equivalent.
  const Mat34& P = rig.P_left;
  const double b = (rig.R_rect_right * rig.T_right_left.translation()).norm();
  std::string s = "# cam_to_cam.yaml written by the_sean_bench (DSEC layout). The event cameras are cam0 (left)\n"
                  "# and cam3 (right); the frame cameras cam1/cam2 do not exist here, so T_10 = T_21 = I and\n"
                  "# T_32 = T_30 = T_right_left.\n";
  s += "intrinsics:\n";
  auto camera = [&](const char* name, const char* location, const CameraIntrinsics& c, const SE3* T_cn_cnm1) {
    std::string o = fmt::format("  {}:\n    camera_type: event\n    camera_location: {}\n    is_rectified: false\n",
                                name, location);
    if (T_cn_cnm1 != nullptr) o += DsecMatrix("    ", "T_cn_cnm1", Homogeneous(*T_cn_cnm1));
    o += "    camera_model: pinhole\n";
    const std::vector<double> d = Coefficients(c);
    o += d.empty() ? std::string("    distortion_coeffs: []\n") : DsecList("    ", "distortion_coeffs", d);
    o += fmt::format("    distortion_model: {}\n", EnumToString(c.model, DistortionModelNames()));
    o += fmt::format("    resolution:\n    - {}\n    - {}\n", c.width, c.height);
    o += DsecList("    ", "camera_matrix", {c.fx, c.fy, c.cx, c.cy});
    return o;
  };
  auto rect = [&](const char* name, const char* location) {
    std::string o = fmt::format(
        "  {}:\n    camera_type: event\n    camera_location: {}\n    is_rectified: true\n    camera_model: pinhole\n",
        name, location);
    o += DsecList("    ", "camera_matrix", {P(0, 0), P(1, 1), P(0, 2), P(1, 2)});
    o += fmt::format("    resolution:\n    - {}\n    - {}\n", rig.rect_width, rig.rect_height);
    return o;
  };
  s += camera("cam0", "left", rig.left, nullptr);
  s += rect("camRect0", "left");
  s += camera("cam3", "right", rig.right, &rig.T_right_left);
  s += rect("camRect3", "right");
  s += "extrinsics:\n";
  s += DsecMatrix("  ", "T_10", Eigen::Matrix4d::Identity());
  s += DsecMatrix("  ", "T_21", Eigen::Matrix4d::Identity());
  s += DsecMatrix("  ", "T_32", Homogeneous(rig.T_right_left));
  s += DsecMatrix("  ", "R_rect0", rig.R_rect_left);
  s += DsecMatrix("  ", "R_rect3", rig.R_rect_right);
  // OpenCV stereoRectify Q with Tx = -b and equal principal points: [1 0 0 -cx; 0 1 0 -cy;
  // 0 0 0 f; 0 0 1/b 0].
  Eigen::Matrix4d Q = Eigen::Matrix4d::Zero();
  Q(0, 0) = 1;
  Q(1, 1) = 1;
  Q(0, 3) = -P(0, 2);
  Q(1, 3) = -P(1, 2);
  Q(2, 3) = P(0, 0);
  Q(3, 2) = 1.0 / b;
  s += "disparity_to_depth:\n";
  s += DsecMatrix("  ", "cams_03", Q);
  WriteFileAtomic(file, s);
}

// ===============================================================================================
// Kalibr camchain (MVSEC)
// ===============================================================================================

StereoRig LoadKalibrCamchain(const std::string& file) {
  const YAML::Node root = LoadYaml(file);
  const YAML::Node c0 = Child(root, "cam0", file, "");
  const YAML::Node c1 = Child(root, "cam1", file, "");
  StereoRig rig;
  rig.left = ReadKalibrCamera(c0, file, "cam0", "intrinsics");
  rig.right = ReadKalibrCamera(c1, file, "cam1", "intrinsics");
  rig.T_right_left =
      CheckedTransform44(AsNestedMatrix(Child(c1, "T_cn_cnm1", file, "cam1"), file, "cam1.T_cn_cnm1", 4, 4), file,
                         "cam1.T_cn_cnm1");
  for (const char* cam : {"cam0", "cam1"}) {
    for (const char* key : {"rectification_matrix", "projection_matrix"}) {
      TSB_ENSURE(Has(root[cam], key), DataError,
                 "{}: missing key '{}.{}': a plain Kalibr camchain has no rectification (MVSEC's files add "
                 "rectification_matrix and projection_matrix); rectify the pair first or use left.yaml/right.yaml",
                 file, cam, key);
    }
  }
  rig.R_rect_left = CheckedRotation(
      AsNestedMatrix(c0["rectification_matrix"], file, "cam0.rectification_matrix", 3, 3), file,
      "cam0.rectification_matrix");
  rig.R_rect_right = CheckedRotation(
      AsNestedMatrix(c1["rectification_matrix"], file, "cam1.rectification_matrix", 3, 3), file,
      "cam1.rectification_matrix");
  rig.P_left = AsNestedMatrix(c0["projection_matrix"], file, "cam0.projection_matrix", 3, 4);
  rig.P_right = AsNestedMatrix(c1["projection_matrix"], file, "cam1.projection_matrix", 3, 4);
  rig.rect_width = rig.left.width;
  rig.rect_height = rig.left.height;
  rig.source = "kalibr";
  rig.Validate(file);
  return rig;
}

void WriteKalibrCamchain(const StereoRig& rig, const std::string& file) {
  rig.Validate(file);
  TSB_ENSURE(rig.rect_width == rig.left.width && rig.rect_height == rig.left.height, DataError,
             "{}: the camchain format has rectified size = cam0 resolution; rig has {}x{} vs {}x{}", file,
             rig.rect_width, rig.rect_height, rig.left.width, rig.left.height);
  auto camera = [&](const char* name, const CameraIntrinsics& c, const Mat3& R, const Mat34& P, const SE3* T,
                    const char* topic) {
    std::string o = fmt::format("{}:\n", name);
    if (T != nullptr) {
      o += "  # Transform that takes a point in the left camera frame to the right camera frame.\n";
      o += KalibrMatrix("  ", "T_cn_cnm1", Homogeneous(*T));
    }
    o += KalibrMatrix("  ", "projection_matrix", P);
    o += KalibrMatrix("  ", "rectification_matrix", R);
    o += "  camera_model: pinhole\n";
    o += fmt::format("  distortion_coeffs: {}\n", FlowList(Coefficients(c)));
    o += fmt::format("  distortion_model: {}\n", EnumToString(c.model, DistortionModelNames()));
    o += fmt::format("  intrinsics: {}\n", FlowList({c.fx, c.fy, c.cx, c.cy}));
    o += fmt::format("  resolution: [{}, {}]\n", c.width, c.height);
    o += fmt::format("  rostopic: {}\n", topic);
    return o;
  };
  std::string s = "# Kalibr camchain written by the_sean_bench (MVSEC layout, with rectification).\n";
  s += camera("cam0", rig.left, rig.R_rect_left, rig.P_left, nullptr, "/davis/left/events");
  s += camera("cam1", rig.right, rig.R_rect_right, rig.P_right, &rig.T_right_left, "/davis/right/events");
  WriteFileAtomic(file, s);
}

// ===============================================================================================
// MVSEC text LUT
// ===============================================================================================

cv::Mat LoadMvsecLutText(const std::string& path, int width, int height) {
  TSB_ENSURE(width > 0 && height > 0, DataError, "{}: requested LUT size {}x{}", path, width, height);
  const std::string text = ReadFile(path);
  cv::Mat lut(height, width, CV_64FC1);
  const char* p = text.data();
  const char* const end = p + text.size();
  int row = 0;
  int line_no = 0;
  while (p < end) {
    const char* eol = static_cast<const char*>(std::memchr(p, '\n', static_cast<std::size_t>(end - p)));
    if (eol == nullptr) eol = end;
    ++line_no;
    const char* q = p;
    int col = 0;
    auto skip_blank = [&] {
      while (q < eol && (*q == ' ' || *q == '\t' || *q == '\r')) ++q;
    };
    skip_blank();
    if (q != eol) {
      TSB_ENSURE(row < height, DataError, "{}:{}: more than {} rows", path, line_no, height);
      double* out = lut.ptr<double>(row);
      while (q < eol) {
        double v = 0;
        const char* next = ParseDouble(q, eol, &v);
        const char* tok_end = q;
        while (tok_end < eol && *tok_end != ' ' && *tok_end != '\t' && *tok_end != '\r') ++tok_end;
        TSB_ENSURE(next == tok_end && std::isfinite(v), DataError, "{}:{}: invalid number '{}' in column {}", path,
                   line_no, std::string_view(q, static_cast<std::size_t>(tok_end - q)), col + 1);
        TSB_ENSURE(col < width, DataError, "{}:{}: more than {} values", path, line_no, width);
        out[col++] = v;
        q = next;
        skip_blank();
      }
      TSB_ENSURE(col == width, DataError, "{}:{}: {} values, expected {}", path, line_no, col, width);
      ++row;
    }
    p = eol + (eol < end ? 1 : 0);
  }
  TSB_ENSURE(row == height, DataError, "{}: {} rows, expected {}", path, row, height);
  return lut;
}

}  // namespace the_sean
