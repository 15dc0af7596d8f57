#include "mpctune/core/closed_loop_rule.hpp"

#include <algorithm>
#include <cmath>

#include "mpctune/core/ackermann.hpp"
#include "mpctune/core/error.hpp"
#include "mpctune/core/text.hpp"
#include "mpctune/core/units.hpp"

namespace mpctune {
namespace {

/// The damping ratios searched, besides the spec's own: under 1 a complex pair, 1 a double real
/// pole, over 1 two real poles (for a spec whose overshoot the sampled loop exceeds otherwise).
constexpr double kDampingLines[] = {0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1.0, 1.25, 1.6, 2.0};
/// Steps of the natural frequency while looking for the first design that meets the spec.
constexpr double kFrequencyStep = 1.5;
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

Trace predict_step(const DiscretePlant& d, const Eigen::VectorXd& x0, const Eigen::RowVectorXd& K,
                   const NominalStep& run, std::optional<double> stop_above) {
  // Plain loops over copies of the matrices: this runs for every candidate of the search, and
  // Eigen's dynamic-size products cost more than the arithmetic at n = 1.
  const std::size_t n = static_cast<std::size_t>(d.Ad.rows());
  const double T = d.sample_time_s;
  const std::size_t samples = static_cast<std::size_t>(std::lround(run.duration_s / T));
  const double w = run.target_output;
  std::vector<double> ad(n * n), bd(n), cd(n), k(n), x(n), previous(n), next(n);
  for (std::size_t r = 0; r < n; ++r) {
    for (std::size_t c = 0; c < n; ++c) ad[r * n + c] = d.Ad(static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(c));
    bd[r] = d.Bd(static_cast<Eigen::Index>(r));
    cd[r] = d.Cd(static_cast<Eigen::Index>(r));
    k[r] = K(static_cast<Eigen::Index>(r));
  }
  const double ky = K(static_cast<Eigen::Index>(n));
  const double sign = w >= run.initial_output ? 1.0 : -1.0, size = std::abs(w - run.initial_output);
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
    if (stop_above && sign * (y - w) > *stop_above * size) {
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
};

/// The search over the lines of damping, with the inputs every try shares. What one line's
/// search has met so far is in its members `line_*` and `last_unrealized`.
class Searcher {
 public:
  Searcher(const ContinuousPlant& plant, const DiscretePlant& d, const TransientSpec& spec, double margin,
           const NominalStep& run, const ExtraPoleRule& extra_rule, const GainTest& realizable)
      : d_(d), run_(run), extra_rule_(extra_rule), realizable_(realizable), T_(d.sample_time_s),
        model_(make_incremental(d)), placer_(model_), x0_(initial_state(plant, run.initial_output)),
        by_weights_(extra_rule.by_weights && !extra_rule.poles && d.order() > 1),
        allowed_overshoot_(spec.overshoot * (1.0 - margin) - kPredictionGuard),
        allowed_settling_(spec.settling_time_s * (1.0 - margin)),
        band_(spec.settling_band - kPredictionGuard) {
    if (!by_weights_) {
      extra_ = desired_poles(d, {Pole(0.5, 0.0), Pole(0.5, 0.0)}, extra_rule.poles);
      extra_.erase(extra_.begin(), extra_.begin() + 2);
    }
  }

  const IncrementalModel& model() const { return model_; }
  bool by_weights() const { return by_weights_; }
  double allowed_overshoot() const { return allowed_overshoot_; }
  double allowed_settling() const { return allowed_settling_; }

  /// Every line, the spec's own damping first: its design is usually a good bound for the others.
  LineSearch run(const TransientSpec& spec, double formula_zeta) {
    std::vector<double> lines{formula_zeta};
    for (const double zeta : kDampingLines) {
      if (zeta != formula_zeta) lines.push_back(zeta);
    }
    result_.lines = static_cast<int>(lines.size());
    for (const double zeta : lines) search_line(spec, zeta);
    return result_;
  }

 private:
  /// One design: whether it meets the spec (and is realized), and the candidate.
  std::pair<bool, ClosedLoopCandidate> evaluate(double zeta, double omega_n) {
    last_unrealized_ = false;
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
    // A run whose overshoot already passes the allowed one has failed: it stops there.
    const Trace tr = predict_step(d_, x0_, c.K, run_, allowed_overshoot_);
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
      if (peak <= allowed_overshoot_ && ts) {
        result_.fewest_settling = std::min(result_.fewest_settling.value_or(HUGE_VAL), *ts);
      }
      meets = peak <= allowed_overshoot_ && ts && within_samples(*ts, allowed_settling_, T_);
      if (meets && !by_weights_ && realizable_ && !realizable_(model_, c.K)) {
        meets = false;
        line_unrealized_ = last_unrealized_ = true;
      }
    }
    return {meets, c};
  }

  /// One line of damping: up to the first design that meets the spec, then a bisection down to
  /// the slowest one within kFrequencyPrecision.
  void search_line(const TransientSpec& spec, double zeta) {
    const double top = largest_frequency(zeta, T_);
    double w = std::min(top, 0.5 * -std::log(spec.settling_band) / (slow_decay(zeta) * spec.settling_time_s));
    std::optional<double> fail, pass;
    double fail_peak = 0.0;  // the peak torque at `fail`
    std::optional<ClosedLoopCandidate> best;
    line_unrealized_ = false;
    line_unplaced_ = false;
    // One try at omega_n = at: it moves the passing or the failing end of the bracket.
    const auto try_at = [&](double at) {
      auto [meets, c] = evaluate(zeta, at);
      if (meets) {
        pass = at;
        best = c;
      } else {
        fail = at;
        fail_peak = c.predicted.peak_torque_Nm;
      }
      return meets;
    };
    // Up from half the envelope formula's frequency to the first design that meets the spec.
    std::optional<double> unrealized_at;  // the last try that met the spec, not realized
    double unrealized_peak = 0.0;         // its peak torque
    while (!try_at(w)) {
      if (last_unrealized_) {
        unrealized_at = w;
        unrealized_peak = fail_peak;
      } else if (unrealized_at) {
        // A design the weights do not realize, then a faster one that misses the spec: the
        // designs between may do both, in a window narrower than the step (an overshoot of 0
        // leaves one between too slow and too fast). Bisect for one; the slow end of the
        // window then bounds the bracket below, for the bisection after this loop.
        double lo = *unrealized_at, hi = w, lo_peak = unrealized_peak;
        while (hi / lo - 1.0 > kFrequencyPrecision) {
          const double mid = std::sqrt(lo * hi);
          if (try_at(mid)) break;
          if (last_unrealized_) {
            lo = mid;
            lo_peak = fail_peak;
          } else {
            hi = mid;
          }
        }
        if (pass) {
          fail = lo;
          fail_peak = lo_peak;
          break;
        }
        unrealized_at.reset();
      }
      if (w >= top || fail_peak >= best_peak_) break;  // the rest of the line costs more torque
      w = std::min(top, w * kFrequencyStep);
    }
    if (!pass) {
      result_.unrealized += line_unrealized_ ? 1 : 0;
      result_.unplaced += line_unplaced_ ? 1 : 0;
      return;
    }
    // Down while it still meets (when the first try already did), then bisect the bracket.
    for (int k = 0; !fail && k < 60; ++k) try_at(*pass / kFrequencyStep);
    // The peak torque grows with omega_n along a line, so the failing end of the bracket bounds
    // the line's best from below: a line that cannot beat the best so far is left there.
    while (fail && *pass / *fail - 1.0 > kFrequencyPrecision && fail_peak < best_peak_) {
      try_at(std::sqrt(*pass * *fail));
    }
    best_peak_ = std::min(best_peak_, best->predicted.peak_torque_Nm);
    result_.found.push_back(*best);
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
  const double allowed_overshoot_, allowed_settling_, band_;
  Poles extra_;
  LineSearch result_;
  double best_peak_ = HUGE_VAL;  // the least peak torque of the designs found so far
  bool line_unrealized_ = false;  // the current line has a design that meets the spec, not realized
  bool last_unrealized_ = false;  // the last try met the spec and was not realized
  bool line_unplaced_ = false;    // by_weights: the weights place no loop at some try on the line
};

/// Why no design was found, in the words of what refuses it.
void word_refusal(const LineSearch& s, const Searcher& searcher, const TransientSpec& spec, double margin,
                  const NominalStep& run, const ExtraPoleRule& extra_rule, double T, ClosedLoopSearch& out) {
  const auto refuse = [&out](ClosedLoopRefusal why, std::string field, std::string message) {
    out.refusal = why;
    out.field = std::move(field);
    out.message = std::move(message);
  };
  const std::string samples = format_number(spec.settling_time_s / T, kMessageDigits);
  // With a margin the search asks for less than the spec: the refusals say what.
  const std::string with_margin = margin > 0.0 ? " (" + readable(searcher.allowed_settling()) + " s with spec.margin " +
                                                     format_number(margin) + ")"
                                               : std::string();
  const std::string overshoot = readable(spec.overshoot * (1.0 - margin));
  const std::string lines = std::to_string(s.lines);
  if (s.unrealized > 0) {
    return refuse(ClosedLoopRefusal::kNotRealized, "mpc.prediction_horizon",
                  "designs that meet the spec exist on " + std::to_string(s.unrealized) + " of the " + lines +
                      " damping ratios searched, and diagonal weights realize none of them at this prediction horizon");
  }
  if (searcher.allowed_overshoot() < 0.0 && !(s.unplaced > 0 && !extra_rule.longest)) {
    // Below the guard (an overshoot of 0 among them) the reading of the spec is what refuses it,
    // and the run's length decides how slow a loop must be: say both, and what admits a loop
    // that ends at the target. (Weights that place no loop at this horizon may at a longer one:
    // that refusal comes first.)
    const std::string settles =
        s.fewest_settling ? "the fastest such loop the search finds settles in " +
                                count_of(std::lround(*s.fewest_settling / T), "sample") + " (" +
                                readable(*s.fewest_settling) + " s), against the spec's " + samples + " (" +
                                format_number(spec.settling_time_s) + " s)" + with_margin
                          : "no such loop settles within the run";
    return refuse(ClosedLoopRefusal::kBelowGuard, "spec.overshoot",
                  "an overshoot of " + overshoot + " asks the response to stay below the target, by " +
                      readable(-searcher.allowed_overshoot()) + " of the step, to the end of the " +
                      format_number(run.duration_s) +
                      " s run, since a loop that settles ends within rounding of the target, above or below it by "
                      "chance; " + settles +
                      (searcher.by_weights() ? " with the other poles placed by the weights at Np = " +
                                                   std::to_string(extra_rule.horizon)
                                             : std::string()) +
                      "; expected an overshoot of at least " + readable(2 * kPredictionGuard) +
                      ", which admits a loop that ends at the target, or a shorter simulation.duration_s");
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
    const std::string what = "no design meets the spec: on " + std::to_string(s.unplaced) + " of the " + lines +
                             " damping ratios searched, diagonal weights at Np = " + std::to_string(extra_rule.horizon) +
                             (extra_rule.longest ? " (the longest searched)" : "") +
                             " place the dominant pair with the other poles at least " +
                             format_number(extra_rule.factor) + " times as fast only at some of the frequencies tried, "
                             "or at none" + best + " (a settling time of " + format_number(spec.settling_time_s) +
                             " s is " + samples + " samples)";
    const std::string others = "a smaller spec.extra_pole_factor, spec.extra_poles: plant or a list, or a looser spec";
    if (extra_rule.longest) {
      // The requirement the placed designs missed; with none placed, the bound itself.
      return refuse(ClosedLoopRefusal::kUnplacedAtLongest,
                    s.fewest_settling ? "spec.settling_time_s" : s.least_overshoot ? "spec.overshoot"
                                                                                  : "spec.extra_pole_factor",
                    what + "; expected " + others);
    }
    return refuse(ClosedLoopRefusal::kUnplaced, "mpc.prediction_horizon",
                  what + "; expected a longer prediction horizon, " + others);
  }
  if (!s.fewest_settling) {
    return refuse(ClosedLoopRefusal::kOvershoot, "spec.overshoot",
                  "no dominant pole pair of this loop keeps the overshoot of the nominal step at or below " +
                      overshoot + " and settles within the run" +
                      (s.least_overshoot ? "; the least overshoot found is " + readable(*s.least_overshoot)
                                         : std::string()) +
                      "; expected a larger overshoot or a longer run");
  }
  refuse(ClosedLoopRefusal::kSettling, "spec.settling_time_s",
         "a settling time of " + format_number(spec.settling_time_s) + " s is " + samples + " samples at T = " +
             format_number(T) + " s" + with_margin + "; with an overshoot of at most " + overshoot +
             " the fastest design the search finds settles in " +
             count_of(std::lround(*s.fewest_settling / T), "sample") + " (" + readable(*s.fewest_settling) +
             " s); expected a longer settling time or a larger overshoot");
}

/// Of the designs found, least aggressive first (the smallest peak torque, ties to the smaller
/// omega_n): the first, or with `choice_test` the first that passes it.
ClosedLoopChoice choose(std::vector<ClosedLoopCandidate> found, const IncrementalModel& model,
                        const GainTest& choice_test) {
  std::stable_sort(found.begin(), found.end(), [](const ClosedLoopCandidate& a, const ClosedLoopCandidate& b) {
    if (a.predicted.peak_torque_Nm != b.predicted.peak_torque_Nm) {
      return a.predicted.peak_torque_Nm < b.predicted.peak_torque_Nm;
    }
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

bool horizon_limited(ClosedLoopRefusal refusal) {
  return refusal == ClosedLoopRefusal::kNotRealized || refusal == ClosedLoopRefusal::kUnplaced;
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
    word_refusal(s, searcher, spec, margin, run, extra_rule, T, out);
    return out;
  }
  ClosedLoopChoice choice = choose(s.found, searcher.model(), choice_test);
  choice.evaluations = s.evaluations;
  choice.margin = margin;
  choice.placed_by_weights = searcher.by_weights();
  if (searcher.by_weights()) {
    choice.extra_pole_factor = extra_rule.factor;
    choice.placement_horizon = extra_rule.horizon;
  }
  const std::string realized = searcher.by_weights()
      ? " with the other poles where the weights put them, at least " + format_number(extra_rule.factor) +
            " times as fast as the pair"
      : realizable ? " and that diagonal weights realize" + (realized_where.empty() ? "" : " " + realized_where) : "";
  choice.why = "the least aggressive (smallest peak torque) design that meets the spec" + realized + ", over the " +
               std::to_string(s.found.size()) + " of " + std::to_string(s.lines) +
               " damping ratios searched that have one";
  if (choice_test) {
    choice.why += choice.choice_passed
        ? "; of those, least aggressive first, the first for which the tuner's probe (its horizon search's solve) "
          "finds exact weights (" + count_of(choice.choice_tests, "design") + " tried; at N_c > 1 not certified)"
        : "; the tuner's probe finds exact weights for none of them at this horizon, so the least aggressive is kept";
  }
  out.choice = std::move(choice);
  return out;
}

}  // namespace mpctune
