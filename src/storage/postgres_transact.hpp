#pragma once
// Inside the PostgreSQL backend (postgres_storage.cpp, postgres_dashboard_reads.cpp): the
// connection, which failures are a lost connection, and the transaction runner that reconnects
// and repeats.

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <pqxx/pqxx>
#include <stdexcept>
#include <string>
#include <thread>

#include "storage/postgres_storage.hpp"

namespace slamtune::storage {

// The connection with the hot statements of workers prepared on it (postgres_statements.cpp):
// a claim, a finish or a heartbeat is then executed without being parsed and planned again,
// which is most of the server's CPU per statement. A new connection (after a lost one)
// prepares them again.
struct PostgresConnection {
  explicit PostgresConnection(const std::string& conninfo);
  pqxx::connection connection;
};

namespace postgres_errors {

// A connection that went away (server restart, network) rather than a statement that failed.
// 08: connection exceptions; 57P01-57P03: the server is shutting down or starting up.
inline bool is_connection_loss(const std::exception& error) {
  if (dynamic_cast<const pqxx::broken_connection*>(&error)) return true;
  if (dynamic_cast<const pqxx::in_doubt_error*>(&error)) return true;
  if (dynamic_cast<const pqxx::statement_completion_unknown*>(&error)) return true;
  if (const auto* sql = dynamic_cast<const pqxx::sql_error*>(&error)) {
    const std::string state = sql->sqlstate();
    return state.starts_with("08") || state.starts_with("57P");
  }
  return false;
}

// Deadlocks and serialization failures are retried at once: the transaction was rolled back.
inline bool is_retryable_conflict(const std::exception& error) {
  return dynamic_cast<const pqxx::deadlock_detected*>(&error) != nullptr ||
         dynamic_cast<const pqxx::serialization_failure*>(&error) != nullptr;
}

}  // namespace postgres_errors

// Reads and single-statement writes use pqxx::nontransaction: one round trip instead of three
// (BEGIN, the statement, COMMIT), which is most of what the driver does per trial.
template <class Transaction, class Body>
auto PostgresStorage::transact(const char* what, Body&& body) {
  const auto give_up_at = std::chrono::steady_clock::now() + options_.retry_for;
  auto backoff = std::chrono::milliseconds(50);
  bool retrying = false;
  for (;;) {
    try {
      if (!connection_ || !connection_->connection.is_open()) connect();
      Transaction tx(connection_->connection);
      auto result = body(tx, retrying);
      tx.commit();
      return result;
    } catch (const std::exception& e) {
      const bool lost = postgres_errors::is_connection_loss(e);
      if (!lost && !postgres_errors::is_retryable_conflict(e)) throw;
      if (lost) connection_.reset();
      if (std::chrono::steady_clock::now() + backoff > give_up_at) {
        throw std::runtime_error(
            fmt::format("{}: {} failed and the connection did not come back "
                        "within {} s: {}",
                        url_, what, options_.retry_for.count() / 1000, e.what()));
      }
      // After a lost connection the previous attempt may have committed; the body checks.
      retrying = retrying || lost;
      if (lost) {
        std::this_thread::sleep_for(backoff);
        backoff = std::min(backoff * 2, std::chrono::milliseconds(2000));
      }
    }
  }
}

}  // namespace slamtune::storage
