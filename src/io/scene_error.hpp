#pragma once
// Bad input: an error that names the key, the value and what is allowed. Exit code 2.
#include <stdexcept>
#include <string>

namespace chute {

struct SceneError : std::runtime_error {
  std::string key;
  explicit SceneError(const std::string& key_, const std::string& msg)
      : std::runtime_error(key_.empty() ? msg : key_ + ": " + msg), key(key_) {}
};

}  // namespace chute
