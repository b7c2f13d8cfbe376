#pragma once
// The dashboard's HTML pages, drawn from the JSON of dashboard_json.hpp. Everything that comes
// from storage or a study file is escaped (report::html_escape): a parameter value, a study
// name, a failure cause or a stderr line containing <script> shows as text.

#include <string>

#include "serve/dashboard_json.hpp"

namespace slamtune::serve {

// Percent-encodes a path segment or query value (RFC 3986 unreserved characters kept).
std::string url_encode(const std::string& text);

// A whole page: the shared style and live script, the title bar, `body`. `token_url` is what
// live.js polls ("" : the page does not update).
std::string page_html(const std::string& title, const std::string& body,
                      const std::string& token_url);

// GET /: every study of the storage.
std::string studies_body(const Json& studies);
// GET /studies/NAME: progress, outcomes, causes, workers, figures, the trials table.
std::string study_body(const Json& study, const std::string& figures_html, const Json& trials);
// GET /studies/NAME/trials/N: config, runs (each with its top view html, keyed by run id).
std::string trial_body(const std::string& study_name, const Json& trial,
                       const std::map<std::int64_t, std::string>& top_views);

}  // namespace slamtune::serve
