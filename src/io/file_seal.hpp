#pragma once
// An integrity seal for files ChuteLab must be able to trust when it reads them back
// (checkpoints): a 32-byte trailer after the file's last byte holding a magic, the length of
// what precedes it and its CRC-32. HDF5 ignores bytes past its end-of-file address, so a
// sealed file is still an ordinary HDF5 file; the reader checks the seal before libhdf5 sees a
// byte, so a truncated or damaged file is refused with a clear reason and never parsed.
#include <cstddef>
#include <stdexcept>
#include <string>

namespace chute {

struct SealError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

inline constexpr std::size_t kSealBytes = 32;

// Appends the trailer to path and fsyncs it. Throws std::runtime_error on I/O failure.
void seal_file(const std::string& path);
// Returns normally when path carries an intact seal; otherwise throws SealError saying what
// is wrong ("truncated or incomplete", "corrupt: checksum mismatch", ...).
void verify_seal(const std::string& path);
// Removes the trailer (for tools and tests that edit a sealed file); throws if unsealed.
void unseal_file(const std::string& path);

}  // namespace chute
