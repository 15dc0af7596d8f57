#include "mpctune/config/config.hpp"
#include "mpctune/codegen/identifier.hpp"

#include <algorithm>
#include <cctype>
#include <cfloat>
#include <cmath>
#include <map>

#include "mpctune/core/error.hpp"
#include "mpctune/core/text.hpp"
#include "yaml_reader.hpp"

namespace mpctune {
namespace {

using YAML::Node;

std::string index_path(const std::string& path, std::size_t i) { return path + "[" + std::to_string(i) + "]"; }

/// 'text' (N characters): a value whose length matters.
std::string fmt_length(const std::string& text) {
  return quoted(text) + " (" + std::to_string(text.size()) + " characters)";
}

double positive(YamlReader& r, const Node& map, const char* key, const std::string& path, const char* unit) {
  const double v = r.number(YamlReader::child(map, key), path);
  if (!(v > 0.0)) r.fail(YamlReader::child(map, key), path, format_number(v), std::string("a value > 0") + unit);
  return v;
}

/// A named choice: `parse` maps the text to a value or nullopt; `expected` lists the names.
template <typename Parse>
auto choice(YamlReader& r, const Node& map, const char* key, const std::string& path, Parse parse,
            const char* expected) {
  const Node node = YamlReader::child(map, key);
  const std::string text = r.string(node, path);
  const auto value = parse(text);
  if (!value) r.fail(node, path, quoted(text), expected);
  return *value;
}

/// A choice of two names: true for `yes`, false for `no`.
bool either(YamlReader& r, const Node& map, const char* key, const std::string& path, const std::string& yes,
            const std::string& no) {
  const std::string expected = yes + " or " + no;
  return choice(
      r, map, key, path,
      [&](const std::string& t) -> std::optional<bool> {
        if (t == yes) return true;
        if (t == no) return false;
        return std::nullopt;
      },
      expected.c_str());
}

double non_negative(YamlReader& r, const Node& map, const char* key, const std::string& path) {
  const double v = r.number(YamlReader::child(map, key), path);
  if (!(v >= 0.0)) r.fail(YamlReader::child(map, key), path, format_number(v), "a value >= 0");
  return v;
}

/// An observer gain L: a number (first-order plants) or a list of n numbers.
Eigen::RowVectorXd read_gain(YamlReader& r, const Node& g, const std::string& path) {
  const std::vector<double> values = g.IsSequence() ? r.number_list(g, path) : std::vector<double>{r.number(g, path)};
  return Eigen::Map<const Eigen::RowVectorXd>(values.data(), static_cast<Eigen::Index>(values.size()));
}

/// The drive's limits. A missing torque key leaves that side unbounded; with neither torque
/// key, a rate or power limit alone bounds the design.
void read_actuator(YamlReader& r, const Node& node, Config& c) {
  r.expect_mapping(node, "actuator",
                   {"torque_min_Nm", "torque_max_Nm", "torque_rate_max_Nm_per_s", "power_max_W", "disturbance_max_Nm"});
  const auto* spec = std::get_if<TransientSpec>(&c.design.spec);
  if (!(spec && spec->rule == SettlingRule::kClosedLoop)) {
    r.fail_at("actuator",
              spec ? std::string("limits with settling_rule: ") + to_string(spec->rule) : "limits with spec.poles",
              "spec.settling_rule: closed_loop, the rule that designs for the limits (a formula or given poles "
              "would only be checked against them)");
  }
  ActuatorLimits a;
  if (YamlReader::has(node, "torque_min_Nm"))
    a.torque_min_Nm = r.number(YamlReader::child(node, "torque_min_Nm"), "actuator.torque_min_Nm");
  if (YamlReader::has(node, "torque_max_Nm"))
    a.torque_max_Nm = r.number(YamlReader::child(node, "torque_max_Nm"), "actuator.torque_max_Nm");
  if (YamlReader::has(node, "torque_min_Nm") && YamlReader::has(node, "torque_max_Nm") &&
      !(a.torque_min_Nm < a.torque_max_Nm)) {
    r.fail(YamlReader::child(node, "torque_max_Nm"), "actuator.torque_max_Nm",
           format_number(a.torque_max_Nm) + " with torque_min_Nm " + format_number(a.torque_min_Nm),
           "a largest torque above the least [N m]");
  }
  if (YamlReader::has(node, "torque_rate_max_Nm_per_s")) {
    a.torque_rate_max_Nm_per_s =
        positive(r, node, "torque_rate_max_Nm_per_s", "actuator.torque_rate_max_Nm_per_s", " [N m/s]");
  }
  if (YamlReader::has(node, "power_max_W")) {
    if (!c.shaft) {
      r.fail(YamlReader::child(node, "power_max_W"), "actuator.power_max_W",
             "a power limit on a model given as A, B, C, E",
             "a shaft (plant.inertia and damping), whose output is the speed the power is the torque times");
    }
    a.power_max_W = positive(r, node, "power_max_W", "actuator.power_max_W", " [W]");
  }
  if (YamlReader::has(node, "disturbance_max_Nm")) {
    a.disturbance_max_Nm = non_negative(r, node, "disturbance_max_Nm", "actuator.disturbance_max_Nm");
  }
  if (node.size() == 0) r.fail_at("actuator", "an empty section", "at least one of its limits");
  c.actuator = a;
}

void read_observer(YamlReader& r, const Node& node, Config& c) {
  r.expect_mapping(node, "observer", {"gain", "pole"});
  const bool gain = YamlReader::has(node, "gain"), pole = YamlReader::has(node, "pole");
  if (gain == pole) {
    r.fail(node, "observer", gain ? "both gain and pole" : "neither gain nor pole",
           "observer.gain (L) or observer.pole (the pole of the error recursion, eq. 19)");
  }
  if (pole) {
    c.observer_pole = r.number(YamlReader::child(node, "pole"), "observer.pole");
    return;
  }
  c.observer_gain = read_gain(r, YamlReader::child(node, "gain"), "observer.gain");
}

Disturbance read_disturbance(YamlReader& r, const Node& node, const std::string& path) {
  if (node.IsScalar()) {
    const std::string text = r.string(node, path);
    if (text == "paper") return Disturbance::paper();
    if (text == "none") return Disturbance{};
    r.fail(node, path, quoted(text), "paper, none, or a mapping with constant and sines");
  }
  r.expect_mapping(node, path, {"constant", "sines"});
  Disturbance d;
  if (YamlReader::has(node, "constant")) d.constant = r.number(YamlReader::child(node, "constant"), path + ".constant");
  if (YamlReader::has(node, "sines")) {
    const Node list = YamlReader::child(node, "sines");
    r.expect_sequence(list, path + ".sines");
    for (std::size_t i = 0; i < list.size(); ++i) {
      const std::string at = index_path(path + ".sines", i);
      r.expect_mapping(list[i], at, {"amplitude", "frequency_hz", "phase_rad"});
      Sine sine;
      sine.amplitude = r.number(YamlReader::child(list[i], "amplitude"), at + ".amplitude");
      sine.frequency_hz = r.number(YamlReader::child(list[i], "frequency_hz"), at + ".frequency_hz");
      if (YamlReader::has(list[i], "phase_rad"))
        sine.phase_rad = r.number(YamlReader::child(list[i], "phase_rad"), at + ".phase_rad");
      d.sines.push_back(sine);
    }
  }
  return d;
}

const std::initializer_list<const char*> kScenarioKeys = {
    "name",          "disturbance",   "observer",  "observer_gain", "torque_limit_Nm",
    "inertia_scale", "damping_scale", "noise_std", "noise_seed",    "controller"};

Scenario read_scenario(YamlReader& r, const Node& node, const std::string& at) {
  r.expect_mapping(node, at, kScenarioKeys);
  Scenario s;
  const Node name = YamlReader::child(node, "name");
  s.name = r.string(name, at + ".name");
  const bool plain = !s.name.empty() && std::all_of(s.name.begin(), s.name.end(), [](char ch) {
    return std::isalnum(static_cast<unsigned char>(ch)) || ch == '_' || ch == '-';
  });
  if (!plain) r.fail(name, at + ".name", quoted(s.name), "letters, digits, _ and - only (it names CSV rows)");
  const std::string p = "simulation.scenarios." + s.name;
  r.expect_mapping(node, p, kScenarioKeys);  // again, to record its keys' lines under its name
  if (YamlReader::has(node, "disturbance"))
    s.disturbance = read_disturbance(r, YamlReader::child(node, "disturbance"), p + ".disturbance");
  if (YamlReader::has(node, "observer")) s.observer = r.boolean(YamlReader::child(node, "observer"), p + ".observer");
  if (YamlReader::has(node, "observer_gain")) {
    if (YamlReader::has(node, "observer") && !s.observer) {
      r.fail_at(p + ".observer", "false together with observer_gain",
                "true, or no observer_gain (a gain means the observer runs)");
    }
    s.observer_gain = read_gain(r, YamlReader::child(node, "observer_gain"), p + ".observer_gain");
    s.observer = true;
  }
  if (YamlReader::has(node, "torque_limit_Nm"))
    s.torque_limit_Nm = positive(r, node, "torque_limit_Nm", p + ".torque_limit_Nm", " [N m]");
  if (YamlReader::has(node, "inertia_scale"))
    s.inertia_scale = positive(r, node, "inertia_scale", p + ".inertia_scale", "");
  if (YamlReader::has(node, "damping_scale"))
    s.damping_scale = non_negative(r, node, "damping_scale", p + ".damping_scale");
  if (YamlReader::has(node, "noise_std")) s.noise_std = non_negative(r, node, "noise_std", p + ".noise_std");
  if (YamlReader::has(node, "noise_seed")) {
    const int seed = r.integer(YamlReader::child(node, "noise_seed"), p + ".noise_seed");
    if (seed < 0)
      r.fail(YamlReader::child(node, "noise_seed"), p + ".noise_seed", std::to_string(seed), "an integer >= 0");
    s.noise_seed = static_cast<std::uint32_t>(seed);
  }
  if (YamlReader::has(node, "controller")) {
    const Node ctrl = YamlReader::child(node, "controller");
    if (ctrl.IsScalar()) {
      const std::string text = r.string(ctrl, p + ".controller");
      if (text != "mpc") r.fail(ctrl, p + ".controller", quoted(text), "mpc, or {pi: {kp: ..., ki: ...}}");
    } else {
      r.expect_mapping(ctrl, p + ".controller", {"pi"});
      const Node pi = YamlReader::child(ctrl, "pi");
      r.expect_mapping(pi, p + ".controller.pi", {"kp", "ki"});
      s.pi = PiGains{r.number(YamlReader::child(pi, "kp"), p + ".controller.pi.kp"),
                     r.number(YamlReader::child(pi, "ki"), p + ".controller.pi.ki")};
    }
  }
  return s;
}

void read_simulation(YamlReader& r, const Node& node, Config& c) {
  r.expect_mapping(node, "simulation", {"duration_s", "substeps", "scenarios"});
  if (YamlReader::has(node, "duration_s"))
    c.duration_s = positive(r, node, "duration_s", "simulation.duration_s", " [s]");
  if (YamlReader::has(node, "substeps")) {  // the RK4 of earlier builds; the plant is now integrated exactly
    const Node n = YamlReader::child(node, "substeps");
    r.fail(n, "simulation.substeps", describe(n),
           "no substeps: the plant is integrated exactly over each sample (remove the key)");
  }
  if (YamlReader::has(node, "scenarios")) {
    const Node list = YamlReader::child(node, "scenarios");
    r.expect_sequence(list, "simulation.scenarios");
    if (list.size() == 0) r.fail(list, "simulation.scenarios", "an empty list", "at least one scenario");
    for (std::size_t i = 0; i < list.size(); ++i) {
      Scenario s = read_scenario(r, list[i], index_path("simulation.scenarios", i));
      for (const Scenario& other : c.scenarios) {
        if (other.name == s.name)
          r.fail(list[i], index_path("simulation.scenarios", i) + ".name", quoted(s.name) + " again",
                 "unique scenario names");
      }
      c.scenarios.push_back(s);
    }
  }
}

Poles read_poles(YamlReader& r, const Node& node, const std::string& path) {
  r.expect_sequence(node, path);
  Poles poles;
  for (std::size_t i = 0; i < node.size(); ++i) {
    const std::string at = index_path(path, i);
    const Node pair = node[i];
    if (!pair.IsSequence() || pair.size() != 2) {
      r.fail(pair, at, describe(pair) + (pair.IsSequence() ? " of " + std::to_string(pair.size()) + " numbers" : ""),
             "a [re, im] pair in the z-plane, e.g. [0.3, 0] for a real pole");
    }
    poles.emplace_back(r.number(pair[0], at + "[0]"), r.number(pair[1], at + "[1]"));
  }
  return poles;
}

const std::initializer_list<const char*> kShiftKeys = {"motor_speed_rpm", "from_ratio", "to_ratio",
                                                       "sync_tolerance_rpm"};
const std::initializer_list<const char*> kSpecKeys = {
    "overshoot", "settling_time_s", "settling_band", "settling_band_rpm", "settling_rule",
    "margin",    "poles",           "extra_poles",   "extra_pole_factor", "objective"};
const std::initializer_list<const char*> kMpcKeys = {"prediction_horizon", "control_horizon", "horizon_bound"};
/// What a schedule point may give of the plant: a shaft's inertia and damping.
const std::initializer_list<const char*> kPointPlantKeys = {"inertia", "damping"};

void read_plant(YamlReader& r, const Node& node, Config& c) {
  r.expect_mapping(node, "plant", {"inertia", "damping", "A", "B", "C", "E", "sample_time_s"});
  const bool shaft = YamlReader::has(node, "inertia") || YamlReader::has(node, "damping");
  const bool model = YamlReader::has(node, "A") || YamlReader::has(node, "B") || YamlReader::has(node, "C") ||
                     YamlReader::has(node, "E");
  if (shaft && model) {
    r.fail_at("plant", "both a shaft (inertia, damping) and a model (A, B, C, E)", "one of the two");
  }
  if (!shaft && !model) {
    r.fail(node, "plant", "neither inertia/damping nor A/B/C",
           "a shaft (inertia, damping) or a model (A, B, C and optionally E)");
  }
  c.design.sample_time_s = r.number(YamlReader::child(node, "sample_time_s"), "plant.sample_time_s");
  if (shaft) {
    c.shaft = true;
    c.inertia = r.number(YamlReader::child(node, "inertia"), "plant.inertia");
    c.damping = r.number(YamlReader::child(node, "damping"), "plant.damping");
    c.design.plant = make_shaft(c.inertia, c.damping);
    return;
  }
  const Node a = YamlReader::child(node, "A");
  r.expect_sequence(a, "plant.A");
  const auto n = static_cast<Eigen::Index>(a.size());
  Eigen::MatrixXd A(n, n);
  for (std::size_t i = 0; i < a.size(); ++i) {
    const std::string at = index_path("plant.A", i);
    const std::vector<double> row = r.number_list(a[i], at);
    if (static_cast<Eigen::Index>(row.size()) != n) {
      r.fail(a[i], at, "a row of " + std::to_string(row.size()) + " numbers",
             std::to_string(n) + " numbers (A is a list of " + std::to_string(n) + " rows, so square)");
    }
    for (Eigen::Index j = 0; j < n; ++j) A(static_cast<Eigen::Index>(i), j) = row[static_cast<std::size_t>(j)];
  }
  auto vector = [&](const char* key) {
    const std::string path = std::string("plant.") + key;
    const std::vector<double> v = r.number_list(YamlReader::child(node, key), path);
    if (static_cast<Eigen::Index>(v.size()) != n) {
      r.fail(YamlReader::child(node, key), path, std::to_string(v.size()) + " numbers",
             std::to_string(n) + " numbers (the order of A)");
    }
    return Eigen::Map<const Eigen::VectorXd>(v.data(), n).eval();
  };
  c.design.plant.A = A;
  c.design.plant.B = vector("B");
  c.design.plant.C = vector("C").transpose();
  c.design.plant.E = YamlReader::has(node, "E") ? vector("E") : c.design.plant.B;
}

void read_shift(YamlReader& r, const Node& node, Config& c) {
  r.expect_mapping(node, "shift", kShiftKeys);
  GearShift s;
  s.motor_speed_rpm = r.number(YamlReader::child(node, "motor_speed_rpm"), "shift.motor_speed_rpm");
  s.from_ratio = r.number(YamlReader::child(node, "from_ratio"), "shift.from_ratio");
  s.to_ratio = r.number(YamlReader::child(node, "to_ratio"), "shift.to_ratio");
  validate(s);
  if (s.from_ratio == s.to_ratio) {
    r.fail(YamlReader::child(node, "to_ratio"), "shift.to_ratio", format_number(s.to_ratio),
           "a ratio different from shift.from_ratio (the shift must change the motor speed)");
  }
  if (YamlReader::has(node, "sync_tolerance_rpm")) {
    c.sync_tolerance_rpm = positive(r, node, "sync_tolerance_rpm", "shift.sync_tolerance_rpm", " [rpm]");
  }
  c.shift = s;
}

/// Two keys that cannot go together: the error is about the one --set gave when only one came
/// from --set (so it is placed there, not at a line of the file that lacks it), else `second`.
[[noreturn]] void conflict(const YamlReader& r, const std::string& first, const std::string& second,
                           const std::string& expected) {
  const auto from_set = [&](const std::string& key) {  // the key, or a key within it, given by --set
    const std::vector<std::string>& set = r.source().overrides();
    return std::any_of(set.begin(), set.end(), [&](const std::string& k) { return key_path_within(k, key); }) ||
           r.source().overridden(key);
  };
  const bool first_set = from_set(first) && !from_set(second);
  const std::string& about = first_set ? first : second;
  const Error e(ErrorKind::kInvalidInput, about, "it together with " + (first_set ? second : first), expected);
  if (first_set || from_set(second)) throw e.at(kOverrideSource, 0);
  r.fail_at(about, e.value(), expected);
}

void read_spec(YamlReader& r, const Node& node, Config& c) {
  r.expect_mapping(node, "spec", kSpecKeys);
  if (YamlReader::has(node, "poles")) {
    for (const char* other : {"overshoot", "settling_time_s", "settling_band", "settling_band_rpm", "settling_rule",
                              "margin", "extra_poles", "extra_pole_factor", "objective"}) {
      if (YamlReader::has(node, other)) {
        conflict(r, "spec.poles", std::string("spec.") + other,
                 "either poles (all of them, given directly) or a transient spec (overshoot, "
                 "settling_time_s, ...), not both");
      }
    }
    c.design.spec = read_poles(r, YamlReader::child(node, "poles"), "spec.poles");
    return;
  }
  TransientSpec spec;
  spec.rule = SettlingRule::kClosedLoop;  // the default of a config (docs/config.md)
  spec.overshoot = r.number(YamlReader::child(node, "overshoot"), "spec.overshoot");
  spec.settling_time_s = r.number(YamlReader::child(node, "settling_time_s"), "spec.settling_time_s");
  if (YamlReader::has(node, "settling_band") && YamlReader::has(node, "settling_band_rpm")) {
    conflict(r, "spec.settling_band", "spec.settling_band_rpm", "one of the two (a fraction of the step, or rpm)");
  }
  if (YamlReader::has(node, "settling_band")) {
    spec.settling_band = r.number(YamlReader::child(node, "settling_band"), "spec.settling_band");
  }
  if (YamlReader::has(node, "settling_band_rpm")) {
    const double band_rpm = r.number(YamlReader::child(node, "settling_band_rpm"), "spec.settling_band_rpm");
    if (!c.shift) {
      r.fail_at("spec.settling_band_rpm", format_number(band_rpm) + " rpm without a shift",
                "a shift: section (its speed step turns rpm into a fraction) or spec.settling_band as a fraction");
    }
    c.settling_band_rpm = band_rpm;
    spec.settling_band = settling_band_from_rpm(band_rpm, step_rpm(*c.shift));
  }
  if (YamlReader::has(node, "settling_rule")) {
    spec.rule = choice(r, node, "settling_rule", "spec.settling_rule", settling_rule_from_string,
                       "closed_loop, envelope, damped_envelope or classic");
  }
  if (YamlReader::has(node, "objective")) {
    spec.objective = choice(r, node, "objective", "spec.objective", design_objective_from_string,
                            "peak_torque, peak_torque_rate or delay_margin");
    if (spec.rule != SettlingRule::kClosedLoop) {
      r.fail(YamlReader::child(node, "objective"), "spec.objective",
             std::string(to_string(spec.objective)) + " with settling_rule: " + to_string(spec.rule),
             "settling_rule: closed_loop (a formula rule chooses no design)");
    }
  }
  if (YamlReader::has(node, "margin")) {
    const Node margin = YamlReader::child(node, "margin");
    c.design.margin = r.number(margin, "spec.margin");
    if (spec.rule != SettlingRule::kClosedLoop) {
      r.fail(margin, "spec.margin", format_number(c.design.margin) + " with settling_rule: " + to_string(spec.rule),
             "settling_rule: closed_loop (a formula rule has no prediction to keep slack in)");
    }
    if (!(c.design.margin >= 0.0 && c.design.margin < 0.5)) {
      r.fail(margin, "spec.margin", format_number(c.design.margin), "a share of each requirement in [0, 0.5)");
    }
  }
  if (YamlReader::has(node, "extra_poles")) {
    const Node extra = YamlReader::child(node, "extra_poles");
    if (extra.IsScalar() && extra.Scalar() == "plant") {
      c.extra_pole_policy = ExtraPolePolicy::kPlant;
    } else if (extra.IsScalar() && extra.Scalar() == "weights") {
      c.extra_pole_policy = ExtraPolePolicy::kWeights;
    } else if (extra.IsSequence()) {
      c.design.extra_poles = read_poles(r, extra, "spec.extra_poles");
      c.extra_pole_policy = ExtraPolePolicy::kGiven;
    } else {
      r.fail(extra, "spec.extra_poles", describe(extra), "weights, plant, or a list of [re, im] pairs in the z-plane");
    }
  }
  if (YamlReader::has(node, "extra_pole_factor")) {
    const Node factor = YamlReader::child(node, "extra_pole_factor");
    c.design.extra_pole_factor = r.number(factor, "spec.extra_pole_factor");
    if (!(c.design.extra_pole_factor > 1.0 && c.design.extra_pole_factor <= 100.0)) {
      r.fail(factor, "spec.extra_pole_factor", format_number(c.design.extra_pole_factor),
             "a factor over 1, up to 100 (each extra pole at least that many times as fast as the dominant pair)");
    }
  }
  c.design.spec = spec;
}

/// The extra poles' policy once the rule and the control horizon are known: by default the
/// weights place them where the closed_loop rule can ask them (N_c = 1), else the plant's own.
void resolve_extra_poles(YamlReader& r, const Node& spec_node, Config& c) {
  const auto* spec = std::get_if<TransientSpec>(&c.design.spec);
  if (!spec) return;
  const bool searched = spec->rule == SettlingRule::kClosedLoop;
  if (c.extra_pole_policy == ExtraPolePolicy::kWeights) {
    const Node at = YamlReader::child(spec_node, "extra_poles");
    if (!searched) {
      r.fail(at, "spec.extra_poles", "weights with settling_rule: " + std::string(to_string(spec->rule)),
             "settling_rule: closed_loop (only it searches the dominant pair the weights place the rest around), "
             "or plant, or a list");
    }
    if (c.control_horizon != 1) {
      r.fail(at, "spec.extra_poles", "weights with mpc.control_horizon: " + std::to_string(c.control_horizon),
             "mpc.control_horizon: 1 (only there does a linear program decide what the weights realize), or plant, or "
             "a list");
    }
  }
  if (c.design.plant.A.rows() == 1) {
    // (plant, the old default, stays a harmless no-op there; a list is checked by its length.)
    const char* none = "no extra poles: the dominant pair is all the poles a first-order plant's loop has";
    if (c.extra_pole_policy == ExtraPolePolicy::kWeights && YamlReader::has(spec_node, "extra_poles")) {
      const Node at = YamlReader::child(spec_node, "extra_poles");
      r.fail(at, "spec.extra_poles", describe(at) + " on a plant of order 1", none);
    }
    if (YamlReader::has(spec_node, "extra_pole_factor")) {
      r.fail(YamlReader::child(spec_node, "extra_pole_factor"), "spec.extra_pole_factor",
             format_number(c.design.extra_pole_factor) + " on a plant of order 1", none);
    }
  }
  const bool by_weights = c.extra_pole_policy == ExtraPolePolicy::kWeights ||
                          (c.extra_pole_policy == ExtraPolePolicy::kDefault && searched && c.control_horizon == 1);
  if (YamlReader::has(spec_node, "extra_pole_factor") && !by_weights) {
    r.fail(YamlReader::child(spec_node, "extra_pole_factor"), "spec.extra_pole_factor",
           format_number(c.design.extra_pole_factor) + " with extra poles that the weights do not place",
           "spec.extra_poles: weights (the default with settling_rule: closed_loop and mpc.control_horizon: 1)");
  }
  c.extra_poles_by_weights = by_weights && c.design.plant.A.rows() > 1;
}

void read_mpc(YamlReader& r, const Node& node, Config& c) {
  r.expect_mapping(node, "mpc", kMpcKeys);
  const Node np = YamlReader::child(node, "prediction_horizon");
  if (np.IsScalar() && np.Scalar() == "auto") {
    c.auto_prediction_horizon = true;
  } else {
    c.prediction_horizon = r.integer(np, "mpc.prediction_horizon");
  }
  if (YamlReader::has(node, "control_horizon")) {
    c.control_horizon = r.integer(YamlReader::child(node, "control_horizon"), "mpc.control_horizon");
  }
  if (YamlReader::has(node, "horizon_bound")) {
    const Node b = YamlReader::child(node, "horizon_bound");
    c.horizon_bound = r.integer(b, "mpc.horizon_bound");
    if (c.horizon_bound < 1 || c.horizon_bound > kMaxHorizonSearch) {
      r.fail(b, "mpc.horizon_bound", std::to_string(c.horizon_bound),
             "an integer in [1, " + std::to_string(kMaxHorizonSearch) + "]");
    }
    const auto* spec = std::get_if<TransientSpec>(&c.design.spec);
    if (!(spec && spec->rule == SettlingRule::kClosedLoop && c.control_horizon == 1)) {
      r.fail(b, "mpc.horizon_bound", std::to_string(c.horizon_bound) + " where no design is searched over horizons",
             "spec.settling_rule: closed_loop with mpc.control_horizon: 1 (the only designs chosen over horizons)");
    }
  }
}

void read_tuner(YamlReader& r, const Node& node, Config& c) {
  r.expect_mapping(node, "tuner", {"backend", "objective", "r", "max_iterations"});
  if (YamlReader::has(node, "backend")) {
    c.tuner.backend = choice(r, node, "backend", "tuner.backend", tuner_backend_from_string, "nlopt or ipopt");
  }
  if (YamlReader::has(node, "objective")) {
    c.tuner.objective =
        choice(r, node, "objective", "tuner.objective", tuner_objective_from_string, "balanced or residual");
  }
  if (YamlReader::has(node, "r")) c.tuner.r = positive(r, node, "r", "tuner.r", "");
  if (YamlReader::has(node, "max_iterations")) {
    const Node m = YamlReader::child(node, "max_iterations");
    c.tuner.max_iterations = r.integer(m, "tuner.max_iterations");
    if (c.tuner.max_iterations < 1) {
      r.fail(m, "tuner.max_iterations", std::to_string(c.tuner.max_iterations), "an integer >= 1");
    }
  }
}

void read_weights(YamlReader& r, const Node& node, Config& c) {
  r.expect_mapping(node, "weights", {"Q", "R"});
  if (!c.prediction_horizon) {
    r.fail_at("weights", "weights without an mpc: section",
              "mpc.prediction_horizon (and control_horizon) to size Q and R");
  }
  const std::vector<double> q = r.number_list(YamlReader::child(node, "Q"), "weights.Q");
  c.weights_q = Eigen::Map<const Eigen::VectorXd>(q.data(), static_cast<Eigen::Index>(q.size()));
  const Node rn = YamlReader::child(node, "R");
  if (rn.IsSequence()) {
    const std::vector<double> rv = r.number_list(rn, "weights.R");
    c.weights_r = Eigen::Map<const Eigen::VectorXd>(rv.data(), static_cast<Eigen::Index>(rv.size()));
  } else {
    c.weights_r = Eigen::VectorXd::Constant(c.control_horizon, positive(r, node, "R", "weights.R", " (R = r I)"));
  }
}

/// A fraction of the nominal value in [0, 1), for robustness.inertia and robustness.damping.
double fraction(YamlReader& r, const Node& map, const char* key, const std::string& path) {
  const double v = r.number(YamlReader::child(map, key), path);
  if (!(v >= 0.0 && v < 1.0)) r.fail(YamlReader::child(map, key), path, format_number(v), "a fraction in [0, 1)");
  return v;
}

void read_robustness(YamlReader& r, const Node& node, Config& c) {
  r.expect_mapping(
      node, "robustness",
      {"samples", "seed", "inertia", "damping", "delay_samples", "noise_std", "float32", "corners", "require"});
  RobustnessOptions o;
  if (YamlReader::has(node, "samples")) {
    const Node n = YamlReader::child(node, "samples");
    o.samples = r.integer(n, "robustness.samples");
    if (o.samples < 0 || o.samples > kMaxRobustnessSamples) {
      r.fail(n, "robustness.samples", std::to_string(o.samples),
             "a whole number from 0 to " + std::to_string(kMaxRobustnessSamples));
    }
  }
  if (YamlReader::has(node, "seed")) o.seed = r.uint32(YamlReader::child(node, "seed"), "robustness.seed");
  for (const char* key : {"inertia", "damping"}) {
    if (!YamlReader::has(node, key)) continue;
    const std::string path = std::string("robustness.") + key;
    const double v = fraction(r, node, key, path);
    if (v != 0.0 && !c.shaft) {
      r.fail(YamlReader::child(node, key), path, format_number(v) + " with a model (A, B, C, E)",
             "0, or a shaft plant (plant.inertia and plant.damping, which it varies)");
    }
    (key[0] == 'i' ? o.inertia : o.damping) = v;
  }
  if (YamlReader::has(node, "delay_samples")) {
    const Node n = YamlReader::child(node, "delay_samples");
    o.delay_samples = r.integer(n, "robustness.delay_samples");
    if (o.delay_samples != 0 && o.delay_samples != 1) {
      r.fail(n, "robustness.delay_samples", std::to_string(o.delay_samples), "0 or 1 (samples of computation delay)");
    }
  }
  if (YamlReader::has(node, "noise_std")) o.noise_std = non_negative(r, node, "noise_std", "robustness.noise_std");
  if (YamlReader::has(node, "float32")) o.float32 = r.boolean(YamlReader::child(node, "float32"), "robustness.float32");
  if (YamlReader::has(node, "corners")) o.corners = r.boolean(YamlReader::child(node, "corners"), "robustness.corners");
  if (YamlReader::has(node, "require")) o.require = r.boolean(YamlReader::child(node, "require"), "robustness.require");
  c.robustness = o;
}

/// The run shows the spec: a settling time of at most kMaxSettlingSamples samples, and a run
/// long enough that a response settled by then stays settled over the run's last kSettledShare
/// (what "settled" means). Without simulation.duration_s the run is the longer of
/// kDefaultDuration and twice the settling time.
void cover_the_spec(YamlReader& r, const Node& root, const TransientSpec& spec, Config& c) {
  const double ts = spec.settling_time_s, T = c.design.sample_time_s;
  if (!(std::isfinite(ts) && ts > 0.0 && T > 0.0)) return;  // the design refuses these, in its words
  const Node spec_node = YamlReader::child(root, "spec");
  const long samples = samples_within(ts, T);
  if (samples > kMaxSettlingSamples) {
    r.fail(YamlReader::child(spec_node, "settling_time_s"), "spec.settling_time_s",
           format_number(ts) + " s, " + format_number(ts / T, kMessageDigits) + " samples at T = " + format_number(T) +
               " s",
           "at most " + std::to_string(kMaxSettlingSamples) + " samples (" + format_number(kMaxSettlingSamples * T) +
               " s): a settling time in seconds, not milliseconds");
  }
  // In samples, as the run counts them: settled from sample k of a run of N samples means
  // N - k >= kSettledShare N.
  const long shortest_samples = static_cast<long>(std::ceil(static_cast<double>(samples) / (1.0 - kSettledShare)));
  const double shortest = static_cast<double>(shortest_samples) * T;
  const bool given =
      YamlReader::has(root, "simulation") && YamlReader::has(YamlReader::child(root, "simulation"), "duration_s");
  if (!given) {
    c.duration_s = std::max(kDefaultDuration, 2.0 * ts);
  } else if (std::lround(c.duration_s / T) < shortest_samples) {
    r.fail(YamlReader::child(YamlReader::child(root, "simulation"), "duration_s"), "simulation.duration_s",
           format_number(c.duration_s) + " s with spec.settling_time_s " + format_number(ts) + " s",
           "a run of at least " + format_number(shortest, kMessageDigits) +
               " s, so that a response settled by "
               "spec.settling_time_s stays settled over the last " +
               format_number(100 * kSettledShare) + " % of the run (or a shorter spec.settling_time_s)");
  }
}

/// Every section but the schedule, from a top level already checked to be a mapping of these keys.
Config read_design(const Node& root, YamlReader& r) {
  r.expect_mapping(root, "",
                   {"name", "plant", "spec", "mpc", "tuner", "weights", "verify", "shift", "observer", "step",
                    "simulation", "header", "robustness", "schedule", "actuator"});
  Config c;
  c.header_section = kDefaultCalibrationSection;
  const Node name = YamlReader::child(root, "name");
  c.name = r.string(name, "name");
  if (!is_c_identifier(c.name) || c.name.size() > kMaxIdentifierLength) {
    r.fail(name, "name", quoted(c.name),
           "a C identifier of at most " + std::to_string(kMaxIdentifierLength) +
               " characters (letters, digits and _, starting with a "
               "letter, no __; not a C or C++ keyword)");
  }
  read_plant(r, YamlReader::child(root, "plant"), c);
  if (YamlReader::has(root, "shift")) read_shift(r, YamlReader::child(root, "shift"), c);
  read_spec(r, YamlReader::child(root, "spec"), c);
  if (YamlReader::has(root, "mpc")) read_mpc(r, YamlReader::child(root, "mpc"), c);
  if (YamlReader::has(root, "tuner")) {
    read_tuner(r, YamlReader::child(root, "tuner"), c);
    try {
      validate(c.tuner);
    } catch (const Error& e) {
      throw locate(e, r.source());
    }
  }
  resolve_extra_poles(r, YamlReader::child(root, "spec"), c);
  if (c.auto_prediction_horizon && YamlReader::has(root, "weights")) {
    r.fail(YamlReader::child(YamlReader::child(root, "mpc"), "prediction_horizon"), "mpc.prediction_horizon",
           "auto with a weights: section", "a number of steps: the weights' Q has one entry per step");
  }
  if (YamlReader::has(root, "weights")) read_weights(r, YamlReader::child(root, "weights"), c);
  if (YamlReader::has(root, "verify")) {
    const Node v = YamlReader::child(root, "verify");
    r.expect_mapping(v, "verify", {"pole_tolerance", "overshoot_tolerance", "settling_tolerance_s"});
    if (YamlReader::has(v, "pole_tolerance")) {
      c.pole_tolerance = positive(r, v, "pole_tolerance", "verify.pole_tolerance", "");
    }
    if (YamlReader::has(v, "overshoot_tolerance")) {
      c.overshoot_tolerance = non_negative(r, v, "overshoot_tolerance", "verify.overshoot_tolerance");
    }
    if (YamlReader::has(v, "settling_tolerance_s")) {
      c.settling_tolerance_s = non_negative(r, v, "settling_tolerance_s", "verify.settling_tolerance_s");
    }
  }
  if (YamlReader::has(root, "observer")) read_observer(r, YamlReader::child(root, "observer"), c);
  if (YamlReader::has(root, "actuator")) read_actuator(r, YamlReader::child(root, "actuator"), c);
  if (YamlReader::has(root, "step")) {
    const Node st = YamlReader::child(root, "step");
    r.expect_mapping(st, "step", {"initial", "target"});
    if (c.shift) conflict(r, "shift", "step", "one of the two (a shift sets the step)");
    c.step_initial = YamlReader::has(st, "initial") ? r.number(YamlReader::child(st, "initial"), "step.initial") : 0.0;
    c.step_target = YamlReader::has(st, "target") ? r.number(YamlReader::child(st, "target"), "step.target") : 1.0;
    if (*c.step_initial == *c.step_target) {
      r.fail(YamlReader::child(st, "target"), "step.target", format_number(*c.step_target),
             "a target different from step.initial");
    }
  }
  if (YamlReader::has(root, "simulation")) read_simulation(r, YamlReader::child(root, "simulation"), c);
  if (c.actuator && !YamlReader::has(YamlReader::child(root, "actuator"), "disturbance_max_Nm")) {
    // The disturbance the design rides through within the limits: by default the largest any
    // scenario runs (each bounded by |constant| + the sum of its sines' amplitudes).
    for (const Scenario& s : scenarios_to_run(c)) {
      c.actuator->disturbance_max_Nm = std::max(c.actuator->disturbance_max_Nm, s.disturbance.bound());
    }
  }
  if (const auto* spec = std::get_if<TransientSpec>(&c.design.spec)) cover_the_spec(r, root, *spec, c);
  if (YamlReader::has(root, "header")) {
    const Node h = YamlReader::child(root, "header");
    r.expect_mapping(h, "header", {"scalar", "prefix", "storage", "section", "byte_order"});
    if (YamlReader::has(h, "scalar")) {
      c.header_float = either(r, h, "scalar", "header.scalar", "float", "double");
    }
    if (YamlReader::has(h, "prefix")) {
      const Node prefix = YamlReader::child(h, "prefix");
      c.header_prefix = r.string(prefix, "header.prefix");
      c.header_prefix_given = true;
      if (!is_symbol_prefix(c.header_prefix)) {
        r.fail(prefix, "header.prefix", fmt_length(c.header_prefix), prefix_expected(c.header_prefix));
      }
    }
    if (YamlReader::has(h, "storage")) {
      c.header_calibration = !either(r, h, "storage", "header.storage", "define", "calibration");
    }
    if (YamlReader::has(h, "byte_order")) {
      c.header_big_endian = !either(r, h, "byte_order", "header.byte_order", "little", "big");
    }
    if (YamlReader::has(h, "section")) {
      const Node section = YamlReader::child(h, "section");
      c.header_section = r.string(section, "header.section");
      if (!c.header_calibration) {
        r.fail(section, "header.section", quoted(c.header_section) + " with storage: define",
               "header.storage: calibration (only the calibration struct has a section)");
      }
      if (!is_linker_section(c.header_section)) {
        r.fail(section, "header.section", quoted(c.header_section), kLinkerSectionExpected);
      }
    }
  }
  if (!c.header_prefix_given) c.header_prefix = upper_case(c.name);
  // A scenario's torque limit goes into the runtime's scalar: in float it must be one a float
  // holds, refused at its own key (not as a header.scalar error of the run).
  if (c.header_float && YamlReader::has(root, "simulation") &&
      YamlReader::has(YamlReader::child(root, "simulation"), "scenarios")) {
    const Node list = YamlReader::child(YamlReader::child(root, "simulation"), "scenarios");
    for (std::size_t i = 0; i < c.scenarios.size() && i < list.size(); ++i) {
      const std::optional<double>& limit = c.scenarios[i].torque_limit_Nm;
      if (limit && (*limit > static_cast<double>(FLT_MAX) || *limit < static_cast<double>(FLT_MIN))) {
        r.fail(YamlReader::child(list[i], "torque_limit_Nm"),
               index_path("simulation.scenarios", i) + ".torque_limit_Nm", format_number(*limit),
               "a limit a float holds (1.2e-38 to 3.4e38 N m) with header.scalar: float");
      }
    }
  }
  if (YamlReader::has(root, "robustness")) read_robustness(r, YamlReader::child(root, "robustness"), c);
  return c;
}

/// A key a schedule point gives in place of the top level's: the top level's key `key` of the
/// same section is not inherited when the point gives it, or a key it goes with only one of
/// (spec.poles against a transient spec; settling_band against settling_band_rpm).
bool displaced(const std::string& section, const std::string& key, const Node& own) {
  if (YamlReader::has(own, key.c_str())) return true;
  if (section != "spec") return false;
  const auto gives_any_but = [&](const std::initializer_list<const char*> keys, const char* but) {
    return std::any_of(keys.begin(), keys.end(),
                       [&](const char* k) { return std::string(k) != but && YamlReader::has(own, k); });
  };
  if (key == "poles") return gives_any_but(kSpecKeys, "poles");
  if (YamlReader::has(own, "poles")) return true;
  if (key == "settling_band") return YamlReader::has(own, "settling_band_rpm");
  if (key == "settling_band_rpm") return YamlReader::has(own, "settling_band");
  return false;
}

/// Fresh mappings in the memory of the file's own nodes. yaml-cpp (0.7) merges the memory of two
/// node trees on every assignment between them, copying the set of every node of one into the
/// other's; a point's config built in fresh nodes from the file's would copy the whole file once
/// per point, quadratic in the points (56 s for 6 000). Made inside one arena that holds the file,
/// the merge is a no-op and a point costs its own size. The arena is a sequence: indexing one is
/// constant time, where a yaml-cpp map looks a key up by converting every key it holds.
class NodeArena {
 public:
  explicit NodeArena(const Node& root) : arena_(YAML::NodeType::Sequence) { arena_.push_back(root); }
  Node fresh_map() {
    arena_.push_back(Node(YAML::NodeType::Map));
    return arena_[++last_];
  }

 private:
  Node arena_;
  std::size_t last_ = 0;  // the index of the last node pushed
};

/// The schedule: section. Each point is the top level with the point's keys of shift, plant,
/// spec and mpc in place of the top level's, read by read_design like a file of its own; its
/// keys' lines are the point's, the inherited ones' the top level's.
std::vector<SchedulePoint> read_schedule(const Node& root, YamlReader& r, const Config& top) {
  const Node list = YamlReader::child(root, "schedule");
  r.expect_sequence(list, "schedule");
  if (list.size() == 0) {
    r.fail(list, "schedule", "an empty list", "one operating point or more, such as {name: up_1_3, shift: {...}}");
  }
  struct Section {
    const char* name;
    std::initializer_list<const char*> keys;
  };
  const Section sections[] = {
      {"shift", kShiftKeys}, {"plant", kPointPlantKeys}, {"spec", kSpecKeys}, {"mpc", kMpcKeys}};
  std::vector<SchedulePoint> points;
  // What every point inherits of the top level's lines, found once: the loop is linear in the
  // points (a schedule of 10 000 points loads in seconds, bench/).
  std::vector<std::pair<std::string, int>> top_lines;
  for (const auto& [path, line] : r.source().lines()) {
    if (!key_path_within(path, "schedule")) top_lines.emplace_back(path, line);
  }
  std::map<std::string, std::string> upper_names;  // each point's name in upper case: the name
  NodeArena arena(root);
  for (std::size_t i = 0; i < list.size(); ++i) {
    SchedulePoint p;
    p.path = index_path("schedule", i);
    const Node point = list[i];
    r.expect_mapping(point, p.path, {"name", "shift", "plant", "spec", "mpc"});
    const Node name = YamlReader::child(point, "name");
    p.name = r.string(name, p.path + ".name");
    if (!is_c_identifier(p.name) || p.name.size() > kMaxIdentifierLength) {
      r.fail(name, p.path + ".name", quoted(p.name),
             "a C identifier of at most " + std::to_string(kMaxIdentifierLength) +
                 " characters (letters, digits and _, starting with a letter, no __; it names the point's "
                 "index macro)");
    }
    if (const auto [at, fresh] = upper_names.emplace(upper_case(p.name), p.name); !fresh) {
      const std::string& q = at->second;
      r.fail(name, p.path + ".name",
             quoted(p.name) + " again" + (q == p.name ? "" : " (as " + quoted(q) + " in upper case)"),
             "a name of its own for each point, also in upper case (it names the point's index macro)");
    }
    Node merged = arena.fresh_map();
    for (const auto& entry : root) {
      const std::string key = entry.first.Scalar();
      if (key != "schedule") merged[key] = entry.second;
    }
    SourceMap source(r.file());
    std::vector<std::string> replaced;  // the point's keys, and the top level's keys they displace
    for (const Section& section : sections) {
      if (!YamlReader::has(point, section.name)) continue;
      const std::string own_path = p.path + "." + section.name;
      const Node own = YamlReader::child(point, section.name);
      r.expect_mapping(own, own_path, section.keys);
      if (std::string(section.name) == "plant" && !top.shaft) {
        r.fail(own, own_path, "a plant for a model (A, B, C, E)",
               "no plant: in a point of a model plant (a point may change a shaft's inertia and damping only)");
      }
      Node values = arena.fresh_map();
      const Node base = YamlReader::child(root, section.name);
      if (base.IsMap()) {
        for (const auto& entry : base) {
          const std::string key = entry.first.Scalar();
          if (!displaced(section.name, key, own))
            values[key] = entry.second;
          else
            replaced.push_back(std::string(section.name) + "." + key);
        }
      }
      source.record(section.name, r.line_of(own_path));
      for (const auto& entry : own) {
        const std::string key = entry.first.Scalar();
        values[key] = entry.second;
        replaced.push_back(std::string(section.name) + "." + key);
        source.record(replaced.back(), r.line_of(own_path + "." + key));
      }
      merged[section.name] = values;
    }
    const auto is_replaced = [&replaced](const std::string& path) {
      return std::any_of(replaced.begin(), replaced.end(),
                         [&](const std::string& key) { return key_path_within(path, key); });
    };
    for (const auto& [path, line] : top_lines) {
      if (!is_replaced(path)) source.record(path, line);
    }
    const std::string own_prefix = p.path + ".";
    for (const std::string& key : r.source().overrides()) {
      if (key.rfind(own_prefix, 0) == 0) {
        source.record_override(key.substr(own_prefix.size()));
      } else if (!key_path_within(key, "schedule") && !is_replaced(key)) {
        source.record_override(key);
      }
    }
    YamlReader reader(source);
    try {
      p.config = read_design(merged, reader);
    } catch (const Error& e) {
      p.source = reader.source();
      throw locate(e, p);
    }
    p.source = reader.source();
    points.push_back(std::move(p));
  }
  return points;
}

Config parse_config(const std::string& text, const std::vector<Override>& overrides, YamlReader& r) {
  Node root = r.parse(text);
  if (root.IsMap()) {
    for (const Override& o : overrides) r.apply(root, o);
  }
  Config c = read_design(root, r);
  if (YamlReader::has(root, "schedule")) c.schedule = read_schedule(root, r, c);
  return c;
}

}  // namespace

LoadedConfig load_config(const std::string& file, const std::string& text, const std::vector<Override>& overrides) {
  YamlReader reader(file);
  try {
    Config config = parse_config(text, overrides, reader);
    return {std::move(config), reader.source()};
  } catch (const Error& e) {
    throw locate(e, reader.source());  // core's checks of a value name its key
  }
}

std::vector<Scenario> scenarios_to_run(const Config& c) {
  std::vector<Scenario> list = c.scenarios;
  if (list.empty()) {
    // What makes sense for any plant: the nominal step, and with an observer section the same
    // step with the observer on. A disturbance is the config's to state (the paper's examples
    // list the paper's).
    Scenario nominal, observed;
    nominal.name = "nominal";
    list = {nominal};
    if (c.observer_gain || c.observer_pole) {
      observed.name = "observer";
      observed.observer = true;
      list.push_back(observed);
    }
  }
  const auto nominal = std::find_if(list.begin(), list.end(), [](const Scenario& s) { return s.name == "nominal"; });
  if (nominal == list.end()) {
    Scenario s;
    s.name = "nominal";
    list.insert(list.begin(), s);
  } else {
    std::rotate(list.begin(), nominal, nominal + 1);
  }
  return list;
}

Override parse_override(const std::string& text) {
  const std::size_t eq = text.find('=');
  if (eq == std::string::npos || eq == 0) {
    throw Error(ErrorKind::kInvalidInput, kOverrideSource, quoted(text), "KEY=VALUE, e.g. spec.overshoot=0.2");
  }
  return {text.substr(0, eq), text.substr(eq + 1)};
}

Error locate(const Error& error, const SourceMap& source) {
  if (!error.file().empty()) return error;  // placed by the reader
  if (source.overridden(error.field())) return error.at(kOverrideSource, 0);
  return error.at(source.file(), source.line_of(error.field()));
}

void expect_no_schedule(const LoadedConfig& loaded, const std::string& command) {
  if (loaded.config.schedule.empty()) return;
  throw locate(Error(ErrorKind::kInvalidInput, "schedule",
                     "a schedule of " + std::to_string(loaded.config.schedule.size()) + " points for " + command,
                     "a config of one design (tune, verify, sim and design run every point of a schedule)"),
               loaded.source);
}

Error locate(const Error& error, const SchedulePoint& point) {
  const Error placed = locate(error, point.source);
  return placed.renamed(point.path + (placed.field().empty() ? "" : "." + placed.field()));
}

}  // namespace mpctune
