// Our own check of the emitted header text (docs/header.md, "Checks"), beside cppcheck's MISRA
// addon: no // comments; every literal of a float header carries f (and none of a double
// header does); no identifier longer than 31 characters (the significant length C90 guarantees
// for macro and internal names; MISRA C:2012 rules 5.1 to 5.5) and none with __ (reserved in
// C++); no line over C90's 509
// characters but the initializer macros; no array of unstated size; and every initializer as
// long as its size macros say.
#include <gtest/gtest.h>

#include <cctype>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;

struct Token {
  enum Kind { kIdentifier, kNumber, kPunct } kind;
  std::string text;
  int line;
};

/// The code of `text` as tokens, comments dropped; "//" anywhere is reported in *problems.
std::vector<Token> tokenize(const std::string& text, std::vector<std::string>* problems) {
  std::vector<Token> tokens;
  int line = 1;
  for (std::size_t i = 0; i < text.size();) {
    const char c = text[i];
    const auto at = [&](const std::string& what) { problems->push_back("line " + std::to_string(line) + ": " + what); };
    if (text.compare(i, 2, "//") == 0) at("a // comment (C89 has none)");
    if (c == '\n') {
      ++line;
      ++i;
    } else if (text.compare(i, 2, "/*") == 0) {
      const std::size_t end = text.find("*/", i + 2);
      const std::size_t stop = end == std::string::npos ? text.size() : end + 2;
      for (std::size_t k = i; k < stop; ++k) {
        if (text[k] == '\n') ++line;
        if (text.compare(k, 2, "//") == 0) at("a // inside a comment");
      }
      i = stop;
    } else if (std::isdigit(static_cast<unsigned char>(c)) ||
               (c == '.' && i + 1 < text.size() && std::isdigit(static_cast<unsigned char>(text[i + 1])))) {
      std::size_t k = i;
      while (k < text.size() && (std::isalnum(static_cast<unsigned char>(text[k])) || text[k] == '.' ||
                                 ((text[k] == '-' || text[k] == '+') && (text[k - 1] == 'e' || text[k - 1] == 'E')))) {
        ++k;
      }
      tokens.push_back({Token::kNumber, text.substr(i, k - i), line});
      i = k;
    } else if (std::isalpha(static_cast<unsigned char>(c)) || c == '_') {
      std::size_t k = i;
      while (k < text.size() && (std::isalnum(static_cast<unsigned char>(text[k])) || text[k] == '_')) ++k;
      tokens.push_back({Token::kIdentifier, text.substr(i, k - i), line});
      i = k;
    } else {
      if (!std::isspace(static_cast<unsigned char>(c))) tokens.push_back({Token::kPunct, std::string(1, c), line});
      ++i;
    }
  }
  return tokens;
}

/// MPCTUNE_RT_MAX_N of the runtime (runtime/mpctune_runtime.h), the size P_PARAMS fills to.
long runtime_max_n() {
  std::ifstream in(fs::path(MPCTUNE_SOURCE_DIR) / "runtime/mpctune_runtime.h");
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("#define MPCTUNE_RT_MAX_N ", 0) == 0) return std::stol(line.substr(25));
  }
  return -1;
}

/// P_PARAMS(torque_min, torque_max, torque_rate) must be the runtime's mpctune_params in order:
/// the format and scalar tag, P_N, P_KX, P_KY, P_AD, P_BD, P_ED, P_OBSERVER_GAIN (zeros without
/// an observer), each array followed by zeros to the runtime's size, the observer flag (1 with
/// an observer), P_SAMPLE_TIME_S, the three limits, each parameter in parentheses, and the
/// runtime's MPCTUNE_RT_NO_ESTIMATOR.
template <class CheckValue, class Problem>
void params_problems(const std::string& name, const std::vector<Token>& value, const std::string& prefix,
                     const std::map<std::string, std::vector<Token>>& macros, long format, bool is_float,
                     const CheckValue& check_value, const Problem& problem) {
  std::size_t at = 0;
  const auto fail = [&](const std::string& what) {
    problem(at < value.size() ? value[at] : value.back(), name + ": " + what);
    return false;
  };
  const auto expect = [&](const std::string& text) {
    if (at < value.size() && value[at].text == text) return ++at, true;
    return fail("expected " + text + " at entry " + std::to_string(at) + ", found " +
                (at < value.size() ? value[at].text : "the end"));
  };
  const auto numbers_of = [&](const std::string& macro) {
    std::vector<std::string> out;
    const auto it = macros.find(prefix + "_" + macro);
    if (it != macros.end()) {
      const std::vector<Token>& v = it->second;
      for (std::size_t i = 0; i < v.size(); ++i) {
        if (v[i].kind == Token::kNumber) out.push_back((i > 0 && v[i - 1].text == "-" ? "-" : "") + v[i].text);
      }
    }
    return out;
  };
  // A {...} group: `macro`'s literals, then zeros, `size` in all.
  const auto group = [&](const std::string& macro, long size, bool present) {
    if (!expect("{")) return false;
    const std::vector<std::string> own = present ? numbers_of(macro) : std::vector<std::string>{};
    long count = 0;
    while (at < value.size() && value[at].text != "}") {
      const bool minus = value[at].text == "-" && at + 1 < value.size();
      if (minus) ++at;
      const Token& t = value[at];
      if (t.kind != Token::kNumber) return fail("expected a number in " + macro + "'s entries, found " + t.text);
      check_value(name, t);
      const std::string signed_text = (minus ? "-" : "") + t.text;
      const std::size_t i = static_cast<std::size_t>(count);
      if (i < own.size() ? signed_text != own[i] : std::stod(t.text) != 0.0) {
        return fail(macro + " entry " + std::to_string(count) + " is " + signed_text + "; expected " +
                    (i < own.size() ? own[i] + ", as in " + prefix + "_" + macro : std::string("a zero")));
      }
      ++count;
      if (at + 1 < value.size() && value[at + 1].text == ",") ++at;
      ++at;
    }
    if (count != size)
      return fail(macro + ": " + std::to_string(count) + " entries; the runtime holds " + std::to_string(size));
    return expect("}");
  };
  const long max_n = runtime_max_n();
  const bool observer = macros.count(prefix + "_OBSERVER_GAIN") > 0;
  const std::string tag = "MPCTUNE_RT_FORMAT_" + std::to_string(format) + (is_float ? "_FLOAT" : "_DOUBLE");
  const std::string flag = observer ? "1" : "0";
  for (const char* t : {"(", "torque_min", ",", "torque_max", ",", "torque_rate", ")", "{"})
    if (!expect(t)) return;
  if (!expect(tag) || !expect(",") || !expect(prefix + "_N") || !expect(",") || !group("KX", max_n + 1, true) ||
      !expect(",") || !expect(prefix + "_KY") || !expect(",") || !group("AD", max_n * max_n, true) || !expect(",") ||
      !group("BD", max_n, true) || !expect(",") || !group("ED", max_n, true) || !expect(",") ||
      !group("OBSERVER_GAIN", max_n, observer) || !expect(",") || !expect(flag) || !expect(",")) {
    return;
  }
  if (!expect(prefix + "_SAMPLE_TIME_S") || !expect(",")) return;
  for (const char* t : {"(", "torque_min", ")", ",", "(", "torque_max", ")", ",", "(", "torque_rate", ")", ",",
                        "MPCTUNE_RT_NO_ESTIMATOR", "}"})
    if (!expect(t)) return;
  if (at != value.size()) fail("more after the closing brace");
}

/// An identifier with __ that the compiler does not provide (those start with _, such as
/// __attribute__ and __STDC_VERSION__): reserved in C++, never one mpctune emits.
bool reserved_in_cxx(const std::string& name) { return name[0] != '_' && name.find("__") != std::string::npos; }

/// Every rule broken by a header's text, as "line N: what"; empty for a good header.
std::vector<std::string> header_problems(const std::string& text) {
  std::vector<std::string> problems;
  const bool is_float = text.find(" * scalar       float") != std::string::npos;
  const std::vector<Token> tokens = tokenize(text, &problems);
  const auto problem = [&](const Token& t, const std::string& what) {
    problems.push_back("line " + std::to_string(t.line) + ": " + what);
  };
  // #define NAME value...: the values of each macro, per line.
  std::map<std::string, std::vector<Token>> macros;
  for (std::size_t i = 0; i < tokens.size(); ++i) {
    const Token& t = tokens[i];
    if (t.kind == Token::kIdentifier && t.text.size() > 31)
      problem(t, "identifier " + t.text + " is longer than 31 characters");
    if (t.kind == Token::kIdentifier && reserved_in_cxx(t.text)) problem(t, "identifier " + t.text + " holds __");
    if (t.kind == Token::kPunct && t.text == "[" && i + 1 < tokens.size() && tokens[i + 1].text == "]") {
      problem(t, "an array without an explicit size");
    }
    if (t.text == "define" && i + 1 < tokens.size() && i > 0 && tokens[i - 1].text == "#") {
      std::vector<Token>& value = macros[tokens[i + 1].text];
      for (std::size_t k = i + 2; k < tokens.size() && tokens[k].line == t.line; ++k) value.push_back(tokens[k]);
    }
  }
  // C90 guarantees 509 characters per logical line; only initializer macros may pass it
  // (docs/header.md, "Checks": a deviation the macro form of docs/design.md §6 forces).
  std::istringstream lines(text);
  int number = 0;
  for (std::string line; std::getline(lines, line);) {
    ++number;
    const bool initializer = line.rfind("#define ", 0) == 0 && line.find(" { ") != std::string::npos;
    if (line.size() > 509 && !initializer) {
      problems.push_back("line " + std::to_string(number) + ": " + std::to_string(line.size()) +
                         " characters, more than C90's 509");
    }
  }
  // The prefix is the name of the macro that ends in _KX, or with header.storage: calibration
  // (no gain macros) of the struct the header declares, P_CALIBRATION.
  // A schedule's header (docs/header.md, "Schedules") has P_KX_TABLE instead of P_KX.
  std::string prefix;
  for (const auto& [name, value] : macros) {
    if (name.size() > 3 && name.compare(name.size() - 3, 3, "_KX") == 0) prefix = name.substr(0, name.size() - 3);
    if (name.size() > 9 && name.compare(name.size() - 9, 9, "_KX_TABLE") == 0) prefix = name.substr(0, name.size() - 9);
  }
  const std::string suffix = "_CALIBRATION";
  for (std::size_t i = 0; prefix.empty() && i + 2 < tokens.size(); ++i) {
    const std::string& name = tokens[i + 1].text;
    if (tokens[i].text == "mpctune_params" && tokens[i + 2].text == ";" && name.size() > suffix.size() &&
        name.compare(name.size() - suffix.size(), suffix.size(), suffix) == 0) {
      prefix = name.substr(0, name.size() - suffix.size());
    }
  }
  if (prefix.empty()) return {"no _KX macro and no _CALIBRATION struct"};
  const auto size_of = [&](const std::string& macro) -> long {
    const auto it = macros.find(prefix + "_" + macro);
    return it == macros.end() || it->second.size() != 1 ? -1 : std::stol(it->second[0].text);
  };
  const long n = size_of("N"), format = size_of("FORMAT"), points = size_of("POINTS");
  const std::map<std::string, long> sizes = {{"KX", size_of("NX")},
                                             {"AD", n * n},
                                             {"BD", n},
                                             {"ED", n},
                                             {"CD", n},
                                             {"OBSERVER_GAIN", n},
                                             {"Q", size_of("NP")},
                                             {"R", size_of("NC")},
                                             {"KY_TABLE", points},
                                             {"KX_TABLE", points * size_of("NX")},
                                             {"AD_TABLE", points * n * n},
                                             {"BD_TABLE", points * n},
                                             {"ED_TABLE", points * n},
                                             {"L_TABLE", points * n}};
  // A value literal: floating, with an f exactly in a float header.
  const auto check_value = [&](const std::string& name, const Token& t) {
    if (t.text.find_first_of(".eE") == std::string::npos) {
      problem(t, name + ": " + t.text + " is an integer literal; expected a floating literal");
    } else if (is_float != (t.text.back() == 'f')) {
      problem(
          t, name + ": " + t.text + (is_float ? " lacks the f of a float header" : " carries an f in a double header"));
    }
  };
  // A schedule: one index macro P_POINT_<NAME> per point, numbering them 0 to POINTS - 1 once each.
  std::vector<bool> indexed(points > 0 ? static_cast<std::size_t>(points) : 0, false);
  long index_macros = 0;
  for (const auto& [name, value] : macros) {
    if (name.rfind(prefix + "_POINT_", 0) != 0) continue;
    ++index_macros;
    const long i = value.size() == 1 && value[0].kind == Token::kNumber ? std::stol(value[0].text) : -1;
    if (i < 0 || i >= points || indexed[static_cast<std::size_t>(i)]) {
      problems.push_back(name + ": index " + (value.empty() ? std::string("none") : value[0].text) +
                         " is not a new one below " + prefix + "_POINTS");
    } else {
      indexed[static_cast<std::size_t>(i)] = true;
    }
  }
  if (points >= 0 && index_macros != points) {
    problems.push_back(std::to_string(index_macros) + " index macros " + prefix + "_POINT_*; " + prefix +
                       "_POINTS is " + std::to_string(points));
  }
  for (const auto& [name, value] : macros) {
    if (name.rfind(prefix + "_", 0) != 0) continue;  // the include guard
    const std::string key = name.substr(prefix.size() + 1);
    if (key == "PARAMS") {
      params_problems(name, value, prefix, macros, format, is_float, check_value, problem);
      continue;
    }
    if (key == "RUN_ID") {  // calibration storage: a fingerprint, an unsigned hex literal of 32 bits
      const bool hex = value.size() == 1 && value[0].text.size() == 12 && value[0].text.rfind("0x", 0) == 0 &&
                       value[0].text.compare(10, 2, "UL") == 0 &&
                       value[0].text.find_first_not_of("0123456789abcdef", 2) == 10;
      if (!hex) problems.push_back(name + ": not a run id 0x followed by 8 hex digits and UL");
      continue;
    }
    const bool size_macro = key == "FORMAT" || key == "N" || key == "NX" || key == "NP" || key == "NC" ||
                            key == "POINTS" || key.rfind("POINT_", 0) == 0;
    long elements = 0;
    for (const Token& t : value) {
      if (t.kind != Token::kNumber) continue;
      ++elements;
      const bool floating = t.text.find_first_of(".eE") != std::string::npos;
      if (size_macro && (floating || !std::isdigit(static_cast<unsigned char>(t.text.back())))) {
        problem(t, name + ": size " + t.text + " is not a plain integer");
      } else if (!size_macro) {
        check_value(name, t);
      }
    }
    if (!value.empty() && value[0].text == "{") {
      const auto expected = sizes.find(key);
      if (expected == sizes.end()) {
        problem(value[0], name + ": an initializer without a size rule in this check");
      } else if (expected->second != elements) {
        problem(value[0], name + ": " + std::to_string(elements) + " elements; its size macros give " +
                              std::to_string(expected->second));
      }
    }
  }
  return problems;
}

/// The rules for the FILE.c of header.storage: calibration: no // comment, no identifier over
/// 31 characters, no line over 509 characters (it has no initializer macro to excuse one), and
/// its one initializer, the runtime's mpctune_params: the two integer fields (n, use_observer)
/// and every other number a floating literal with the f of a float file or without it in a
/// double one, or the runtime's MPCTUNE_RT_NO_LIMIT for a limit, as many as the runtime's
/// arrays and scalars hold ((N + 1) + 1 + N*N + 3 N + 4 for N = MPCTUNE_RT_MAX_N), and then
/// the runtime's MPCTUNE_RT_NO_ESTIMATOR once.
std::vector<std::string> source_problems(const std::string& text) {
  std::vector<std::string> problems;
  const bool is_float = text.find("mpctune_params in float") != std::string::npos;
  const std::vector<Token> tokens = tokenize(text, &problems);
  std::istringstream lines(text);
  int number = 0;
  for (std::string line; std::getline(lines, line);) {
    ++number;
    if (line.size() > 509) problems.push_back("line " + std::to_string(number) + ": more than C90's 509 characters");
  }
  long integers = 0, reals = 0, no_estimator = 0;
  bool inside = false;
  for (std::size_t i = 0; i < tokens.size(); ++i) {
    const Token& t = tokens[i];
    if (t.kind == Token::kIdentifier && t.text.size() > 31)
      problems.push_back("identifier " + t.text + " is longer than 31 characters");
    if (t.kind == Token::kIdentifier && reserved_in_cxx(t.text))
      problems.push_back("identifier " + t.text + " holds __");
    if (t.text == "=" && i + 1 < tokens.size() && tokens[i + 1].text == "{") inside = true;
    if (inside && t.text == "MPCTUNE_RT_NO_LIMIT") ++reals;
    if (inside && t.text == "MPCTUNE_RT_NO_ESTIMATOR") ++no_estimator;
    if (!inside || t.kind != Token::kNumber) continue;
    if (t.text.find_first_of(".eE") == std::string::npos) {
      ++integers;
    } else if (is_float != (t.text.back() == 'f')) {
      problems.push_back("line " + std::to_string(t.line) + ": " + t.text +
                         (is_float ? " lacks the f" : " carries an f"));
    } else {
      ++reals;
    }
  }
  const long max_n = runtime_max_n();
  if (integers != 2) problems.push_back(std::to_string(integers) + " integer literals; expected 2 (n, use_observer)");
  if (reals != (max_n + 1) + 1 + max_n * max_n + 3 * max_n + 4) {
    problems.push_back(std::to_string(reals) + " floating literals; the runtime's mpctune_params holds " +
                       std::to_string((max_n + 1) + 1 + max_n * max_n + 3 * max_n + 4));
  }
  if (no_estimator != 1) {
    problems.push_back(std::to_string(no_estimator) + " MPCTUNE_RT_NO_ESTIMATOR; expected 1, the estimator's fields");
  }
  return problems;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string join(const std::vector<std::string>& lines) {
  std::string out;
  for (const auto& l : lines) out += l + "\n";
  return out;
}

TEST(HeaderText, GoldenHeadersFollowTheRules) {
  int checked = 0, doubles = 0;
  for (const auto& entry : fs::directory_iterator(fs::path(MPCTUNE_SOURCE_DIR) / "tests/golden")) {
    if (entry.is_directory()) continue;  // calibration/, below
    const std::string text = slurp(entry.path());
    EXPECT_EQ(join(header_problems(text)), "") << entry.path();
    doubles += text.find(" * scalar       double") != std::string::npos;
    ++checked;
  }
  int examples = 0;  // one golden header per example (make golden)
  for (const auto& entry : fs::directory_iterator(fs::path(MPCTUNE_SOURCE_DIR) / "examples")) {
    examples += entry.path().extension() == ".yaml";
  }
  EXPECT_EQ(checked, examples);
  EXPECT_GE(checked, 9);
  EXPECT_GE(doubles, 1) << "the golden set should hold a double header too";
}

// header.storage: calibration: each golden header follows the header's rules, and its FILE.c
// those of source_problems.
TEST(HeaderText, CalibrationPairsFollowTheRules) {
  int headers = 0, sources = 0;
  for (const auto& entry : fs::directory_iterator(fs::path(MPCTUNE_SOURCE_DIR) / "tests/golden/calibration")) {
    const std::string text = slurp(entry.path());
    if (entry.path().extension() == ".h") {
      EXPECT_EQ(join(header_problems(text)), "") << entry.path();
      ++headers;
    } else {
      EXPECT_EQ(join(source_problems(text)), "") << entry.path();
      ++sources;
    }
  }
  EXPECT_EQ(headers, 2);
  EXPECT_EQ(sources, 2);
}

// The check of FILE.c can fail: a golden one broken one way at a time.
TEST(HeaderText, SourceRuleCatchesEachViolation) {
  const std::string golden = slurp(fs::path(MPCTUNE_SOURCE_DIR) / "tests/golden/calibration/hdct_1to3_upshift.c");
  const auto with = [&](const std::string& from, const std::string& to) {
    std::string text = golden;
    const std::size_t at = text.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    return at == std::string::npos ? text : text.replace(at, from.size(), to);
  };
  const std::vector<std::pair<std::string, std::string>> cases = {
      {with("0.319257766f", "0.319257766"), "0.319257766 lacks the f"},
      {with("0.319257766f", "1"), "3 integer literals"},
      {with("0.319257766f, ", ""), "floating literals; the runtime's mpctune_params holds 198"},
      {with("#include", "// a comment\n#include"), "a // comment"},
      {with("  1,\n", "  1, " + std::string(510, ' ') + "\n"), "more than C90's 509 characters"},
      {with("#include", "static const int x__y = 0;\n#include"), "identifier x__y holds __"},
  };
  for (const auto& [text, expected] : cases) {
    EXPECT_NE(join(source_problems(text)).find(expected), std::string::npos) << expected << "\n"
                                                                             << join(source_problems(text));
  }
}

// The check itself: one header that breaks every rule once.
TEST(HeaderText, EachRuleCatchesItsViolation) {
  const std::string bad =
      "/* X_H: gains\n * scalar       float\n */\n"
      "#define X_FORMAT 2.0\n"
      "#define X_N 2 // two states\n"
      "#define X_NX 3\n#define X_NP 2\n#define X_NC 1\n"
      "#define X_KY 0.5\n"
      "#define X_KX { 1.0f, 2.0f }\n"
      "#define X_AD { 1.0f, 0.0f, 0.0f, 1 }\n"
      "#define X_A_VERY_LONG_NAME_FOR_A_SINGLE_GAIN 1.0f\n"
      "#define X__NAME 1.0f\n"
      "#define X_RUN_ID 12\n"
      "extern const float x_q[];\n"
      "/* " +
      std::string(520, 'x') + " */\n";
  const std::string found = join(header_problems(bad));
  for (const char* expected :
       {"X_FORMAT: size 2.0 is not a plain integer", "line 5: a // comment", "X_KY: 0.5 lacks the f",
        "X_KX: 2 elements; its size macros give 3", "X_AD: 1 is an integer literal",
        "X_A_VERY_LONG_NAME_FOR_A_SINGLE_GAIN is longer than 31", "line 15: an array without an explicit size",
        "line 16: 526 characters, more than C90's 509", "line 13: identifier X__NAME holds __",
        "X_RUN_ID: not a run id 0x followed by 8 hex digits and UL"}) {
    EXPECT_NE(found.find(expected), std::string::npos) << "missing: " << expected << "\nfound:\n" << found;
  }
  std::string as_double = bad;
  as_double.replace(as_double.find("float"), 5, "double");
  EXPECT_NE(join(header_problems(as_double)).find("X_KX: 1.0f carries an f in a double header"), std::string::npos);
}

// P_PARAMS against the header's other macros and the runtime's sizes: a golden header with
// one thing wrong at a time.
TEST(HeaderText, ParamsRuleCatchesEachMismatch) {
  const std::string golden = slurp(fs::path(MPCTUNE_SOURCE_DIR) / "tests/golden/hdct_1to3_upshift.h");
  ASSERT_EQ(join(header_problems(golden)), "");
  const std::size_t line = golden.find("#define HDCT_SYNC_PARAMS(");
  ASSERT_NE(line, std::string::npos);
  const auto with = [&](const std::string& from, const std::string& to) {
    std::string text = golden;
    const std::size_t at = text.find(from, line);
    EXPECT_NE(at, std::string::npos) << from;
    return join(header_problems(text.replace(at, from.size(), to)));
  };
  const std::string ky = "0.0545527898f";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {with("MPCTUNE_RT_FORMAT_3_FLOAT", "MPCTUNE_RT_FORMAT_3_DOUBLE"), "expected MPCTUNE_RT_FORMAT_3_FLOAT"},
      {with("0.319257766f", "0.319257767f"), "KX entry 0 is 0.319257767f; expected 0.319257766f, as in HDCT_SYNC_KX"},
      {with(ky + ", 0.0f, ", ky + ", 0.5f, "), "KX entry 2 is 0.5f; expected a zero"},
      {with(ky + ", 0.0f, ", ky + ", "), "KX: 12 entries; the runtime holds 13"},
      {with("0.999427259f, 0.0f, ", "0.999427259f, 0.0f, 0.0f, "), "AD: 145 entries; the runtime holds 144"},
      {with("2.0f, 0.0f", "2.0, 0.0f"), "HDCT_SYNC_PARAMS: 2.0 lacks the f of a float header"},
      {with(" }, 1, HDCT_SYNC_SAMPLE_TIME_S", " }, 0, HDCT_SYNC_SAMPLE_TIME_S"), "expected 1 at entry"},
      {with("(torque_min), (torque_max)", "(torque_max), (torque_min)"), "expected torque_min at entry"},
      {with(", MPCTUNE_RT_NO_ESTIMATOR }", " }"), "expected , at entry"},
  };
  for (const auto& [found, expected] : cases) {
    EXPECT_NE(found.find("HDCT_SYNC_PARAMS: "), std::string::npos) << found;
    EXPECT_NE(found.find(expected), std::string::npos) << "missing: " << expected << "\nfound:\n" << found;
  }
}

}  // namespace
