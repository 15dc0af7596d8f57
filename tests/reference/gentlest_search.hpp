// gentlest_search.hpp: an independent reference for "the gentlest design" of an order-1 plant.
//
// What it is. For a first-order discrete plant x_{k+1} = a x_k + b u_k, y_k = x_k (a shaft
// J dw/dt = u - d w held at sample time T) under the incremental control law
//     du_k = ky (w - y_k) - k1 (x_k - x_{k-1}),   u_k = u_{k-1} + du_k,
// it finds, by brute force over the closed-loop pole pairs, the pair whose nominal step meets a
// transient spec (overshoot, settling time, band) with the least peak torque max_k |u_k|, among
// the gains that an MPC with prediction horizon Np <= np_bound, control horizon 1 and diagonal
// weights Q = diag(q_1..q_Np) >= 0, R = 1 realizes exactly.
//
// It is written separately from mpctune's own search (core/src/closed_loop_rule.cpp searches
// along lines of constant damping and bisects in frequency; this file shares no code with it and
// depends only on Eigen 3 and the standard library), as a second opinion to compare against:
// read it as a specification that happens to run.
//
// Method.
//  * Placement: for the incremental model At = [[a, 0], [a, 1]], Bt = [b; b] and K = [k1, ky],
//    det(zI - (At - Bt K)) = z^2 - (1 + a - b k1 - b ky) z + (a - b k1); matching it with
//    (z - z1)(z - z2) = z^2 - S z + P gives k1 = (a - P) / b and ky = (1 - S + P) / b.
//  * Realizability: the MPC gain is K(q) = (sum q_i phi_i^2 + r)^-1 sum q_i phi_i F_i with
//    F_i = Ct At^i and phi_i = Ct At^(i-1) Bt, so K is realized at Np iff r K lies in the convex
//    cone of v_i = phi_i (F_i - phi_i K), i = 1..Np: a cone in R^2, tested by angles (in_cone;
//    its tolerance, 1e-9 rad plus what rounding can do, at cone_generators). No LP, no solver.
//    A zero last weight gives the shorter horizon's gain, so the realizable sets grow with Np
//    and smallest_np can scan Np upwards.
//  * Search: a coarse grid over all pole pairs of the right half of the unit disc, logarithmic
//    in the per-sample decay rate rho = -ln|z| (dense near |z| -> 1) and in the angle theta
//    (complex pairs) or in both decay rates (real pairs); then a finer scan around the grid's
//    best local minima, and pattern searches on finer and finer local grids from the best of
//    those. See gentlest() for the numbers and the accuracy.
//
// Names: the step response is `Response` (not `Run`: inside a GoogleTest body an unqualified
// `Run` names testing::Test::Run).
#pragma once

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <complex>
#include <cstddef>
#include <limits>
#include <stdexcept>
#include <utility>
#include <vector>

namespace gentlest_ref {

/// The guard of the spec: the overshoot and the band are each tightened by it.
constexpr double kGuard = 1e-5;
/// The settled stretch must cover at least this share of the run.
constexpr double kSettledShare = 0.25;
/// The slack of the settling-time test, relative, in samples.
constexpr double kSettlingSlack = 1e-9;
/// The cone test's slack on the boundary, an angle in radians (so relative: see cone_generators).
constexpr double kConeAngleTolerance = 1e-9;
constexpr double kPi = 3.14159265358979323846;

struct Plant1 {
  double a, b, T;
};

/// The shaft J dw/dt = u - d w (inertia J > 0, damping d >= 0) with a zero-order hold at T.
inline Plant1 shaft(double J, double d, double T) {
  if (!(J > 0.0) || !(d >= 0.0) || !(T > 0.0) || !std::isfinite(J) || !std::isfinite(d) || !std::isfinite(T)) {
    throw std::invalid_argument("gentlest_ref::shaft: expected J > 0, d >= 0, T > 0");
  }
  const double rate = d * T / J;  // decay per sample
  const double a = std::exp(-rate);
  const double b = d > 0.0 ? -std::expm1(-rate) / d : T / J;  // (1 - a) / d without cancellation
  return {a, b, T};
}

struct Step {
  double y0, w, duration_s;
};
struct Spec {
  double overshoot, settling_time_s, band;
};
struct Gain {
  double k1, ky;
};

/// The gain that puts the eigenvalues of At - Bt K at z1, z2 (a conjugate pair or two reals).
inline Gain place(const Plant1& p, std::complex<double> z1, std::complex<double> z2) {
  const std::complex<double> sum = z1 + z2, product = z1 * z2;
  const double scale = 1.0 + std::abs(z1) + std::abs(z2);
  if (std::abs(sum.imag()) > 1e-12 * scale || std::abs(product.imag()) > 1e-12 * scale * scale) {
    throw std::invalid_argument("gentlest_ref::place: expected a conjugate pair or two real poles");
  }
  const double S = sum.real(), P = product.real();
  return {(p.a - P) / p.b, (1.0 - S + P) / p.b};
}

struct Response {
  std::vector<double> y, u;
};

/// The nominal step: x_0 = y0 = x_{-1}, u_{-1} = 0, samples k = 0..N with N = round(duration / T).
inline Response predict(const Plant1& p, const Gain& K, const Step& s) {
  const long N = std::lround(s.duration_s / p.T);
  if (N < 1) throw std::invalid_argument("gentlest_ref::predict: expected a run of at least one sample time");
  Response run;
  run.y.reserve(static_cast<std::size_t>(N) + 1);
  run.u.reserve(static_cast<std::size_t>(N) + 1);
  double x = s.y0, x_before = s.y0, u = 0.0;
  for (long k = 0; k <= N; ++k) {
    const double y = x;
    u += K.ky * (s.w - y) - K.k1 * (x - x_before);
    run.y.push_back(y);
    run.u.push_back(u);
    x_before = x;
    x = p.a * x + p.b * u;
  }
  return run;
}

inline double peak_torque(const Response& run) {
  double peak = 0.0;
  for (const double u : run.u) peak = std::max(peak, std::abs(u));
  return peak;
}

/// The signed peak max_k s (y_k - w) / |step| (negative for a run that stays below the target).
inline double signed_peak(const Response& run, const Step& s) {
  const double step = s.w - s.y0, sign = step > 0.0 ? 1.0 : -1.0;
  double peak = -std::numeric_limits<double>::infinity();
  for (const double y : run.y) peak = std::max(peak, sign * (y - s.w) / std::abs(step));
  return peak;
}

/// The earliest sample j from which every later sample is within tolerance of w, when that
/// stretch covers at least kSettledShare of the run; -1 when there is none.
inline long settling_sample(const Response& run, const Step& s, double tolerance, double T) {
  std::size_t j = run.y.size();
  while (j > 0 && std::abs(run.y[j - 1] - s.w) <= tolerance) --j;
  if (j == run.y.size()) return -1;
  const double t_end = static_cast<double>(run.y.size() - 1) * T, t_j = static_cast<double>(j) * T;
  if (t_end - t_j < kSettledShare * t_end) return -1;
  return static_cast<long>(j);
}

/// Whether the run meets the spec (margin 0, guard kGuard). A run that is not finite does not.
inline bool meets(const Response& run, const Step& s, const Spec& spec, double T) {
  const double step = s.w - s.y0;
  if (step == 0.0 || run.y.empty() || run.y.size() != run.u.size()) return false;
  for (std::size_t k = 0; k < run.y.size(); ++k) {
    if (!std::isfinite(run.y[k]) || !std::isfinite(run.u[k])) return false;
  }
  if (!(signed_peak(run, s) <= spec.overshoot - kGuard)) return false;
  const long j = settling_sample(run, s, (spec.band - kGuard) * std::abs(step), T);
  return j >= 0 && static_cast<double>(j) <= spec.settling_time_s / T * (1.0 + kSettlingSlack);
}

/// A generator of a cone in R^2 and how far (an angle, radians) its direction may be off.
struct Generator {
  Eigen::Vector2d v;
  double tolerance;
};

/// Whether the cone generated by `generators` (in R^2) holds b, tested by angles.
///
/// Each generator's signed angle from b, delta_i in [-pi, pi], is atan2(b x v_i, b . v_i).
/// b is in the cone iff b = 0, or b lies along a generator (|delta_i| <= tolerance_i), or two
/// generators lie on either side of b (delta_i < 0 < delta_j) less than pi apart (then b is a
/// positive combination of that pair; when the generators span a half plane or more some such
/// pair exists for every b). By Caratheodory two generators always suffice in R^2, and the pair
/// to try is the nearest generator on each side. The pair must be at most pi - (tolerance_i +
/// tolerance_j) apart: anti-parallel generators span a line, not a half plane, and rounding must
/// not make them look a hair under pi. Zero generators add nothing and are skipped.
///
/// The tolerance is an angle, hence relative: along a generator it accepts b when b moved by at
/// most tolerance |b| (or the generator turned by that angle) would lie on it.
inline bool in_cone(const Eigen::Vector2d& b, const std::vector<Generator>& generators) {
  if (b.x() == 0.0 && b.y() == 0.0) return true;
  double below = -std::numeric_limits<double>::infinity();  // the largest delta_i < 0
  double above = std::numeric_limits<double>::infinity();   // the smallest delta_i > 0
  double below_tolerance = 0.0, above_tolerance = 0.0;
  for (const Generator& g : generators) {
    const Eigen::Vector2d& v = g.v;
    if (v.x() == 0.0 && v.y() == 0.0) continue;
    const double delta = std::atan2(b.x() * v.y() - b.y() * v.x(), b.dot(v));
    if (std::abs(delta) <= g.tolerance) return true;
    if (delta < 0.0 && delta > below) {
      below = delta;
      below_tolerance = g.tolerance;
    } else if (delta > 0.0 && delta < above) {
      above = delta;
      above_tolerance = g.tolerance;
    }
  }
  return std::isfinite(below) && std::isfinite(above) && above - below < kPi - (below_tolerance + above_tolerance);
}

/// The same with one tolerance for all generators.
inline bool in_cone(const Eigen::Vector2d& b, const std::vector<Eigen::Vector2d>& generators,
                    double tolerance = kConeAngleTolerance) {
  std::vector<Generator> g;
  g.reserve(generators.size());
  for (const Eigen::Vector2d& v : generators) g.push_back({v, tolerance});
  return in_cone(b, g);
}

/// The generators v_i = phi_i (F_i - phi_i K), i = 1..np, of the cone that must hold r K (r = 1),
/// each with its tolerance:
///   tolerance_i = kConeAngleTolerance + 8 eps (|F_i| + phi_i |K|) / |F_i - phi_i K|.
/// The first term, 1e-9 rad, is the slack of "on the boundary": a gain 1e-9 relative outside the
/// cone counts as realized (it changes the predicted step by ~1e-9 relative, below anything a
/// design depends on). The second is what rounding can do to the direction of v_i: F_i - phi_i K
/// cancels when K is near F_i / phi_i, the gain of an unbounded weight on step i alone (a gain
/// of one weight q has |F_i| / |F_i - phi_i K| ~ q phi_i^2), and its direction is then off by up
/// to about eps times that factor (1.1 eps times it at the worst, measured over single-weight
/// gains of q = 1e-8 to 1e8). With that term a gain realized by a single nonzero weight, which
/// sits exactly on the cone's boundary, is accepted however large the weight; for the designs of
/// the search the factor is ~1 to 10 and the tolerance is 1e-9.
inline std::vector<Generator> cone_generators(const Plant1& p, const Gain& K, int np) {
  constexpr double eps = std::numeric_limits<double>::epsilon();
  Eigen::Matrix2d At;
  At << p.a, 0.0, p.a, 1.0;
  const Eigen::Vector2d Bt(p.b, p.b);
  const Eigen::RowVector2d Kr(K.k1, K.ky);
  Eigen::RowVector2d row(0.0, 1.0);  // Ct At^(i-1)
  std::vector<Generator> v;
  v.reserve(static_cast<std::size_t>(std::max(np, 0)));
  for (int i = 1; i <= np; ++i) {
    const double phi = row * Bt;  // the Markov parameter Ct At^(i-1) Bt
    row = row * At;               // F_i = Ct At^i
    const Eigen::RowVector2d difference = row - phi * Kr;
    const double scale = row.norm() + std::abs(phi) * Kr.norm(), size = difference.norm();
    const double tolerance = size > 0.0 ? kConeAngleTolerance + 8.0 * eps * scale / size : 0.0;
    v.push_back({phi * difference.transpose(), tolerance});
  }
  return v;
}

/// Whether diagonal weights q >= 0 at prediction horizon np (control horizon 1, r = 1) give K.
inline bool realizable(const Plant1& p, const Gain& K, int np) {
  if (np < 1) return false;
  if (!std::isfinite(K.k1) || !std::isfinite(K.ky)) return false;
  return in_cone(Eigen::Vector2d(K.k1, K.ky), cone_generators(p, K, np));
}

/// The smallest horizon <= np_bound that realizes K; 0 when none does.
inline int smallest_np(const Plant1& p, const Gain& K, int np_bound) {
  for (int np = 1; np <= np_bound; ++np) {
    if (realizable(p, K, np)) return np;
  }
  return 0;
}

/// The MPC gain of diagonal weights q (size Np) and r, straight from its formula.
inline Gain mpc_gain(const Plant1& p, const std::vector<double>& q, double r = 1.0) {
  Eigen::Matrix2d At;
  At << p.a, 0.0, p.a, 1.0;
  const Eigen::Vector2d Bt(p.b, p.b);
  Eigen::RowVector2d row(0.0, 1.0), numerator(0.0, 0.0);
  double denominator = r;
  for (const double qi : q) {
    const double phi = row * Bt;
    row = row * At;
    denominator += qi * phi * phi;
    numerator += qi * phi * row;
  }
  return {numerator(0) / denominator, numerator(1) / denominator};
}

/// The delay margin of the loop broken at the plant input, L(z) = K (zI - At)^-1 Bt with
/// At = [a 0; a 1], Bt = [b; b] (the incremental model [x_k - x_(k-1); y_k]): over the
/// frequencies w in (0, pi/T] where |L(e^(jwT))| = 1, the least phase margin (pi + arg L, taken
/// in [0, 2 pi)) over w [s]; infinity when |L| never crosses 1. The crossings are bracketed on
/// 2 000 frequencies evenly spaced in ln w from 1e-7 pi/T to pi/T and bisected 60 times.
inline double delay_margin(const Plant1& p, const Gain& K) {
  using C = std::complex<double>;
  const auto loop = [&](double w) {
    const C z = std::polar(1.0, w * p.T);
    // (zI - At)^-1 Bt for the lower-triangular At: the first entry b / (z - a), then
    // (a * first + b) / (z - 1).
    const C first = p.b / (z - p.a);
    const C second = (p.a * first + p.b) / (z - 1.0);
    return K.k1 * first + K.ky * second;
  };
  const double top = kPi / p.T, bottom = 1e-7 * top;
  const int count = 2000;
  double best = std::numeric_limits<double>::infinity();
  double w_before = bottom, f_before = std::abs(loop(bottom)) - 1.0;
  for (int i = 1; i <= count; ++i) {
    const double w = i == count ? top : bottom * std::exp(std::log(top / bottom) * i / count);
    const double f = std::abs(loop(w)) - 1.0;
    if ((f_before > 0.0) != (f > 0.0)) {
      double lo = w_before, hi = w;
      for (int k = 0; k < 60; ++k) {
        const double mid = 0.5 * (lo + hi);
        if ((std::abs(loop(mid)) - 1.0 > 0.0) == (f_before > 0.0)) {
          lo = mid;
        } else {
          hi = mid;
        }
      }
      const double at = 0.5 * (lo + hi);
      double phase = kPi + std::arg(loop(at));
      if (phase < 0.0) phase += 2.0 * kPi;
      best = std::min(best, phase / at);
    }
    w_before = w;
    f_before = f;
  }
  return best;
}

/// The largest delay margin over the designs of a coarse grid of pole pairs (`points` per axis,
/// the grid of gentlest() below, both families) whose step meets the spec and whose gain diagonal
/// weights realize at Np = np_bound; 0 when none does. A grid search, so it bounds the best
/// margin from below.
inline double largest_delay_margin(const Plant1& p, const Step& s, const Spec& spec, int np_bound, int points);

struct Best {
  bool found = false;
  double peak_torque_Nm = 0.0;
  std::complex<double> z1, z2;  // z1 with Im >= 0 (a complex pair), or the larger real pole
  Gain K{0.0, 0.0};
  int np = 0;         // the smallest horizon <= np_bound that realizes K
  long meeting = 0;   // coarse-grid designs that meet the spec
  long realized = 0;  // of those, realized at np_bound
};

namespace detail {

/// A point of the search: a family and two log coordinates.
///  complex: (ln rho, ln theta), z = exp(-rho) e^(+-i theta), theta < pi/2;
///  real:    (ln rho1, ln rho2), z1 = exp(-min rho), z2 = exp(-max rho).
enum class Family { complex_pair, real_pair };

struct Candidate {
  double cost = std::numeric_limits<double>::infinity();  // the peak torque, or inf
  bool met = false;
  std::complex<double> z1, z2;
};

inline bool poles_at(Family f, double u, double v, std::complex<double>& z1, std::complex<double>& z2) {
  if (f == Family::complex_pair) {
    const double theta = std::exp(v);
    if (!(theta < kPi / 2)) return false;  // the right half of the disc only
    z1 = std::polar(std::exp(-std::exp(u)), theta);
    z2 = std::conj(z1);
  } else {
    const double rho1 = std::exp(std::min(u, v)), rho2 = std::exp(std::max(u, v));
    z1 = std::exp(-rho1);
    z2 = std::exp(-rho2);
  }
  return true;
}

inline Candidate evaluate(const Plant1& p, const Step& s, const Spec& spec, int np_bound, Family f, double u,
                          double v) {
  Candidate c;
  if (!poles_at(f, u, v, c.z1, c.z2)) return c;
  const Gain K = place(p, c.z1, c.z2);
  const Response run = predict(p, K, s);
  c.met = meets(run, s, spec, p.T);
  if (c.met && realizable(p, K, np_bound)) c.cost = peak_torque(run);
  return c;
}

struct Seed {
  double cost;
  Family family;
  double u, v;
};

/// A grid scan: the local minima among its points (sorted, least first), and its counts.
struct Scan {
  std::vector<Seed> minima;
  long meeting = 0, realized = 0;
};

/// Evaluates the nu x nv points (u0 + i du, v0 + j dv) of family f (only j >= i when
/// `triangle`, for the real pairs' own grid, whose u and v axes are then the same). A local
/// minimum is a point that meets the spec and is realized, with no such neighbour of the eight
/// that costs less.
inline Scan scan(const Plant1& p, const Step& s, const Spec& spec, int np_bound, Family f, double u0, double du, int nu,
                 double v0, double dv, int nv, bool triangle) {
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<double> cost(static_cast<std::size_t>(nu) * static_cast<std::size_t>(nv), inf);
  const auto at = [&](int i, int j) -> double& {
    return cost[static_cast<std::size_t>(i) * static_cast<std::size_t>(nv) + static_cast<std::size_t>(j)];
  };
  Scan out;
  for (int i = 0; i < nu; ++i) {
    for (int j = triangle ? i : 0; j < nv; ++j) {
      const Candidate c = evaluate(p, s, spec, np_bound, f, u0 + i * du, v0 + j * dv);
      out.meeting += c.met ? 1 : 0;
      out.realized += std::isfinite(c.cost) ? 1 : 0;
      at(i, j) = c.cost;
    }
  }
  for (int i = 0; i < nu; ++i) {
    for (int j = triangle ? i : 0; j < nv; ++j) {
      const double here = at(i, j);
      if (!std::isfinite(here)) continue;
      bool minimum = true;
      for (int di = -1; di <= 1 && minimum; ++di) {
        for (int dj = -1; dj <= 1 && minimum; ++dj) {
          const int ni = i + di, nj = j + dj;
          if (ni < 0 || ni >= nu || nj < 0 || nj >= nv || (triangle && nj < ni)) continue;
          minimum = !(at(ni, nj) < here);
        }
      }
      if (minimum) out.minima.push_back({here, f, u0 + i * du, v0 + j * dv});
    }
  }
  std::sort(out.minima.begin(), out.minima.end(), [](const Seed& x, const Seed& y) { return x.cost < y.cost; });
  return out;
}

/// Pattern search from a seed: an 11 x 11 grid over +-h around the best point so far. When the
/// best is in the outer part of the window (more than half way to the rim) the window moves
/// there at the same size; otherwise it moves and shrinks to +-2 of its spacings. Ends when the
/// spacing is below `finest` (in the log coordinates).
inline Candidate pattern(const Plant1& p, const Step& s, const Spec& spec, int np_bound, const Seed& seed, double hu,
                         double hv, double finest) {
  constexpr int m = 5;
  constexpr int kMaxMoves = 200;
  Candidate best = evaluate(p, s, spec, np_bound, seed.family, seed.u, seed.v);
  double cu = seed.u, cv = seed.v;
  int moves = 0;
  while (std::max(hu, hv) / m >= finest) {
    int bi = 0, bj = 0;
    for (int i = -m; i <= m; ++i) {
      for (int j = -m; j <= m; ++j) {
        if (i == 0 && j == 0) continue;
        const Candidate c = evaluate(p, s, spec, np_bound, seed.family, cu + hu * i / m, cv + hv * j / m);
        if (c.cost < best.cost) {
          best = c;
          bi = i;
          bj = j;
        }
      }
    }
    cu += hu * bi / m;
    cv += hv * bj / m;
    if (2 * std::max(std::abs(bi), std::abs(bj)) > m && moves < kMaxMoves) {
      ++moves;
    } else {
      hu *= 2.0 / m;
      hv *= 2.0 / m;
    }
  }
  return best;
}

}  // namespace detail

/// The sizes of the search (the defaults are what the numbers below are for).
struct Search {
  int points = 400;      // per axis of the coarse grid
  int seeds = 6;         // local minima of the coarse grid taken further
  int local = 2;         // local minima of each seed's local scan refined
  double finest = 1e-9;  // the refinement's last spacing, in the log coordinates
};

/// The gentlest design: the least peak torque over the pole pairs whose step meets the spec and
/// whose gain diagonal weights realize at Np = np_bound.
///
/// 1. Coarse grid: 400 x 400 complex pairs, ln rho and ln theta evenly spaced (cell midpoints)
///    over rho = -ln r in [1e-5, 7] (r from 0.99999 down to 0.0009) and theta in [1e-5, pi/2);
///    and the 400 * 401 / 2 real pairs rho1 <= rho2 on the same rho grid. Both coordinates are
///    thereby resolved to 3.4 % relative everywhere (in continuous terms: the decay rate and the
///    damped frequency, hence omega_n and zeta, to a few per cent), however slow the poles.
///    `meeting` and `realized` count this grid's designs.
/// 2. Local scans: around the 6 best local minima of that grid (over both families), a grid of
///    61 x 61 over +-3 coarse cells (a tenth of a cell apart).
/// 3. Pattern searches (detail::pattern) from the 2 best local minima of each local scan, from
///    +-2 of its spacings down to a spacing of 1e-9 in the log coordinates.
///
/// Why two scales: the constraints are max_k over the samples (the sampled peak, |y_k - w| for
/// each k >= settling / T), so the feasible set's boundary is scalloped: it has a corner wherever
/// the sample that binds changes, and such corners recur every few per cent of omega_n (the peak
/// of the step moves by one sample when omega_d changes by about 1/k of itself, k ~ 20). Each
/// corner is a local minimum of the peak torque; neighbouring ones differ by ~1e-4 relative, and
/// a pattern search started from a coarse cell alone ends in whichever is nearest (seen on the
/// paper's shift at np_bound = 6). The local scans resolve the corners near each seed.
///
/// Accuracy: the answer is always a design that meets the spec, so it bounds the infimum from
/// above. Near a corner the feasible set is a wedge bounded by finitely many smooth constraints,
/// so a grid of spacing h holds a point within O(h) of its tip and the pattern search ends within
/// about 1e-8 relative of the corner's peak torque. On the paper's shift, runs with other grid
/// sizes (150 to 800 points per axis) agree to 2e-9 relative, at np_bound = 60 and at 6. Where
/// the optimum sits on the cone's boundary (np_bound = 6 there) it uses the cone test's slack:
/// its K is up to ~5e-9 relative outside the exact cone, and a slack of 1e-13 rad instead gives a
/// peak torque 5e-9 relative higher. What no grid can promise: a feasible basin narrower than a
/// coarse cell that holds none of its points would be missed.
inline Best gentlest(const Plant1& p, const Step& s, const Spec& spec, int np_bound, const Search& search = Search()) {
  using detail::Family;
  if (s.w == s.y0) throw std::invalid_argument("gentlest_ref::gentlest: expected a non-zero step");
  if (np_bound < 1) throw std::invalid_argument("gentlest_ref::gentlest: expected np_bound >= 1");
  if (search.points < 3 || search.seeds < 1 || search.local < 1 || !(search.finest > 0.0)) {
    throw std::invalid_argument("gentlest_ref::gentlest: expected at least 3 points, 1 seed, 1 local and finest > 0");
  }
  const int n = search.points;
  const double lo_u = std::log(1e-5), hi_u = std::log(7.0);
  const double lo_v = std::log(1e-5), hi_v = std::log(kPi / 2);
  const double du = (hi_u - lo_u) / n, dv = (hi_v - lo_v) / n;

  Best best;
  const detail::Scan complex_grid =
      detail::scan(p, s, spec, np_bound, Family::complex_pair, lo_u + du / 2, du, n, lo_v + dv / 2, dv, n, false);
  const detail::Scan real_grid =
      detail::scan(p, s, spec, np_bound, Family::real_pair, lo_u + du / 2, du, n, lo_u + du / 2, du, n, true);
  best.meeting = complex_grid.meeting + real_grid.meeting;
  best.realized = complex_grid.realized + real_grid.realized;
  std::vector<detail::Seed> seeds = complex_grid.minima;
  seeds.insert(seeds.end(), real_grid.minima.begin(), real_grid.minima.end());
  if (seeds.empty()) return best;
  std::sort(seeds.begin(), seeds.end(), [](const detail::Seed& x, const detail::Seed& y) { return x.cost < y.cost; });
  if (seeds.size() > static_cast<std::size_t>(search.seeds)) seeds.resize(static_cast<std::size_t>(search.seeds));

  constexpr int kLocalCells = 3, kLocalSteps = 10;  // +-3 cells, a tenth of a cell apart
  detail::Candidate winner;
  for (const detail::Seed& seed : seeds) {
    const double cu = du, cv = seed.family == Family::real_pair ? du : dv;  // the coarse cell
    const double su = cu / kLocalSteps, sv = cv / kLocalSteps;
    const int count = 2 * kLocalCells * kLocalSteps + 1;
    detail::Scan local = detail::scan(p, s, spec, np_bound, seed.family, seed.u - kLocalCells * cu, su, count,
                                      seed.v - kLocalCells * cv, sv, count, false);
    const auto keep = static_cast<std::size_t>(search.local);
    if (local.minima.size() > keep) local.minima.resize(keep);
    if (local.minima.empty()) local.minima.push_back(seed);  // (the scan's centre is the seed, up to rounding)
    for (const detail::Seed& start : local.minima) {
      const detail::Candidate c = detail::pattern(p, s, spec, np_bound, start, 2 * su, 2 * sv, search.finest);
      if (c.cost < winner.cost) winner = c;
    }
  }
  if (!std::isfinite(winner.cost)) return best;
  best.found = true;
  best.peak_torque_Nm = winner.cost;
  best.z1 = winner.z1;
  best.z2 = winner.z2;
  best.K = place(p, winner.z1, winner.z2);
  best.np = smallest_np(p, best.K, np_bound);
  return best;
}

inline double largest_delay_margin(const Plant1& p, const Step& s, const Spec& spec, int np_bound, int points) {
  using detail::Family;
  const double lo_u = std::log(1e-5), hi_u = std::log(7.0);
  const double lo_v = std::log(1e-5), hi_v = std::log(kPi / 2);
  const double du = (hi_u - lo_u) / points, dv = (hi_v - lo_v) / points;
  double best = 0.0;
  for (const Family f : {Family::complex_pair, Family::real_pair}) {
    for (int i = 0; i < points; ++i) {
      for (int j = f == Family::real_pair ? i : 0; j < points; ++j) {
        std::complex<double> z1, z2;
        const double u = lo_u + du / 2 + i * du;
        const double v = f == Family::real_pair ? lo_u + du / 2 + j * du : lo_v + dv / 2 + j * dv;
        if (!detail::poles_at(f, u, v, z1, z2)) continue;
        const Gain K = place(p, z1, z2);
        if (!meets(predict(p, K, s), s, spec, p.T)) continue;
        const double margin = delay_margin(p, K);
        if (margin > best && realizable(p, K, np_bound)) best = margin;
      }
    }
  }
  return best;
}

}  // namespace gentlest_ref
