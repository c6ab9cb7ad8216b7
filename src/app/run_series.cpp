#include "app/run_series.hpp"

#include "app/flight.hpp"

namespace apfsim::app {

void RunSeries::push(const LogRow& r) {
  t_s.push_back(r.t_s);
  p_W_m.push_back(r.p_W_m);
  rpy_rad.push_back(r.rpy_rad);
  f_t.push_back(r.f_t);
  f_t_norm.push_back(r.f_t_norm);
  active.push_back(r.apf_active ? 1 : 0);
}

namespace {
template <typename T>
void keep_even(std::vector<T>* v) {
  std::size_t j = 0;
  for (std::size_t i = 0; i < v->size(); i += 2) (*v)[j++] = (*v)[i];
  v->resize(j);
}
}  // namespace

void RunSeries::halve() {
  keep_even(&t_s);
  keep_even(&p_W_m);
  keep_even(&rpy_rad);
  keep_even(&f_t);
  keep_even(&f_t_norm);
  keep_even(&active);
}

void BoundedSeries::add(const LogRow& r) {
  // Kept rows are 0, step, 2 step, ...; at capacity (an even number) the
  // next one, capacity x step, is also a multiple of the doubled step.
  const bool keep = added_ % step_ == 0;
  ++added_;
  has_last_ = !keep;
  if (!keep) {
    last_t_s_ = r.t_s;
    last_p_W_m_ = r.p_W_m;
    last_rpy_rad_ = r.rpy_rad;
    last_f_t_ = r.f_t;
    last_f_t_norm_ = r.f_t_norm;
    last_active_ = r.apf_active ? 1 : 0;
    return;
  }
  if (kept_.size() == capacity_) {
    kept_.halve();
    step_ *= 2;
  }
  kept_.push(r);
}

RunSeries BoundedSeries::finish() && {
  RunSeries out = std::move(kept_);
  if (has_last_) {
    out.t_s.push_back(last_t_s_);
    out.p_W_m.push_back(last_p_W_m_);
    out.rpy_rad.push_back(last_rpy_rad_);
    out.f_t.push_back(last_f_t_);
    out.f_t_norm.push_back(last_f_t_norm_);
    out.active.push_back(last_active_);
  }
  return out;
}

}  // namespace apfsim::app
