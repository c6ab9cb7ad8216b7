#include "sim/lidar/pcd_reader.hpp"

#include <algorithm>
#include <fstream>
#include <sstream>

namespace apfsim::sim {

namespace {

Status bad(const std::string& path, const std::string& what) {
  return Status::Error(Status::Code::kInvalidInput, path + ": " + what);
}

// What the header says (read up to and including its DATA line).
struct Header {
  long points = -1;
  std::string data;
};

Status read_header(const std::string& path, std::istream& in, Header* h) {
  const std::pair<const char*, const char*> expected[] = {
      {"FIELDS", "x y z"}, {"SIZE", "4 4 4"}, {"TYPE", "F F F"}, {"COUNT", "1 1 1"}};
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream ls(line);
    std::string key, rest;
    ls >> key;
    std::getline(ls >> std::ws, rest);
    while (!rest.empty() && (rest.back() == '\r' || rest.back() == ' ')) rest.pop_back();
    for (const auto& [k, v] : expected) {
      if (key == k && rest != v) return bad(path, key + " is '" + rest + "', expected '" + v + "'");
    }
    if (key == "POINTS") {
      try {
        h->points = std::stol(rest);
      } catch (...) {
        h->points = -1;
      }
      if (h->points < 0) return bad(path, "POINTS is '" + rest + "', expected a count");
    }
    if (key == "DATA") {
      h->data = rest;
      if (h->points < 0) return bad(path, "no POINTS line before DATA");
      if (rest != "binary" && rest != "ascii") return bad(path, "DATA is '" + rest + "', expected binary or ascii");
      return Status::Ok();
    }
  }
  return bad(path, "no DATA line");
}

}  // namespace

Status read_pcd(const std::string& path, std::vector<Eigen::Vector3f>* points) {
  points->clear();
  std::ifstream in(path, std::ios::binary);
  if (!in) return bad(path, "not found or unreadable");
  Header h;
  if (Status st = read_header(path, in, &h); !st.ok()) return st;
  const auto n = static_cast<std::size_t>(h.points);
  // What is left of the file bounds what POINTS may promise (a corrupt
  // count must not allocate gigabytes).
  const std::streamoff data_at = in.tellg();
  in.seekg(0, std::ios::end);
  const auto left = static_cast<std::size_t>(std::max<std::streamoff>(0, in.tellg() - data_at));
  in.seekg(data_at);
  if (h.data == "binary") {
    static_assert(sizeof(Eigen::Vector3f) == 3 * sizeof(float), "Vector3f must be packed");
    if (n > left / sizeof(Eigen::Vector3f)) {
      return bad(path, "the binary data holds fewer than POINTS " + std::to_string(n) + " points");
    }
    points->resize(n);
    in.read(reinterpret_cast<char*>(points->data()), static_cast<std::streamsize>(n * sizeof(Eigen::Vector3f)));
    if (static_cast<std::size_t>(in.gcount()) != n * sizeof(Eigen::Vector3f)) {
      points->clear();
      return bad(path, "the binary data holds fewer than POINTS " + std::to_string(n) + " points");
    }
    return Status::Ok();
  }
  points->reserve(std::min(n, left / 6));  // a point takes at least "0 0 0\n"
  for (std::size_t i = 0; i < n; ++i) {
    float x = 0, y = 0, z = 0;
    if (!(in >> x >> y >> z)) {
      points->clear();
      return bad(path, "point " + std::to_string(i) + " of " + std::to_string(n) + " is not three numbers");
    }
    points->emplace_back(x, y, z);
  }
  return Status::Ok();
}

}  // namespace apfsim::sim
