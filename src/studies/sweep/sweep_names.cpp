#include "studies/sweep/sweep_names.hpp"

#include "io/scene.hpp"

#include <algorithm>
#include <cctype>
#include <utility>

namespace chute {

std::string nearest_word(const std::string& word, const std::vector<std::string>& candidates) {
  std::string best;
  std::size_t bestd = 1000;
  for (const auto& c : candidates) {
    const std::size_t d = edit_distance(word, c);
    if (d < bestd) {
      bestd = d;
      best = c;
    }
  }
  return bestd <= std::max<std::size_t>(2, word.size() / 3) ? best : "";
}

bool is_folder_safe(const std::string& s) {
  if (s.empty() || s == "." || s == "..") return false;
  return std::all_of(s.begin(), s.end(), [](unsigned char c) {
    return std::isalnum(c) || c == '.' || c == '_' || c == '+' || c == '-';
  });
}

std::string short_key_name(const std::string& key) {
  // The paper's symbols for the keys its figures vary; others: the key's last part.
  static const std::vector<std::pair<std::string, std::string>> known = {
      {"box.h", "H"},       {"flow.theta_deg", "theta"}, {"contact.mu", "mu"},
      {"contact.k_n", "kn"}, {"contact.e_n", "en"},       {"time.n_c", "nc"}};
  for (auto& [k, n] : known)
    if (k == key) return n;
  std::string last = key.substr(key.rfind('.') == std::string::npos ? 0 : key.rfind('.') + 1);
  std::string out;
  for (char c : last)
    if (std::isalnum(static_cast<unsigned char>(c)) || c == '_') out += c;
  return out;
}

std::string csv_cell(const std::string& s) {
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) {
    if (c == '"') q += '"';
    q += c;
  }
  return q + "\"";
}

}  // namespace chute
