#include "walkex/common/config/yaml_reader.hpp"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <utility>

namespace walkex::config {

int lineOf(const YAML::Node& n) { return n && n.Mark().line >= 0 ? n.Mark().line + 1 : 0; }

std::string notAFile(const std::string& path) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);
  if (ec || !fs::exists(st) || fs::is_regular_file(st)) return "";
  return fs::is_directory(st) ? "is a folder, not a file"
                              : "is not a regular file (a device, pipe or socket)";
}

std::string readFileText(const std::string& path, std::uintmax_t max_bytes) {
  namespace fs = std::filesystem;
  if (const std::string why = notAFile(path); !why.empty()) throw ConfigError(path, 0, "file", why);
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ConfigError(path, 0, "file", "cannot be opened for reading");
  std::error_code ec;
  const std::uintmax_t size = fs::file_size(path, ec);
  if (!ec && size > max_bytes)
    throw ConfigError(path, 0, "file",
                      "is " + std::to_string(size) + " bytes; at most " +
                          std::to_string(max_bytes) + " are read (" + kFileLimitDoc + ")");
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

namespace {

/// The deepest nesting of flow collections ([…], {…}) in `text`, outside quotes and comments, and
/// the line where it is first reached. yaml-cpp parses nesting by recursion: a few hundred
/// thousand brackets overflow the stack.
std::pair<int, int> flowDepth(const std::string& text) {
  int depth = 0, deepest = 0, line = 1, at = 0;
  char quote = 0, before = ' ';  // `before`: the last character outside quotes
  bool comment = false, escaped = false;
  for (const char c : text) {
    if (c == '\n') ++line, comment = false;
    if (comment) continue;
    if (quote != 0) {
      if (escaped)
        escaped = false;
      else if (quote == '"' && c == '\\')
        escaped = true;
      else if (c == quote)
        quote = 0, before = c;
      continue;
    }
    // A quote opens a quoted scalar only where a scalar starts; inside a plain one (it's) it is
    // a character.
    const bool starts = before == ' ' || before == '\t' || before == '\n' || before == ':' ||
                        before == ',' || before == '[' || before == '{' || before == '-';
    if ((c == '"' || c == '\'') && starts)
      quote = c;
    else if (c == '#' && (before == ' ' || before == '\t' || before == '\n'))
      comment = true;
    else if (c == '[' || c == '{') {
      if (++depth > deepest) deepest = depth, at = line;
    } else if (c == ']' || c == '}') {
      depth = std::max(0, depth - 1);
    }
    before = c;
  }
  return {deepest, at};
}

/// A key given twice in one map: yaml-cpp keeps both and a lookup finds the first, so the second
/// (usually the one meant, at the end of a file) would be ignored without a word. And a key that
/// is not a name.
/// The walk is bounded: an alias can refer to the map it is in (a cycle) or expand itself
/// exponentially ("billion laughs"); the typed readers visit only their fields, this visits all.
struct WalkBudget {
  long nodes = 1'000'000;
  static constexpr int kMaxDepth = 256;
};

void refuseDuplicateKeys(const YAML::Node& node, const std::string& source, const std::string& path,
                         WalkBudget& budget, int depth) {
  if (--budget.nodes < 0 || depth > WalkBudget::kMaxDepth)
    throw ConfigError(source, lineOf(node), path.empty() ? "document" : path,
                      depth > WalkBudget::kMaxDepth
                          ? "nested deeper than 256 levels (an alias inside what it names?)"
                          : "more than 1 000 000 values (aliases expanding themselves?)");
  if (node.IsSequence()) {
    for (std::size_t i = 0; i < node.size(); ++i)
      refuseDuplicateKeys(node[i], source, path + "[" + std::to_string(i) + "]", budget, depth + 1);
    return;
  }
  if (!node.IsMap()) return;
  std::map<std::string, int> seen;
  for (const auto& kv : node) {
    // `? [a, b]: 1` is YAML, but no key of ours is a list or a map (read as a name, yaml-cpp's
    // conversion error escaped naming no file).
    if (!kv.first.IsScalar())
      throw ConfigError(source, lineOf(kv.first), path.empty() ? "document" : path,
                        "a key must be a name, not a list or a map");
    const std::string key = kv.first.Scalar();
    const std::string here = joinPath(path, key);
    if (const auto [it, fresh] = seen.emplace(key, lineOf(kv.first)); !fresh)
      throw ConfigError(source, lineOf(kv.first), here,
                        "given twice (first at line " + std::to_string(it->second) + ")");
    refuseDuplicateKeys(kv.second, source, here, budget, depth + 1);
  }
}

}  // namespace

YAML::Node loadMap(const std::string& text, const std::string& source) {
  if (text.size() > kMaxYamlBytes)
    throw ConfigError(source, 0, "file",
                      "is " + std::to_string(text.size()) + " bytes of YAML; at most " +
                          std::to_string(kMaxYamlBytes) + " are read (" + kFileLimitDoc + ")");
  if (const auto [depth, line] = flowDepth(text); depth > kMaxYamlDepth)
    throw ConfigError(source, line, "YAML",
                      "nested deeper than " + std::to_string(kMaxYamlDepth) + " levels");
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::ParserException& e) {
    throw ConfigError(source, e.mark.line + 1, "YAML", "malformed: " + e.msg);
  }
  if (!root.IsMap()) throw ConfigError(source, lineOf(root), "document", "expected a map");
  WalkBudget budget;
  refuseDuplicateKeys(root, source, "", budget, 0);
  return root;
}

std::string joinPath(const std::string& path, std::string_view key) {
  if (key.empty()) return path;
  return path.empty() ? std::string(key) : path + "." + std::string(key);
}

Override parseOverride(const std::string& assignment, const std::string& what) {
  const std::size_t eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0)
    throw ConfigError(what, 0, assignment, "expected key.path=value");
  return {assignment.substr(0, eq), assignment.substr(eq + 1), assignment};
}

namespace {

/// "--set key=value", or where else it was given.
std::string origin(const Override& o) {
  return o.from + " " + (o.given.empty() ? o.path + "=" + o.value : o.given);
}

}  // namespace

void applyOverrides(YAML::Node root, const std::vector<Override>& overrides,
                    const std::string& source) {
  for (const Override& o : overrides) {
    const std::string where = origin(o) + " (over " + source + ")";
    YAML::Node value;
    try {
      value = YAML::Load(o.value);
    } catch (const YAML::ParserException& e) {
      throw ConfigError(where, 0, o.path, "malformed value: " + e.msg);
    }
    // Split "a.b[2].c" into keys and indices; walk, creating missing map keys.
    std::vector<YAML::Node> chain{root};
    std::string done;
    std::size_t i = 0;
    const std::string& p = o.path;
    while (i < p.size()) {
      YAML::Node here = chain.back();
      if (p[i] == '[') {
        const std::size_t close = p.find(']', i);
        if (close == std::string::npos) throw ConfigError(where, 0, o.path, "expected ']'");
        const std::string index = p.substr(i + 1, close - i - 1);
        if (index.empty() || index.find_first_not_of("0123456789") != std::string::npos)
          throw ConfigError(where, 0, o.path, "expected a list index, got '" + index + "'");
        const std::size_t k = std::stoul(index);
        if (!here.IsSequence() || k >= here.size())
          throw ConfigError(where, 0, done + "[" + index + "]",
                            here.IsSequence() ? "index past the list's " +
                                                    std::to_string(here.size()) + " entries"
                                              : "not a list in the file");
        done += "[" + index + "]";
        chain.push_back(here[k]);
        i = close + 1;
        if (i < p.size() && p[i] == '.') ++i;
        continue;
      }
      const std::size_t end = p.find_first_of(".[", i);
      const std::string key = p.substr(i, end == std::string::npos ? std::string::npos : end - i);
      if (key.empty()) throw ConfigError(where, 0, o.path, "expected a key");
      if (here && !here.IsMap() && !here.IsNull())
        throw ConfigError(where, 0, joinPath(done, key), "its parent is not a map in the file");
      done = joinPath(done, key);
      const bool last = end == std::string::npos;
      if (last) {
        here[key] = value;
        break;
      }
      if (!here[key]) here[key] = YAML::Node(YAML::NodeType::Map);
      chain.push_back(here[key]);
      i = end + (p[end] == '.' ? 1 : 0);
    }
  }
}

YamlReader::YamlReader(const std::string& source, YAML::Node map, std::string path,
                       const std::vector<Override>* overrides)
    : source_(source), overrides_(overrides), map_(std::move(map)), path_(std::move(path)) {
  if (map_ && map_.IsMap()) {
    if (const YAML::Node base = map_["<<"]) {
      if (!base.IsMap()) fail(base, joinPath(path_, "<<"), "expected an alias of a map");
      merged_ = base;
    }
  }
}

YAML::Node YamlReader::lookup(const char* key) const {
  if (!map_) return {};
  if (const YAML::Node own = map_[key]) return own;
  if (merged_) return merged_[key];
  return {};
}

void YamlReader::refuseUnknownKeys() const {
  const auto check = [&](const YAML::Node& map) {
    for (const auto& kv : map) {
      const std::string key = kv.first.as<std::string>();
      if (key == "<<") continue;
      bool known = false;
      for (const char* v : visited_) known = known || key == v;
      if (known) continue;
      std::string list;
      for (const char* v : visited_) list += (list.empty() ? "" : ", ") + std::string(v);
      fail(kv.first, joinPath(path_, key),
           list.empty() ? "unknown key (this map takes none here)"
                        : "unknown key (expected one of: " + list + ")");
    }
  };
  check(map_);
  if (merged_) check(merged_);
}

void YamlReader::fail(const YAML::Node& at, const std::string& path,
                      const std::string& what) const {
  failAt(lineOf(at) > 0 ? lineOf(at) : lineOf(map_), path, what);
}

void YamlReader::failAt(int line, const std::string& path, const std::string& what) const {
  // A value given on the command line has no line in the file: the error names it instead.
  if (overrides_ != nullptr)
    for (const Override& o : *overrides_)
      if (path == o.path || path.rfind(o.path + ".", 0) == 0 || path.rfind(o.path + "[", 0) == 0)
        throw ConfigError(origin(o) + " (over " + source_ + ")", 0, path, what);
  throw ConfigError(source_, line, path, what);
}

int YamlReader::lineOfKey(std::string_view key) const {
  // A dotted key ("map.resolution") is looked up map by map, as deep as the file goes.
  int line = lineOf(map_);
  YAML::Node n;
  bool first = true;
  while (!key.empty()) {
    const std::size_t dot = key.find('.');
    const std::string part(key.substr(0, dot));
    const YAML::Node& parent = n;  // const: a lookup must not add the key
    YAML::Node next = first ? lookup(part.c_str()) : (parent.IsMap() ? parent[part] : YAML::Node());
    first = false;
    // (A key the file does not have: its map's line. Assigning an invalid node to `n` would
    // throw: Node::operator= assigns into the node it refers to.)
    if (!next) break;
    n.reset(next);
    if (lineOf(n) > 0) line = lineOf(n);
    key = dot == std::string_view::npos ? std::string_view() : key.substr(dot + 1);
  }
  return line;
}

std::string YamlReader::joinWords(std::span<const char* const> words) {
  std::string s;
  for (const char* w : words) s += (s.empty() ? "" : ", ") + std::string(w);
  return s;
}

double YamlReader::number(const YAML::Node& n, const std::string& path, const Bounds& b,
                          bool whole) const {
  const char* kind = whole ? "a whole number" : "a number";
  if (!n.IsScalar()) fail(n, path, std::string("expected ") + kind);
  double v = 0.0;
  try {
    v = n.as<double>();
  } catch (const YAML::Exception&) {
    fail(n, path, std::string("expected ") + kind + ", got '" + n.Scalar() + "'");
  }
  if (!std::isfinite(v)) fail(n, path, "expected a finite number, got " + n.Scalar());
  if (v < b.lo || v > b.hi || (b.lo_open && v == b.lo))
    fail(n, path,
         std::string("expected ") + kind + rangePhrase(b.lo, b.hi, b.lo_open) + ", got " +
             n.Scalar());
  if (whole && v != std::floor(v)) fail(n, path, "expected a whole number, got " + n.Scalar());
  return v;
}

std::string YamlReader::word(const YAML::Node& n, const std::string& path, const Bounds& b) const {
  if (!n.IsScalar())
    fail(n, path, b.words.empty() ? "expected a word" : "expected one of " + joinWords(b.words));
  const std::string w = n.Scalar();
  if (b.words.empty()) return w;
  for (const char* allowed : b.words)
    if (w == allowed) return w;
  fail(n, path, "expected one of " + joinWords(b.words) + ", got '" + w + "'");
}

bool YamlReader::boolean(const YAML::Node& n, const std::string& path) const {
  try {
    if (n.IsScalar()) return n.as<bool>();
  } catch (const YAML::Exception&) {
  }
  fail(n, path,
       "expected true or false, got '" +
           (n.IsScalar() ? n.Scalar() : std::string("a map or list")) + "'");
}

void YamlReader::StructValidation::fail(std::string_view key, const std::string& what) const {
  reader_.failAt(reader_.lineOfKey(key), joinPath(reader_.path_, key), what);
}

}  // namespace walkex::config
