#include "experiments/records/json_document.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

#include "core/model/version.hpp"

namespace cti {

nlohmann::json number_to_json(double v) {
  if (std::isnan(v)) return nullptr;
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  return v;
}

double number_from_json(const nlohmann::json& j) {
  if (j.is_number()) return j.get<double>();
  if (j.is_null()) return std::numeric_limits<double>::quiet_NaN();
  if (j.is_string()) {
    if (j.get<std::string>() == "inf") return std::numeric_limits<double>::infinity();
    if (j.get<std::string>() == "-inf") return -std::numeric_limits<double>::infinity();
  }
  throw std::invalid_argument("expected a number, \"inf\", \"-inf\" or null, got " + j.dump());
}

namespace {

void encode_non_finite(nlohmann::json& j) {
  if (j.is_number_float()) {
    const double v = j.get<double>();
    if (!std::isfinite(v)) j = number_to_json(v);
  } else if (j.is_structured()) {
    for (nlohmann::json& child : j) encode_non_finite(child);
  }
}

}  // namespace

std::string json_document_text(nlohmann::json doc, int indent) {
  if (!doc.is_object()) throw std::invalid_argument("json_document_text: a document is a JSON object");
  encode_non_finite(doc);
  doc["schema_version"] = kSchemaVersion;
  doc["cti_version"] = cti_version();
  doc["cti_commit"] = cti_git_commit();
  return doc.dump(indent, ' ', false, nlohmann::json::error_handler_t::replace) + "\n";
}

}  // namespace cti
