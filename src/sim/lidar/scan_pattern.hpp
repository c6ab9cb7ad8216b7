// LiDAR scan pattern: the beam directions of one full scan in the sensor
// frame S (x forward, y left, z up), computed once per configuration.
#pragma once

#include "core/types.hpp"

#include <vector>

namespace apfsim::sim {

// Spinning multi-beam LiDAR. Defaults are a Velodyne VLP-16 (16 channels,
// -15..+15 deg in 2 deg steps, 0.2 deg azimuth resolution at 10 Hz, 100 m).
struct LidarConfig {
  double range_max_m = 100.0;     // returns beyond this are dropped
  double fov_h_deg = 360.0;       // (0, 360]; a partial FOV is centred on +x
  double fov_v_deg = 30.0;        // [0, 180); channels symmetric about horizontal
  int channels = 16;              // >= 1 (1 channel: a single horizontal beam)
  double azimuth_step_deg = 0.2;  // > 0
  double rate_hz = 10.0;          // scans per second (for the caller's scheduler)
  double noise_std_m = 0.0;       // Gaussian range noise, 0 = off
};

// Returns a non-ok Status saying which field is out of range.
Status validate(const LidarConfig& config);

// Ray layout: ray index = column * channels + channel (firing order of a
// spinning LiDAR: all channels of one azimuth, then the next azimuth).
//   elevation(ch)  = -fov_v/2 + ch * fov_v / (channels - 1)   (ch 0 lowest)
//   360 deg:  columns = round(360 / step), azimuth(col) = -180 + col * step
//             (no duplicate ray at +180)
//   partial:  columns = floor(fov_h / step) + 1,
//             azimuth(col) = -(columns - 1) * step / 2 + col * step
// Azimuth is counter-clockwise about +z from +x (towards +y).
//
// The directions also come as three float arrays, x, y and z of ray i, each
// float(directions_S()[i][k]): what a caster that works in float (Embree)
// takes, converted once here rather than at every scan.
struct DirectionsF {
  std::vector<float> x, y, z;
};

class ScanPattern {
 public:
  // Throws std::invalid_argument if validate(config) fails.
  explicit ScanPattern(const LidarConfig& config);

  int channels() const { return channels_; }
  int columns() const { return columns_; }
  int rays() const { return channels_ * columns_; }
  int channel_of(int ray) const { return ray % channels_; }
  int column_of(int ray) const { return ray / channels_; }
  double elevation_deg(int channel) const { return elevation_deg_[static_cast<size_t>(channel)]; }
  double azimuth_deg(int column) const { return azimuth_deg_[static_cast<size_t>(column)]; }
  const std::vector<double>& elevations_deg() const { return elevation_deg_; }
  const std::vector<double>& azimuths_deg() const { return azimuth_deg_; }
  // Unit directions in the sensor frame, indexed by ray.
  const std::vector<Vec3>& directions_S() const { return directions_S_; }
  const DirectionsF& directions_S_f() const { return directions_S_f_; }
  // directions_S_f() in blocks of kBlockColumns consecutive columns, channel
  // by channel: entry (b * channels + ch) * kBlockColumns + k is ray
  // (b * kBlockColumns + k) * channels + ch, for the whole blocks only
  // (columns / kBlockColumns of them). What a caster that takes one channel
  // over kBlockColumns columns at a time reads contiguously.
  static constexpr size_t kBlockColumns = 16;
  const DirectionsF& directions_S_f_blocked() const { return blocked_f_; }
  // The factors of every direction: directions_S()[col * channels + ch] is
  // direction_S(cos_el[ch], sin_el[ch], cos_az[col], sin_az[col]) (angles
  // in rad), for a caller that rebuilds directions from 4 small tables
  // rather than reading one of 24 bytes a ray.
  static Vec3 direction_S(double cos_el, double sin_el, double cos_az, double sin_az) {
    return Vec3(cos_el * cos_az, cos_el * sin_az, sin_el);
  }
  const std::vector<double>& cos_elevation() const { return cos_el_; }
  const std::vector<double>& sin_elevation() const { return sin_el_; }
  const std::vector<double>& cos_azimuth() const { return cos_az_; }
  const std::vector<double>& sin_azimuth() const { return sin_az_; }

 private:
  int channels_ = 0;
  int columns_ = 0;
  std::vector<double> elevation_deg_;
  std::vector<double> azimuth_deg_;
  std::vector<double> cos_el_, sin_el_, cos_az_, sin_az_;
  std::vector<Vec3> directions_S_;
  DirectionsF directions_S_f_;
  DirectionsF blocked_f_;
};

// float(d[i][k]) of every direction.
DirectionsF to_float(const std::vector<Vec3>& dirs);

}  // namespace apfsim::sim
