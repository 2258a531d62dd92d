#include "experiments/replay/replay_html.hpp"

#include <stdexcept>

#include "core/model/version.hpp"
#include "experiments/replay/replay_assets.hpp"
#include "experiments/replay/replay_data.hpp"

namespace cti {

namespace {

std::string html_escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

// Replaces the one occurrence of `key` in the template.
void fill(std::string& page, const std::string& key, const std::string& value) {
  const size_t at = page.find(key);
  if (at == std::string::npos) throw std::logic_error("replay template has no " + key);
  page.replace(at, key.size(), value);
}

}  // namespace

std::string replay_html_from_data(const nlohmann::json& data) {
  // JSON inside a <script> element: "</" would end the element, so it is written "<\/"
  // (the same string to JSON.parse).
  std::string json = data.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  for (size_t at = 0; (at = json.find("</", at)) != std::string::npos; at += 3) json.replace(at, 2, "<\\/");
  std::string title = "cti replay";
  if (data.contains("scenario") && data["scenario"].is_string() && !data["scenario"].get<std::string>().empty())
    title += ": " + data["scenario"].get<std::string>();
  if (data.contains("formulation") && data["formulation"].is_string())
    title += " (" + data["formulation"].get<std::string>() + ")";
  std::string page(replay_page_template());
  // The data last: nothing in it can be taken for a placeholder.
  fill(page, "@CTI_VERSION@", cti_version());
  fill(page, "@TITLE@", html_escape(title));
  fill(page, "@TITLE@", html_escape(title));
  fill(page, "@CSS@", std::string(replay_page_style()));
  fill(page, "@JS@", std::string(replay_page_script()));
  fill(page, "@DATA@", json);
  return page;
}

std::string replay_html(const SimulationResult& r, const nlohmann::json& extra) {
  return replay_html_from_data(replay_data(r, extra));
}

}  // namespace cti
