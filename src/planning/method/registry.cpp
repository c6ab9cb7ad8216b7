// The method registry (avoidance_method.hpp): the built-ins first, in a
// fixed order, then the ones registered later.
#include "planning/method/apf_method.hpp"
#include "planning/method/avoidance_method.hpp"

#include <algorithm>
#include <deque>

namespace apfsim::planning {

namespace {

// A deque: registering keeps the addresses find_method handed out valid.
std::deque<MethodInfo>& registry() {
  static std::deque<MethodInfo> r = [] {
    using V = ApfMethod::Variant;
    auto apf = [](V v) { return [v] { return std::unique_ptr<AvoidanceMethod>(new ApfMethod(v)); }; };
    return std::deque<MethodInfo>{
        {"modified", "the paper's modified APF: translational + rotational repulsion, no attraction, F_threshold switch",
         apf(V::kModified)},
        {"conventional", "the conventional APF baseline: translational repulsion only, same switch (stalls in local minima)",
         apf(V::kConventional)},
        {"khatib", "Khatib's classic APF: translational repulsion plus attraction to the goal, always active",
         apf(V::kKhatib)},
    };
  }();
  return r;
}

bool valid_name(const std::string& n) {
  return !n.empty() && n.size() <= 64 &&
         std::all_of(n.begin(), n.end(), [](char c) { return (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_'; });
}

}  // namespace

bool register_method(MethodInfo info) {
  if (!valid_name(info.name) || !info.factory || find_method(info.name) != nullptr) return false;
  registry().push_back(std::move(info));
  return true;
}

const MethodInfo* find_method(const std::string& name) {
  for (const MethodInfo& m : registry()) {
    if (m.name == name) return &m;
  }
  return nullptr;
}

std::vector<MethodInfo> registered_methods() { return {registry().begin(), registry().end()}; }

}  // namespace apfsim::planning
