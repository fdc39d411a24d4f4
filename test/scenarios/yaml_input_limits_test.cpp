// Only a bounded, well-formed scenario file is read (issue 10): a regular file (never a
// directory, device, FIFO or socket, for the scenario path and for `base:`), at most
// kMaxYamlFileBytes, one YAML document, valid UTF-8 without NUL, nesting at most kMaxYamlDepth
// levels, at most kMaxYamlNodes nodes counting alias expansions, and explicit tags kept (`!!str`
// is text). Each refusal is one line file:line:col: error: ... at the offending byte.
#include <gtest/gtest.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/un.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "scenarios/scenario_loader.h"
#include "scenarios/validation_error.h"
#include "scenarios/yaml_tree.h"

namespace railcosim::scenarios {
namespace {

namespace fs = std::filesystem;

const std::string kMinimal =
    "simulation:\n"
    "  duration: 10\n"
    "trains:\n"
    "  leader: {position: 24000, velocity: 60}\n"
    "  followers:\n"
    "    - {position: 16000, velocity: 55}\n";

class TempDir {
 public:
  TempDir() {
    path_ = fs::temp_directory_path() / ("railcosim-limits-" + std::to_string(::getpid()) + "-" +
                                         ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(path_);
    fs::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  std::string file(const std::string& name, const std::string& text) const {
    const std::string p = (path_ / name).string();
    std::ofstream(p, std::ios::binary) << text;
    return p;
  }
  std::string path(const std::string& name) const { return (path_ / name).string(); }

 private:
  fs::path path_;
};

std::string load_error(const std::string& path) {
  try {
    load_scenario(path);
  } catch (const ValidationError& e) {
    return e.what();
  }
  return "(no error)";
}

std::string parse_error(const std::string& text) {
  try {
    parse_yaml(text, "bad.yaml");
  } catch (const ValidationError& e) {
    return e.what();
  }
  return "(no error)";
}

std::string text_error(const std::string& text) {
  try {
    load_scenario_text(text, "bad.yaml");
  } catch (const ValidationError& e) {
    return e.what();
  }
  return "(no error)";
}

// ---- only regular files --------------------------------------------------------------------

TEST(YamlInputLimits, ADirectoryAsTheScenarioIsNamedADirectory) {
  TempDir dir;
  fs::create_directories(dir.path("sub.yaml"));
  const std::string p = dir.path("sub.yaml");
  EXPECT_EQ(load_error(p), p + ":1:1: error: '" + p + "' is a directory, not a scenario file; expected a regular file (.yaml)");
}

TEST(YamlInputLimits, ACharacterDeviceAsTheScenarioIsRefusedWithoutReadingIt) {
  for (const std::string dev : {"/dev/zero", "/dev/urandom"}) {
    EXPECT_EQ(load_error(dev), dev + ":1:1: error: '" + dev + "' is a character device, not a scenario file; expected a regular file (.yaml)");
  }
}

TEST(YamlInputLimits, AFifoAsTheScenarioIsRefusedWithoutBlocking) {
  TempDir dir;
  const std::string p = dir.path("fifo.yaml");
  ASSERT_EQ(::mkfifo(p.c_str(), 0600), 0);
  EXPECT_EQ(load_error(p), p + ":1:1: error: '" + p + "' is a FIFO (named pipe), not a scenario file; expected a regular file (.yaml)");
}

TEST(YamlInputLimits, ASocketAsTheScenarioIsNamedASocket) {
  TempDir dir;
  const std::string p = dir.path("s.yaml");
  const int fd = ::socket(AF_UNIX, SOCK_STREAM, 0);
  ASSERT_GE(fd, 0);
  sockaddr_un addr{};
  addr.sun_family = AF_UNIX;
  ASSERT_LT(p.size(), sizeof(addr.sun_path));
  p.copy(addr.sun_path, p.size());
  ASSERT_EQ(::bind(fd, reinterpret_cast<sockaddr*>(&addr), sizeof(addr)), 0);
  EXPECT_EQ(load_error(p), p + ":1:1: error: '" + p + "' is a socket, not a scenario file; expected a regular file (.yaml)");
  ::close(fd);
}

TEST(YamlInputLimits, AMissingScenarioSaysItDoesNotExist) {
  TempDir dir;
  const std::string p = dir.path("nowhere.yaml");
  EXPECT_EQ(load_error(p), p + ":1:1: error: '" + p + "' does not exist; expected a regular file (.yaml)");
}

TEST(YamlInputLimits, ADirectoryAsBaseIsNamedADirectoryAtTheBaseKey) {
  TempDir dir;
  fs::create_directories(dir.path("common"));
  const std::string p = dir.file("child.yaml", "base: common\n");
  EXPECT_EQ(load_error(p), p + ":1:7: error: base file 'common' is a directory, not a scenario file (looked for " +
                               dir.path("common") + "); expected a regular file (.yaml)");
}

TEST(YamlInputLimits, ADeviceAsBaseIsNamedADevice) {
  TempDir dir;
  const std::string p = dir.file("child.yaml", "base: /dev/zero\n");
  EXPECT_EQ(load_error(p), p + ":1:7: error: base file '/dev/zero' is a character device, not a scenario file "
                               "(looked for /dev/zero); expected a regular file (.yaml)");
}

TEST(YamlInputLimits, AFifoAsBaseIsRefusedWithoutBlocking) {
  TempDir dir;
  ASSERT_EQ(::mkfifo(dir.path("pipe.yaml").c_str(), 0600), 0);
  const std::string p = dir.file("child.yaml", "base: pipe.yaml\n");
  EXPECT_EQ(load_error(p), p + ":1:7: error: base file 'pipe.yaml' is a FIFO (named pipe), not a scenario file (looked for " +
                               dir.path("pipe.yaml") + "); expected a regular file (.yaml)");
}

// ---- size -----------------------------------------------------------------------------------

TEST(YamlInputLimits, AFileOverTheSizeLimitIsRefusedBeforeItIsRead) {
  TempDir dir;
  const std::string p = dir.path("big.yaml");
  {
    std::ofstream out(p, std::ios::binary);
    out << "simulation: {duration: 1}\nx: [";
  }
  fs::resize_file(p, 50'000'000);  // 50 MB (sparse): must not be read, let alone parsed
  EXPECT_EQ(load_error(p), p + ":1:1: error: the file is 50000000 bytes, over the limit of 16777216 bytes (16 MiB); "
                               "expected a scenario file of at most 16 MiB");
}

TEST(YamlInputLimits, AFileJustUnderTheSizeLimitIsRead) {
  constexpr std::size_t kMaxYamlFileBytes = 16u << 20;  // the documented limit
  TempDir dir;
  std::string text = kMinimal + "description: \"";
  text += std::string(kMaxYamlFileBytes - text.size() - 2, 'a') + "\"\n";
  ASSERT_EQ(text.size(), kMaxYamlFileBytes);
  EXPECT_EQ(load_scenario(dir.file("edge.yaml", text)).description.size(), kMaxYamlFileBytes - kMinimal.size() - 16);
}

// ---- one document ----------------------------------------------------------------------------

TEST(YamlInputLimits, ASecondDocumentIsRefusedAtItsStart) {
  EXPECT_EQ(parse_error(kMinimal + "---\nsimulation: {duration: 5}\n"),
            "bad.yaml:7:1: error: a second YAML document starts here; expected one document per scenario file "
            "(remove the '---' line)");
}

TEST(YamlInputLimits, ASecondDocumentIsRefusedEvenWhenItIsNotValidYaml) {
  EXPECT_EQ(text_error(kMinimal + "---\n"),
            "bad.yaml:7:1: error: a second YAML document starts here; expected one document per scenario file "
            "(remove the '---' line)");
  const std::string e = text_error(kMinimal + "--- \n]]] {{ : :\n");
  EXPECT_NE(e.find("bad.yaml:7:"), std::string::npos) << e;
}

TEST(YamlInputLimits, AnExplicitStartOfTheOnlyDocumentIsFine) {
  EXPECT_EQ(load_scenario_text("---\n" + kMinimal + "...\n", "ok.yaml").followers.size(), 1u);
}

// ---- bytes -----------------------------------------------------------------------------------

TEST(YamlInputLimits, ANulByteIsRefusedAtItsPosition) {
  EXPECT_EQ(parse_error("name: ab\n" + std::string("x: a") + '\0' + "b\n"),
            "bad.yaml:2:5: error: NUL byte (0x00) in the file; expected text (UTF-8) without control bytes");
}

TEST(YamlInputLimits, InvalidUtf8IsRefusedAtTheFirstBadByte) {
  EXPECT_EQ(parse_error("name: \"caf\xc3\xa9\"\ndescription: \"x\xff\"\n"),
            "bad.yaml:2:16: error: invalid UTF-8 (byte 0xff); expected text encoded as UTF-8");
  // truncated sequence, overlong encoding, surrogate
  EXPECT_EQ(parse_error("name: \xe2\x82\n"), "bad.yaml:1:7: error: invalid UTF-8 (byte 0xe2); expected text encoded as UTF-8");
  EXPECT_EQ(parse_error("name: \xc0\xaf\n"), "bad.yaml:1:7: error: invalid UTF-8 (byte 0xc0); expected text encoded as UTF-8");
  EXPECT_EQ(parse_error("name: \xed\xa0\x80\n"), "bad.yaml:1:7: error: invalid UTF-8 (byte 0xed); expected text encoded as UTF-8");
}

TEST(YamlInputLimits, ValidUtf8AndABomAreAccepted) {
  const Scenario s = load_scenario_text("\xef\xbb\xbfname: \"Zug \xc3\xbc\xe2\x82\xac\xf0\x9f\x9a\x84\"\n" + kMinimal, "ok.yaml");
  EXPECT_EQ(s.name, "Zug \xc3\xbc\xe2\x82\xac\xf0\x9f\x9a\x84");
}

TEST(YamlInputLimits, AControlByteIsRefused) {
  EXPECT_EQ(parse_error("name: a\x07z\n"),
            "bad.yaml:1:8: error: control byte 0x07 in the file; expected text (UTF-8) without control bytes");
}

// ---- nesting and aliases --------------------------------------------------------------------

TEST(YamlInputLimits, DeepFlowNestingIsRefusedAtTheFirstLevelTooDeep) {
  // The root mapping is level 1: the 64th '[' opens level 65.
  std::string closed = "x: ";
  closed.append(100, '[').append(100, ']').append("\n");
  EXPECT_EQ(parse_error(closed),
            "bad.yaml:1:67: error: nesting deeper than 64 levels; expected at most 64 nested lists or mappings");
  // 100000 unclosed '[' would overflow a recursive parser's stack (yaml-cpp opens a mapping and a
  // list per unclosed '[', so level 65 is reached at the 33rd).
  std::string open = "x: ";
  open.append(100000, '[');
  EXPECT_EQ(parse_error(open),
            "bad.yaml:1:36: error: nesting deeper than 64 levels; expected at most 64 nested lists or mappings");
}

TEST(YamlInputLimits, DeepBlockNestingIsRefused) {
  std::string text;
  for (int i = 0; i < 100; ++i) text += std::string(static_cast<std::size_t>(i), ' ') + "k:\n";
  EXPECT_EQ(parse_error(text), "bad.yaml:65:65: error: nesting deeper than 64 levels; expected at most 64 nested lists or mappings");
}

TEST(YamlInputLimits, SixtyFourLevelsAreAccepted) {
  EXPECT_NO_THROW(parse_yaml("x: " + std::string(63, '[') + std::string(63, ']') + "\n", "ok.yaml"));
}

// Not timed (speed is for benchmarks): a return of the unbounded reads or expansions below would
// hang the test until CTest's timeout, and the fuzz targets' 10 s timeout catches them too.
TEST(YamlInputLimits, AnAliasBombIsRefusedAtTheAlias) {
  // "billion laughs": 10 levels of 10 aliases each = 10^10 nodes once expanded.
  std::string text = "a0: &a0 [lol, lol, lol, lol, lol, lol, lol, lol, lol, lol]\n";
  for (int i = 1; i <= 9; ++i) {
    const std::string prev = "*a" + std::to_string(i - 1);
    text.append("a").append(std::to_string(i)).append(": &a").append(std::to_string(i)).append(" [");
    for (int k = 0; k < 10; ++k) text.append(k ? ", " : "").append(prev);
    text += "]\n";
  }
  // a1..a4 copy 10 x 11, 10 x 111, 10 x 1111 nodes (12330), then the 8th alias of a4 (11111
  // nodes each) passes 100000.
  EXPECT_EQ(parse_error(text), "bad.yaml:5:45: error: the aliases expand to more than 100000 nodes (a YAML alias bomb?); "
                               "expected aliases that copy at most 100000 nodes in all (and at most 500000 nodes in the file)");
}

TEST(YamlInputLimits, AModestAliasIsExpanded) {
  const YamlNode root = parse_yaml("v: &v {mass: 500}\nw: *v\n", "ok.yaml");
  ASSERT_EQ(root.find("w")->kind, YamlNode::Kind::map);
  EXPECT_EQ(root.find("w")->find("mass")->scalar, "500");
}

TEST(YamlInputLimits, TooManyNodesAreRefused) {
  std::string text = "x: [";
  for (int i = 0; i < 500001; ++i) text += "1,";
  text += "]\n";
  const std::string e = parse_error(text);
  EXPECT_NE(e.find("error: the file has more than 500000 nodes; expected a scenario of at most 500000 nodes"), std::string::npos) << e;
}

// (It took over 20 s before the duplicate check became linear; the cost is not timed here:
// a timed unit test fails on a slow or sanitized build, and the fuzz target's 10 s timeout
// catches a quadratic return.)
TEST(YamlInputLimits, ADuplicateKeyInALargeMappingIsFoundAtItsLine) {
  std::string text;
  for (int i = 0; i < 100000; ++i) {
    text += 'k';
    text += std::to_string(i);
    text += ": 1\n";
  }
  text += "k7: 2\n";
  EXPECT_EQ(parse_error(text).substr(0, 57), "bad.yaml:100001:1: error: duplicate key 'k7' (first given");
}

// ---- tags ------------------------------------------------------------------------------------

TEST(YamlInputLimits, AStrTaggedNumberIsTextNotANumber) {
  const YamlNode root = parse_yaml("a: !!str 100\nb: 100\n", "ok.yaml");
  EXPECT_TRUE(root.find("a")->quoted);
  EXPECT_FALSE(root.find("b")->quoted);
  const std::string e = text_error("simulation:\n  duration: !!str 100\n");
  EXPECT_EQ(e.substr(0, e.find(';')), "bad.yaml:2:13: error: simulation.duration = '100' is not a number") << e;
}

TEST(YamlInputLimits, AnUnknownTagIsRefused) {
  EXPECT_EQ(parse_error("a: !custom 3\n"),
            "bad.yaml:1:4: error: unsupported YAML tag '!custom'; expected no tag (or !!str to make a value text)");
}

}  // namespace
}  // namespace railcosim::scenarios
