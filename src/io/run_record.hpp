#pragma once
// run.json: every setting and the outcome of a run, written atomically (temporary file, rename).
#include <nlohmann/json.hpp>
#include <string>

namespace sphfsi {

/// Writes a temporary file beside `path`, flushes it, renames it over `path`.
void write_file_atomically(const std::string& path, const std::string& text);
void write_json_atomic(const std::string& path, const nlohmann::json& record);

}  // namespace sphfsi
