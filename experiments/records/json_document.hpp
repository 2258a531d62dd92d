#pragma once
// What every JSON file cti writes has in common: the schema version and the cti version that
// wrote it, and one encoding of numbers that are not finite.
//
// Numbers: a finite number is a JSON number; +infinity and -infinity (an unbounded interval
// end) are the strings "inf" and "-inf"; NaN ("not available", e.g. the TOT spread when a
// vehicle never arrived) is null. No infinite number is ever written as null.
#include <string>

#include <nlohmann/json.hpp>

namespace cti {

// The version of the layout of cti's JSON files (plans, simulation summaries, run records,
// manifests, comparisons, graphs and paths). Raised whenever a field changes meaning or goes;
// files written before cti 0.2 have none.
constexpr int kSchemaVersion = 1;

nlohmann::json number_to_json(double v);
// The inverse of number_to_json: a number, "inf", "-inf" or null (NaN). Throws
// std::invalid_argument for anything else.
double number_from_json(const nlohmann::json& j);

// `doc` (an object) with "schema_version", "cti_version" and "cti_commit" added and every
// infinite number encoded as above, as text: indented by `indent` spaces per level and ending
// in a newline, or on one line (indent < 0, as in runs.jsonl). Text that is not valid UTF-8
// is written with replacement characters.
std::string json_document_text(nlohmann::json doc, int indent = 1);

}  // namespace cti
