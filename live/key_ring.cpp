#include "live/key_ring.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <openssl/rand.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>

namespace railcosim::live {
namespace {

int hex_digit(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

[[noreturn]] void fail(const std::string& path, std::size_t line, std::size_t column, const std::string& what,
                       const std::string& expected) {
  throw KeyFileError(path + ":" + std::to_string(line) + ":" + std::to_string(column) + ": error: " + what +
                     "\n  expected: " + expected);
}

// A name from the file as a message may quote it: printable ASCII as it is, any other byte (and
// the backslash) escaped as \xNN (\\), at most 32 bytes of it, then "..." and the length. A file
// of random bytes must not put raw bytes (or a megabyte) on the terminal.
std::string quoted(const std::string& name) {
  constexpr std::size_t kMost = 32;
  static const char* digits = "0123456789abcdef";
  std::string out = "'";
  for (std::size_t i = 0; i < name.size() && i < kMost; ++i) {
    const auto b = static_cast<unsigned char>(name[i]);
    if (b == '\\') {
      out += "\\\\";
    } else if (b >= 0x20 && b < 0x7f) {
      out += static_cast<char>(b);
    } else {
      out += "\\x";
      out += digits[b >> 4];
      out += digits[b & 15];
    }
  }
  if (name.size() > kMost) return out + "...' (" + std::to_string(name.size()) + " bytes)";
  return out + "'";
}

}  // namespace

std::string to_hex(const Key& key) {
  static const char* digits = "0123456789abcdef";
  std::string out;
  for (std::uint8_t b : key) {
    out += digits[b >> 4];
    out += digits[b & 15];
  }
  return out;
}

KeyRing KeyRing::load(const std::string& path) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) {
    throw KeyFileError(path + ": error: cannot read the key file: " + std::strerror(errno));
  }
  if (!S_ISREG(st.st_mode)) throw KeyFileError(path + ": error: the key file is not a regular file");
  if ((st.st_mode & 077) != 0) {
    char mode[8];
    std::snprintf(mode, sizeof mode, "%04o", static_cast<unsigned>(st.st_mode & 07777));
    throw KeyFileError(path + ": error: the key file is accessible by group or others (mode " + mode +
                       "); refused, as ssh refuses such a private key\n  expected: chmod 600 " + path);
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw KeyFileError(path + ": error: cannot open the key file: " + std::strerror(errno));
  KeyRing ring;
  std::string text;
  std::size_t number = 0;
  while (std::getline(in, text)) {
    ++number;
    if (!text.empty() && text.back() == '\r') text.pop_back();
    const std::size_t first = text.find_first_not_of(" \t");
    if (first == std::string::npos || text[first] == '#') continue;
    std::istringstream words(text.substr(first));
    std::string name, hex, extra;
    words >> name >> hex;
    const std::optional<EndpointId> id = parse_endpoint_name(name);
    if (!id) fail(path, number, first + 1, "unknown endpoint name " + quoted(name), "leader, train:N, rbc:N or external:N");
    const std::size_t hex_column = text.find(hex, first + name.size()) + 1;
    if (hex.size() != 64) {
      fail(path, number, hex.empty() ? text.size() + 1 : hex_column,
           "the key of " + name + " has " + std::to_string(hex.size()) + " hex digits", "64 hex digits (a 256-bit key)");
    }
    Key key{};
    for (std::size_t i = 0; i < 32; ++i) {
      const int hi = hex_digit(hex[2 * i]), lo = hex_digit(hex[2 * i + 1]);
      if (hi < 0 || lo < 0) fail(path, number, hex_column + 2 * i + (hi < 0 ? 0 : 1), "not a hex digit", "0-9, a-f");
      key[i] = static_cast<std::uint8_t>(hi * 16 + lo);
    }
    if (words >> extra) fail(path, number, text.find(extra, hex_column + 63) + 1, "text after the key", "NAME HEX only");
    if (ring.keys_.count(*id)) fail(path, number, first + 1, "a second key for " + name, "one line per endpoint");
    ring.keys_[*id] = key;
  }
  if (ring.keys_.empty()) throw KeyFileError(path + ": error: the key file has no key\n  expected: lines NAME HEX");
  return ring;
}

KeyRing KeyRing::generate(const std::vector<EndpointId>& endpoints) {
  KeyRing ring;
  for (EndpointId id : endpoints) {
    Key key{};
    if (RAND_bytes(key.data(), static_cast<int>(key.size())) != 1) {
      throw KeyFileError("cannot generate live keys: OpenSSL RAND_bytes failed");
    }
    ring.keys_[id] = key;
  }
  return ring;
}

void KeyRing::save(const std::string& path) const {
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0600);
  if (fd < 0) throw KeyFileError(path + ": error: cannot create the key file: " + std::strerror(errno));
  std::string text = "# railcosim live keys (docs/live.md): NAME HEX, HMAC-SHA256 keys; keep this file private\n";
  for (const auto& [id, key] : keys_) text += endpoint_name(id) + " " + to_hex(key) + "\n";
  std::size_t done = 0;
  while (done < text.size()) {
    const ssize_t n = ::write(fd, text.data() + done, text.size() - done);
    if (n < 0) {
      const int error = errno;
      ::close(fd);
      ::unlink(path.c_str());
      throw KeyFileError(path + ": error: cannot write the key file: " + std::strerror(error));
    }
    done += static_cast<std::size_t>(n);
  }
  const bool synced = ::fsync(fd) == 0;
  const int sync_error = errno;
  const bool closed = ::close(fd) == 0;
  if (!synced || !closed) {
    const int error = synced ? errno : sync_error;
    ::unlink(path.c_str());
    throw KeyFileError(path + ": error: cannot write the key file: " + std::strerror(error));
  }
}

const Key* KeyRing::find(EndpointId id) const {
  const auto it = keys_.find(id);
  return it == keys_.end() ? nullptr : &it->second;
}

std::vector<EndpointId> KeyRing::endpoints() const {
  std::vector<EndpointId> out;
  for (const auto& [id, key] : keys_) out.push_back(id);
  return out;
}

}  // namespace railcosim::live
