#pragma once
// run.json: every setting and the outcome of a run, written atomically (temporary file, rename).
#include <nlohmann/json.hpp>
#include <string>

namespace sphfsi {

void write_json_atomic(const std::string& path, const nlohmann::json& record);

}  // namespace sphfsi
