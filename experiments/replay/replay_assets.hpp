#pragma once
// The replay page's template, style and script (experiments/replay/web/), compiled in.
#include <string_view>

namespace cti {

std::string_view replay_page_template();  // replay.html with @...@ placeholders
std::string_view replay_page_style();     // replay.css
std::string_view replay_page_script();    // replay.js

}  // namespace cti
