#pragma once
// Small text helpers of the sweep driver: did-you-mean over a word list, folder-safe names.
#include <string>
#include <vector>

namespace chute {

// The candidate nearest to word by edit distance, "" when none is close.
std::string nearest_word(const std::string& word, const std::vector<std::string>& candidates);

// Letters, digits and . _ + - only (a point's folder name, a label).
bool is_folder_safe(const std::string& s);

// Short name of a scene key in point folder names: box.h → H, flow.theta_deg → theta, ...
std::string short_key_name(const std::string& key);

// A CSV cell (RFC 4180: quoted when it holds a comma, quote or line break).
std::string csv_cell(const std::string& s);

}  // namespace chute
