#include "mpctune/core/closed_loop_rule.hpp"

#include <algorithm>
#include <cmath>

#include "mpctune/core/ackermann.hpp"
#include "mpctune/core/error.hpp"
#include "mpctune/core/margins.hpp"
#include "mpctune/core/text.hpp"
#include "mpctune/core/units.hpp"

namespace mpctune {
namespace {

/// The damping ratios searched, besides the spec's own: under 1 a complex pair, 1 a double real
/// pole, over 1 two real poles (for a spec whose overshoot the sampled loop exceeds otherwise).
constexpr double kDampingLines[] = {0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1.0, 1.25, 1.6, 2.0};
/// Steps of the natural frequency while looking for the first design that meets the spec.
constexpr double kFrequencyStep = 1.5;
/// Rounds of the search between the lines, around the best line's damping (refine_damping).
constexpr int kDampingRefinements = 5;
/// The bisection stops when the bracket is this narrow (relative).
constexpr double kFrequencyPrecision = 1e-3;
constexpr double kSmallestPole = kSmallestSearchedPole;

/// The decay rate of the slower continuous pole per unit omega_n.
double slow_decay(double zeta) { return zeta <= 1.0 ? zeta : zeta - std::sqrt(zeta * zeta - 1.0); }

/// The largest omega_n searched on a line: omega_d T below pi/2 (the poles in the right half of
/// the z-plane), and no pole closer to the origin than kSmallestPole.
double largest_frequency(double zeta, double T) {
  const double fast = zeta < 1.0 ? zeta : zeta + std::sqrt(zeta * zeta - 1.0);
  double w = -std::log(kSmallestPole) / (fast * T);
  if (zeta < 1.0) w = std::min(w, (kPi / 2) / (T * std::sqrt(1.0 - zeta * zeta)) * (1.0 - 1e-9));
  return w;
}

std::string count_of(long n, const char* noun) { return std::to_string(n) + " " + noun + (n == 1 ? "" : "s"); }

}  // namespace

std::array<Pole, 2> pair_at(double zeta, double omega_n, double T) {
  if (zeta < 1.0) {
    const Pole z = std::exp(Pole(-zeta * omega_n, omega_n * std::sqrt(1.0 - zeta * zeta)) * T);
    return {z, std::conj(z)};
  }
  const double root = std::sqrt(zeta * zeta - 1.0);
  return {Pole(std::exp((-zeta + root) * omega_n * T), 0.0), Pole(std::exp((-zeta - root) * omega_n * T), 0.0)};
}

DisturbanceGain disturbance_gain(const DiscretePlant& d, const Eigen::RowVectorXd& K) {
  // In the incremental state the loop is x_(k+1) = A_cl x_k + E_t (d_k - d_(k-1)) with
  // u_k - u_(k-1) = -K x_k, so the impulse response from d to u is h_k = -K A_cl^(k-1) E_t.
  const IncrementalModel m = make_incremental(d);
  const Eigen::MatrixXd A = m.At - m.Bt * K;
  const Eigen::Index n = A.rows();
  Eigen::VectorXd Et(n);
  Et.head(n - 1) = d.Ed;
  Et(n - 1) = d.Cd.dot(d.Ed);
  // N with |A^N|_inf <= 1/2 (the induced norm: the largest row sum), by squaring: beyond any
  // sample M the states are then bounded by twice the sum of the next N, and the tail of |h| by
  // |K|_1 times that. The slack covers the rounding of the products.
  const auto induced = [](const Eigen::MatrixXd& P) { return P.cwiseAbs().rowwise().sum().maxCoeff(); };
  Eigen::MatrixXd P = A;
  long N = 1;
  while (!(induced(P) * (1.0 + 1e-12 * static_cast<double>(N)) <= 0.5)) {
    if (N >= 4096 || !P.allFinite()) return {};
    P = P * P;
    N *= 2;
  }
  const long M = 8 * N;  // samples summed; the tail then starts where the response has decayed
  DisturbanceGain g{0.0, 0.0};
  Eigen::VectorXd x = Et;  // x_1
  double before = 0.0, last = 0.0, tail = 0.0;
  for (long k = 1; k < M + N; ++k) {
    const double h = -K.dot(x);
    if (k < M) {
      g.torque += std::abs(h);
      g.change += std::abs(h - before);
      before = last = h;
    } else {
      tail += x.lpNorm<Eigen::Infinity>();
    }
    x = A * x;
  }
  const double tail_h = 2.0 * K.lpNorm<1>() * tail;  // bounds the sum of |h_k| from k = M on
  g.torque += tail_h;
  g.change += std::abs(last) + 2.0 * tail_h;  // |h_M - h_(M-1)| and the later changes
  return g;
}

Trace predict_step(const DiscretePlant& d, const Eigen::VectorXd& x0, const Eigen::RowVectorXd& K,
                   const NominalStep& run, std::optional<double> stop_above,
                   std::optional<UnsettledStop> stop_unsettled) {
  // Plain loops over copies of the matrices: this runs for every candidate of the search, and
  // Eigen's dynamic-size products cost more than the arithmetic at n = 1.
  const std::size_t n = static_cast<std::size_t>(d.Ad.rows());
  const double T = d.sample_time_s;
  const std::size_t samples = static_cast<std::size_t>(std::lround(run.duration_s / T));
  const double w = run.target_output;
  std::vector<double> ad(n * n), bd(n), cd(n), k(n), x(n), previous(n), next(n);
  for (std::size_t r = 0; r < n; ++r) {
    for (std::size_t c = 0; c < n; ++c)
      ad[r * n + c] = d.Ad(static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(c));
    bd[r] = d.Bd(static_cast<Eigen::Index>(r));
    cd[r] = d.Cd(static_cast<Eigen::Index>(r));
    k[r] = K(static_cast<Eigen::Index>(r));
  }
  const double ky = K(static_cast<Eigen::Index>(n));
  const double sign = w >= run.initial_output ? 1.0 : -1.0, size = std::abs(w - run.initial_output);
  // The first sample at which a run outside the band has failed to settle in time.
  const std::size_t unsettled_from =
      stop_unsettled ? static_cast<std::size_t>(std::max(0L, samples_within(stop_unsettled->after_s, T) + 1))
                     : samples + 1;
  for (std::size_t r = 0; r < n; ++r) x[r] = previous[r] = x0(static_cast<Eigen::Index>(r));
  Trace tr;
  tr.t_s.resize(samples + 1);
  tr.output.resize(samples + 1);
  tr.target.assign(samples + 1, w);
  tr.torque_Nm.resize(samples + 1);
  tr.disturbance_Nm.assign(samples + 1, 0.0);
  tr.estimate_Nm.assign(samples + 1, 0.0);
  double u = 0.0;
  for (std::size_t step = 0; step <= samples; ++step) {
    double y = 0.0;
    for (std::size_t r = 0; r < n; ++r) y += cd[r] * x[r];
    double du = ky * w - ky * y;
    for (std::size_t r = 0; r < n; ++r) du -= k[r] * (x[r] - previous[r]);
    u += du;
    if (run.torque_limit_Nm && std::abs(u) > *run.torque_limit_Nm) {
      u = u > 0.0 ? *run.torque_limit_Nm : -*run.torque_limit_Nm;
    }
    tr.t_s[step] = static_cast<double>(step) * T;
    tr.output[step] = y;
    tr.torque_Nm[step] = u;
    if ((stop_above && sign * (y - w) > *stop_above * size) ||
        (step >= unsettled_from && std::abs(y - w) > stop_unsettled->band * size)) {
      for (auto* v : {&tr.t_s, &tr.output, &tr.target, &tr.torque_Nm, &tr.disturbance_Nm, &tr.estimate_Nm}) {
        v->resize(step + 1);
      }
      tr.stopped_early = true;
      break;
    }
    if (step == samples) break;
    bool finite = true;
    for (std::size_t r = 0; r < n; ++r) {
      double v = bd[r] * u;
      for (std::size_t c = 0; c < n; ++c) v += ad[r * n + c] * x[c];
      next[r] = v;
      finite = finite && std::isfinite(v);
    }
    previous.swap(x);
    x.swap(next);
    if (!finite) {
      tr.diverged_at_s = static_cast<double>(step + 1) * T;
      for (auto* v : {&tr.t_s, &tr.output, &tr.target, &tr.torque_Nm, &tr.disturbance_Nm, &tr.estimate_Nm}) {
        v->resize(step + 1);
      }
      break;
    }
  }
  return tr;
}

namespace {

/// What the line search met: the designs found (one per line that has one) and, for a refusal's
/// words, the best it saw.
struct LineSearch {
  std::vector<ClosedLoopCandidate> found;
  std::optional<double> least_overshoot, fewest_settling;
  int lines = 0;
  int unrealized = 0;  ///< lines with designs that meet the spec, none of them realized
  int unplaced = 0;    ///< by_weights: lines where the weights placed no loop at some try, none met the spec
  int evaluations = 0;
  /// With an overshoot of 0: designs that settle in time but have a complex pole (beyond the
  /// pair: the pairs searched are real), which the proof does not cover.
  int settled_with_complex_poles = 0;
  int inadmissible = 0;  ///< lines with designs that meet the spec, none within the actuator's limits
};

/// Whether the nominal step does not overshoot in exact arithmetic (docs/theory.md §4,
/// "Overshoot 0"). From sample 1 on the loop is linear and time-invariant in the incremental
/// state, so the signed error e_k = sign (w - y_k) / |step| follows the recurrence whose
/// characteristic roots are the loop's poles. When every pole is real and non-negative, sorted
/// l_1 <= ... <= l_m, the differences g0 = e, g(j)_k = g(j-1)_(k+1) - l_j g(j-1)_k end in
/// g(m-1)_(k+1) = l_m g(m-1)_k and satisfy g(j-1)_(k+1) = l_j g(j-1)_k + g(j)_k, so by induction
/// e_k >= 0 for every k >= 1 (not only over the run) once g(j)_1 >= 0 for each j < m: m numbers
/// from the run's first m + 1 samples. Each is asked to be kShownMargin or more, far above the
/// prediction's rounding, so the verdict is that of the loop with these poles. A run whose torque
/// limit engages is not linear and shows nothing.
enum class Shown { kYes, kNotRealPoles, kClamped, kNo };
Shown shown_not_to_overshoot(const Poles& poles, const Trace& tr, const NominalStep& run) {
  std::vector<double> roots;
  for (const Pole& p : poles) {
    if (p.imag() != 0.0 || !(p.real() >= 0.0)) return Shown::kNotRealPoles;
    roots.push_back(p.real());
  }
  std::sort(roots.begin(), roots.end());
  const std::size_t m = roots.size();
  if (tr.output.size() < m + 1) return Shown::kNo;
  if (run.torque_limit_Nm) {
    for (const double u : tr.torque_Nm) {
      if (!(std::abs(u) < *run.torque_limit_Nm)) return Shown::kClamped;
    }
  }
  const double w = run.target_output, sign = w >= run.initial_output ? 1.0 : -1.0;
  const double size = std::abs(w - run.initial_output);
  std::vector<double> g(m);  // g(j)_1, ..., g(j)_(m-j) at level j
  for (std::size_t k = 0; k < m; ++k) g[k] = sign * (w - tr.output[k + 1]) / size;
  for (std::size_t j = 0; j < m; ++j) {
    if (!(g[0] >= kShownMargin)) return Shown::kNo;
    for (std::size_t k = 0; k + 1 < m - j; ++k) g[k] = g[k + 1] - roots[j] * g[k];
  }
  return Shown::kYes;
}

/// Whether a predicted run keeps the actuator's limits; widens [low, high] by its torques.
/// A run whose nominal torque_limit_Nm clamps it does not keep them either: its torque is then no
/// longer affine in the step.
bool keeps_limits(const Trace& tr, const ActuatorLimits& a, std::optional<double> clamp, double T, double& low,
                  double& high) {
  bool keeps = true;
  for (std::size_t k = 0; k < tr.torque_Nm.size(); ++k) {
    const double u = tr.torque_Nm[k], before = k == 0 ? 0.0 : tr.torque_Nm[k - 1];
    low = std::min(low, u);
    high = std::max(high, u);
    keeps = keeps && u >= a.torque_min_Nm && u <= a.torque_max_Nm && (!clamp || std::abs(u) < *clamp);
    if (a.torque_rate_max_Nm_per_s) keeps = keeps && std::abs(u - before) / T <= *a.torque_rate_max_Nm_per_s;
    if (a.power_max_W) keeps = keeps && std::abs(u * tr.output[k]) <= *a.power_max_W;
  }
  return keeps;
}

/// keeps_actuator with the nominal step's trace already predicted.
bool admissible(const DiscretePlant& d, const Eigen::VectorXd& x0, const NominalStep& run, const Trace& tr,
                ClosedLoopCandidate& c) {
  // The step and the run with no step from the same start: the torque is affine in the step, so
  // every step between stays inside when both do.
  const ActuatorLimits& a = *run.actuator;
  const double T = d.sample_time_s;
  NominalStep still = run;
  still.target_output = run.initial_output;
  c.torque_low_Nm = HUGE_VAL;
  c.torque_high_Nm = -HUGE_VAL;
  c.disturbance_torque_Nm = 0.0;
  bool keeps = keeps_limits(tr, a, run.torque_limit_Nm, T, c.torque_low_Nm, c.torque_high_Nm);
  keeps = keeps_limits(predict_step(d, x0, c.K, still), a, run.torque_limit_Nm, T, c.torque_low_Nm, c.torque_high_Nm) &&
          keeps;
  if (keeps && a.disturbance_max_Nm > 0.0) {
    // A disturbance up to D moves the torque by at most D |h|_1 and its change by D |dh|_1.
    const DisturbanceGain g = disturbance_gain(d, c.K);
    c.disturbance_torque_Nm = a.disturbance_max_Nm * g.torque;
    keeps =
        c.torque_low_Nm - c.disturbance_torque_Nm >= a.torque_min_Nm &&
        c.torque_high_Nm + c.disturbance_torque_Nm <= a.torque_max_Nm &&
        (!a.torque_rate_max_Nm_per_s ||
         c.predicted.peak_torque_rate_Nm_per_s + a.disturbance_max_Nm * g.change / T <= *a.torque_rate_max_Nm_per_s);
  }
  return keeps;
}

/// The search over the lines of damping, with the inputs every try shares. What one line's
/// search has met so far is in its members `line_*` and `last_unrealized`.
class Searcher {
 public:
  Searcher(const ContinuousPlant& plant, const DiscretePlant& d, const TransientSpec& spec, double margin,
           const NominalStep& run, const ExtraPoleRule& extra_rule, const GainTest& realizable)
      : d_(d),
        run_(run),
        extra_rule_(extra_rule),
        realizable_(realizable),
        T_(d.sample_time_s),
        model_(make_incremental(d)),
        placer_(model_),
        x0_(initial_state(plant, run.initial_output)),
        by_weights_(extra_rule.by_weights && !extra_rule.poles && d.order() > 1),
        allowed_overshoot_(spec.overshoot * (1.0 - margin) - kPredictionGuard),
        exact_no_overshoot_(allowed_overshoot_ <= 0.0),
        allowed_settling_(spec.settling_time_s * (1.0 - margin)),
        band_(spec.settling_band - kPredictionGuard),
        objective_(spec.objective) {
    if (!by_weights_) {
      extra_ = desired_poles(d, {Pole(0.5, 0.0), Pole(0.5, 0.0)}, extra_rule.poles);
      extra_.erase(extra_.begin(), extra_.begin() + 2);
    }
  }

  const IncrementalModel& model() const { return model_; }
  bool by_weights() const { return by_weights_; }
  bool exact_no_overshoot() const { return exact_no_overshoot_; }
  double allowed_settling() const { return allowed_settling_; }
  // A lower bound when the prediction stopped early.
  double cost(const ClosedLoopCandidate& c) const { return objective_cost(c, objective_); }

  /// Every line, the spec's own damping first: its design is usually a good bound for the others.
  LineSearch run(const TransientSpec& spec, double formula_zeta) {
    std::vector<double> lines{formula_zeta};
    for (const double zeta : kDampingLines) {
      if (zeta != formula_zeta) lines.push_back(zeta);
    }
    // A complex dominant pair is never shown not to overshoot: with an overshoot of 0 only the
    // real pairs are searched.
    if (exact_no_overshoot_)
      lines.erase(std::remove_if(lines.begin(), lines.end(), [](double z) { return z < 1.0; }), lines.end());
    for (const double zeta : lines) search_line(spec, zeta);
    refine_damping(spec, lines);
    result_.lines = static_cast<int>(lines.size());
    return result_;
  }

 private:
  /// One design: whether it meets the spec (and is realized), and the candidate.
  std::pair<bool, ClosedLoopCandidate> evaluate(double zeta, double omega_n) {
    last_unrealized_ = false;
    last_inadmissible_ = false;
    ClosedLoopCandidate c;
    c.zeta = zeta;
    c.omega_n = omega_n;
    c.dominant = pair_at(zeta, omega_n, T_);
    c.poles = {c.dominant[0], c.dominant[1]};
    if (by_weights_) {
      // |z_d|^factor for the slower pole z_d = exp(-slow_decay omega_n T), by the exp of pair_at.
      const double radius = std::exp(-extra_rule_.factor * slow_decay(zeta) * omega_n * T_);
      const std::optional<PlacedLoop> placed = extra_rule_.by_weights(model_, c.dominant, radius, kSmallestPole);
      if (!placed) {
        line_unplaced_ = true;
        return {false, c};
      }
      c.K = placed->K;
      c.extra_pole_radius = radius;
      c.poles.insert(c.poles.end(), placed->others.begin(), placed->others.end());
    } else {
      c.poles.insert(c.poles.end(), extra_.begin(), extra_.end());
      c.K = placer_.gain(c.poles);
    }
    if (objective_ == DesignObjective::kDelayMargin && c.K.allFinite()) {
      c.delay_margin_s = stability_margins(model_, c.K, T_).delay_margin_s.value_or(HUGE_VAL);
    }
    // A run whose overshoot already passes the allowed one has failed: it stops there (with an
    // overshoot of 0, at a sample beyond the target by more than rounding).
    // Once a design has been found no refusal needs a slower one's settling time, so a run still
    // outside the band after the allowed time stops there too.
    std::optional<UnsettledStop> unsettled;
    if (best_cost_ < HUGE_VAL || line_passed_) unsettled = UnsettledStop{allowed_settling_, band_};
    const Trace tr =
        predict_step(d_, x0_, c.K, run_, exact_no_overshoot_ ? kPredictionGuard : allowed_overshoot_, unsettled);
    ++result_.evaluations;
    bool meets = false;
    if (tr.stopped_early) {
      c.predicted = step_metrics(tr, run_.initial_output, band_, std::nullopt);  // a lower bound of the peak torque
    } else if (!tr.diverged_at_s && c.K.allFinite()) {
      c.predicted = step_metrics(tr, run_.initial_output, band_, std::nullopt);
      const double step = run_.target_output - run_.initial_output, sign = step > 0.0 ? 1.0 : -1.0;
      double peak = -HUGE_VAL;
      for (const double y : tr.output) peak = std::max(peak, sign * (y - run_.target_output) / std::abs(step));
      const auto& ts = c.predicted.settling_time_s;
      result_.least_overshoot = std::min(result_.least_overshoot.value_or(HUGE_VAL), c.predicted.overshoot);
      bool overshoot_met = peak <= allowed_overshoot_;
      if (exact_no_overshoot_) {
        const Shown shown = shown_not_to_overshoot(c.poles, tr, run_);
        overshoot_met = shown == Shown::kYes;
        if (ts && within_samples(*ts, allowed_settling_, T_) && shown == Shown::kNotRealPoles) {
          ++result_.settled_with_complex_poles;
        }
        // A faster design needs more torque: the designs the clamp leaves linear are slower, as
        // for the actuator's limits (search_line's window).
        if (shown == Shown::kClamped && ts && within_samples(*ts, allowed_settling_, T_)) last_inadmissible_ = true;
      }
      if (overshoot_met && ts) result_.fewest_settling = std::min(result_.fewest_settling.value_or(HUGE_VAL), *ts);
      meets = overshoot_met && ts && within_samples(*ts, allowed_settling_, T_);
      if (meets && !by_weights_ && realizable_ && !realizable_(model_, c.K)) {
        meets = false;
        line_unrealized_ = last_unrealized_ = true;
      }
      c.torque_low_Nm = *std::min_element(tr.torque_Nm.begin(), tr.torque_Nm.end());
      c.torque_high_Nm = *std::max_element(tr.torque_Nm.begin(), tr.torque_Nm.end());
      if (meets && run_.actuator) {
        meets = admissible(d_, x0_, run_, tr, c);
        if (!meets) {
          line_inadmissible_ = last_inadmissible_ = true;
          if (cost(c) < least_over_limits_cost_) {
            least_over_limits_cost_ = cost(c);
            least_over_limits_zeta_ = zeta;
          }
        }
      }
    }
    return {meets, c};
  }

  /// Between the lines: the best line's damping and its searched neighbours bracket the damping of
  /// least peak torque; kDampingRefinements times the midpoints on either side of the best are
  /// searched, and the bracket closes on whichever is best (each line only adds designs).
  void refine_damping(const TransientSpec& spec, std::vector<double>& lines) {
    // The centre: the line of the least cost among the designs that meet the spec, those over
    // the actuator's limits included (the cost jumps between lines, so limits between the best
    // fixed line and the best between lines are met only by refining there).
    double best = 0.0, best_peak = HUGE_VAL;
    for (const ClosedLoopCandidate& c : result_.found) {
      if (cost(c) < best_peak) {
        best = c.zeta;
        best_peak = cost(c);
      }
    }
    if (least_over_limits_cost_ < best_peak) {
      best = least_over_limits_zeta_;
      best_peak = least_over_limits_cost_;
    }
    if (!(best_peak < HUGE_VAL)) return;
    std::vector<double> sorted = lines;
    std::sort(sorted.begin(), sorted.end());
    const auto at = std::lower_bound(sorted.begin(), sorted.end(), best);
    double lo = at == sorted.begin() ? best : *(at - 1);
    double hi = at + 1 == sorted.end() ? best : *(at + 1);
    for (int round = 0; round < kDampingRefinements; ++round) {
      const double left = (lo + best) / 2, right = (best + hi) / 2;
      double next = best;
      bool improved = false;
      for (const double zeta : {left, right}) {
        if (zeta == best) continue;
        lines.push_back(zeta);
        const double peak = search_line(spec, zeta);
        if (peak < best_peak) {
          best_peak = peak;
          next = zeta;
          improved = true;
        }
      }
      if (improved && next == left) {
        hi = best;
      } else if (improved) {
        lo = best;
      } else {
        lo = left;
        hi = right;
      }
      best = next;
    }
  }

  /// One line of damping: up to the first design that meets the spec, then a bisection down to
  /// the slowest one within kFrequencyPrecision. Its design's peak torque (infinite without one).
  double search_line(const TransientSpec& spec, double zeta) {
    const double top = largest_frequency(zeta, T_);
    double w = std::min(top, 0.5 * -std::log(spec.settling_band) / (slow_decay(zeta) * spec.settling_time_s));
    std::optional<double> fail, pass;
    double fail_cost = 0.0;  // the cost (objective) at `fail`
    std::optional<ClosedLoopCandidate> best;
    line_unrealized_ = false;
    line_unplaced_ = false;
    line_passed_ = false;
    line_inadmissible_ = false;
    // One try at omega_n = at: it moves the passing or the failing end of the bracket.
    const auto try_at = [&](double at) {
      auto [meets, c] = evaluate(zeta, at);
      if (meets) {
        pass = at;
        best = c;
        line_passed_ = true;
      } else {
        fail = at;
        fail_cost = cost(c);
      }
      return meets;
    };
    // Up from half the envelope formula's frequency to the first design that meets the spec.
    // The last try that met the spec, not realized (a flag and a value: gcc 12 takes an optional's
    // value here for uninitialized)
    bool unrealized = false;
    double unrealized_at = 0.0;
    double unrealized_cost = 0.0;   // its cost
    std::optional<double> slow_at;  // the last try that missed the spec
    double slow_cost = 0.0;
    while (!try_at(w)) {
      if (last_inadmissible_) {
        // The spec is met here but not the limits, and a faster design needs more: the
        // admissible designs of this line are slower. With a slower try that missed the spec,
        // bisect between the two; the first try steps down until one is no longer over the
        // limits. The slow end, where the spec is missed, then bounds the bracket below.
        double lo = w, hi = w, lo_cost = 0.0;
        bool lo_missed = false;
        if (slow_at) {
          lo = *slow_at;
          lo_cost = slow_cost;
          lo_missed = true;
        } else {
          for (int k = 0; k < 60; ++k) {
            lo /= kFrequencyStep;
            if (try_at(lo)) break;
            if (!last_inadmissible_) {
              lo_missed = true;
              lo_cost = fail_cost;
              break;
            }
            hi = lo;
          }
        }
        while (!pass && lo_missed && hi / lo - 1.0 > kFrequencyPrecision) {
          const double mid = std::sqrt(lo * hi);
          if (try_at(mid)) break;
          if (last_inadmissible_) {
            hi = mid;
          } else {
            lo = mid;
            lo_cost = fail_cost;
          }
        }
        if (pass && lo_missed) {
          fail = lo;
          fail_cost = lo_cost;
        } else if (pass) {
          fail.reset();  // found stepping down: the loop below goes on down to a design that misses
        }
        break;
      }
      if (!last_unrealized_) {
        slow_at = w;
        slow_cost = fail_cost;
      }
      if (last_unrealized_) {
        unrealized = true;
        unrealized_at = w;
        unrealized_cost = fail_cost;
      } else if (unrealized) {
        // A design the weights do not realize, then a faster one that misses the spec: the
        // designs between may do both, in a window narrower than the step (an overshoot of 0
        // leaves one between too slow and too fast). Bisect for one; the slow end of the
        // window then bounds the bracket below, for the bisection after this loop.
        double lo = unrealized_at, hi = w, lo_cost = unrealized_cost;
        while (hi / lo - 1.0 > kFrequencyPrecision) {
          const double mid = std::sqrt(lo * hi);
          if (try_at(mid)) break;
          if (last_unrealized_) {
            lo = mid;
            lo_cost = fail_cost;
          } else {
            hi = mid;
          }
        }
        if (pass) {
          fail = lo;
          fail_cost = lo_cost;
          break;
        }
        unrealized = false;
      }
      if (w >= top || fail_cost >= best_cost_) break;  // the rest of the line costs more torque
      w = std::min(top, w * kFrequencyStep);
    }
    if (!pass) {
      result_.unrealized += line_unrealized_ ? 1 : 0;
      result_.unplaced += line_unplaced_ ? 1 : 0;
      result_.inadmissible += line_inadmissible_ ? 1 : 0;
      return HUGE_VAL;
    }
    // Down while it still meets (when the first try already did), then bisect the bracket.
    for (int k = 0; !fail && k < 60; ++k) try_at(*pass / kFrequencyStep);
    // The peak torque grows with omega_n along a line, so the failing end of the bracket bounds
    // the line's best from below: a line that cannot beat the best so far is left there.
    while (fail && *pass / *fail - 1.0 > kFrequencyPrecision && fail_cost < best_cost_) {
      try_at(std::sqrt(*pass * *fail));
    }
    best_cost_ = std::min(best_cost_, cost(*best));
    result_.found.push_back(*best);
    return cost(*best);
  }

  const DiscretePlant& d_;
  const NominalStep& run_;
  const ExtraPoleRule& extra_rule_;
  const GainTest& realizable_;
  const double T_;
  const IncrementalModel model_;
  const PolePlacer placer_;
  const Eigen::VectorXd x0_;
  const bool by_weights_;
  const double allowed_overshoot_;
  /// Below the guard (an overshoot of 0 among them) the prediction cannot tell rounding from an
  /// overshoot: the step must be shown not to overshoot in exact arithmetic.
  const bool exact_no_overshoot_;
  const double allowed_settling_, band_;
  Poles extra_;
  LineSearch result_;
  const DesignObjective objective_;
  double best_cost_ = HUGE_VAL;               // the least cost of the designs found so far
  bool line_unrealized_ = false;              // the current line has a design that meets the spec, not realized
  bool last_unrealized_ = false;              // the last try met the spec and was not realized
  bool line_unplaced_ = false;                // by_weights: the weights place no loop at some try on the line
  bool line_passed_ = false;                  // the current line has a design that meets the spec
  bool line_inadmissible_ = false;            // the current line has a design that meets the spec, not the limits
  bool last_inadmissible_ = false;            // the last try met the spec and not the limits
  double least_over_limits_cost_ = HUGE_VAL;  // the least cost of a design over the limits, and its line
  double least_over_limits_zeta_ = 0.0;
};

/// Why no design was found, in the words of what refuses it.
void word_refusal(const LineSearch& s, const Searcher& searcher, const TransientSpec& spec, double margin,
                  const ExtraPoleRule& extra_rule, double T, ClosedLoopSearch& out) {
  const auto refuse = [&out](ClosedLoopRefusal why, std::string field, std::string message) {
    out.refusal = why;
    out.field = std::move(field);
    out.message = std::move(message);
  };
  const std::string samples = format_number(spec.settling_time_s / T, kMessageDigits);
  // With a margin the search asks for less than the spec: the refusals say what.
  const std::string with_margin =
      margin > 0.0 ? " (" + readable(searcher.allowed_settling()) + " s with spec.margin " + format_number(margin) + ")"
                   : std::string();
  const std::string overshoot = readable(spec.overshoot * (1.0 - margin));
  const std::string lines = std::to_string(s.lines);
  if (s.inadmissible > 0) {
    return refuse(ClosedLoopRefusal::kActuator, "actuator",
                  "designs that meet the spec exist on " + std::to_string(s.inadmissible) + " of the " + lines +
                      " damping ratios searched, and none of them keeps its nominal step within the actuator's limits");
  }
  if (s.unrealized > 0) {
    return refuse(ClosedLoopRefusal::kNotRealized, "mpc.prediction_horizon",
                  "designs that meet the spec exist on " + std::to_string(s.unrealized) + " of the " + lines +
                      " damping ratios searched, and diagonal weights realize none of them at this prediction horizon");
  }
  if (searcher.exact_no_overshoot() && !(s.unplaced > 0 && !extra_rule.longest)) {
    // An overshoot of 0 (or one below the guard) asks a step shown not to overshoot in exact
    // arithmetic. (Weights that place no loop at this horizon may at a longer one: that refusal
    // comes first.)
    const std::string settles =
        s.fewest_settling ? "the fastest such design the search finds settles in " +
                                count_of(std::lround(*s.fewest_settling / T), "sample") + " (" +
                                readable(*s.fewest_settling) + " s), against the spec's " + samples + " (" +
                                format_number(spec.settling_time_s) + " s)" + with_margin
        : s.settled_with_complex_poles > 0
            ? "the " + count_of(s.settled_with_complex_poles, "design") +
                  " the search finds that "
                  "settle in time have complex poles beyond the dominant pair, which this proof does not "
                  "cover"
            : "the search finds no design that settles within the run and is shown not to overshoot";
    return refuse(ClosedLoopRefusal::kBelowGuard, "spec.overshoot",
                  "an overshoot of " + overshoot +
                      " asks a nominal step that does not overshoot in exact "
                      "arithmetic, shown from the loop's poles (all real and non-negative) and its first samples; " +
                      settles +
                      (searcher.by_weights()
                           ? " with the other poles placed by the weights at Np = " + std::to_string(extra_rule.horizon)
                           : std::string()) +
                      "; expected a longer spec.settling_time_s or an overshoot of at least " +
                      readable(2 * kPredictionGuard));
  }
  if (s.unplaced > 0) {
    // What the placed designs showed, in the words of the spec, then what else may help.
    std::string best;
    if (s.fewest_settling) {
      best = "; where they do, the fastest step found settles in " +
             count_of(std::lround(*s.fewest_settling / T), "sample") + " with an overshoot of at most " + overshoot;
    } else if (s.least_overshoot) {
      best = "; where they do, the least overshoot of the step is " + readable(*s.least_overshoot);
    }
    const std::string what =
        "no design meets the spec: on " + std::to_string(s.unplaced) + " of the " + lines +
        " damping ratios searched, diagonal weights at Np = " + std::to_string(extra_rule.horizon) +
        (extra_rule.longest ? " (the longest searched)" : "") +
        " place the dominant pair with the other poles at least " + format_number(extra_rule.factor) +
        " times as fast only at some of the frequencies tried, "
        "or at none" +
        best + " (a settling time of " + format_number(spec.settling_time_s) + " s is " + samples + " samples)";
    const std::string others = "a smaller spec.extra_pole_factor, spec.extra_poles: plant or a list, or a looser spec";
    if (extra_rule.longest) {
      // The requirement the placed designs missed; with none placed, the bound itself.
      return refuse(ClosedLoopRefusal::kUnplacedAtLongest,
                    s.fewest_settling   ? "spec.settling_time_s"
                    : s.least_overshoot ? "spec.overshoot"
                                        : "spec.extra_pole_factor",
                    what + "; expected " + others);
    }
    return refuse(ClosedLoopRefusal::kUnplaced, "mpc.prediction_horizon",
                  what + "; expected a longer prediction horizon, " + others);
  }
  if (!s.fewest_settling) {
    return refuse(
        ClosedLoopRefusal::kOvershoot, "spec.overshoot",
        "no dominant pole pair of this loop keeps the overshoot of the nominal step at or below " + overshoot +
            " and settles within the run" +
            (s.least_overshoot ? "; the least overshoot found is " + readable(*s.least_overshoot) : std::string()) +
            "; expected a larger overshoot or a longer run");
  }
  refuse(ClosedLoopRefusal::kSettling, "spec.settling_time_s",
         "a settling time of " + format_number(spec.settling_time_s) + " s is " + samples +
             " samples at T = " + format_number(T) + " s" + with_margin + "; with an overshoot of at most " +
             overshoot + " the fastest design the search finds settles in " +
             count_of(std::lround(*s.fewest_settling / T), "sample") + " (" + readable(*s.fewest_settling) +
             " s); expected a longer settling time or a larger overshoot");
}

/// Of the designs found, least aggressive first (the smallest peak torque, ties to the smaller
/// omega_n): the first, or with `choice_test` the first that passes it.
ClosedLoopChoice choose(std::vector<ClosedLoopCandidate> found, const Searcher& searcher, const GainTest& choice_test) {
  const IncrementalModel& model = searcher.model();
  std::stable_sort(found.begin(), found.end(), [&](const ClosedLoopCandidate& a, const ClosedLoopCandidate& b) {
    if (searcher.cost(a) != searcher.cost(b)) return searcher.cost(a) < searcher.cost(b);
    return a.omega_n < b.omega_n;
  });
  ClosedLoopChoice choice;
  choice.meeting = static_cast<int>(found.size());
  choice.chosen = found.front();
  if (!choice_test) return choice;
  for (const ClosedLoopCandidate& c : found) {
    ++choice.choice_tests;
    bool reached = false;
    try {
      reached = choice_test(model, c.K);
    } catch (const Error&) {
      reached = false;  // a solve that failed on its own numbers reaches nothing
    }
    if (reached) {
      choice.chosen = c;
      choice.choice_passed = true;
      break;
    }
  }
  return choice;
}

}  // namespace

double objective_value(const ClosedLoopCandidate& c, DesignObjective objective) {
  switch (objective) {
    case DesignObjective::kPeakTorqueRate:
      return c.predicted.peak_torque_rate_Nm_per_s;
    case DesignObjective::kDelayMargin:
      return c.delay_margin_s;
    case DesignObjective::kPeakTorque:
      break;
  }
  return c.predicted.peak_torque_Nm;
}

double objective_cost(const ClosedLoopCandidate& c, DesignObjective objective) {
  const double value = objective_value(c, objective);
  return objective == DesignObjective::kDelayMargin ? -value : value;
}

namespace {

/// How a report names each objective's best design, and the unit of its value.
struct ObjectiveText {
  const char* words;
  const char* unit;
};

ObjectiveText objective_text(DesignObjective objective) {
  switch (objective) {
    case DesignObjective::kPeakTorqueRate:
      return {"smallest peak torque rate", "N m/s"};
    case DesignObjective::kDelayMargin:
      return {"largest delay margin", "s"};
    case DesignObjective::kPeakTorque:
      break;
  }
  return {"smallest peak torque", "N m"};
}

}  // namespace

const char* objective_words(DesignObjective objective) { return objective_text(objective).words; }

const char* objective_unit(DesignObjective objective) { return objective_text(objective).unit; }

bool keeps_actuator(const ContinuousPlant& plant, const DiscretePlant& d, const NominalStep& run,
                    ClosedLoopCandidate& c) {
  if (!run.actuator) return true;
  const Eigen::VectorXd x0 = initial_state(plant, run.initial_output);
  return admissible(d, x0, run, predict_step(d, x0, c.K, run), c);
}

ClosedLoopSearch closed_loop_search(const ContinuousPlant& plant, const DiscretePlant& d, const TransientSpec& spec,
                                    double margin, const NominalStep& run, const ExtraPoleRule& extra_rule,
                                    const GainTest& realizable, const GainTest& choice_test,
                                    const std::string& realized_where) {
  if (!std::isfinite(margin) || margin < 0.0 || margin >= 0.5) {
    throw_invalid("spec.margin", format_number(margin), "a share of each requirement in [0, 0.5)");
  }
  const SecondOrder formula = second_order_from_spec(spec);  // checks the spec's numbers
  const double T = d.sample_time_s;
  validate_duration(run.duration_s, T);
  if (extra_rule.by_weights && !extra_rule.poles && d.order() > 1 &&
      !(std::isfinite(extra_rule.factor) && extra_rule.factor > 1.0 && extra_rule.factor <= 100.0)) {
    throw_invalid("spec.extra_pole_factor", format_number(extra_rule.factor), "a factor over 1, up to 100");
  }
  if (!(spec.settling_band - kPredictionGuard > 0.0)) {
    throw_invalid("spec.settling_band", format_number(spec.settling_band),
                  "a band wider than " + readable(kPredictionGuard) + " of the step for the closed_loop rule");
  }
  Searcher searcher(plant, d, spec, margin, run, extra_rule, realizable);
  const LineSearch s = searcher.run(spec, formula.zeta);

  ClosedLoopSearch out;
  out.lines = s.lines;
  out.meeting = static_cast<int>(s.found.size()) + s.unrealized;
  out.unrealized = s.unrealized;
  out.evaluations = s.evaluations;
  if (s.found.empty()) {
    word_refusal(s, searcher, spec, margin, extra_rule, T, out);
    return out;
  }
  ClosedLoopChoice choice = choose(s.found, searcher, choice_test);
  choice.evaluations = s.evaluations;
  choice.margin = margin;
  choice.placed_by_weights = searcher.by_weights();
  if (searcher.by_weights()) {
    choice.extra_pole_factor = extra_rule.factor;
    choice.placement_horizon = extra_rule.horizon;
  }
  const std::string realized =
      searcher.by_weights() ? " with the other poles where the weights put them, at least " +
                                  format_number(extra_rule.factor) + " times as fast as the pair"
      : realizable ? " and that diagonal weights realize" + (realized_where.empty() ? "" : " " + realized_where)
                   : "";
  const std::string limits = run.actuator ? " and the actuator's limits" : "";
  choice.why = std::string("the least aggressive (") + objective_words(spec.objective) +
               ") design that meets the spec" + limits + realized + ", over the " + std::to_string(s.found.size()) +
               " of " + std::to_string(s.lines) + " damping ratios searched that have one";
  if (choice_test) {
    choice.why +=
        choice.choice_passed
            ? "; of those, least aggressive first, the first for which the tuner's probe (its horizon search's solve) "
              "finds exact weights (" +
                  count_of(choice.choice_tests, "design") + " tried; at N_c > 1 not certified)"
            : "; the tuner's probe finds exact weights for none of them at this horizon, so the least aggressive is "
              "kept";
  }
  out.choice = std::move(choice);
  return out;
}

}  // namespace mpctune
