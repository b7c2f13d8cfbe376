#pragma once
// A schema as a reference page: one section per mapping the file holds (the file itself, each
// definition that is a mapping), each a table of its keys with what a value must be, its
// default and its description, and its examples. docs/usage/study-file.md and target-file.md
// are this page (`slamtune schema study --markdown`), checked by a test to stay equal to it.

#include <nlohmann/json.hpp>
#include <string>

namespace slamtune {

// `title` heads the page; `intro` follows it (what the file is, how to point an editor at it).
std::string schema_markdown(const nlohmann::json& schema, const std::string& title,
                            const std::string& intro);

}  // namespace slamtune
