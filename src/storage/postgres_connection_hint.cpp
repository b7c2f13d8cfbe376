#include "storage/postgres_connection_hint.hpp"

namespace slamtune::storage {

std::string connection_hint(const std::string& why) {
  const auto has = [&](const char* text) { return why.find(text) != std::string::npos; };
  constexpr const char* kPassword =
      "keep it in ~/.pgpass (a line HOST:PORT:DATABASE:USER:PASSWORD, mode 0600), in the file "
      "PGPASSFILE names, or in PGPASSWORD";
  if (has("refused") || has("timeout")) {
    const std::string start = "scripts/postgres-private.sh up DIR starts one";
    // libpq asks "Is the server running on that host and accepting TCP/IP connections?" itself.
    return has("Is the server running")
               ? start
               : "is the server running and listening there? (" + start + ")";
  }
  if (has("role") && has("does not exist"))
    return "create the role first (createuser NAME, or CREATE ROLE NAME LOGIN in psql), or name "
           "an existing user in the URL";
  if (has("does not exist")) return "create it first (createdb), or name an existing database";
  if (has("no password supplied"))
    return std::string("the server asks for a password: ") + kPassword;
  if (has("password authentication failed") || has("authentication"))
    return std::string("check the user and password: ") + kPassword;
  return "check the URL (postgresql://USER@HOST:PORT/DATABASE)";
}

}  // namespace slamtune::storage
