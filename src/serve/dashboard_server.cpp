#include "serve/dashboard_server.hpp"

#include <fmt/format.h>
#include <httplib.h>

#include <unistd.h>

#include <fstream>
#include <limits>
#include <map>
#include <mutex>
#include <sstream>
#include <thread>

#include "core/input_error.hpp"
#include "method/study_results.hpp"
#include "report/html_page.hpp"
#include "report/study_sections.hpp"
#include "serve/access_token.hpp"
#include "serve/byte_answering_server.hpp"
#include "serve/dashboard_json.hpp"
#include "serve/html_views.hpp"
#include "serve/request_parsing.hpp"
#include "serve/run_files.hpp"
#include "serve/static_assets.hpp"
#include "serve/study_figures.hpp"

namespace slamtune::serve {
namespace {

struct NotFound : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// How long the first request for a study's figures waits for them before the page is sent
// with "being drawn" (the live update brings them).
constexpr std::chrono::milliseconds kFirstFigureWait{1500};
constexpr std::size_t kMaxFileBytes = 16u << 20;
// A token request may wait (long polling) up to this long for a change; the pool has a thread
// for each open page beyond the requests being served.
constexpr std::int64_t kMaxTokenWaitMs = 25'000;
constexpr std::size_t kServerThreads = 32;

std::string status_text(int status) {
  switch (status) {
    case 400:
      return "Bad Request";
    case 401:
      return "Unauthorized";
    case 404:
      return "Not Found";
    default:
      return "Error";
  }
}

// When the request being handled on this thread arrived (httplib runs a request's pre- and
// post-routing handlers on the thread that serves it): the Server-Timing header of every answer
// says how long the server spent, which bench/serve_speed.cpp reads.
thread_local std::chrono::steady_clock::time_point request_start;

std::multimap<std::string, std::string> params_of(const httplib::Request& req) {
  return {req.params.begin(), req.params.end()};
}

}  // namespace

struct DashboardServer::Impl {
  ServeOptions options;
  std::string storage_url;
  std::unique_ptr<storage::Storage> storage;
  std::shared_ptr<const studyfile::StudyFile> given_file;
  std::mutex files_mutex;
  std::map<std::string, std::shared_ptr<const studyfile::StudyFile>> files_by_path;
  std::map<std::string, std::string> file_errors;  // why a study file could not be read
  std::unique_ptr<StudyFigures> figures;
  std::mutex cache_mutex;
  std::map<storage::StudyId, std::pair<std::string, Json>> summaries, details;
  std::mutex views_mutex;
  std::map<storage::RunId, std::string> top_views;
  std::filesystem::path scratch;
  ByteAnsweringServer server;
  int port = 0;

  explicit Impl(const ServeOptions& given) : options(given) {
    check_serve_options(options);
    if (!options.study_file.empty()) {
      given_file =
          std::make_shared<studyfile::StudyFile>(studyfile::load_study_file(options.study_file));
    }
    storage_url = options.storage.empty() ? given_file->storage : options.storage;
    storage = storage::open_storage_read_only(storage_url);
    if (given_file && !storage->find_study(given_file->name)) {
      throw InputError(options.study_file, 1,
                       fmt::format("storage {} holds no study '{}' yet (start it with 'slamtune "
                                   "study run {}', or pass --storage)",
                                   storage_url, given_file->name, options.study_file));
    }
    const std::string url = storage_url;
    figures =
        std::make_unique<StudyFigures>([url] { return storage::open_storage_read_only(url); });
    scratch = std::filesystem::temp_directory_path() /
              fmt::format("slamtune-serve-views-{}-{}", ::getpid(), static_cast<void*>(this));
    routes();
  }

  ~Impl() {
    std::error_code ec;
    std::filesystem::remove_all(scratch, ec);
  }

  // --- lookups

  storage::StudyInfo study_named(const std::string& name) {
    const auto info = storage->find_study(name);
    if (!info) throw NotFound(fmt::format("no study '{}' in {}", name, storage_url));
    return *info;
  }

  std::shared_ptr<const studyfile::StudyFile> file_for(const storage::StudyInfo& info) {
    if (given_file && given_file->name == info.name) return given_file;
    const auto it = info.attributes.find("study_file");
    if (it == info.attributes.end() || !it->is_string()) return nullptr;
    const auto path = it->get<std::string>();
    std::lock_guard lock(files_mutex);
    const auto cached = files_by_path.find(path);
    if (cached != files_by_path.end()) return cached->second;
    std::shared_ptr<const studyfile::StudyFile> file;
    try {
      auto loaded = studyfile::load_study_file(path);
      if (loaded.name == info.name)
        file = std::make_shared<studyfile::StudyFile>(std::move(loaded));
    } catch (const std::exception& e) {
      // Moved or edited into something unreadable: the pages say there are no figures, and why.
      file_errors[path] = e.what();
    }
    files_by_path[path] = file;
    return file;
  }

  Json cached(std::map<storage::StudyId, std::pair<std::string, Json>>& cache,
              const storage::StudyInfo& info, const std::string& token,
              const std::function<Json()>& make) {
    {
      std::lock_guard lock(cache_mutex);
      const auto it = cache.find(info.id);
      if (it != cache.end() && it->second.first == token) return it->second.second;
    }
    Json made = make();
    std::lock_guard lock(cache_mutex);
    cache[info.id] = {token, made};
    return made;
  }

  Json summary(const storage::StudyInfo& info, const std::string& token) {
    return cached(summaries, info, token, [&] {
      return study_summary_json(*storage, info, file_for(info).get(), now_unix());
    });
  }

  Json detail(const storage::StudyInfo& info, const std::string& token) {
    return cached(details, info, token, [&] {
      return study_detail_json(*storage, info, file_for(info).get(), now_unix());
    });
  }

  // The token now, or (with ?since=T&wait=MS) once it differs from T, checked every 100 ms, or
  // when MS have passed: a page learns of a finished run within ~0.1 s without asking again.
  Json token_answer(const httplib::Request& req, const std::function<std::string()>& token_now) {
    std::string since;
    std::int64_t wait_ms = 0;
    if (req.has_param("wait")) {
      wait_ms = parse_whole_number(req.get_param_value("wait"), "wait", 0, kMaxTokenWaitMs);
    }
    if (req.has_param("since")) since = req.get_param_value("since");
    const auto until = std::chrono::steady_clock::now() + std::chrono::milliseconds(wait_ms);
    std::string token = token_now();
    while (!since.empty() && token == since && std::chrono::steady_clock::now() < until &&
           server.is_running()) {
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
      token = token_now();
    }
    return Json{{"token", token}};
  }

  std::string all_studies_token() {
    std::string token;
    for (const auto& info : storage->list_studies()) {
      token += std::to_string(info.id) + ":" + storage->change_token(info.id) + ";";
    }
    return token;
  }

  Json studies() {
    Json out = Json::array();
    for (const auto& info : storage->list_studies()) {
      out.push_back(summary(info, storage->change_token(info.id)));
    }
    return out;
  }

  FigureSnapshot figures_of(const storage::StudyInfo& info, const std::string& token) {
    auto snapshot = figures->get(info, file_for(info), token, kFirstFigureWait);
    const auto it = info.attributes.find("study_file");
    if (!snapshot.error.empty() && it != info.attributes.end() && it->is_string()) {
      std::lock_guard lock(files_mutex);
      const auto error = file_errors.find(it->get<std::string>());
      if (error != file_errors.end()) snapshot.error += " (" + error->second + ")";
    }
    return snapshot;
  }

  static std::string figures_html(const FigureSnapshot& snapshot) {
    if (!snapshot.error.empty()) {
      return "<section><h2>Figures</h2><p class=\"muted\">" + report::html_escape(snapshot.error) +
             "</p></section>";
    }
    if (snapshot.token.empty()) {
      return "<section><h2>Figures</h2><p class=\"muted\">The figures are being drawn; they "
             "appear here when ready.</p></section>";
    }
    std::string note = fmt::format(
        "<p class=\"muted\">Figures drawn in {:.2f} s{}.</p>", snapshot.seconds,
        snapshot.computing ? "; a newer drawing follows (large studies are redrawn every few "
                             "seconds at most)"
                           : "");
    return note + snapshot.html;
  }

  std::string top_view_html(const storage::RunRecord& run, const studyfile::StudyFile* file) {
    const bool final = run.state == storage::RunState::finished;
    if (final) {
      std::lock_guard lock(views_mutex);
      const auto it = top_views.find(run.id);
      if (it != top_views.end()) return it->second;
    }
    std::string html;
    if (!file) {
      html =
          "<p class=\"muted\">No top view: the study file is not known or not readable, so "
          "the sequence's ground truth cannot be found.</p>";
    } else {
      const auto view = method::run_view(run);
      const auto dir = scratch / std::to_string(run.id);
      std::error_code ec;
      std::filesystem::create_directories(dir, ec);
      auto drawn = report::top_view_figure(
          *file, run.spec.sequence, {{"run " + std::to_string(run.id), &view}}, {dir, false});
      if (const auto* figure = std::get_if<report::Figure>(&drawn)) {
        html = "<figure class=\"top-view\">" +
               report::inline_svg(figure->svg, fmt::format("run{}-", run.id)) + "<figcaption>" +
               report::html_escape(figure->caption) + "</figcaption></figure>";
      } else {
        html =
            "<p class=\"muted\">No top view: " + report::html_escape(std::get<std::string>(drawn)) +
            ".</p>";
      }
    }
    if (final) {
      std::lock_guard lock(views_mutex);
      top_views[run.id] = html;
    }
    return html;
  }

  storage::TrialRecord trial_of(const storage::StudyInfo& info, const std::string& number_text) {
    const auto number = parse_whole_number(number_text, "trial number", 0, 1'000'000'000'000);
    const auto trial = storage->trial_by_number(info.id, number);
    if (!trial) throw NotFound(fmt::format("study '{}' has no trial {}", info.name, number));
    return *trial;
  }

  storage::RunRecord run_of(const std::string& id_text) {
    const auto id =
        parse_whole_number(id_text, "run id", 1, std::numeric_limits<std::int64_t>::max());
    try {
      return storage->run(id);
    } catch (const std::out_of_range&) {
      throw NotFound(fmt::format("no run {}", id));
    }
  }

  // --- responses

  using Handler = std::function<void(const httplib::Request&, httplib::Response&)>;

  // Every handler's failure becomes a status with its reason, as JSON under /api/ and as a page
  // elsewhere; nothing escapes to end the server.
  static Handler guarded(bool api, Handler handler) {
    return [api, handler](const httplib::Request& req, httplib::Response& res) {
      int status = 500;
      std::string message;
      try {
        handler(req, res);
        return;
      } catch (const BadRequest& e) {
        status = 400;
        message = e.what();
      } catch (const NotFound& e) {
        status = 404;
        message = e.what();
      } catch (const InputError& e) {
        status = 400;
        message = e.what();
      } catch (const std::exception& e) {
        message = std::string("internal error: ") + e.what();
      }
      send_error(res, status, message, api);
    };
  }

  static void send_error(httplib::Response& res, int status, const std::string& message, bool api) {
    res.status = status;
    if (api) {
      res.set_content(Json{{"error", message}, {"status", status}}.dump(
                          -1, ' ', false, Json::error_handler_t::replace),
                      "application/json");
    } else {
      res.set_content(page_html(fmt::format("{} {}", status, status_text(status)),
                                "<p>" + report::html_escape(message) + "</p>", ""),
                      "text/html; charset=utf-8");
    }
  }

  static void send_json(httplib::Response& res, const Json& json) {
    res.set_content(json.dump(), "application/json");
  }

  static void send_html(httplib::Response& res, const std::string& html) {
    res.set_content(html, "text/html; charset=utf-8");
  }

  void routes() {
    handlers();
    static_routes();
    json_routes();
    page_routes();
  }

  // Limits, the token check before any route, the headers after every answer, and the error
  // pages.
  void handlers() {
    server.new_task_queue = [] { return new httplib::ThreadPool(kServerThreads); };
    server.set_payload_max_length(64 * 1024);
    server.set_read_timeout(5, 0);
    server.set_write_timeout(5, 0);
    server.set_pre_routing_handler([this](const httplib::Request& req, httplib::Response& res) {
      request_start = std::chrono::steady_clock::now();
      if (options.token.empty()) return httplib::Server::HandlerResponse::Unhandled;
      TokenSources sources{req.get_header_value("Authorization"),
                           req.get_header_value("X-Slamtune-Token"), req.get_header_value("Cookie"),
                           req.has_param("token") ? req.get_param_value("token") : ""};
      if (request_has_token(sources, options.token)) {
        // A browser opened with ?token=T keeps it as a cookie for the pages it loads next.
        if (!sources.query_token.empty()) {
          res.set_header("Set-Cookie", std::string(kTokenCookie) + "=" + options.token +
                                           "; Path=/; HttpOnly; SameSite=Strict");
        }
        return httplib::Server::HandlerResponse::Unhandled;
      }
      res.set_header("WWW-Authenticate", "Bearer");
      send_error(res, 401,
                 "this server needs its token: header 'Authorization: Bearer T', header "
                 "X-Slamtune-Token, cookie slamtune_token, or ?token=T once in a browser",
                 req.path.starts_with("/api/"));
      return httplib::Server::HandlerResponse::Handled;
    });
    server.set_post_routing_handler([](const httplib::Request&, httplib::Response& res) {
      // Even if something slipped through escaping, no script but ours would run.
      res.set_header("Content-Security-Policy",
                     "default-src 'none'; script-src 'self'; style-src 'self' 'unsafe-inline'; "
                     "img-src 'self' data:; connect-src 'self'; form-action 'self'; "
                     "frame-ancestors 'none'; base-uri 'none'");
      res.set_header("X-Content-Type-Options", "nosniff");
      res.set_header("Referrer-Policy", "no-referrer");
      res.set_header("Cache-Control", "no-store");
      const auto spent = std::chrono::steady_clock::now() - request_start;
      res.set_header(
          "Server-Timing",
          fmt::format("app;dur={:.3f}", std::chrono::duration<double, std::milli>(spent).count()));
    });
    server.set_error_handler([](const httplib::Request& req, httplib::Response& res) {
      if (!res.body.empty()) return;  // a handler's own error page
      send_error(res, res.status,
                 res.status == 404 ? "no such page: " + req.path : "the request cannot be served",
                 req.path.starts_with("/api/"));
    });
    server.set_exception_handler(
        [](const httplib::Request& req, httplib::Response& res, std::exception_ptr) {
          send_error(res, 500, "internal error", req.path.starts_with("/api/"));
        });
  }

  void static_routes() {
    server.Get("/static/live.js", [](const httplib::Request&, httplib::Response& res) {
      res.set_content(std::string(kLiveScript), "text/javascript; charset=utf-8");
    });
    server.Get("/static/dashboard.css", [](const httplib::Request&, httplib::Response& res) {
      res.set_content(report::page_style() + std::string(kDashboardStyle),
                      "text/css; charset=utf-8");
    });
  }

  void json_routes() {
    // --- JSON. A study name may hold a slash, so it is matched greedily and the longer
    // routes come first (httplib tries them in order, each against the whole path).
    server.Get("/api/studies",
               guarded(true, [this](const auto&, auto& res) { send_json(res, studies()); }));
    server.Get("/api/token", guarded(true, [this](const auto& req, auto& res) {
                 send_json(res, token_answer(req, [this] { return all_studies_token(); }));
               }));
    server.Get(R"(/api/studies/(.+)/token)", guarded(true, [this](const auto& req, auto& res) {
                 const auto info = study_named(req.matches[1]);
                 send_json(res, token_answer(req, [&] { return storage->change_token(info.id); }));
               }));
    server.Get(R"(/api/studies/(.+)/trials/([^/]+))",
               guarded(true, [this](const auto& req, auto& res) {
                 const auto info = study_named(req.matches[1]);
                 send_json(res, trial_json(*storage, trial_of(info, req.matches[2])));
               }));
    server.Get(R"(/api/studies/(.+)/trials)", guarded(true, [this](const auto& req, auto& res) {
                 const auto info = study_named(req.matches[1]);
                 send_json(res, trials_json(*storage, info, parse_trial_query(params_of(req))));
               }));
    server.Get(R"(/api/studies/(.+))", guarded(true, [this](const auto& req, auto& res) {
                 const auto info = study_named(req.matches[1]);
                 const auto token = storage->change_token(info.id);
                 Json out = detail(info, token);
                 const auto drawn = figures_of(info, token);
                 out["figures"] = drawn.error.empty() ? drawn.json : Json{{"error", drawn.error}};
                 out["token"] = token;
                 send_json(res, out);
               }));
    server.Get(R"(/api/runs/([^/]+))", guarded(true, [this](const auto& req, auto& res) {
                 send_json(res, run_json(run_of(req.matches[1])));
               }));
  }

  void page_routes() {
    // --- pages
    server.Get("/", guarded(false, [this](const auto&, auto& res) {
                 send_html(res,
                           page_html("slamtune studies", studies_body(studies()), "/api/token"));
               }));
    server.Get(
        R"(/studies/(.+)/trials/([^/]+))", guarded(false, [this](const auto& req, auto& res) {
          const auto info = study_named(req.matches[1]);
          const auto trial = trial_of(info, req.matches[2]);
          const auto json = trial_json(*storage, trial);
          const auto file = file_for(info);
          std::map<std::int64_t, std::string> views;
          storage::RunFilter filter;
          filter.trial = trial.id;
          for (const auto& run : storage->list_runs(info.id, filter)) {
            if (run.result) views[run.id] = top_view_html(run, file.get());
          }
          send_html(res, page_html(fmt::format("study {}: trial {}", info.name, trial.number),
                                   trial_body(info.name, json, views),
                                   "/api/studies/" + url_encode(info.name) + "/token"));
        }));
    server.Get(R"(/studies/(.+)/trials)", guarded(false, [this](const auto& req, auto& res) {
                 // The jump form: ?number=N goes to that trial's page.
                 const auto info = study_named(req.matches[1]);
                 if (!req.has_param("number")) throw BadRequest("give ?number=N, a trial number");
                 const auto trial = trial_of(info, req.get_param_value("number"));
                 res.set_redirect(
                     fmt::format("/studies/{}/trials/{}", url_encode(info.name), trial.number));
               }));
    server.Get(R"(/studies/(.+))", guarded(false, [this](const auto& req, auto& res) {
                 const auto info = study_named(req.matches[1]);
                 const auto query = parse_trial_query(params_of(req));
                 const auto token = storage->change_token(info.id);
                 const auto body =
                     study_body(detail(info, token), figures_html(figures_of(info, token)),
                                trials_json(*storage, info, query));
                 send_html(res, page_html("study " + info.name, body,
                                          "/api/studies/" + url_encode(info.name) + "/token"));
               }));
    server.Get(R"(/runs/([^/]+)/files/(.+))", guarded(false, [this](const auto& req, auto& res) {
                 const auto run = run_of(req.matches[1]);
                 const auto file = find_run_file(run, req.matches[2]);
                 if (!file) {
                   throw NotFound("run " + std::to_string(run.id) + " has no file " +
                                  std::string(req.matches[2]));
                 }
                 std::ifstream in(file->canonical, std::ios::binary);
                 std::string bytes(kMaxFileBytes, '\0');
                 in.read(bytes.data(), static_cast<std::streamsize>(bytes.size()));
                 bytes.resize(static_cast<std::size_t>(in.gcount()));
                 // Always plain text: a log that holds HTML is shown, never rendered.
                 res.set_content(bytes, "text/plain; charset=utf-8");
               }));

    server.Get(R"(/runs/([^/]+))", guarded(false, [this](const auto& req, auto& res) {
                 const auto run = run_of(req.matches[1]);
                 const auto trial = storage->trial(run.trial);
                 std::string name;
                 for (const auto& info : storage->list_studies()) {
                   if (info.id == run.study) name = info.name;
                 }
                 res.set_redirect(fmt::format("/studies/{}/trials/{}#run-{}", url_encode(name),
                                              trial.number, run.id));
               }));
  }
};

DashboardServer::DashboardServer(const ServeOptions& options)
    : impl_(std::make_unique<Impl>(options)) {}

DashboardServer::~DashboardServer() {
  stop();
}

int DashboardServer::bind() {
  auto& s = impl_->server;
  const auto& o = impl_->options;
  // cpp-httplib sets SO_REUSEPORT by default, with which a second server binds the same port and
  // the kernel shares the connections between the two. SO_REUSEADDR alone only allows a restart
  // while old connections linger in TIME_WAIT; a port another server holds stays refused.
  s.set_socket_options([](socket_t sock) {
    int yes = 1;
    ::setsockopt(sock, SOL_SOCKET, SO_REUSEADDR, &yes, sizeof(yes));
  });
  const std::string host = o.host == "[::1]" ? "::1" : o.host;
  if (o.port == 0) {
    impl_->port = s.bind_to_any_port(host);
    if (impl_->port <= 0) throw InputError("--host", 0, fmt::format("cannot listen on {}", o.host));
  } else {
    if (!s.bind_to_port(host, o.port)) {
      throw InputError("--port", 0,
                       fmt::format("cannot listen on {}:{} (in use, or not an address of this "
                                   "machine)",
                                   o.host, o.port));
    }
    impl_->port = o.port;
  }
  return impl_->port;
}

void DashboardServer::run() {
  impl_->server.listen_after_bind();
}

ConnectionAnswers DashboardServer::answer_bytes(std::string_view connection) {
  return impl_->server.answer_bytes(connection);
}

void DashboardServer::stop() {
  if (impl_) impl_->server.stop();
}

std::string DashboardServer::url() const {
  const auto& host = impl_->options.host;
  const bool v6 = host.find(':') != std::string::npos && !host.starts_with("[");
  return fmt::format("http://{}:{}", v6 ? "[" + host + "]" : host, impl_->port);
}

std::string DashboardServer::storage_url() const {
  return impl_->storage_url;
}

}  // namespace slamtune::serve
