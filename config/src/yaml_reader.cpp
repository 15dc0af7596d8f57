#include "yaml_reader.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <climits>
#include <cmath>
#include <cstdint>
#include <sstream>

#include <yaml-cpp/anchor.h>
#include <yaml-cpp/eventhandler.h>

#include "mpctune/core/error.hpp"
#include "mpctune/core/text.hpp"

namespace mpctune {
namespace {

int line(const YAML::Node& node) { return node.Mark().line + 1; }

std::string join(const std::vector<std::string>& words) {
  std::string out;
  for (const auto& w : words) out += (out.empty() ? "" : ", ") + w;
  return out;
}

bool is_digit(char c) { return c >= '0' && c <= '9'; }

/// Length of the run of digits starting at text[i].
std::size_t digits_at(const std::string& text, std::size_t i) {
  std::size_t k = i;
  while (k < text.size() && is_digit(text[k])) ++k;
  return k - i;
}

/// [-+]? (digits (. digits?)? | . digits) ([eE] [-+]? digits)?
bool is_decimal(const std::string& text) {
  std::size_t i = (!text.empty() && (text[0] == '-' || text[0] == '+')) ? 1 : 0;
  const std::size_t whole = digits_at(text, i);
  i += whole;
  std::size_t fraction = 0;
  if (i < text.size() && text[i] == '.') {
    fraction = digits_at(text, i + 1);
    i += 1 + fraction;
  }
  if (whole == 0 && fraction == 0) return false;
  if (i < text.size() && (text[i] == 'e' || text[i] == 'E')) {
    ++i;
    if (i < text.size() && (text[i] == '-' || text[i] == '+')) ++i;
    const std::size_t exponent = digits_at(text, i);
    if (exponent == 0) return false;
    i += exponent;
  }
  return i == text.size();
}

/// [-+]? digits
bool is_whole(const std::string& text) {
  const std::size_t i = (!text.empty() && (text[0] == '-' || text[0] == '+')) ? 1 : 0;
  const std::size_t n = digits_at(text, i);
  return n > 0 && i + n == text.size();
}

/// A leading zero followed by more digits, as in 010 (octal in YAML 1.1).
bool has_leading_zero(const std::string& text) {
  const std::size_t i = (!text.empty() && (text[0] == '-' || text[0] == '+')) ? 1 : 0;
  return text.size() > i + 1 && text[i] == '0' && is_digit(text[i + 1]);
}

/// Rough lexer for what makes yaml-cpp slow or deep, run before it sees the text: an upper
/// bound on the nesting depth (two levels per indentation step, two per leading "- ", "? " or
/// ": " indicator that opens a compact nesting, one per open flow bracket), the number of
/// anchors and aliases, and of keys and list entries. Quoted text, comments and block scalars
/// are skipped as YAML reads them, and where the lexer cannot tell it errs towards counting;
/// yaml-cpp's own depth guard stays behind it.
void check_limits(const std::string& text, const std::string& file) {
  if (text.size() > kMaxConfigBytes) {
    throw Error(ErrorKind::kInvalidInput, "the file is larger than " + std::to_string(kMaxConfigBytes) +
                                              " bytes; expected a config of a few kilobytes")
        .at(file, 0);
  }
  const auto fail = [&](int line_number, const std::string& what) {
    throw Error(ErrorKind::kInvalidInput, what).at(file, line_number);
  };
  std::vector<std::size_t> indents;         // open block indentations, increasing
  int flow = 0;                             // open [ and {
  char quote = 0;                           // ' or " while inside a quoted scalar
  std::optional<std::size_t> block_scalar;  // indentation of the line that opened | or >
  int block_depth = 0;                      // of the last line read in block context, with its indicators
  int aliases = 0;
  int items = 0;  // keys and list entries
  std::size_t begin = 0;
  for (int number = 1; begin <= text.size(); ++number) {
    std::size_t end = text.find('\n', begin);
    if (end == std::string::npos) end = text.size();
    const std::string_view line(text.data() + begin, end - begin);
    begin = end + 1;
    std::size_t i = line.find_first_not_of(' ');
    if (i == std::string_view::npos) continue;  // blank
    if (block_scalar) {
      if (i > *block_scalar) continue;  // content of a | or > scalar
      block_scalar.reset();
    }
    if (quote == 0 && flow == 0) {
      if (line[i] == '#') continue;
      while (!indents.empty() && indents.back() > i) indents.pop_back();
      if (indents.empty() || indents.back() < i) indents.push_back(i);
      block_depth = 2 * static_cast<int>(indents.size());
    }
    const std::size_t indent = i;
    const bool block_line = quote == 0 && flow == 0;
    std::optional<std::size_t> first_node;  // column of the first token that is not "- " or "? "
    std::size_t last_token = i;             // column where the last token outside quotes began
    std::size_t content_end = line.size();  // before a comment
    bool token_start = true;                // after white space: where a comment may begin
    bool node_start = quote == 0;           // where a node, a quote, an anchor or an alias may begin
    bool after_node = false;                // right after a quoted scalar or a [ ] or { } that ended
    bool in_property = false;               // inside an anchor, alias or tag (from last_token), which a comma ends
    for (; i < line.size(); ++i) {
      const char ch = line[i];
      if (quote == '\'') {
        if (ch == '\'' && i + 1 < line.size() && line[i + 1] == '\'') {
          ++i;
        } else if (ch == '\'') {
          quote = 0;
          after_node = true;
        }
        continue;
      }
      if (quote == '"') {
        if (ch == '\\') {
          ++i;
        } else if (ch == '"') {
          quote = 0;
          after_node = true;
        }
        continue;
      }
      if (ch == ' ' || ch == '\t') {
        token_start = true;
        if (in_property && line[last_token] != '*') node_start = true;  // an anchor or tag precedes its node
        in_property = false;
        continue;
      }
      if (ch == '#' && token_start) {  // a comment
        content_end = i;
        break;
      }
      // yaml-cpp 0.7 loops forever, allocating, on a comma it reads as a flow entry outside
      // any flow collection at the top of a document (",", "[1],", "\"x\",", "!t,"): refuse
      // every comma outside [ ] and { } where a node may start or that ends a node, an
      // anchor, an alias or a tag; no config value needs one. (parse() also stops at two
      // documents.)
      if (node_start) in_property = ch == '&' || ch == '*' || ch == '!';
      if (ch == ',' && flow == 0 && (node_start || after_node || in_property)) {
        fail(number,
             "YAML syntax error: a ',' outside [ ] or { }; expected commas only between "
             "the items of a [ ] list or a { } mapping");
      }
      const bool indicator_space = i + 1 == line.size() || line[i + 1] == ' ' || line[i + 1] == '\t';
      const bool value_indicator = ch == ':' && (indicator_space || after_node || (flow > 0 && node_start));
      const bool entry_indicator = (ch == '-' || ch == '?') && indicator_space && node_start && flow == 0;
      after_node = false;
      if (token_start) last_token = i;
      if (!first_node && !entry_indicator && !value_indicator) first_node = i;
      bool next_node_start = false;
      if (entry_indicator || value_indicator) {
        if (flow == 0 && (entry_indicator || !first_node)) block_depth += 2;  // compact nesting
        ++items;
        next_node_start = true;
      } else if (node_start && (ch == '\'' || ch == '"') &&
                 (!block_line || first_node != i || line.find(ch, i + 1) != std::string_view::npos)) {
        // A quote at the start of a block line opens a scalar only when it closes on that line
        // (a quoted key); otherwise the line may continue a plain scalar, which may hold quotes.
        quote = ch;
      } else if ((ch == '[' || ch == '{') && (node_start || flow > 0)) {
        ++flow;
        next_node_start = true;
      } else if ((ch == ']' || ch == '}') && flow > 0) {
        --flow;
        after_node = true;
      } else if (ch == ',' && flow > 0) {
        ++items;
        next_node_start = true;
      } else if (node_start && (ch == '*' || ch == '&')) {
        ++aliases;
      }
      node_start = next_node_start;
      token_start = ch == ',' || ch == '[' || ch == '{';
      if (block_depth + flow > kMaxNestingDepth) {
        fail(number, "the YAML nesting is deeper than " + std::to_string(kMaxNestingDepth) +
                         " levels; expected a config a few levels deep (plant: A: [[...]])");
      }
      if (aliases > kMaxAnchorsAndAliases) {
        fail(number, "the file uses more than " + std::to_string(kMaxAnchorsAndAliases) +
                         " YAML anchors and aliases (& and *); expected a config that spells out its values");
      }
      if (items > kMaxYamlItems) {
        fail(number, "the file holds more than " + std::to_string(kMaxYamlItems) +
                         " YAML items (keys and list entries); expected a config of a few hundred");
      }
    }
    // A block scalar header (|, >, |-, >+2, ...) ends the line: its content is every following
    // line indented more than the node that holds it.
    const std::string_view tail = line.substr(last_token, content_end - last_token);
    const std::size_t tail_end = tail.find_last_not_of(" \t") + 1;
    if (quote == 0 && flow == 0 && tail_end > 0 && (tail[0] == '|' || tail[0] == '>') && tail_end <= 3 &&
        tail.substr(1, tail_end - 1).find_first_not_of("+-123456789") == std::string_view::npos) {
      block_scalar = (first_node && *first_node != last_token) ? *first_node : indent;
    }
  }
}

/// Records where each document starts and ignores everything else.
struct DocumentStarts : YAML::EventHandler {
  std::vector<YAML::Mark> marks;
  void OnDocumentStart(const YAML::Mark& mark) override { marks.push_back(mark); }
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark&, YAML::anchor_t) override {}
  void OnAlias(const YAML::Mark&, YAML::anchor_t) override {}
  void OnScalar(const YAML::Mark&, const std::string&, YAML::anchor_t, const std::string&) override {}
  void OnSequenceStart(const YAML::Mark&, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {}
  void OnSequenceEnd() override {}
  void OnMapStart(const YAML::Mark&, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {}
  void OnMapEnd() override {}
};

}  // namespace

std::optional<long long> parse_whole(const std::string& text, long long lowest, long long highest, std::string* why) {
  *why = "";
  if (!is_whole(text)) return std::nullopt;
  if (has_leading_zero(text)) {
    *why = " (a leading zero: YAML 1.1 reads it as octal)";
    return std::nullopt;
  }
  const char* begin = text.c_str() + (text[0] == '+' ? 1 : 0);
  long long value = 0;
  const auto result = std::from_chars(begin, text.c_str() + text.size(), value);
  if (result.ec != std::errc() || value < lowest || value > highest) {
    *why = result.ec != std::errc() ? (text[0] == '-' ? " (too small)" : " (too large)")
           : value > highest        ? " (too large)"
                                    : " (too small)";
    return std::nullopt;
  }
  return value;
}

std::optional<double> parse_decimal(const std::string& text, std::string* why) {
  std::string lower = text;
  std::transform(lower.begin(), lower.end(), lower.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (!is_decimal(text)) {
    if (lower.find("nan") != std::string::npos || lower.find("inf") != std::string::npos) {
      *why = " (not finite)";
    } else if (lower.find("0x") != std::string::npos || lower.find("0o") != std::string::npos) {
      *why = " (hexadecimal or octal)";
    } else {
      *why = "";
    }
    return std::nullopt;
  }
  if (has_leading_zero(text)) {
    *why = " (a leading zero: YAML 1.1 reads it as octal)";
    return std::nullopt;
  }
  const char* begin = text.c_str() + (text[0] == '+' ? 1 : 0);
  double value = 0.0;
  const auto result = std::from_chars(begin, text.c_str() + text.size(), value);
  if (result.ec != std::errc() || result.ptr != text.c_str() + text.size() || !std::isfinite(value)) {
    *why = " (outside the range of a double)";
    return std::nullopt;
  }
  return value;
}

std::string describe(const YAML::Node& node) {
  if (!node.IsDefined()) return "nothing (the key is missing)";
  if (node.IsNull()) return "nothing (null)";
  if (node.IsSequence()) return "a list";
  if (node.IsMap()) return "a mapping";
  return quoted(node.Scalar());
}

namespace {

/// True when some line begins with a document marker ("---" or "...", then a blank or the
/// end of the line): without one the stream is a single document (YAML 1.2, section 9.2),
/// so there is no second one to look for.
bool has_document_marker(const std::string& text) {
  for (std::size_t at = 0; at < text.size();) {
    if (text.compare(at, 3, "---") == 0 || text.compare(at, 3, "...") == 0) {
      if (at + 3 == text.size() || std::string_view(" \t\r\n").find(text[at + 3]) != std::string_view::npos) {
        return true;
      }
    }
    const std::size_t newline = text.find('\n', at);
    if (newline == std::string::npos) break;
    at = newline + 1;
  }
  return false;
}

/// Where a second YAML document of `text` starts, if there is one. Counted with a parser of our
/// own, stopping at two: yaml-cpp 0.7's LoadAll can loop forever on a stray token between
/// documents, returning empty ones without end. This second pass over the text took as long as
/// the Load itself; it runs only where a second document can begin. Throws YAML::Exception.
std::optional<YAML::Mark> second_document(const std::string& text) {
  if (!has_document_marker(text)) return std::nullopt;
  std::istringstream in(text);
  YAML::Parser parser(in);
  DocumentStarts starts;
  while (starts.marks.size() < 2 && parser.HandleNextDocument(starts)) {
  }
  if (starts.marks.size() > 1) return starts.marks[1];
  return std::nullopt;
}

}  // namespace

YAML::Node YamlReader::parse(const std::string& text) {
  check_limits(text, file());
  YAML::Node root;
  std::optional<YAML::Mark> second;  // where a second document starts, if there is one
  try {
    root = YAML::Load(text);
    second = second_document(text);
  } catch (const YAML::Exception& e) {
    throw Error(ErrorKind::kInvalidInput, "YAML syntax error: " + e.msg).at(file(), e.mark.line + 1);
  }
  if (!root.IsDefined() || root.IsNull()) {
    throw Error(ErrorKind::kInvalidInput,
                "the file holds no configuration; expected a mapping with name, plant and spec")
        .at(file(), 1);
  }
  if (second) {
    throw Error(ErrorKind::kInvalidInput,
                "the file holds a second YAML document here; expected exactly one (remove the extra '---')")
        .at(file(), second->line + 1);
  }
  return root;
}

void YamlReader::record(const std::string& path, const YAML::Node& node) { source_.record(path, line(node)); }

void YamlReader::fail(const YAML::Node& node, const std::string& path, const std::string& value,
                      const std::string& expected) const {
  const Error e(ErrorKind::kInvalidInput, path, value, expected);
  if (source_.overridden(path)) throw e.at(kOverrideSource, 0);
  throw e.at(file(), node.IsDefined() ? line(node) : line_of(path));
}

void YamlReader::apply(YAML::Node& root, const Override& o) {
  const auto refuse = [&](const std::string& value, const std::string& expected) {
    throw Error(ErrorKind::kInvalidInput, o.key, value, expected).at(kOverrideSource, 0);
  };
  YAML::Node value;
  try {
    check_limits(o.value, kOverrideSource);
    value = YAML::Load(o.value);
    if (second_document(o.value)) {
      refuse(quoted(o.value) + " (a second YAML document)", "one YAML value such as 0.2, [0.5, 0.1] or ipopt");
    }
  } catch (const YAML::Exception& e) {
    refuse(quoted(o.value) + " (YAML syntax error: " + e.msg + ")", "a YAML value such as 0.2, [0.5, 0.1] or ipopt");
  }
  YAML::Node at;
  at.reset(root);
  std::string path;
  for (std::size_t begin = 0; begin <= o.key.size();) {
    const std::size_t dot = std::min(o.key.find('.', begin), o.key.size());
    const std::string segment = o.key.substr(begin, dot - begin);
    const std::size_t bracket = segment.find('[');
    const std::string name = segment.substr(0, bracket);
    if (name.empty()) refuse(quoted(o.key), "a key path such as spec.overshoot or plant.A[0][1]");
    path += (path.empty() ? "" : ".") + name;
    if (at.IsDefined() && !at.IsNull() && !at.IsMap())
      refuse(quoted(o.key), path.substr(0, path.rfind('.')) + " to be a mapping");
    YAML::Node next = at[name];
    at.reset(next);
    for (std::size_t i = bracket; i != std::string::npos && i < segment.size();) {
      const std::size_t close = segment.find(']', i);
      const std::string index = close == std::string::npos ? "" : segment.substr(i + 1, close - i - 1);
      std::string why;
      const std::optional<long long> k = at.IsSequence() && at.size() > 0
                                             ? parse_whole(index, 0, static_cast<long long>(at.size()) - 1, &why)
                                             : std::nullopt;
      if (!k || index[0] == '+' || index[0] == '-') {
        refuse(quoted(o.key), "[i] only after a list of the file, with 0 <= i < its length");
      }
      path += "[" + index + "]";
      YAML::Node element = at[static_cast<std::size_t>(*k)];
      at.reset(element);
      i = close + 1 < segment.size() && segment[close + 1] == '[' ? close + 1 : std::string::npos;
      if (i == std::string::npos && close + 1 != segment.size())
        refuse(quoted(o.key), "a key path such as spec.overshoot or plant.A[0][1]");
    }
    begin = dot + 1;
  }
  at = value;  // assigns through the reference: the file's value is replaced
  source_.record_override(o.key);
}

void YamlReader::fail_at(const std::string& path, const std::string& value, const std::string& expected) const {
  const Error e(ErrorKind::kInvalidInput, path, value, expected);
  if (source_.overridden(path)) throw e.at(kOverrideSource, 0);
  throw e.at(file(), line_of(path));
}

int SourceMap::line_of(std::string path) const {
  while (!path.empty()) {
    const auto it = lines_.find(path);
    if (it != lines_.end()) return it->second;
    const auto cut = path.find_last_of(".[ ");
    if (cut == std::string::npos) break;
    path.resize(cut);
  }
  return lines_.count("") ? lines_.at("") : 1;
}

bool key_path_within(const std::string& path, const std::string& key) {
  return path.rfind(key, 0) == 0 && (path.size() == key.size() || path[key.size()] == '.' || path[key.size()] == '[');
}

bool SourceMap::overridden(const std::string& path) const {
  return std::any_of(overrides_.begin(), overrides_.end(),
                     [&](const std::string& key) { return key_path_within(path, key); });
}

std::optional<int> SourceMap::recorded(const std::string& path) const {
  const auto it = lines_.find(path);
  return it == lines_.end() ? std::nullopt : std::optional<int>(it->second);
}

void YamlReader::expect_mapping(const YAML::Node& node, const std::string& path,
                                std::initializer_list<const char*> allowed) {
  const std::string shown = path.empty() ? "the top level" : path;
  if (!node.IsMap()) {
    fail(node, shown, describe(node), "a mapping of keys (" + join({allowed.begin(), allowed.end()}) + ")");
  }
  record(path, node);
  std::vector<std::string> seen;
  for (const auto& entry : node) {
    const YAML::Node& key = entry.first;
    const std::string where = path.empty() ? "" : path + ".";
    if (!key.IsScalar()) fail(key, shown, "a key that is " + describe(key), "plain key names");
    const std::string name = key.Scalar();
    if (std::find(seen.begin(), seen.end(), name) != seen.end()) {
      fail(key, where + name,
           "a second " + quoted(name) + " (first at line " + std::to_string(*source_.recorded(where + name)) + ")",
           "each key once (YAML parsers keep only one of duplicate keys)");
    }
    seen.push_back(name);
    if (std::find_if(allowed.begin(), allowed.end(), [&](const char* a) { return name == a; }) == allowed.end()) {
      const std::optional<std::string> near = closest_name(name, {allowed.begin(), allowed.end()});
      const std::string hint = near ? " (did you mean '" + *near + "'?)" : "";
      // A huge key is shown cut, like any value (quoted).
      fail(key, where + (name.size() <= 40 ? name : quoted(name)), "an unknown key" + hint,
           "one of " + join({allowed.begin(), allowed.end()}) + " in " + shown);
    }
    record(where + name, key);
  }
}

YAML::Node YamlReader::child(const YAML::Node& map, const char* key) {
  for (const auto& entry : map) {
    if (entry.first.Scalar() == key) return entry.second;
  }
  return YAML::Node(YAML::NodeType::Undefined);
}

bool YamlReader::has(const YAML::Node& map, const char* key) { return child(map, key).IsDefined(); }

std::string YamlReader::scalar_text(const YAML::Node& node, const std::string& path, const char* what) {
  if (!node.IsDefined()) fail(node, path, "nothing (the key is missing)", what);
  if (!node.IsScalar()) fail(node, path, describe(node), what);
  if (node.Tag() != "?") {
    fail(node, path,
         quoted(node.Scalar()) + " (" +
             (node.Tag() == "!" ? std::string("quoted, so a string") : "tagged " + node.Tag()) + ")",
         what);
  }
  record(path, node);
  return node.Scalar();
}

double YamlReader::number(const YAML::Node& node, const std::string& path) {
  const std::string text = scalar_text(node, path, kDecimalExpected);
  std::string why;
  const std::optional<double> value = parse_decimal(text, &why);
  if (!value) fail(node, path, quoted(text) + why, kDecimalExpected);
  return *value;
}

long long YamlReader::whole(const YAML::Node& node, const std::string& path, const char* what, long long lowest,
                            long long highest) {
  const std::string text = scalar_text(node, path, what);
  std::string why;
  const std::optional<long long> value = parse_whole(text, lowest, highest, &why);
  if (!value) fail(node, path, quoted(text) + why, what);
  return *value;
}

int YamlReader::integer(const YAML::Node& node, const std::string& path) {
  return static_cast<int>(whole(node, path, "a whole number such as 6", INT_MIN, INT_MAX));
}

std::uint32_t YamlReader::uint32(const YAML::Node& node, const std::string& path) {
  return static_cast<std::uint32_t>(whole(node, path, "a whole number in [0, 4294967295]", 0, UINT32_MAX));
}

bool YamlReader::boolean(const YAML::Node& node, const std::string& path) {
  const char* what = "true or false";
  const std::string text = scalar_text(node, path, what);
  if (text == "true") return true;
  if (text == "false") return false;
  fail(node, path, quoted(text), what);
}

std::string YamlReader::string(const YAML::Node& node, const std::string& path) {
  const char* what = "a string";
  if (!node.IsDefined()) fail(node, path, "nothing (the key is missing)", what);
  if (!node.IsScalar()) fail(node, path, describe(node), what);
  record(path, node);
  return node.Scalar();
}

void YamlReader::expect_sequence(const YAML::Node& node, const std::string& path) {
  if (!node.IsDefined()) fail(node, path, "nothing (the key is missing)", "a list");
  if (!node.IsSequence()) fail(node, path, describe(node), "a list");
  record(path, node);
  for (std::size_t i = 0; i < node.size(); ++i) record(path + "[" + std::to_string(i) + "]", node[i]);
}

std::vector<double> YamlReader::number_list(const YAML::Node& node, const std::string& path) {
  expect_sequence(node, path);
  std::vector<double> values;
  for (std::size_t i = 0; i < node.size(); ++i) {
    values.push_back(number(node[i], path + "[" + std::to_string(i) + "]"));
  }
  return values;
}

}  // namespace mpctune
