#include "sim/lidar/pcd_writer.hpp"

#include <cstdio>
#include <fstream>
#include <sstream>

namespace apfsim::sim {

Status write_pcd(const std::string& path, const std::vector<Eigen::Vector3f>& points, PcdFormat format) {
  std::ofstream f(path, std::ios::binary | std::ios::trunc);
  if (!f) return Status::Error(Status::Code::kInvalidInput, "cannot open for writing: " + path);
  const size_t n = points.size();
  f << "# .PCD v0.7 - Point Cloud Data file format\n"
    << "VERSION 0.7\n"
    << "FIELDS x y z\n"
    << "SIZE 4 4 4\n"
    << "TYPE F F F\n"
    << "COUNT 1 1 1\n"
    << "WIDTH " << n << "\n"
    << "HEIGHT 1\n"
    << "VIEWPOINT 0 0 0 1 0 0 0\n"
    << "POINTS " << n << "\n"
    << "DATA " << (format == PcdFormat::kBinary ? "binary" : "ascii") << "\n";
  if (format == PcdFormat::kBinary) {
    // Little-endian float32 x y z per point, packed (Eigen::Vector3f is 3 floats).
    static_assert(sizeof(Eigen::Vector3f) == 3 * sizeof(float), "Vector3f must be packed");
    if (n > 0) f.write(reinterpret_cast<const char*>(points.data()), static_cast<std::streamsize>(n * sizeof(Eigen::Vector3f)));
  } else {
    char buf[96];
    for (const auto& p : points) {
      // %.9g round-trips a float exactly.
      const int len = std::snprintf(buf, sizeof(buf), "%.9g %.9g %.9g\n", static_cast<double>(p.x()),
                                    static_cast<double>(p.y()), static_cast<double>(p.z()));
      f.write(buf, len);
    }
  }
  f.flush();
  if (!f) return Status::Error(Status::Code::kInternal, "write failed: " + path);
  return Status::Ok();
}

}  // namespace apfsim::sim
