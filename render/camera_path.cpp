#include "render/camera_path.hpp"

#include <algorithm>
#include <cmath>

#include "sim/kinematics/error.hpp"

namespace crashreel::render {

C1Curve::C1Curve(std::vector<double> times, std::vector<Eigen::VectorXd> values)
    : times_(std::move(times)), values_(std::move(values)) {
  CRASHREEL_ASSERT(!times_.empty() && times_.size() == values_.size());
  const std::size_t n = times_.size();
  tangents_.assign(n, Eigen::VectorXd::Zero(values_[0].size()));
  for (std::size_t i = 1; i + 1 < n; ++i) {
    CRASHREEL_ASSERT(times_[i] > times_[i - 1] && times_[i + 1] > times_[i]);
    const double h0 = times_[i] - times_[i - 1], h1 = times_[i + 1] - times_[i];
    const Eigen::VectorXd s0 = (values_[i] - values_[i - 1]) / h0;
    const Eigen::VectorXd s1 = (values_[i + 1] - values_[i]) / h1;
    // Slopes weighted by the far interval: exact for quadratics on uneven keys.
    tangents_[i] = (h1 * s0 + h0 * s1) / (h0 + h1);
  }
}

std::size_t C1Curve::Segment(double t) const {
  const auto upper = std::upper_bound(times_.begin(), times_.end(), t);
  const std::size_t i = static_cast<std::size_t>(upper - times_.begin());
  return std::clamp<std::size_t>(i, 1, times_.size() - 1) - 1;
}

Eigen::VectorXd C1Curve::At(double t) const {
  if (times_.size() == 1 || t <= times_.front()) return values_.front();
  if (t >= times_.back()) return values_.back();
  const std::size_t i = Segment(t);
  const double h = times_[i + 1] - times_[i], s = (t - times_[i]) / h;
  const double s2 = s * s, s3 = s2 * s;
  return (2 * s3 - 3 * s2 + 1) * values_[i] + (s3 - 2 * s2 + s) * h * tangents_[i] +
         (-2 * s3 + 3 * s2) * values_[i + 1] + (s3 - s2) * h * tangents_[i + 1];
}

Eigen::VectorXd C1Curve::Velocity(double t) const {
  if (times_.size() == 1 || t <= times_.front() || t >= times_.back())
    return Eigen::VectorXd::Zero(values_.front().size());
  const std::size_t i = Segment(t);
  const double h = times_[i + 1] - times_[i], s = (t - times_[i]) / h;
  const double s2 = s * s;
  return ((6 * s2 - 6 * s) * values_[i] + (3 * s2 - 4 * s + 1) * h * tangents_[i] +
          (-6 * s2 + 6 * s) * values_[i + 1] + (3 * s2 - 2 * s) * h * tangents_[i + 1]) /
         h;
}

namespace {

// Layout of the interpolated vector for dial keys.
enum DialIndex {
  kAzimuth,
  kElevation,
  kLogZoom,
  kPanX,
  kPanY,
  kCentreX,
  kCentreY,
  kCentreZ,
  kLogHeight,
  kDepth,
  kDialCount
};
// And for explicit keys.
enum ExplicitIndex {
  kEyeX,
  kEyeY,
  kEyeZ,
  kTargetX,
  kTargetY,
  kTargetZ,
  kUpX,
  kUpY,
  kUpZ,
  kLogOrtho,
  kExplicitCount
};

}  // namespace

CameraPath::CameraPath(std::vector<CameraKey> keys, const Lens& lens,
                       const std::vector<Eigen::Vector3d>& points, double aspect)
    : keys_(std::move(keys)), lens_(lens), extent_(Extent::Of(points)) {
  CRASHREEL_ASSERT(!keys_.empty());
  std::vector<double> times;
  std::vector<Eigen::VectorXd> values;
  double previous_azimuth = 0;
  for (std::size_t i = 0; i < keys_.size(); ++i) {
    const CameraKey& k = keys_[i];
    CRASHREEL_ASSERT(k.explicit_eye == keys_[0].explicit_eye);
    times.push_back(k.t);
    if (!k.explicit_eye) {
      // The short way round: each azimuth within 180 degrees of the one before.
      double azimuth = k.azimuth_deg;
      if (i > 0) azimuth = previous_azimuth + std::remainder(azimuth - previous_azimuth, 360.0);
      previous_azimuth = azimuth;
      const FittedView fit = FitView(azimuth, k.elevation_deg, points, aspect);
      Eigen::VectorXd v(kDialCount);
      v << azimuth, k.elevation_deg, std::log(k.zoom), k.pan.x(), k.pan.y(), fit.centre.x(),
          fit.centre.y(), fit.centre.z(), std::log(fit.height), fit.depth;
      values.push_back(v);
    } else {
      double height = k.ortho_height;
      if (height <= 0 && !lens.perspective && !points.empty()) {
        Camera c;
        c.eye = k.eye, c.target = k.target, c.up = k.up;
        FitToPoints(&c, points, aspect);
        height = c.ortho_height;
      }
      Eigen::VectorXd v(kExplicitCount);
      v << k.eye.x(), k.eye.y(), k.eye.z(), k.target.x(), k.target.y(), k.target.z(), k.up.x(),
          k.up.y(), k.up.z(), std::log(std::max(height, 1e-6));
      values.push_back(v);
    }
  }
  curve_ = C1Curve(times, values);
}

Camera CameraPath::At(double t) const {
  const Eigen::VectorXd v = curve_.At(t);
  if (!keys_[0].explicit_eye) {
    FittedView view;
    view.azimuth_deg = v[kAzimuth];
    view.elevation_deg = v[kElevation];
    view.centre = {v[kCentreX], v[kCentreY], v[kCentreZ]};
    view.height = std::exp(v[kLogHeight]);
    view.depth = v[kDepth];
    return MakeCamera(view, std::exp(v[kLogZoom]), {v[kPanX], v[kPanY]}, lens_, extent_);
  }
  Camera c;
  c.eye = {v[kEyeX], v[kEyeY], v[kEyeZ]};
  c.target = {v[kTargetX], v[kTargetY], v[kTargetZ]};
  c.up = {v[kUpX], v[kUpY], v[kUpZ]};
  c.projection = lens_.perspective ? Projection::kPerspective : Projection::kOrthographic;
  c.fov_deg = lens_.fov_deg;
  c.ortho_height = std::exp(v[kLogOrtho]);
  ClipToExtent(&c, extent_);
  return c;
}

FollowPath::FollowPath(std::vector<double> times, const std::vector<Eigen::Vector3d>& positions,
                       double time_constant)
    : times_(std::move(times)) {
  CRASHREEL_ASSERT(times_.size() == positions.size());
  if (times_.empty()) return;
  offsets_.resize(times_.size());
  if (!(time_constant > 0)) {
    for (std::size_t k = 0; k < times_.size(); ++k) offsets_[k] = positions[k] - positions[0];
    return;
  }
  // Per interval the input is p(s) = p0 + r s; with e = x - p the error obeys
  // e'' + 2 w e' + w^2 e = -2 w r (a constant), whose solution is
  // e(s) = e_inf + (A + B s) exp(-w s), e_inf = -2 r / w, A = e(0) - e_inf,
  // B = e'(0) + w A, e'(0) = x'(0) - r.
  const double w = 1 / time_constant;
  Eigen::Vector3d x = positions[0], v = Eigen::Vector3d::Zero();
  offsets_[0].setZero();
  for (std::size_t k = 1; k < times_.size(); ++k) {
    const double h = times_[k] - times_[k - 1];
    const Eigen::Vector3d r = (positions[k] - positions[k - 1]) / h;
    const Eigen::Vector3d e0 = x - positions[k - 1], de0 = v - r;
    const Eigen::Vector3d e_inf = -2 * r / w;
    const Eigen::Vector3d a = e0 - e_inf, b = de0 + w * a;
    const double decay = std::exp(-w * h);
    const Eigen::Vector3d e = e_inf + (a + b * h) * decay;
    const Eigen::Vector3d de = (b - w * (a + b * h)) * decay;
    x = positions[k] + e;
    v = r + de;
    offsets_[k] = x - positions[0];
  }
}

Eigen::Vector3d FollowPath::At(double t) const {
  if (times_.empty()) return Eigen::Vector3d::Zero();
  if (t <= times_.front()) return offsets_.front();
  if (t >= times_.back()) return offsets_.back();
  const auto k =
      static_cast<std::size_t>(std::upper_bound(times_.begin(), times_.end(), t) - times_.begin());
  const double s = (t - times_[k - 1]) / (times_[k] - times_[k - 1]);
  return (1 - s) * offsets_[k - 1] + s * offsets_[k];
}

}  // namespace crashreel::render
