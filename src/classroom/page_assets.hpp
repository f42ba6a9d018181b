#pragma once
// The page of `chutelab serve` (src/classroom/page/: index.html, scripts, style), compiled into
// the binary by cmake/embed_assets.cmake: the page works offline and the server never opens a
// file for a request.
#include <string>
#include <string_view>

namespace chute {

struct PageAsset {
  const char* path;  // as requested: "/", "/app.js", ...
  const char* mime;
  std::string_view body;
};

// nullptr when no asset has that path.
const PageAsset* find_page_asset(const std::string& path);

}  // namespace chute
