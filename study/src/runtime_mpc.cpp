// One half of runtime_mpc.hpp, compiled once per scalar (study/CMakeLists.txt): with
// MPCTUNE_RT_DOUBLE and without, and with mpctune_start, mpctune_step, mpctune_load and
// mpctune_select renamed to the copy of runtime/mpctune_runtime.c compiled alongside. The
// runtime's header is included in a namespace of its own per scalar, so that its two
// mpctune_params types never meet.
#include "runtime_mpc.hpp"

#include <array>
#include <cmath>
#include <stdexcept>

#include "mpctune/codegen/header.hpp"
#include "mpctune/core/plant.hpp"

#ifdef MPCTUNE_RT_DOUBLE
#define MPCTUNE_RUNTIME_NAMESPACE runtime_double
#else
#define MPCTUNE_RUNTIME_NAMESPACE runtime_float
#endif

namespace mpctune::MPCTUNE_RUNTIME_NAMESPACE {

extern "C" {
#include "mpctune_runtime.h"
}

// The runtime holds every plant mpctune designs, and reads the headers mpctune writes.
static_assert(MPCTUNE_RT_MAX_N == kMaxPlantOrder, "runtime/mpctune_runtime.h: MPCTUNE_RT_MAX_N != kMaxPlantOrder");
static_assert(MPCTUNE_RT_FORMAT_VERSION == kHeaderFormat,
              "runtime/mpctune_runtime.h: MPCTUNE_RT_FORMAT_VERSION != the header's kHeaderFormat");

namespace {

mpctune_real real(double value) { return static_cast<mpctune_real>(value); }

/// A limit in the runtime's scalar; an infinite one is none.
mpctune_real limit(double value) {
  if (std::isfinite(value)) return real(value);
  return value < 0.0 ? -MPCTUNE_RT_NO_LIMIT : MPCTUNE_RT_NO_LIMIT;
}

class RuntimeMpc final : public Controller {
 public:
  explicit RuntimeMpc(const RuntimeMpcValues& v) {
    const Eigen::Index n = v.ad.rows();
    params_.format = MPCTUNE_RT_FORMAT;
    params_.n = static_cast<int>(n);
    for (Eigen::Index i = 0; i <= n; ++i) params_.kx[i] = real(v.kx(i));
    params_.ky = real(v.ky);
    for (Eigen::Index r = 0; r < n; ++r) {
      for (Eigen::Index c = 0; c < n; ++c) params_.ad[r * n + c] = real(v.ad(r, c));  // row-major
      params_.bd[r] = real(v.bd(r));
      params_.ed[r] = real(v.ed(r));
      if (v.observer_gain) params_.observer_gain[r] = real((*v.observer_gain)(r));
    }
    params_.use_observer = v.observer_gain ? 1 : 0;
    params_.sample_time_s = real(v.sample_time_s);
    params_.torque_min_Nm = limit(v.limits.low_Nm);
    params_.torque_max_Nm = limit(v.limits.high_Nm);
    params_.torque_rate_max_Nm_per_s = limit(v.limits.rate_Nm_per_s);
    if (v.calibration) {  // the values sit in calibration memory, and each start reads them
      calibration_ = params_;
      params_ = mpctune_params{};
    }
    from_calibration_ = v.calibration;
  }

  void start(const Eigen::VectorXd& x, double torque_Nm) override {
    if (from_calibration_) mpctune_load(&params_, &calibration_);
    if (mpctune_start(&params_, &state_, measured(x), real(torque_Nm)) != 0) {
      throw std::logic_error("mpctune_start refused the parameters");  // the sizes are checked before
    }
  }

  double step(double w, const Eigen::VectorXd& x, double y) override {
    return static_cast<double>(mpctune_step(&params_, &state_, real(w), measured(x), real(y)));
  }

  double estimate() const override { return static_cast<double>(state_.estimate); }

 private:
  const mpctune_real* measured(const Eigen::VectorXd& x) {
    for (Eigen::Index i = 0; i < x.size(); ++i) x_[static_cast<std::size_t>(i)] = real(x(i));
    return x_.data();
  }

  mpctune_params params_{};
  mpctune_params calibration_{};  // with header.storage: calibration, what P_CALIBRATION holds
  bool from_calibration_ = false;
  mpctune_state state_{};
  std::array<mpctune_real, MPCTUNE_RT_MAX_N> x_{};
};

}  // namespace

std::unique_ptr<Controller> make_runtime_mpc(const RuntimeMpcValues& values) {
  return std::make_unique<RuntimeMpc>(values);
}

}  // namespace mpctune::MPCTUNE_RUNTIME_NAMESPACE
