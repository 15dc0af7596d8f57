// The robustness study (docs/design.md §2.12).
#include "mpctune/study/robustness.hpp"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <memory>
#include <random>

#include "mpctune/core/text.hpp"
#include "mpctune/study/parallel.hpp"

namespace mpctune {
namespace {

/// The torque one sample late: a computation delay of one sample.
class DelayedController final : public Controller {
 public:
  explicit DelayedController(std::unique_ptr<Controller> inner) : inner_(std::move(inner)) {}
  void start(const Eigen::VectorXd& x, double torque_Nm) override {
    inner_->start(x, torque_Nm);
    held_ = torque_Nm;
  }
  double step(double w, const Eigen::VectorXd& x, double y) override {
    const double computed = inner_->step(w, x, y);
    const double applied = held_;
    held_ = computed;
    return applied;
  }
  double estimate() const override { return inner_->estimate(); }

 private:
  std::unique_ptr<Controller> inner_;
  double held_ = 0.0;
};

/// [0, 1) from two draws of mt19937, 53 bits (the mapping std::generate_canonical leaves open).
double unit(std::mt19937& g) {
  const auto a = static_cast<std::uint32_t>(g() >> 5), b = static_cast<std::uint32_t>(g() >> 6);  // 27, 26 bits
  return (static_cast<double>(a) * 67108864.0 + static_cast<double>(b)) / 9007199254740992.0;
}

struct Runner {
  const Config& c;
  ClosedLoopSetup setup;
  Scenario nominal;
  std::optional<ClosedLoopReport::Allowed> allowed;
  bool float_scalar;
  int delay;

  RobustRun run(RobustRun r, double noise_std) const {
    Scenario s = nominal;
    s.inertia_scale *= r.inertia_scale;
    s.damping_scale *= r.damping_scale;
    if (noise_std > 0.0) {
      s.noise_std = noise_std;
      s.noise_seed = r.noise_seed;
    }
    std::unique_ptr<Controller> controller = make_controller(setup, s, float_scalar, c.header_calibration);
    if (delay == 1) controller = std::make_unique<DelayedController>(std::move(controller));
    const ScenarioResult result = run_scenario(c, setup, s, *controller, allowed);
    r.metrics = result.metrics;
    r.diverged = result.trace.diverged_at_s.has_value();
    r.meets_spec = result.meets_spec.value_or(!r.diverged);
    return r;
  }

  /// The largest d in [0, 0.9] for which J (1 + side d) meets the spec, by bisection.
  double inertia_error(double side) const {
    const auto passes = [&](double d) {
      RobustRun r;
      r.inertia_scale = 1.0 + side * d;
      return run(r, 0.0).meets_spec;
    };
    if (!passes(0.0)) return 0.0;
    if (passes(0.9)) return 0.9;
    double lo = 0.0, hi = 0.9;
    for (int i = 0; i < 24; ++i) {  // 0.9 / 2^24 = 5e-8
      const double mid = 0.5 * (lo + hi);
      (passes(mid) ? lo : hi) = mid;
    }
    return lo;
  }
};

/// The nearest-rank percentile p of `v` (sorted in place): the ceil(p n)-th smallest.
double nearest_rank(std::vector<double>& v, double p) {
  std::sort(v.begin(), v.end());
  const auto rank = static_cast<std::size_t>(std::ceil(p * static_cast<double>(v.size())));
  return v[std::max<std::size_t>(rank, 1) - 1];
}

std::optional<RobustStatistics> statistics(const std::vector<const RobustRun*>& runs) {
  if (runs.empty()) return std::nullopt;
  std::vector<double> overshoot, settling;  // an unsettled run settles at +inf
  RobustStatistics s;
  for (const RobustRun* r : runs) {
    overshoot.push_back(r->metrics ? r->metrics->overshoot : HUGE_VAL);
    settling.push_back(r->metrics ? r->metrics->settling_time_s.value_or(HUGE_VAL) : HUGE_VAL);
    s.diverged += r->metrics ? 0 : 1;
  }
  s.unsettled = static_cast<int>(std::count(settling.begin(), settling.end(), HUGE_VAL));
  const auto finite = [](double v) { return std::isfinite(v) ? std::optional<double>(v) : std::nullopt; };
  s.p95_overshoot = finite(nearest_rank(overshoot, 0.95));
  s.worst_overshoot = finite(overshoot.back());
  s.p95_settling_time_s = finite(nearest_rank(settling, 0.95));
  s.worst_settling_time_s = finite(settling.back());
  return s;
}

}  // namespace

RobustRun perturbation(const RobustnessOptions& o, std::uint32_t run_index) {
  std::seed_seq seq{o.seed, run_index};
  std::mt19937 g(seq);
  RobustRun r;
  r.inertia_scale = 1.0 + o.inertia * (2.0 * unit(g) - 1.0);
  r.damping_scale = 1.0 + o.damping * (2.0 * unit(g) - 1.0);
  r.noise_seed = static_cast<std::uint32_t>(g());
  return r;
}

RobustnessReport run_robustness(const Config& c, const Design& d, const MpcGain& gain, const ClosedLoopReport& nominal,
                                const Progress& progress, int jobs) {
  RobustnessReport out;
  out.options = c.robustness.value_or(RobustnessOptions{});
  const RobustnessOptions& o = out.options;
  out.float_scalar = c.header_float || o.float32;
  const Runner runner{c,
                      closed_loop_setup(c, d, gain),
                      scenarios_to_run(c).front(),
                      nominal.allowed,
                      out.float_scalar,
                      o.delay_samples};
  out.margins = stability_margins(d.model, gain.Kx, d.discrete.sample_time_s);

  // The runs' perturbations, the samples' then the corners' (run k from (seed, k) alone), run
  // on `jobs` threads and kept in that order, so nothing depends on the number of jobs.
  std::vector<RobustRun> perturbed;
  for (int i = 0; i < o.samples; ++i) perturbed.push_back(perturbation(o, static_cast<std::uint32_t>(i)));
  if (o.corners) {
    std::vector<double> inertia{1.0}, damping{1.0};
    if (o.inertia > 0.0) inertia = {1.0 - o.inertia, 1.0 + o.inertia};
    if (o.damping > 0.0) damping = {1.0 - o.damping, 1.0 + o.damping};
    for (double b : damping) {
      for (double j : inertia) {
        RobustRun r = perturbation(o, static_cast<std::uint32_t>(perturbed.size()));
        r.inertia_scale = j;
        r.damping_scale = b;
        perturbed.push_back(r);
      }
    }
  }
  report_progress(progress, "robustness: " + std::to_string(o.samples) + " Monte Carlo samples");
  std::vector<RobustRun> done =
      map_in_order(perturbed.size(), jobs, [&](std::size_t k) { return runner.run(perturbed[k], o.noise_std); });
  const auto first_corner = done.begin() + o.samples;
  out.samples.assign(std::make_move_iterator(done.begin()), std::make_move_iterator(first_corner));
  out.corners.assign(std::make_move_iterator(first_corner), std::make_move_iterator(done.end()));
  for (const RobustRun& r : out.samples) out.samples_passed += r.meets_spec;
  for (const RobustRun& r : out.corners) out.corners_passed += r.meets_spec;
  std::vector<const RobustRun*> runs;
  for (const RobustRun& r : out.samples) runs.push_back(&r);
  out.sample_statistics = statistics(runs);
  for (const RobustRun& r : out.corners) runs.push_back(&r);
  out.all_statistics = statistics(runs);
  if (c.shaft) {
    report_progress(progress, "robustness: the largest inertia error");
    const std::vector<double> errors =
        map_in_order(2, jobs, [&](std::size_t side) { return runner.inertia_error(side ? 1.0 : -1.0); });
    out.inertia_error_below = errors[0];
    out.inertia_error_above = errors[1];
  }
  const int failed_samples = o.samples - out.samples_passed;
  const int failed_corners = static_cast<int>(out.corners.size()) - out.corners_passed;
  if (failed_samples + failed_corners > 0) {
    out.failure = "the robustness study misses the spec: " + std::to_string(out.samples_passed) + " of " +
                  std::to_string(o.samples) + " samples and " + std::to_string(out.corners_passed) + " of " +
                  std::to_string(out.corners.size()) + " corners meet it (" +
                  (out.all_statistics->worst_overshoot
                       ? "worst overshoot " + readable(*out.all_statistics->worst_overshoot) + ", worst " +
                             settling_text(out.all_statistics->worst_settling_time_s, kMessageDigits)
                       : std::to_string(out.all_statistics->diverged) + " diverged") +
                  ")";
  }
  return out;
}

}  // namespace mpctune
