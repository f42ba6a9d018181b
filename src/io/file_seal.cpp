#include "io/file_seal.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>
#include <zlib.h>

#include <algorithm>
#include <cerrno>
#include <cstdint>
#include <cstring>
#include <vector>

namespace chute {

namespace {
// Layout (little endian): "CHLSEAL1" | u64 payload bytes | u32 crc32 | u32 0 | "CHLSEAL!".
constexpr char kHead[8] = {'C', 'H', 'L', 'S', 'E', 'A', 'L', '1'};
constexpr char kTail[8] = {'C', 'H', 'L', 'S', 'E', 'A', 'L', '!'};

struct Fd {
  int fd;
  ~Fd() {
    if (fd >= 0) ::close(fd);
  }
};

void put_le(unsigned char* p, std::uint64_t v, int bytes) {
  for (int k = 0; k < bytes; ++k) p[k] = static_cast<unsigned char>(v >> (8 * k));
}
std::uint64_t get_le(const unsigned char* p, int bytes) {
  std::uint64_t v = 0;
  for (int k = 0; k < bytes; ++k) v |= std::uint64_t(p[k]) << (8 * k);
  return v;
}

// CRC-32 of the first n bytes of fd.
bool crc_of(int fd, std::uint64_t n, std::uint32_t& crc) {
  std::vector<unsigned char> buf(1 << 20);
  uLong c = crc32(0L, Z_NULL, 0);
  std::uint64_t off = 0;
  while (off < n) {
    const std::size_t want = static_cast<std::size_t>(std::min<std::uint64_t>(buf.size(), n - off));
    const ssize_t got = ::pread(fd, buf.data(), want, static_cast<off_t>(off));
    if (got <= 0) return false;
    c = crc32(c, buf.data(), static_cast<uInt>(got));
    off += static_cast<std::uint64_t>(got);
  }
  crc = static_cast<std::uint32_t>(c);
  return true;
}

std::uint64_t file_size(int fd) {
  struct stat st {};
  if (::fstat(fd, &st) != 0) return 0;
  return static_cast<std::uint64_t>(st.st_size);
}
}  // namespace

void seal_file(const std::string& path) {
  Fd f{::open(path.c_str(), O_RDWR)};
  if (f.fd < 0) throw std::runtime_error("cannot open '" + path + "' to seal it");
  const std::uint64_t n = file_size(f.fd);
  std::uint32_t crc = 0;
  if (!crc_of(f.fd, n, crc)) throw std::runtime_error("cannot read '" + path + "' to seal it");
  unsigned char t[kSealBytes] = {};
  std::memcpy(t, kHead, 8);
  put_le(t + 8, n, 8);
  put_le(t + 16, crc, 4);
  std::memcpy(t + 24, kTail, 8);
  if (::pwrite(f.fd, t, kSealBytes, static_cast<off_t>(n)) != static_cast<ssize_t>(kSealBytes) ||
      ::fsync(f.fd) != 0)
    throw std::runtime_error("cannot write the seal of '" + path + "' (disk full?)");
}

void verify_seal(const std::string& path) {
  Fd f{::open(path.c_str(), O_RDONLY)};
  if (f.fd < 0) throw SealError("cannot open '" + path + "': " + std::strerror(errno));
  const std::uint64_t size = file_size(f.fd);
  unsigned char t[kSealBytes];
  if (size < kSealBytes ||
      ::pread(f.fd, t, kSealBytes, static_cast<off_t>(size - kSealBytes)) != static_cast<ssize_t>(kSealBytes) ||
      std::memcmp(t, kHead, 8) != 0 || std::memcmp(t + 24, kTail, 8) != 0)
    throw SealError("'" + path + "' is truncated or incomplete (its end marker is missing)");
  const std::uint64_t n = get_le(t + 8, 8);
  if (n != size - kSealBytes)
    throw SealError("'" + path + "' is truncated or extended: it should hold " + std::to_string(n) +
                    " bytes before its end marker, it holds " + std::to_string(size - kSealBytes));
  std::uint32_t crc = 0;
  if (!crc_of(f.fd, n, crc)) throw SealError("cannot read '" + path + "'");
  if (crc != static_cast<std::uint32_t>(get_le(t + 16, 4)))
    throw SealError("'" + path + "' is corrupt (checksum mismatch)");
}

void unseal_file(const std::string& path) {
  verify_seal(path);
  Fd f{::open(path.c_str(), O_RDWR)};
  if (f.fd < 0 || ::ftruncate(f.fd, static_cast<off_t>(file_size(f.fd) - kSealBytes)) != 0)
    throw std::runtime_error("cannot unseal '" + path + "'");
}

}  // namespace chute
