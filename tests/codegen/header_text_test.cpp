// Our own check of the emitted header text (docs/header.md, "Checks"), beside cppcheck's MISRA
// addon: no // comments; every literal of a float header carries f (and none of a double
// header does); no identifier longer than 31 characters (the significant length C90 guarantees
// for macro and internal names; MISRA C:2012 rules 5.1 to 5.5); no line over C90's 509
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
    if (t.kind == Token::kIdentifier && t.text.size() > 31) problem(t, "identifier " + t.text + " is longer than 31 characters");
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
  // The prefix is the name of the macro that ends in _KX.
  std::string prefix;
  for (const auto& [name, value] : macros) {
    if (name.size() > 3 && name.compare(name.size() - 3, 3, "_KX") == 0) prefix = name.substr(0, name.size() - 3);
  }
  if (prefix.empty()) return {"no _KX macro"};
  const auto size_of = [&](const std::string& macro) -> long {
    const auto it = macros.find(prefix + "_" + macro);
    return it == macros.end() || it->second.size() != 1 ? -1 : std::stol(it->second[0].text);
  };
  const long n = size_of("N");
  const std::map<std::string, long> sizes = {{"KX", size_of("NX")}, {"AD", n * n}, {"BD", n}, {"ED", n}, {"CD", n},
                                             {"OBSERVER_GAIN", n}, {"Q", size_of("NP")}, {"R", size_of("NC")}};
  for (const auto& [name, value] : macros) {
    if (name.rfind(prefix + "_", 0) != 0) continue;  // the include guard
    const std::string key = name.substr(prefix.size() + 1);
    const bool size_macro = key == "N" || key == "NX" || key == "NP" || key == "NC";
    long elements = 0;
    for (const Token& t : value) {
      if (t.kind != Token::kNumber) continue;
      ++elements;
      const bool floating = t.text.find_first_of(".eE") != std::string::npos;
      const bool suffix_f = t.text.back() == 'f';
      if (size_macro && (floating || !std::isdigit(static_cast<unsigned char>(t.text.back())))) {
        problem(t, name + ": size " + t.text + " is not a plain integer");
      } else if (!size_macro && !floating) {
        problem(t, name + ": " + t.text + " is an integer literal; expected a floating literal");
      } else if (!size_macro && is_float != suffix_f) {
        problem(t, name + ": " + t.text + (is_float ? " lacks the f of a float header" : " carries an f in a double header"));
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
    const std::string text = slurp(entry.path());
    EXPECT_EQ(join(header_problems(text)), "") << entry.path();
    doubles += text.find(" * scalar       double") != std::string::npos;
    ++checked;
  }
  EXPECT_EQ(checked, 5);
  EXPECT_GE(doubles, 1) << "the golden set should hold a double header too";
}

// The check itself: one header that breaks every rule once.
TEST(HeaderText, EachRuleCatchesItsViolation) {
  const std::string bad =
      "/* X_H: gains\n * scalar       float\n */\n"
      "#define X_N 2 // two states\n"
      "#define X_NX 3\n#define X_NP 2\n#define X_NC 1\n"
      "#define X_KY 0.5\n"
      "#define X_KX { 1.0f, 2.0f }\n"
      "#define X_AD { 1.0f, 0.0f, 0.0f, 1 }\n"
      "#define X_A_VERY_LONG_NAME_FOR_A_SINGLE_GAIN 1.0f\n"
      "extern const float x_q[];\n"
      "/* " + std::string(520, 'x') + " */\n";
  const std::string found = join(header_problems(bad));
  for (const char* expected : {"line 4: a // comment", "X_KY: 0.5 lacks the f", "X_KX: 2 elements; its size macros give 3",
                               "X_AD: 1 is an integer literal", "X_A_VERY_LONG_NAME_FOR_A_SINGLE_GAIN is longer than 31",
                               "line 12: an array without an explicit size", "line 13: 526 characters, more than C90's 509"}) {
    EXPECT_NE(found.find(expected), std::string::npos) << "missing: " << expected << "\nfound:\n" << found;
  }
  std::string as_double = bad;
  as_double.replace(as_double.find("float"), 5, "double");
  EXPECT_NE(join(header_problems(as_double)).find("X_KX: 1.0f carries an f in a double header"), std::string::npos);
}

}  // namespace
