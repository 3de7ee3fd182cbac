#include "config/config_reader.h"

#include <yaml-cpp/depthguard.h>
#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/parser.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "config/internal/yaml_node.h"

namespace slung {

int EditDistance(const std::string& a, const std::string& b) {
  std::vector<int> row(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) row[j] = static_cast<int>(j);
  for (size_t i = 1; i <= a.size(); ++i) {
    int diagonal = row[0];
    row[0] = static_cast<int>(i);
    for (size_t j = 1; j <= b.size(); ++j) {
      const int up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] != b[j - 1])});
      diagonal = up;
    }
  }
  return row[b.size()];
}

std::string NearestMatch(const std::string& word, const std::vector<std::string>& candidates) {
  std::string best;
  int best_distance = std::numeric_limits<int>::max();
  for (const auto& c : candidates) {
    const int d = EditDistance(word, c);
    if (d < best_distance) {
      best_distance = d;
      best = c;
    }
  }
  const int limit = std::max(2, static_cast<int>(word.size()) / 2);
  return best_distance <= limit ? best : "";
}

std::string_view ChildName(std::string_view path, std::string_view section) {
  if (!section.empty()) {
    if (path.size() <= section.size() || path.compare(0, section.size(), section) != 0 ||
        path[section.size()] != '.') {
      return {};
    }
    path.remove_prefix(section.size() + 1);
  }
  return path.substr(0, path.find('.'));
}

namespace {

// Nesting deeper, or trees larger (aliases expanded: "billion laughs"), than any format of
// slung needs are refused before anything is read.
constexpr int kMaxDepth = 32;
constexpr long kMaxNodes = 1000000;

// 1-based line of byte `offset` of `text`.
long LineAt(const std::string& text, size_t offset) {
  return 1 + std::count(text.begin(), text.begin() + static_cast<long>(offset), '\n');
}

// Records where each document starts; the events themselves are not needed.
class DocumentStarts final : public YAML::EventHandler {
 public:
  std::vector<YAML::Mark> starts;
  void OnDocumentStart(const YAML::Mark& mark) override { starts.push_back(mark); }
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark&, YAML::anchor_t) override {}
  void OnAlias(const YAML::Mark&, YAML::anchor_t) override {}
  void OnScalar(const YAML::Mark&, const std::string&, YAML::anchor_t,
                const std::string&) override {}
  void OnSequenceStart(const YAML::Mark&, const std::string&, YAML::anchor_t,
                       YAML::EmitterStyle::value) override {}
  void OnSequenceEnd() override {}
  void OnMapStart(const YAML::Mark&, const std::string&, YAML::anchor_t,
                  YAML::EmitterStyle::value) override {}
  void OnMapEnd() override {}
};

// The number of YAML documents in `text`, from yaml-cpp's event parser (no tree is built).
// yaml-cpp 0.7's LoadAll loops forever, adding empty documents, on a ',' where a block node
// should start (",", "\"x\","): its parser returns a document without consuming the token.
// Two documents starting at the same place are that case, reported as malformed YAML.
size_t CountDocuments(const std::string& text, const std::string& source) {
  std::istringstream in(text);
  YAML::Parser parser(in);
  DocumentStarts handler;
  while (parser.HandleNextDocument(handler)) {
    const size_t n = handler.starts.size();
    if (n >= 2 && handler.starts[n - 1].pos == handler.starts[n - 2].pos) {
      const YAML::Mark& m = handler.starts.back();
      throw ConfigError(source + ": malformed YAML at line " + std::to_string(m.line + 1) +
                        ", column " + std::to_string(m.column + 1) +
                        ": unexpected ',' (or another token that cannot start a value)");
    }
  }
  return handler.starts.size();
}

std::string LineOf(const YAML::Node& n) {
  return n.Mark().line >= 0 ? "line " + std::to_string(n.Mark().line + 1) : "a line";
}

// Every mapping key a plain scalar, no key twice in one mapping, bounded nesting: yaml-cpp
// accepts all three, and its first-match lookup would silently take the first of two keys.
void CheckTree(const YAML::Node& node, const std::string& source, int depth, long* nodes) {
  if (++*nodes > kMaxNodes) {
    throw ConfigError(source + ": more than " + std::to_string(kMaxNodes) +
                      " YAML nodes (aliases expanded); not a configuration file");
  }
  if (depth > kMaxDepth) {
    throw ConfigError(source + ": " + LineOf(node) + ": nesting deeper than " +
                      std::to_string(kMaxDepth) + " levels");
  }
  if (node.IsSequence()) {
    for (const YAML::Node& child : node) CheckTree(child, source, depth + 1, nodes);
    return;
  }
  if (!node.IsMap()) return;
  std::map<std::string, YAML::Node> seen;
  for (const auto& entry : node) {
    const YAML::Node& key = entry.first;
    if (!key.IsScalar()) {
      throw ConfigError(source + ": " + LineOf(key) + ": expected a plain name as key, got " +
                        (key.IsSequence() ? "a list"
                         : key.IsMap()    ? "a mapping"
                                          : "nothing"));
    }
    const std::string& name = key.Scalar();
    const bool printable = !ConfigReader::HasControlCharacter(name);
    if (name.size() > ConfigReader::kMaxKeyLength || !printable) {
      throw ConfigError(
          source + ": " + LineOf(key) + ": expected a key name of at most " +
          std::to_string(ConfigReader::kMaxKeyLength) + " printable characters, got " +
          (printable ? std::to_string(name.size()) + " characters" : "a control character"));
    }
    const auto [first, inserted] = seen.emplace(name, key);
    if (!inserted) {
      throw ConfigError(source + ": " + LineOf(key) + ": key '" + key.Scalar() +
                        "' given twice in one mapping (first at " + LineOf(first->second) + ")");
    }
    CheckTree(entry.second, source, depth + 1, nodes);
  }
}

}  // namespace

// Overlong forms, surrogates and code points above U+10FFFF count as malformed.
size_t InvalidUtf8(const std::string& text) {
  const auto* b = reinterpret_cast<const unsigned char*>(text.data());
  const size_t n = text.size();
  for (size_t i = 0; i < n;) {
    const unsigned c = b[i];
    int extra = 0;
    unsigned min = 0, code = 0;
    if (c < 0x80) {
      ++i;
      continue;
    } else if ((c & 0xE0) == 0xC0) {
      extra = 1, min = 0x80, code = c & 0x1F;
    } else if ((c & 0xF0) == 0xE0) {
      extra = 2, min = 0x800, code = c & 0x0F;
    } else if ((c & 0xF8) == 0xF0) {
      extra = 3, min = 0x10000, code = c & 0x07;
    } else {
      return i;
    }
    for (int k = 1; k <= extra; ++k) {
      if (i + k >= n || (b[i + k] & 0xC0) != 0x80) return i;
      code = (code << 6) | (b[i + k] & 0x3F);
    }
    if (code < min || code > 0x10FFFF || (code >= 0xD800 && code <= 0xDFFF)) return i;
    i += extra + 1;
  }
  return std::string::npos;
}

void CheckUtf8(const std::string& text, const std::string& source) {
  const size_t bad = InvalidUtf8(text);
  if (bad == std::string::npos) return;
  throw ConfigError(source + ": line " + std::to_string(LineAt(text, bad)) +
                    ": invalid UTF-8 (byte " + std::to_string(bad + 1) +
                    "); save the file as UTF-8");
}

std::string ConfigReader::ReadText(const std::string& path, const std::string& what) {
  std::error_code error;
  if (std::filesystem::is_directory(path, error)) {
    throw ConfigError(path + ": is a directory; expected " + what + " (a YAML file)");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ConfigError(path + ": cannot open " + what + " (missing or unreadable)");
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

bool ConfigReader::HasControlCharacter(const std::string& name) {
  return std::any_of(name.begin(), name.end(),
                     [](char c) { return static_cast<unsigned char>(c) < 0x20 || c == 0x7f; });
}

ConfigReader ConfigReader::Load(const std::string& path, const std::string& what) {
  return Parse(ReadText(path, what), path);
}

ConfigReader ConfigReader::Parse(const std::string& text, const std::string& source) {
  CheckUtf8(text, source);
  YAML::Node node;
  try {
    const size_t documents = CountDocuments(text, source);
    if (documents > 1) {
      throw ConfigError(source + ": expected one YAML document, found " +
                        std::to_string(documents) + " (separated by ---)");
    }
    if (documents == 1) node = YAML::Load(text);  // one document: Load parses just it
  } catch (const YAML::DeepRecursion& e) {        // yaml-cpp's own guard, before ours (CheckTree)
    throw ConfigError(source + ": line " + std::to_string(e.mark.line + 1) +
                      ": nesting deeper than " + std::to_string(kMaxDepth) + " levels");
  } catch (const YAML::Exception& e) {
    throw ConfigError(source + ": malformed YAML at line " + std::to_string(e.mark.line + 1) +
                      ", column " + std::to_string(e.mark.column + 1) + ": " + e.msg);
  }
  long nodes = 0;
  CheckTree(node, source, 0, &nodes);
  if (node.IsNull()) node = YAML::Node(YAML::NodeType::Map);
  if (!node.IsMap()) throw ConfigError(source + ": expected a YAML mapping at the top level");
  return MakeConfigReader(node, source, "");
}

ConfigReader::ConfigReader(std::shared_ptr<const Node> node, std::string source, std::string prefix)
    : node_(std::move(node)), source_(std::move(source)), prefix_(std::move(prefix)) {}

std::string ConfigReader::KeyPath(const std::string& key) const {
  return prefix_.empty() ? key : prefix_ + "." + key;
}

void ConfigReader::Fail(const std::string& key, const std::string& message) const {
  throw ConfigError(source_ + ": key '" + KeyPath(key) + "': " + message);
}

void ConfigReader::ExpectKeys(const std::vector<std::string>& allowed) const {
  for (const std::string& key : Keys()) {
    if (std::find(allowed.begin(), allowed.end(), key) != allowed.end()) continue;
    std::string message = "unknown key";
    const std::string nearest = NearestMatch(key, allowed);
    if (!nearest.empty()) message += "; did you mean '" + KeyPath(nearest) + "'?";
    std::string valid;
    for (const auto& a : allowed) valid += (valid.empty() ? "" : ", ") + a;
    message += " (valid keys here: " + valid + ")";
    Fail(key, message);
  }
}

bool ConfigReader::Has(const std::string& key) const {
  return static_cast<bool>(YamlAt(*this, key));
}

std::vector<std::string> ConfigReader::Keys() const {
  std::vector<std::string> keys;
  for (const auto& entry : node_->yaml) keys.push_back(entry.first.as<std::string>());
  return keys;
}

std::string ConfigReader::ScalarText(const std::string& key) const {
  const YAML::Node n = YamlAt(*this, key);
  return n && n.IsScalar() ? n.Scalar() : "";
}

void ConfigReader::Require(const std::string& key, const std::string& expected) const {
  if (!Has(key)) Fail(key, "missing (expected " + expected + ")");
}

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

std::string Describe(const YAML::Node& n) {
  if (n.IsScalar()) return "'" + n.Scalar() + "'";
  if (n.IsSequence()) return "a list";
  if (n.IsMap()) return "a mapping";
  return "nothing";
}

std::string Num(double x) {
  std::ostringstream s;
  s << x;
  return s.str();
}

std::string Range(double min, double max, const std::string& unit) {
  std::ostringstream s;
  const std::string u = unit.empty() ? "" : " " + unit;
  if (std::isinf(min) && std::isinf(max)) {
    s << "a finite number" << (unit.empty() ? "" : " (" + unit + ")");
  } else if (std::isinf(max)) {
    s << "a finite number >= " << min << u;
  } else if (std::isinf(min)) {
    s << "a finite number <= " << max << u;
  } else {
    s << "a number in [" << min << ", " << max << "]" << u;
  }
  return s.str();
}

}  // namespace

double ConfigReader::GetDouble(const std::string& key, double fallback, double min, double max,
                               const std::string& unit) const {
  const YAML::Node n = YamlAt(*this, key);
  if (!n) return fallback;
  double value = 0.0;
  if (!n.IsScalar() || !YAML::convert<double>::decode(n, value)) {
    Fail(key, "expected " + Range(min, max, unit) + ", got " + Describe(n));
  }
  if (!std::isfinite(value) || value < min || value > max) {
    Fail(key, "expected " + Range(min, max, unit) + ", got " + n.Scalar());
  }
  return value;
}

double ConfigReader::GetPositive(const std::string& key, double fallback,
                                 const std::string& unit) const {
  const YAML::Node n = YamlAt(*this, key);
  if (!n) return fallback;
  double value = 0.0;
  const bool parsed = n.IsScalar() && YAML::convert<double>::decode(n, value);
  if (!parsed || !std::isfinite(value) || !(value > 0.0)) {
    Fail(key, "expected a positive finite number" + (unit.empty() ? "" : " (" + unit + ")") +
                  ", got " + Describe(n));
  }
  return value;
}

int ConfigReader::GetInt(const std::string& key, int fallback, int min, int max) const {
  const YAML::Node n = YamlAt(*this, key);
  if (!n) return fallback;
  int value = 0;
  if (!n.IsScalar() || !YAML::convert<int>::decode(n, value) || value < min || value > max) {
    Fail(key, "expected an integer in [" + std::to_string(min) + ", " + std::to_string(max) +
                  "], got " + Describe(n));
  }
  return value;
}

bool ConfigReader::GetBool(const std::string& key, bool fallback) const {
  const YAML::Node n = YamlAt(*this, key);
  if (!n) return fallback;
  bool value = false;
  if (!n.IsScalar() || !YAML::convert<bool>::decode(n, value)) {
    Fail(key, "expected true or false, got " + Describe(n));
  }
  return value;
}

std::string ConfigReader::GetString(const std::string& key, const std::string& fallback) const {
  const YAML::Node n = YamlAt(*this, key);
  if (!n) return fallback;
  if (!n.IsScalar()) Fail(key, "expected a string, got " + Describe(n));
  return n.Scalar();
}

std::string ConfigReader::GetChoice(const std::string& key, const std::string& fallback,
                                    const std::vector<std::string>& choices) const {
  const std::string value = GetString(key, fallback);
  if (std::find(choices.begin(), choices.end(), value) != choices.end()) return value;
  std::string list;
  for (const auto& c : choices) list += (list.empty() ? "" : ", ") + c;
  std::string message = "expected one of " + list + ", got '" + value + "'";
  const std::string nearest = NearestMatch(value, choices);
  if (!nearest.empty()) message += "; did you mean '" + nearest + "'?";
  Fail(key, message);
}

Eigen::VectorXd ConfigReader::GetVector(const std::string& key, const Eigen::VectorXd& fallback,
                                        double min) const {
  const YAML::Node n = YamlAt(*this, key);
  if (!n) return fallback;
  const std::string bound = std::isinf(min) ? "" : " >= " + Num(min);
  const std::string expected =
      "expected a list of " + std::to_string(fallback.size()) + " finite numbers" + bound;
  if (!n.IsSequence() || static_cast<int>(n.size()) != fallback.size()) {
    Fail(key, expected + ", got " + Describe(n) +
                  (n.IsSequence() ? " of " + std::to_string(n.size()) : ""));
  }
  Eigen::VectorXd v(fallback.size());
  for (int i = 0; i < v.size(); ++i) {
    double x = 0.0;
    const std::string entry = key + "[" + std::to_string(i) + "]";
    if (!n[i].IsScalar() || !YAML::convert<double>::decode(n[i], x)) {
      Fail(entry, "expected " + Range(min, kInf, "") + ", got " + Describe(n[i]));
    }
    if (!std::isfinite(x) || x < min) {
      Fail(entry, "expected " + Range(min, kInf, "") + ", got " + n[i].Scalar());
    }
    v[i] = x;
  }
  return v;
}

std::vector<double> ConfigReader::GetNumberList(const std::string& key,
                                                const std::vector<double>& fallback, double min,
                                                double max, const std::string& unit) const {
  const YAML::Node n = YamlAt(*this, key);
  if (!n) return fallback;
  const std::string expected =
      "expected a non-empty list of numbers in [" + Num(min) + ", " + Num(max) + "] " + unit;
  if (!n.IsSequence() || n.size() == 0) Fail(key, expected);
  std::vector<double> values;
  for (size_t i = 0; i < n.size(); ++i) {
    double x = 0.0;
    if (!n[i].IsScalar() || !YAML::convert<double>::decode(n[i], x) || !std::isfinite(x) ||
        x < min || x > max) {
      Fail(key, expected + "; entry " + std::to_string(i) + " is " +
                    (n[i].IsScalar() ? "'" + n[i].Scalar() + "'" : std::string("not a number")));
    }
    values.push_back(x);
  }
  return values;
}

std::vector<std::string> ConfigReader::GetStringList(const std::string& key,
                                                     const std::string& what) const {
  const YAML::Node n = YamlAt(*this, key);
  std::vector<std::string> values;
  if (!n) return values;
  if (!n.IsSequence()) Fail(key, "expected a list of " + what);
  for (size_t i = 0; i < n.size(); ++i) {
    if (!n[i].IsScalar()) {
      Fail(key, "expected a list of " + what + "; entry " + std::to_string(i) + " is not one");
    }
    values.push_back(n[i].Scalar());
  }
  return values;
}

ConfigReader ConfigReader::Child(const std::string& key) const {
  YAML::Node n = YamlAt(*this, key);
  if (!n || n.IsNull()) {
    return MakeConfigReader(YAML::Node(YAML::NodeType::Map), source_, KeyPath(key));
  }
  if (!n.IsMap()) Fail(key, "expected a mapping, got " + Describe(n));
  return MakeConfigReader(n, source_, KeyPath(key));
}

std::vector<ConfigReader> ConfigReader::Sequence(const std::string& key) const {
  YAML::Node n = YamlAt(*this, key);
  std::vector<ConfigReader> items;
  if (!n) return items;
  if (!n.IsSequence()) Fail(key, "expected a list, got " + Describe(n));
  for (size_t i = 0; i < n.size(); ++i) {
    const std::string path = KeyPath(key) + "[" + std::to_string(i) + "]";
    if (!n[i].IsMap()) {
      throw ConfigError(source_ + ": key '" + path + "': expected a mapping, got " +
                        Describe(n[i]));
    }
    items.push_back(MakeConfigReader(n[i], source_, path));
  }
  return items;
}

}  // namespace slung
