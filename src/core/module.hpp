// Loading one of apfsim's own modules (a shared object opened with dlopen
// on first use), so that a process that never needs a heavy library never
// maps it: libapfsim_gl.so (OSMesa and LLVM, render/scene_gl.hpp) and
// libapfsim_pcl.so (PCL, perception/internal/pcl_clustering.hpp).
//
// A module is looked for in $<env_var> if that is set, else beside the
// binary holding `anchor` (the apfsim executable, a test, the Python
// extension), else at the path it was built at. Header-only: libc's dlfcn
// is the only dependency.
#pragma once

#include <dlfcn.h>
#include <unistd.h>

#include <cstdlib>
#include <mutex>
#include <string>
#include <utility>
#include <vector>

namespace apfsim::core {

// The directory (with its final '/') of the binary holding `anchor`:
// dladdr's name for a shared object, /proc/self/exe for the executable
// (whose dladdr name is argv[0] as typed).
inline std::string binary_directory(const void* anchor) {
  auto dir = [](const std::string& p) {
    const size_t slash = p.rfind('/');
    return slash == std::string::npos ? std::string() : p.substr(0, slash + 1);
  };
  Dl_info info{};
  if (dladdr(anchor, &info) != 0 && info.dli_fname && info.dli_fname[0] == '/') return dir(info.dli_fname);
  std::vector<char> buf(4096);
  const ssize_t n = readlink("/proc/self/exe", buf.data(), buf.size() - 1);
  return n > 0 ? dir(std::string(buf.data(), static_cast<size_t>(n))) : std::string();
}

// dlopen (never closed) of the first candidate that opens and has `entry`;
// the entry's address, or null with *error naming every path tried.
inline void* open_module_entry(const std::string& file_name, const std::string& build_path, const char* env_var,
                               const void* anchor, const char* entry, std::string* error) {
  std::vector<std::string> paths;
  if (const char* env = std::getenv(env_var); env && env[0] != '\0') {
    paths.push_back(env);
  } else {
    if (const std::string d = binary_directory(anchor); !d.empty()) paths.push_back(d + file_name);
    if (paths.empty() || paths.front() != build_path) paths.push_back(build_path);
  }
  std::string tried;
  for (const std::string& path : paths) {
    void* h = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
    const char* e = h ? nullptr : dlerror();
    void* f = h ? dlsym(h, entry) : nullptr;
    if (f) return f;
    tried += (tried.empty() ? "" : "; ") + (e ? std::string(e) : path + ": no " + entry);
  }
  *error = "cannot load " + file_name + " (" + tried + "); set " + env_var + " to its path";
  return nullptr;
}

// One module's entry point, opened on the first call (thread-safe); the
// same answer, or the same error, on every later call.
class LazyModule {
 public:
  LazyModule(std::string file_name, std::string build_path, const char* env_var, const char* entry)
      : file_(std::move(file_name)), build_path_(std::move(build_path)), env_(env_var), entry_(entry) {}

  void* entry(const void* anchor, std::string* error) {
    std::call_once(once_, [&] { f_ = open_module_entry(file_, build_path_, env_, anchor, entry_, &error_); });
    if (!f_ && error) *error = error_;
    return f_;
  }

 private:
  std::string file_, build_path_;
  const char* env_;
  const char* entry_;
  std::once_flag once_;
  void* f_ = nullptr;
  std::string error_;
};

}  // namespace apfsim::core
