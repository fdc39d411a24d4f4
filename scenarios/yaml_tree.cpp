#include "scenarios/yaml_tree.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>
#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/yaml.h>

#include <cerrno>
#include <cstring>
#include <sstream>
#include <unordered_map>

namespace railcosim::scenarios {
namespace {

SourceMark mark_of(const YAML::Mark& m, const SourceFile& file) {
  return SourceMark{file, m.line + 1, m.column + 1};
}

const char* const kOneLevelTooDeep = "nesting deeper than 64 levels";
static_assert(kMaxYamlDepth == 64, "update kOneLevelTooDeep and docs/scenarios.md");

std::string hex_byte(unsigned char c) {
  const char* digits = "0123456789abcdef";
  return std::string("0x") + digits[c >> 4] + digits[c & 15];
}

// NUL, other C0 control bytes (TAB, LF and CR are text) and DEL, and invalid UTF-8 (truncated,
// overlong, surrogates, above U+10FFFF), at the first bad byte; columns count bytes as yaml-cpp's do.
void check_bytes(const std::string& text, const std::string& file) {
  int line = 1, column = 1;
  const auto* p = reinterpret_cast<const unsigned char*>(text.data());
  const std::size_t n = text.size();
  for (std::size_t i = 0; i < n;) {
    const unsigned char c = p[i];
    if (c < 0x80) {
      if (c == '\n') {
        ++line;
        column = 1;
        ++i;
        continue;
      }
      if ((c < 0x20 && c != '\t' && c != '\r') || c == 0x7f) {
        throw ValidationError(SourceMark{file, line, column},
                              c == 0 ? std::string("NUL byte (0x00) in the file") : "control byte " + hex_byte(c) + " in the file",
                              "expected text (UTF-8) without control bytes");
      }
      ++i;
      ++column;
      continue;
    }
    std::size_t len = 0;
    unsigned char lo = 0x80, hi = 0xbf;  // the valid range of the second byte
    if (c >= 0xc2 && c <= 0xdf) {
      len = 2;
    } else if (c >= 0xe0 && c <= 0xef) {
      len = 3;
      if (c == 0xe0) lo = 0xa0;  // overlong
      if (c == 0xed) hi = 0x9f;  // surrogates
    } else if (c >= 0xf0 && c <= 0xf4) {
      len = 4;
      if (c == 0xf0) lo = 0x90;  // overlong
      if (c == 0xf4) hi = 0x8f;  // above U+10FFFF
    }
    bool ok = len > 0 && i + len <= n && p[i + 1] >= lo && p[i + 1] <= hi;
    for (std::size_t k = 2; ok && k < len; ++k) ok = p[i + k] >= 0x80 && p[i + k] <= 0xbf;
    if (!ok) {
      throw ValidationError(SourceMark{file, line, column}, "invalid UTF-8 (byte " + hex_byte(c) + ")",
                            "expected text encoded as UTF-8");
    }
    i += len;
    column += static_cast<int>(len);
  }
}

const std::string kTagStr = "tag:yaml.org,2002:str";

// Explicit tags: !!str makes a scalar text (like quotes: never a number); the other core-schema
// tags of the node's own kind are allowed and change nothing; any other tag is refused.
void check_tag(const std::string& tag, YamlNode::Kind kind, const SourceMark& at) {
  if (tag.empty() || tag == "?" || tag == "!") return;
  const std::string core = "tag:yaml.org,2002:";
  if (tag.rfind(core, 0) == 0) {
    const std::string name = tag.substr(core.size());
    const bool fits = kind == YamlNode::Kind::scalar
                          ? (name == "str" || name == "int" || name == "float" || name == "bool")
                          : kind == YamlNode::Kind::sequence ? name == "seq" : name == "map";
    if (fits) return;
    throw ValidationError(at, "YAML tag '!!" + name + "' on " + to_string(kind),
                          "expected no tag (or !!str to make a value text)");
  }
  throw ValidationError(at, "unsupported YAML tag '" + tag + "'", "expected no tag (or !!str to make a value text)");
}

// Builds the YamlNode tree straight from yaml-cpp's parse events (no YAML::Node graph: a tenth of
// the memory), counting nodes and nesting as they come so that a file past the limits stops at
// the first node too many, before it costs memory or stack.
class TreeBuilder : public YAML::EventHandler {
 public:
  explicit TreeBuilder(SourceFile file) : file_(std::move(file)) {}

  YamlNode take_root() { return std::move(root_); }

  void OnDocumentStart(const YAML::Mark& mark) override {
    if (++documents_ > 1) {
      throw ValidationError(mark_of(mark, file_), "a second YAML document starts here",
                            "expected one document per scenario file (remove the '---' line)");
    }
  }
  void OnDocumentEnd() override {}

  void OnNull(const YAML::Mark& mark, YAML::anchor_t anchor) override {
    YamlNode n;
    n.mark = mark_of(mark, file_);
    finish_leaf(std::move(n), anchor);
  }

  void OnScalar(const YAML::Mark& mark, const std::string& tag, YAML::anchor_t anchor, const std::string& value) override {
    YamlNode n;
    n.kind = YamlNode::Kind::scalar;
    n.mark = mark_of(mark, file_);
    check_tag(tag, n.kind, n.mark);
    n.scalar = value;
    n.quoted = tag == "!" || tag == kTagStr;
    finish_leaf(std::move(n), anchor);
  }

  void OnAlias(const YAML::Mark& mark, YAML::anchor_t anchor) override {
    const SourceMark at = mark_of(mark, file_);
    const auto it = anchors_.find(anchor);
    if (it == anchors_.end()) {
      throw ValidationError(at, "an alias to a node that contains it", "expected an alias after its anchor's node");
    }
    const Anchored& a = it->second;
    // Checked before copying: an alias bomb stops here, having copied at most kMaxYamlAliasNodes.
    if (alias_nodes_ + a.nodes > kMaxYamlAliasNodes || nodes_ + a.nodes > kMaxYamlNodes) {
      throw ValidationError(at,
                            "the aliases expand to more than " + std::to_string(kMaxYamlAliasNodes) +
                                " nodes (a YAML alias bomb?)",
                            "expected aliases that copy at most " + std::to_string(kMaxYamlAliasNodes) +
                                " nodes in all (and at most " + std::to_string(kMaxYamlNodes) + " nodes in the file)");
    }
    if (stack_.size() + a.height > kMaxYamlDepth) throw ValidationError(at, kOneLevelTooDeep, depth_expected());
    nodes_ += a.nodes;
    alias_nodes_ += a.nodes;
    YamlNode copy = a.node;
    copy.mark = at;
    place(std::move(copy), a.height);
  }

  void OnSequenceStart(const YAML::Mark& mark, const std::string& tag, YAML::anchor_t anchor, YAML::EmitterStyle::value) override {
    open(mark, tag, anchor, YamlNode::Kind::sequence);
  }
  void OnSequenceEnd() override { close(); }
  void OnMapStart(const YAML::Mark& mark, const std::string& tag, YAML::anchor_t anchor, YAML::EmitterStyle::value) override {
    open(mark, tag, anchor, YamlNode::Kind::map);
  }
  void OnMapEnd() override { close(); }

 private:
  struct Frame {
    YamlNode node;
    YAML::anchor_t anchor = 0;
    std::size_t nodes_before = 0;  // nodes_ when the collection opened
    std::size_t height = 1;        // levels of this collection so far
    bool expect_key = true;        // maps: the next node is a key
    std::unordered_map<std::string, std::size_t> index;  // maps: key -> position (duplicates)
  };
  struct Anchored {
    YamlNode node;
    std::size_t nodes = 0;
    std::size_t height = 0;
  };

  static std::string depth_expected() {
    return "expected at most " + std::to_string(kMaxYamlDepth) + " nested lists or mappings";
  }

  void count(const SourceMark& at) {
    if (++nodes_ > kMaxYamlNodes) {
      throw ValidationError(at, "the file has more than " + std::to_string(kMaxYamlNodes) + " nodes",
                            "expected a scenario of at most " + std::to_string(kMaxYamlNodes) +
                                " nodes (list items, keys and values)");
    }
  }

  void finish_leaf(YamlNode n, YAML::anchor_t anchor) {
    count(n.mark);
    if (anchor) anchors_[anchor] = Anchored{n, 1, 0};
    place(std::move(n), 0);
  }

  void open(const YAML::Mark& mark, const std::string& tag, YAML::anchor_t anchor, YamlNode::Kind kind) {
    Frame f;
    f.node.kind = kind;
    f.node.mark = mark_of(mark, file_);
    count(f.node.mark);
    if (stack_.size() >= kMaxYamlDepth) throw ValidationError(f.node.mark, kOneLevelTooDeep, depth_expected());
    check_tag(tag, kind, f.node.mark);
    f.anchor = anchor;
    f.nodes_before = nodes_ - 1;
    stack_.push_back(std::move(f));
  }

  void close() {
    Frame f = std::move(stack_.back());
    stack_.pop_back();
    // Exact sizes: the tree of a large scenario is ~30 times its text (issue 12, scale), and
    // lists grown by doubling hold up to twice their nodes.
    f.node.items.shrink_to_fit();
    f.node.keys.shrink_to_fit();
    f.node.key_marks.shrink_to_fit();
    f.node.values.shrink_to_fit();
    if (f.anchor) anchors_[f.anchor] = Anchored{f.node, nodes_ - f.nodes_before, f.height};
    place(std::move(f.node), f.height);
  }

  // Puts a finished node (`height` levels of collections) into the open collection, or makes it the root.
  void place(YamlNode n, std::size_t height) {
    if (stack_.empty()) {
      root_ = std::move(n);
      return;
    }
    Frame& parent = stack_.back();
    parent.height = std::max(parent.height, height + 1);
    YamlNode& p = parent.node;
    if (p.kind == YamlNode::Kind::sequence) {
      p.items.push_back(std::move(n));
      return;
    }
    if (parent.expect_key) {
      if (n.kind != YamlNode::Kind::scalar) {
        throw ValidationError(n.mark, "a mapping key must be plain text", "expected a key such as 'duration'");
      }
      const auto [it, inserted] = parent.index.emplace(n.scalar, p.keys.size());
      if (!inserted) {
        const SourceMark& first = p.key_marks[it->second];
        throw ValidationError(n.mark,
                              "duplicate key '" + n.scalar + "' (first given at line " + std::to_string(first.line) +
                                  ", column " + std::to_string(first.column) + ")",
                              "expected each key at most once in a mapping");
      }
      p.keys.push_back(std::move(n.scalar));
      p.key_marks.push_back(std::move(n.mark));
      parent.expect_key = false;
      return;
    }
    // A key without a value ("key:") has no mark of its own: use the key's.
    if (n.kind == YamlNode::Kind::null && n.mark.line <= 0) n.mark = p.key_marks.back();
    p.values.push_back(std::move(n));
    parent.expect_key = true;
  }

  const SourceFile file_;  // shared by every mark
  YamlNode root_;
  std::vector<Frame> stack_;
  std::unordered_map<YAML::anchor_t, Anchored> anchors_;
  std::size_t nodes_ = 0;
  std::size_t alias_nodes_ = 0;  // nodes copied by aliases
  int documents_ = 0;
};

const char* file_type_name(mode_t mode) {
  if (S_ISDIR(mode)) return "a directory";
  if (S_ISCHR(mode)) return "a character device";
  if (S_ISBLK(mode)) return "a block device";
  if (S_ISFIFO(mode)) return "a FIFO (named pipe)";
  if (S_ISSOCK(mode)) return "a socket";
  return "not a regular file";
}

// Closes a descriptor on every path out.
struct Fd {
  int fd;
  ~Fd() {
    if (fd >= 0) ::close(fd);
  }
};

}  // namespace

const char* to_string(YamlNode::Kind kind) {
  switch (kind) {
    case YamlNode::Kind::null: return "empty";
    case YamlNode::Kind::scalar: return "a scalar";
    case YamlNode::Kind::sequence: return "a list";
    case YamlNode::Kind::map: return "a mapping";
  }
  return "?";
}

const YamlNode* YamlNode::find(std::string_view key) const {
  for (std::size_t i = 0; i < keys.size(); ++i) {
    if (keys[i] == key) return &values[i];
  }
  return nullptr;
}

YamlNode* YamlNode::find(std::string_view key) {
  return const_cast<YamlNode*>(static_cast<const YamlNode*>(this)->find(key));
}

void YamlNode::erase(std::string_view key) {
  for (std::size_t i = 0; i < keys.size(); ++i) {
    if (keys[i] == key) {
      keys.erase(keys.begin() + static_cast<std::ptrdiff_t>(i));
      key_marks.erase(key_marks.begin() + static_cast<std::ptrdiff_t>(i));
      values.erase(values.begin() + static_cast<std::ptrdiff_t>(i));
      return;
    }
  }
}

YamlNode parse_yaml(const std::string& text, const std::string& file) {
  if (text.size() > kMaxYamlFileBytes) {
    throw ValidationError(SourceMark{file, 1, 1},
                          "the text is " + std::to_string(text.size()) + " bytes, over the limit of " +
                              std::to_string(kMaxYamlFileBytes) + " bytes (16 MiB)",
                          "expected a scenario file of at most 16 MiB");
  }
  check_bytes(text, file);
  std::istringstream in(text);
  TreeBuilder builder(file);
  try {
    YAML::Parser parser(in);
    while (parser.HandleNextDocument(builder)) {
    }
  } catch (const YAML::Exception& e) {
    throw ValidationError(mark_of(e.mark, file), "YAML syntax: " + e.msg,
                          "expected well-formed YAML (indent with spaces, 'key: value')");
  }
  YamlNode out = builder.take_root();
  if (out.kind == YamlNode::Kind::null) out.mark = SourceMark{file, 1, 1};
  return out;
}

std::string read_yaml_file(const std::string& path, const SourceMark& at, const std::string& subject,
                           const std::string& detail) {
  const std::string expected = "expected a regular file (.yaml)";
  struct stat st{};
  if (::stat(path.c_str(), &st) != 0) {
    const int err = errno;
    throw ValidationError(at, subject + (err == ENOENT ? " does not exist" : " cannot be read (" + std::string(std::strerror(err)) + ")") + detail, expected);
  }
  if (!S_ISREG(st.st_mode)) {
    throw ValidationError(at, subject + " is " + file_type_name(st.st_mode) + ", not a scenario file" + detail, expected);
  }
  // O_NONBLOCK: if the path was swapped for a FIFO since stat(), open() must not wait for a writer.
  Fd fd{::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC | O_NOCTTY)};
  if (fd.fd < 0 || ::fstat(fd.fd, &st) != 0) {
    throw ValidationError(at, subject + " cannot be read (" + std::string(std::strerror(errno)) + ")" + detail, expected);
  }
  if (!S_ISREG(st.st_mode)) {
    throw ValidationError(at, subject + " is " + file_type_name(st.st_mode) + ", not a scenario file" + detail, expected);
  }
  const auto too_big = [&](std::uint64_t bytes) {
    return ValidationError(at,
                           "the file is " + std::to_string(bytes) + " bytes, over the limit of " +
                               std::to_string(kMaxYamlFileBytes) + " bytes (16 MiB)" + detail,
                           "expected a scenario file of at most 16 MiB");
  };
  if (static_cast<std::uint64_t>(st.st_size) > kMaxYamlFileBytes) throw too_big(static_cast<std::uint64_t>(st.st_size));
  std::string text;
  text.resize(static_cast<std::size_t>(st.st_size) + 1);
  std::size_t used = 0;
  for (;;) {
    if (used == text.size()) {
      if (used > kMaxYamlFileBytes) throw too_big(used);  // grew while being read
      text.resize(std::min<std::size_t>(text.size() * 2 + 4096, kMaxYamlFileBytes + 1));
    }
    const ssize_t got = ::read(fd.fd, text.data() + used, text.size() - used);
    if (got < 0) {
      if (errno == EINTR) continue;
      throw ValidationError(at, subject + " cannot be read (" + std::string(std::strerror(errno)) + ")" + detail, expected);
    }
    if (got == 0) break;
    used += static_cast<std::size_t>(got);
  }
  if (used > kMaxYamlFileBytes) throw too_big(used);
  text.resize(used);
  return text;
}

YamlNode parse_yaml_file(const std::string& path) {
  return parse_yaml(read_yaml_file(path, SourceMark{path, 1, 1}, "'" + path + "'"), path);
}

YamlNode merge_yaml(YamlNode base, const YamlNode& over) {
  if (base.kind != YamlNode::Kind::map || over.kind != YamlNode::Kind::map) return over;
  for (std::size_t i = 0; i < over.keys.size(); ++i) {
    if (YamlNode* existing = base.find(over.keys[i])) {
      *existing = merge_yaml(std::move(*existing), over.values[i]);
      for (std::size_t k = 0; k < base.keys.size(); ++k) {
        if (base.keys[k] == over.keys[i]) base.key_marks[k] = over.key_marks[i];
      }
    } else {
      base.keys.push_back(over.keys[i]);
      base.key_marks.push_back(over.key_marks[i]);
      base.values.push_back(over.values[i]);
    }
  }
  base.mark = over.mark;
  return base;
}

}  // namespace railcosim::scenarios
