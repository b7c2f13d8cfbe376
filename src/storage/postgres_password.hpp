#pragma once
// A PostgreSQL URL's password, kept off other processes' command lines. Workers that the
// driver starts (Slurm tasks) get the URL without it and read the password from a pgpass file
// of mode 0600 that PGPASSFILE names, as libpq does for any PostgreSQL client: `ps` shows
// every user each process's argv, and a batch script is world-readable by default.

#include <filesystem>
#include <optional>
#include <string>

namespace slamtune::storage {

struct SeparatedPassword {
  std::string url;                      // the URL without its password
  std::optional<std::string> password;  // none: the URL held none (~/.pgpass or PGPASSWORD)
  std::string pgpass_line;              // host:port:database:user:password, escaped for libpq
};

// Splits a postgresql:// or postgres:// URL's password (in its user part or as ?password=)
// from the rest. Any other URL comes back as it is, without a password.
SeparatedPassword separate_password(const std::string& url);

// Writes `text` to `path` with mode 0600 from its first byte (replacing the file): a pgpass
// file (libpq ignores a wider one) or a batch script that names one.
void write_private_file(const std::filesystem::path& path, const std::string& text);

}  // namespace slamtune::storage
