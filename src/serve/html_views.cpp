#include "serve/html_views.hpp"

#include <fmt/chrono.h>
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <ctime>

#include "report/html_page.hpp"
#include "serve/static_assets.hpp"

namespace slamtune::serve {
namespace {

using report::html_escape;

std::string esc(const std::string& text) {
  return html_escape(text);
}

// A JSON value as text: strings as they are, numbers short, null as a dash.
std::string text_of(const Json& value) {
  if (value.is_null()) return "-";
  if (value.is_string()) return value.get<std::string>();
  if (value.is_number_float()) return fmt::format("{:.6g}", value.get<double>());
  return value.dump();
}

std::string cell(const Json& value) {
  return "<td>" + esc(text_of(value)) + "</td>";
}

std::string time_text(double unix_seconds) {
  if (unix_seconds <= 0.0) return "-";
  const std::time_t t = static_cast<std::time_t>(unix_seconds);
  std::tm utc{};
  gmtime_r(&t, &utc);
  return fmt::format("{:%Y-%m-%d %H:%M:%S} UTC", utc);
}

std::string duration_text(const Json& seconds) {
  if (!seconds.is_number()) return "-";
  const double s = seconds.get<double>();
  if (s < 120) return fmt::format("{:.0f} s", s);
  if (s < 7200) return fmt::format("{:.0f} min", s / 60);
  return fmt::format("{:.1f} h", s / 3600);
}

std::string bar(double fraction, double failed_fraction) {
  const double done = std::clamp(fraction, 0.0, 1.0) * 100.0;
  const double failed = std::clamp(failed_fraction, 0.0, 1.0) * 100.0;
  return fmt::format(
      "<span class=\"bar\" role=\"progressbar\" aria-valuenow=\"{:.0f}\" aria-valuemin=\"0\" "
      "aria-valuemax=\"100\"><span style=\"width:{:.1f}%\"></span></span> {:.0f} %{}",
      done, done, done,
      failed > 0
          ? fmt::format(" <span class=\"muted\">({:.0f} % of the runs failed)</span>", failed)
          : "");
}

std::string study_link(const std::string& name) {
  return "/studies/" + url_encode(name);
}

std::string steps_table(const Json& steps, bool with_bars) {
  std::string out =
      "<div class=\"table-scroll\"><table><thead><tr><th>step</th><th>trials</th>"
      "<th>runs (of planned)</th>"
      "<th>finished</th><th>queued</th><th>running</th><th>failed</th>";
  if (with_bars) out += "<th>progress</th><th>ETA</th>";
  out += "<th>best objective</th><th>last activity</th></tr></thead><tbody>";
  for (const auto& s : steps) {
    const double runs = s["runs"].get<double>();
    std::string runs_text = text_of(s["runs"]);
    if (s["planned_runs"].is_number()) runs_text += " of " + text_of(s["planned_runs"]);
    out += "<tr>" + cell(s["step"]) + cell(s["trials"]) + "<td>" + esc(runs_text) + "</td>" +
           cell(s["finished"]) + cell(s["queued"]) + cell(s["running"]) + cell(s["failed"]);
    if (with_bars) {
      out += "<td class=\"text\">" +
             bar(s["progress"].get<double>(), runs > 0 ? s["failed"].get<double>() / runs : 0.0) +
             "</td><td>" + duration_text(s["eta_seconds"]) + "</td>";
    }
    out += cell(s["best_objective"]) + "<td>" + time_text(s["last_activity_at"].get<double>()) +
           "</td></tr>";
  }
  return out + "</tbody></table></div>";
}

// The trials page's URL with one parameter changed (and the others kept).
std::string trials_url(const Json& trials, const std::string& change, const std::string& value) {
  std::vector<std::pair<std::string, std::string>> params = {
      {"step", trials["step"].is_string() ? trials["step"].get<std::string>() : ""},
      {"state", trials["state"].is_string() ? trials["state"].get<std::string>() : ""},
      {"q", trials["q"].get<std::string>()},
      {"sort", trials["sort"].get<std::string>()},
      {"order", trials["order"].get<std::string>()},
      {"offset", std::to_string(trials["offset"].get<std::int64_t>())},
      {"limit", std::to_string(trials["limit"].get<std::int64_t>())}};
  std::string query;
  for (auto& [name, v] : params) {
    if (name == change) v = value;
    if (change == "sort" && name == "offset") v = "0";
    if (v.empty()) continue;
    query += (query.empty() ? "?" : "&") + name + "=" + url_encode(v);
  }
  return study_link(trials["study"].get<std::string>()) + query + "#trials";
}

std::string sort_header(const Json& trials, const std::string& label, const std::string& sort) {
  const bool current = trials["sort"] == sort;
  const bool descending = trials["order"] == "desc";
  std::string href = trials_url(trials, "sort", sort);
  // Clicking the current column again turns its order around.
  const std::string order = current && !descending ? "desc" : "asc";
  const auto at = href.find("order=");
  if (at != std::string::npos) {
    href.replace(at, href.find_first_of("&#", at) - at, "order=" + order);
  }
  return "<th><a href=\"" + esc(href) + "\">" + esc(label) +
         (current ? (descending ? " &#9660;" : " &#9650;") : "") + "</a></th>";
}

std::string select(const std::string& name, const std::vector<std::string>& choices,
                   const std::string& chosen) {
  std::string out = "<select name=\"" + name + "\">";
  for (const auto& c : choices) {
    out += "<option value=\"" + esc(c) + "\"" + (c == chosen ? " selected" : "") + ">" +
           esc(c.empty() ? "all" : c) + "</option>";
  }
  return out + "</select>";
}

std::string trials_section(const Json& study, const Json& trials) {
  const std::string name = study["name"].get<std::string>();
  std::vector<std::string> steps = {""};
  for (const auto& s : study["steps"]) steps.push_back(s["step"].get<std::string>());
  const std::string step = trials["step"].is_string() ? trials["step"].get<std::string>() : "";
  const std::string state = trials["state"].is_string() ? trials["state"].get<std::string>() : "";
  // The form stays outside the live part: what is typed in it survives an update.
  std::string out = "<section id=\"trials\"><h2>Trials</h2>";
  out += "<form class=\"inline\" method=\"get\" action=\"" + esc(study_link(name)) + "#trials\">";
  out += "<label>step " + select("step", steps, step) + "</label>";
  out += "<label>state " +
         select("state", {"", "pending", "running", "complete", "failed", "pruned"}, state) +
         "</label>";
  out += "<label>config contains <input name=\"q\" size=\"16\" value=\"" +
         esc(trials["q"].get<std::string>()) + "\"></label>";
  out += "<label>sort " +
         select("sort", {"number", "objective", "state", "finished_at"},
                trials["sort"].get<std::string>()) +
         "</label>";
  out += "<label>order " + select("order", {"asc", "desc"}, trials["order"].get<std::string>()) +
         "</label>";
  out += "<label>rows <input name=\"limit\" size=\"4\" value=\"" +
         std::to_string(trials["limit"].get<std::int64_t>()) + "\"></label>";
  out += "<button type=\"submit\">show</button></form> ";
  out += "<form class=\"inline\" method=\"get\" action=\"" + esc(study_link(name)) +
         "/trials\"><label>go to trial number <input name=\"number\" size=\"7\" "
         "inputmode=\"numeric\" id=\"jump-number\"></label><button type=\"submit\">go</button>"
         "</form>";

  const auto total = trials["total"].get<std::int64_t>();
  const auto offset = trials["offset"].get<std::int64_t>();
  const auto limit = trials["limit"].get<std::int64_t>();
  out += "<div id=\"trials-live\" data-live>";
  const std::int64_t shown = static_cast<std::int64_t>(trials["rows"].size());
  out +=
      fmt::format("<p id=\"trials-count\" data-total=\"{}\">{} trial{} match; rows {} to {}.</p>",
                  total, total, total == 1 ? "" : "s", shown ? offset + 1 : 0, offset + shown);
  std::string pages = "<p class=\"pages\">";
  const auto link = [&](std::int64_t to, const std::string& label) {
    pages += "<a href=\"" + esc(trials_url(trials, "offset", std::to_string(to))) + "\">" + label +
             "</a>";
  };
  if (offset > 0) {
    link(0, "first");
    link(std::max<std::int64_t>(0, offset - limit), "previous");
  }
  if (offset + limit < total) {
    link(offset + limit, "next");
    link(std::max<std::int64_t>(0, (total - 1) / limit * limit), "last");
  }
  pages += fmt::format("<span class=\"muted\">page {} of {}</span></p>", offset / limit + 1,
                       std::max<std::int64_t>(1, (total + limit - 1) / limit));
  out += pages;
  out += "<div class=\"table-scroll\"><table id=\"trials-table\"><thead><tr>";
  out += sort_header(trials, "number", "number") + "<th>step</th>" +
         sort_header(trials, "state", "state") + sort_header(trials, "objective", "objective") +
         "<th>runs</th><th>finished</th><th>queued</th><th>running</th><th>failed</th>" +
         sort_header(trials, "last finished", "finished_at") + "<th>config</th>";
  out += "</tr></thead><tbody>";
  for (const auto& row : trials["rows"]) {
    const auto number = row["number"].get<std::int64_t>();
    out += fmt::format("<tr data-number=\"{}\"><td><a href=\"{}/trials/{}\">{}</a></td>", number,
                       esc(study_link(name)), number, number);
    out += cell(row["step"]) + cell(row["state"]) + cell(row["objective"]) + cell(row["runs"]) +
           cell(row["finished"]) + cell(row["queued"]) + cell(row["running"]) +
           cell(row["failed"]) + "<td>" + time_text(row["last_finished_at"].get<double>()) +
           "</td>";
    std::string config;
    for (const auto& [key, value] : row["config"].items()) {
      config += (config.empty() ? "" : ", ") + key + "=" + text_of(value);
    }
    out += "<td class=\"text long\">" + esc(config) + "</td></tr>";
  }
  out += "</tbody></table></div>" + pages + "</div></section>";
  return out;
}

}  // namespace

std::string url_encode(const std::string& text) {
  std::string out;
  for (const unsigned char c : text) {
    if (std::isalnum(c) || c == '-' || c == '_' || c == '.' || c == '~') {
      out += static_cast<char>(c);
    } else {
      out += fmt::format("%{:02X}", c);
    }
  }
  return out;
}

std::string page_html(const std::string& title, const std::string& body,
                      const std::string& token_url) {
  std::string out = "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">";
  out += "<title>" + esc(title) + "</title>";
  out += "<link rel=\"stylesheet\" href=\"/static/dashboard.css\">";
  out += "<script src=\"/static/live.js\" defer></script></head>\n";
  out += "<body id=\"page\"" +
         (token_url.empty() ? "" : " data-live-token=\"" + esc(token_url) + "\"") + ">";
  out += "<header class=\"top\"><h1>" + esc(title) +
         "</h1><a href=\"/\">all studies</a><span id=\"live-status\">" +
         (token_url.empty() ? "" : "live updates need JavaScript") + "</span></header>\n";
  return out + body + "\n</body></html>\n";
}

std::string studies_body(const Json& studies) {
  std::string out = "<div id=\"studies\" data-live>";
  if (studies.empty()) {
    out += "<p>No study in this storage yet.</p>";
  } else {
    out +=
        "<div class=\"table-scroll\"><table id=\"studies-table\"><thead><tr><th>study</th>"
        "<th>steps</th><th>trials</th><th>runs done</th><th>queued</th><th>running</th>"
        "<th>failed</th><th>answer</th><th>last activity</th></tr></thead><tbody>";
    for (const auto& s : studies) {
      const auto name = s["name"].get<std::string>();
      std::string steps;
      for (const auto& step : s["steps"]) {
        // Out of the runs the step will have, as the study page and the API count its progress
        // (a running train step has stored only its current batch).
        std::int64_t runs = step["runs"].get<std::int64_t>();
        if (step["planned_runs"].is_number())
          runs = std::max(runs, step["planned_runs"].get<std::int64_t>());
        steps += (steps.empty() ? "" : ", ") + step["step"].get<std::string>() + " " +
                 std::to_string(step["finished"].get<std::int64_t>()) + "/" + std::to_string(runs);
      }
      const auto& runs = s["runs"];
      out += "<tr class=\"study\" data-name=\"" + esc(name) + "\"><td><a href=\"" +
             esc(study_link(name)) + "\">" + esc(name) + "</a></td><td class=\"text\">" +
             esc(steps) + "</td>" + cell(s["trials"]) + "<td class=\"runs-finished\">" +
             esc(text_of(runs["finished"])) + "</td>" + cell(runs["queued"]) +
             cell(runs["running"]) + cell(runs["failed"]) + "<td class=\"text answer\">" +
             esc(text_of(s["answer"])) + "</td><td>" +
             time_text(s["last_activity_at"].get<double>()) + "</td></tr>";
    }
    out += "</tbody></table></div>";
  }
  return out + "</div>";
}

std::string study_body(const Json& study, const std::string& figures_html, const Json& trials) {
  std::string out;
  const auto& runs = study["runs"];
  out += "<section id=\"progress\" data-live><h2>Progress</h2>";
  out += fmt::format(
      "<p id=\"study-counts\" data-finished=\"{}\" data-queued=\"{}\" data-running=\"{}\" "
      "data-failed=\"{}\">{} trials; runs: {} finished ({} failed), {} queued, {} running. "
      "Answer: {}; best training objective {}; last activity {}.</p>",
      runs["finished"].get<std::int64_t>(), runs["queued"].get<std::int64_t>(),
      runs["running"].get<std::int64_t>(), runs["failed"].get<std::int64_t>(),
      study["trials"].get<std::int64_t>(), runs["finished"].get<std::int64_t>(),
      runs["failed"].get<std::int64_t>(), runs["queued"].get<std::int64_t>(),
      runs["running"].get<std::int64_t>(), esc(text_of(study["answer"])),
      esc(text_of(study["best_objective"])), time_text(study["last_activity_at"].get<double>()));
  if (study["study_file"].is_string()) {
    out += "<p class=\"muted\">study file " + esc(study["study_file"].get<std::string>()) + "</p>";
  }
  out += steps_table(study["steps"], true) + "</section>";

  out += "<section id=\"outcomes\" data-live><h2>Outcomes and failure causes</h2>";
  std::string outcomes;
  for (const auto& [outcome, n] : study["outcomes"].items()) {
    outcomes +=
        (outcomes.empty() ? "" : ", ") + std::to_string(n.get<std::int64_t>()) + " " + outcome;
  }
  out += "<p>Finished runs: " + esc(outcomes.empty() ? "none yet" : outcomes) + ".</p>";
  if (!study["failure_causes"].empty()) {
    out +=
        "<div class=\"table-scroll\"><table id=\"failure-causes\"><thead><tr><th>outcome</th>"
        "<th>cause</th><th>runs</th><th>last</th></tr></thead><tbody>";
    for (const auto& c : study["failure_causes"]) {
      out += "<tr>" + cell(c["outcome"]) + "<td class=\"text long\">" +
             esc(c["cause"].get<std::string>()) + "</td>" + cell(c["runs"]) + "<td>" +
             time_text(c["last_finished_at"].get<double>()) + "</td></tr>";
    }
    out += "</tbody></table></div>";
  }
  out += "</section>";

  out += "<section id=\"workers\" data-live><h2>Workers</h2>";
  if (study["workers"].empty()) {
    out += "<p>No worker has registered.</p>";
  } else {
    out +=
        "<div class=\"table-scroll\"><table><thead><tr><th>worker</th><th>host</th><th>pid</th>"
        "<th>job</th><th>running</th><th>finished</th><th>heartbeat</th><th>stopped</th></tr></"
        "thead><tbody>";
    for (const auto& w : study["workers"]) {
      const std::string job = w["job"].get<std::string>();
      out += "<tr>" + cell(w["id"]) + cell(w["host"]) + cell(w["pid"]) + "<td>" +
             esc(job.empty() ? "-" : job) + "</td>" + cell(w["running"]) + cell(w["finished"]) +
             "<td>" + time_text(w["heartbeat_at"].get<double>()) + "</td><td>" +
             (w["stopped_at"].is_number() ? time_text(w["stopped_at"].get<double>()) : "-") +
             (w["lost"].get<bool>() ? " (lost)" : "") + "</td></tr>";
    }
    out += "</tbody></table></div>";
  }
  out += "</section>";

  out += "<div id=\"figures\" data-live>" + figures_html + "</div>";
  out += trials_section(study, trials);
  return out;
}

std::string trial_body(const std::string& study_name, const Json& trial,
                       const std::map<std::int64_t, std::string>& top_views) {
  std::string out = "<p><a href=\"" + esc(study_link(study_name)) + "\">back to study " +
                    esc(study_name) + "</a></p>";
  out += "<section id=\"trial\" data-live><h2>Trial " +
         std::to_string(trial["number"].get<std::int64_t>()) + "</h2>";
  out += "<p>step " + esc(trial["step"].get<std::string>()) + ", key " +
         esc(trial["key"].get<std::string>()) + ", state <span id=\"trial-state\">" +
         esc(trial["state"].get<std::string>()) + "</span>, objective " +
         esc(text_of(trial["objective"])) + "</p>";
  out +=
      "<div class=\"table-scroll\"><table id=\"config\"><thead><tr><th>parameter</th>"
      "<th>value</th></tr></thead><tbody>";
  for (const auto& [key, value] : trial["config"].items()) {
    out += "<tr><td>" + esc(key) + "</td><td class=\"text\">" + esc(text_of(value)) + "</td></tr>";
  }
  out += "</tbody></table></div></section>";
  out += "<section id=\"runs\" data-live><h2>Runs</h2>";
  if (trial["runs"].empty()) out += "<p>No run queued yet.</p>";
  for (const auto& run : trial["runs"]) {
    const auto id = run["id"].get<std::int64_t>();
    out += fmt::format(
        "<div class=\"run\" id=\"run-{}\"><h3>Run {}: {} frames {}..{} repeat {}</h3>", id, id,
        esc(run["sequence"].get<std::string>()), run["first_frame"].get<std::int64_t>(),
        run["end_frame"].get<std::int64_t>(), run["repeat"].get<std::int64_t>());
    out += "<p>state " + esc(run["state"].get<std::string>()) + ", attempts " +
           text_of(run["attempts"]) + ", queued " + time_text(run["queued_at"].get<double>()) +
           ", started " + time_text(run["started_at"].get<double>()) + ", finished " +
           time_text(run["finished_at"].get<double>()) + "</p>";
    const auto& r = run["result"];
    if (r.is_object()) {
      out += "<table><tbody>";
      out += "<tr><th>outcome</th><td class=\"text outcome\">" +
             esc(r["outcome"].get<std::string>()) + "</td></tr>";
      out += "<tr><th>cause</th><td class=\"text cause\">" + esc(r["cause"].get<std::string>()) +
             "</td></tr>";
      out += "<tr><th>ATE rmse</th>" + cell(r["ate_rmse"]) + "</tr>";
      out += "<tr><th>wall time</th><td>" +
             fmt::format("{:.2f} s", r["wall_seconds"].get<double>()) + "</td></tr>";
      out += "<tr><th>CPU time</th><td>" + fmt::format("{:.2f} s", r["cpu_seconds"].get<double>()) +
             "</td></tr>";
      out += "<tr><th>peak memory</th><td>" +
             fmt::format("{:.1f} MB",
                         static_cast<double>(r["peak_rss_kb"].get<std::int64_t>()) / 1024.0) +
             "</td></tr>";
      out += "<tr><th>exit</th><td>" + esc(text_of(r["exit_code"])) + " / signal " +
             esc(text_of(r["signal"])) + "</td></tr>";
      out += "</tbody></table>";
      std::string files;
      for (const auto& f : run["files"]) {
        files += (files.empty() ? "" : " ") + std::string("<a href=\"") +
                 esc(f["url"].get<std::string>()) + "\">" + esc(f["role"].get<std::string>()) +
                 "</a>";
      }
      out += "<p>files: " + (files.empty() ? std::string("none readable") : files) + "</p>";
      const auto tail = r["stderr_tail"].get<std::string>();
      out += "<p>stderr tail:</p><pre class=\"tail\">" +
             esc(tail.empty() ? std::string("(empty)") : tail) + "</pre>";
      const auto view = top_views.find(id);
      if (view != top_views.end()) out += view->second;
    }
    out += "</div>";
  }
  return out + "</section>";
}

}  // namespace slamtune::serve
