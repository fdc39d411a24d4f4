// The key file (live/key_ring.h): refused when group or others can read it, every syntax error
// named with file:line:column, and a generated ring saved with mode 0600 and read back equal.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <cctype>
#include <filesystem>
#include <fstream>
#include <string>

#include "live/key_ring.h"
#include "temp_dir.h"

namespace railcosim::live {
namespace {
namespace fs = std::filesystem;
using testing::TempDir;


std::string write(const fs::path& p, const std::string& text, int mode) {
  std::ofstream(p) << text;
  ::chmod(p.c_str(), static_cast<mode_t>(mode));
  return p.string();
}

std::string message_of(const std::string& path) {
  try {
    KeyRing::load(path);
  } catch (const KeyFileError& e) {
    return e.what();
  }
  return "";
}

const std::string kHex = std::string(64, 'a');

TEST(KeyRing, AGeneratedRingIsSavedPrivateAndReadsBackEqual) {
  const TempDir d("railcosim-keys-");
  const KeyRing ring = KeyRing::generate({0, 1, 2, rbc_endpoint(0), external_endpoint(2)});
  const std::string path = (d / "live.keys").string();
  ring.save(path);
  struct stat st {};
  ASSERT_EQ(::stat(path.c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 0777, 0600u);
  const KeyRing back = KeyRing::load(path);
  ASSERT_EQ(back.endpoints(), ring.endpoints());
  for (EndpointId id : ring.endpoints()) EXPECT_EQ(*back.find(id), *ring.find(id)) << endpoint_name(id);
  EXPECT_NE(*ring.find(0), *ring.find(1));  // independent random keys
  EXPECT_THROW(ring.save(path), KeyFileError);  // never replaces a file
}

TEST(KeyRing, AFileOthersCanReadIsRefused) {
  const TempDir d("railcosim-keys-");
  const std::string p = write(d / "k", "leader " + kHex + "\n", 0644);
  const std::string m = message_of(p);
  EXPECT_NE(m.find("accessible by group or others (mode 0644)"), std::string::npos) << m;
  EXPECT_NE(m.find("chmod 600"), std::string::npos) << m;
  EXPECT_EQ(message_of(write(d / "g", "leader " + kHex + "\n", 0640)).find("mode 0640") != std::string::npos, true);
  EXPECT_EQ(message_of(write(d / "ok", "leader " + kHex + "\n", 0600)), "");
}

TEST(KeyRing, SyntaxErrorsNameLineAndColumn) {
  const TempDir d("railcosim-keys-");
  auto check = [&](const std::string& text, const std::string& where, const std::string& what) {
    const std::string m = message_of(write(d / "k", text, 0600));
    EXPECT_NE(m.find(where), std::string::npos) << m;
    EXPECT_NE(m.find(what), std::string::npos) << m;
  };
  check("# keys\nleader " + kHex + "\nlorry " + kHex + "\n", "k:3:1:", "unknown endpoint name 'lorry'");
  check("train:1 abc\n", "k:1:9:", "has 3 hex digits");
  check("train:1 " + std::string(63, 'a') + "g\n", "k:1:72:", "not a hex digit");
  check("rbc:0 " + kHex + " extra\n", "k:1:72:", "text after the key");
  check("rbc:0 " + kHex + "\nrbc:0 " + kHex + "\n", "k:2:1:", "a second key for rbc:0");
  check("\n# nothing\n", "k: error", "has no key");
  check("train:0 " + kHex + "\n", "k:1:1:", "unknown endpoint name 'train:0'");  // the leader is `leader`
}

TEST(KeyRing, AFileOfRandomBytesIsNamedInPrintableTextOfBoundedLength) {
  const TempDir d("railcosim-keys-");
  // Bytes no text editor wrote: controls, DEL, the high half, and a long run without blanks.
  std::string junk;
  for (int i = 0; i < 400; ++i) junk += static_cast<char>((i * 37 + 11) % 256);
  std::erase_if(junk, [](char c) { return std::isspace(static_cast<unsigned char>(c)) != 0; });  // one word, one line
  junk.insert(0, "\x9f\x01\\");
  const std::string m = message_of(write(d / "k", junk + "\n", 0600));
  const std::string path = (d / "k").string();
  ASSERT_EQ(m.rfind(path + ":1:1: error: unknown endpoint name '\\x9f\\x01\\\\", 0), 0u) << m;
  EXPECT_NE(m.find("...' (" + std::to_string(junk.size()) + " bytes)"), std::string::npos) << m;
  for (char c : m) EXPECT_TRUE(c == '\n' || (c >= 0x20 && c < 0x7f)) << static_cast<int>(static_cast<unsigned char>(c));
  EXPECT_LT(m.size(), path.size() + 300) << m;
  // A short printable name is quoted as it is.
  EXPECT_NE(message_of(write(d / "k", "lorry " + kHex + "\n", 0600)).find("unknown endpoint name 'lorry'\n"),
            std::string::npos);
}

TEST(EndpointId, NamesAndIdsRoundTrip) {
  for (EndpointId id : {EndpointId{0}, EndpointId{1}, EndpointId{42}, rbc_endpoint(0), rbc_endpoint(3),
                        external_endpoint(2)}) {
    EXPECT_EQ(parse_endpoint_name(endpoint_name(id)), id) << endpoint_name(id);
  }
  EXPECT_FALSE(parse_endpoint_name("train:"));
  EXPECT_FALSE(parse_endpoint_name("train:1x"));
  EXPECT_FALSE(parse_endpoint_name("external:0"));
  EXPECT_FALSE(parse_endpoint_name("Leader"));
}

}  // namespace
}  // namespace railcosim::live
