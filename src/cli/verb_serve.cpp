// slamtune serve: the live dashboard of a storage's studies over HTTP, read-only.
#include <pthread.h>
#include <csignal>
#include <iostream>
#include <thread>

#include "cli/verb_registry.hpp"
#include "core/input_error.hpp"
#include "serve/dashboard_server.hpp"

namespace {

const slamtune::cli::VerbRegistrar reg{
    75, "serve", [](CLI::App& app, int& exit_code) {
      auto args = std::make_shared<slamtune::serve::ServeOptions>();
      auto* sub =
          app.add_subcommand("serve",
                             "Live dashboard of the studies in a storage (HTTP, read-only; see "
                             "docs/usage/serve.md)");
      sub->add_option("file", args->study_file, "study file (YAML): its storage and figures");
      sub->add_option("--storage", args->storage, "storage URL (default: the file's storage:)");
      sub->add_option("--host", args->host, "address to listen on (default 127.0.0.1)");
      sub->add_option("--port", args->port, "TCP port (default 8080; 0: any free port)");
      sub->add_option("--token", args->token,
                      "required of every request (header, cookie or ?token=); needed for a "
                      "--host other than loopback");
      sub->callback([args, &exit_code] {
        // Ctrl-C and SIGTERM stop the server cleanly: blocked in every thread (set before any
        // thread starts) and taken by one that waits for them.
        sigset_t stop_signals;
        sigemptyset(&stop_signals);
        sigaddset(&stop_signals, SIGINT);
        sigaddset(&stop_signals, SIGTERM);
        pthread_sigmask(SIG_BLOCK, &stop_signals, nullptr);
        slamtune::serve::DashboardServer server(*args);
        server.bind();
        std::cout << "serve: " << server.url() << " reading " << server.storage_url()
                  << " (read-only); Ctrl-C stops" << std::endl;
        std::thread waiter([&] {
          int signal = 0;
          sigwait(&stop_signals, &signal);
          server.stop();
        });
        server.run();
        // run() also ends when the socket fails; let the waiter go in either case.
        pthread_kill(waiter.native_handle(), SIGTERM);
        waiter.join();
        exit_code = slamtune::kExitOk;
      });
    }};

}  // namespace
