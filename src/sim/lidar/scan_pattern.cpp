#include "sim/lidar/scan_pattern.hpp"

#include <cmath>
#include <stdexcept>

namespace apfsim::sim {

Status validate(const LidarConfig& c) {
  auto bad = [](const std::string& m) { return Status::Error(Status::Code::kInvalidInput, m); };
  if (!(std::isfinite(c.range_max_m) && c.range_max_m > 0.0)) return bad("range_max_m must be > 0");
  if (!(c.fov_h_deg > 0.0 && c.fov_h_deg <= 360.0)) return bad("fov_h_deg must be in (0, 360]");
  if (!(c.fov_v_deg >= 0.0 && c.fov_v_deg < 180.0)) return bad("fov_v_deg must be in [0, 180)");
  if (c.channels < 1) return bad("channels must be >= 1");
  if (!(std::isfinite(c.azimuth_step_deg) && c.azimuth_step_deg > 0.0 && c.azimuth_step_deg <= 360.0)) {
    return bad("azimuth_step_deg must be in (0, 360]");
  }
  if (!(std::isfinite(c.rate_hz) && c.rate_hz > 0.0)) return bad("rate_hz must be > 0");
  if (!(std::isfinite(c.noise_std_m) && c.noise_std_m >= 0.0)) return bad("noise_std_m must be >= 0");
  const double columns = c.fov_h_deg / c.azimuth_step_deg;
  if (columns * c.channels > 1e8) return bad("scan pattern has more than 1e8 rays");
  return Status::Ok();
}

ScanPattern::ScanPattern(const LidarConfig& c) {
  const Status s = validate(c);
  if (!s.ok()) throw std::invalid_argument("LidarConfig: " + s.message);

  channels_ = c.channels;
  elevation_deg_.resize(static_cast<size_t>(channels_));
  for (int ch = 0; ch < channels_; ++ch) {
    elevation_deg_[static_cast<size_t>(ch)] =
        channels_ == 1 ? 0.0 : -0.5 * c.fov_v_deg + ch * c.fov_v_deg / (channels_ - 1);
  }

  // A tiny relative slack so that 30 / 0.2 counts as exactly 150 steps.
  constexpr double kSlack = 1e-9;
  if (c.fov_h_deg >= 360.0) {
    columns_ = std::max(1, static_cast<int>(std::lround(360.0 / c.azimuth_step_deg)));
    azimuth_deg_.resize(static_cast<size_t>(columns_));
    for (int col = 0; col < columns_; ++col) {
      azimuth_deg_[static_cast<size_t>(col)] = -180.0 + col * c.azimuth_step_deg;
    }
  } else {
    columns_ = static_cast<int>(std::floor(c.fov_h_deg / c.azimuth_step_deg * (1.0 + kSlack))) + 1;
    azimuth_deg_.resize(static_cast<size_t>(columns_));
    const double start = -0.5 * (columns_ - 1) * c.azimuth_step_deg;
    for (int col = 0; col < columns_; ++col) {
      azimuth_deg_[static_cast<size_t>(col)] = start + col * c.azimuth_step_deg;
    }
  }

  const double deg = kPi / 180.0;
  for (double el_deg : elevation_deg_) {
    cos_el_.push_back(std::cos(el_deg * deg));
    sin_el_.push_back(std::sin(el_deg * deg));
  }
  for (double az_deg : azimuth_deg_) {
    cos_az_.push_back(std::cos(az_deg * deg));
    sin_az_.push_back(std::sin(az_deg * deg));
  }
  directions_S_.resize(static_cast<size_t>(rays()));
  for (size_t col = 0; col < static_cast<size_t>(columns_); ++col) {
    for (size_t ch = 0; ch < static_cast<size_t>(channels_); ++ch) {
      directions_S_[col * static_cast<size_t>(channels_) + ch] =
          direction_S(cos_el_[ch], sin_el_[ch], cos_az_[col], sin_az_[col]);
    }
  }
  directions_S_f_ = to_float(directions_S_);
  // The same floats in blocks of kBlockColumns columns, channel by channel.
  const size_t per = static_cast<size_t>(channels_), blocks = static_cast<size_t>(columns_) / kBlockColumns;
  for (std::vector<float>* v : {&blocked_f_.x, &blocked_f_.y, &blocked_f_.z}) v->resize(blocks * kBlockColumns * per);
  for (size_t b = 0; b < blocks; ++b) {
    for (size_t ch = 0; ch < per; ++ch) {
      for (size_t k = 0; k < kBlockColumns; ++k) {
        const size_t to = (b * per + ch) * kBlockColumns + k, from = (b * kBlockColumns + k) * per + ch;
        blocked_f_.x[to] = directions_S_f_.x[from];
        blocked_f_.y[to] = directions_S_f_.y[from];
        blocked_f_.z[to] = directions_S_f_.z[from];
      }
    }
  }
}

DirectionsF to_float(const std::vector<Vec3>& dirs) {
  DirectionsF f;
  f.x.resize(dirs.size());
  f.y.resize(dirs.size());
  f.z.resize(dirs.size());
  for (size_t i = 0; i < dirs.size(); ++i) {
    f.x[i] = static_cast<float>(dirs[i].x());
    f.y[i] = static_cast<float>(dirs[i].y());
    f.z[i] = static_cast<float>(dirs[i].z());
  }
  return f;
}

}  // namespace apfsim::sim
