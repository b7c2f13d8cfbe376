#include "storage/postgres_password.hpp"

#include <fcntl.h>
#include <libpq-fe.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <map>
#include <memory>
#include <stdexcept>

namespace slamtune::storage {
namespace {

// A pgpass field: ':' and '\' are escaped with '\'; an empty field matches anything.
std::string pgpass_field(const std::string& value) {
  if (value.empty()) return "*";
  std::string out;
  for (const char c : value) {
    if (c == ':' || c == '\\') out += '\\';
    out += c;
  }
  return out;
}

// The URL with the password of its user part ("user:secret@") and any password=... parameter
// taken out; the rest is kept byte for byte.
std::string without_password(const std::string& url) {
  std::string out = url;
  const auto scheme = out.find("://");
  const auto authority_end = out.find_first_of("/?", scheme + 3);
  const auto at = out.rfind('@', authority_end == std::string::npos ? out.size() : authority_end);
  if (at != std::string::npos && at > scheme) {
    const auto colon = out.find(':', scheme + 3);
    if (colon != std::string::npos && colon < at) out.erase(colon, at - colon);
  }
  const auto query = out.find('?');
  if (query == std::string::npos) return out;
  std::string kept;
  std::size_t start = query + 1;
  while (start <= out.size()) {
    auto end = out.find('&', start);
    if (end == std::string::npos) end = out.size();
    const std::string parameter = out.substr(start, end - start);
    if (!parameter.starts_with("password=") && !parameter.empty())
      kept += (kept.empty() ? "" : "&") + parameter;
    start = end + 1;
  }
  return out.substr(0, query) + (kept.empty() ? "" : "?" + kept);
}

}  // namespace

SeparatedPassword separate_password(const std::string& url) {
  SeparatedPassword out{url, std::nullopt, ""};
  if (!url.starts_with("postgresql://") && !url.starts_with("postgres://")) return out;
  char* error = nullptr;
  // libpq's own parser: percent-decoding, IPv6 hosts and parameters as libpq reads them.
  std::unique_ptr<PQconninfoOption, void (*)(PQconninfoOption*)> options(
      PQconninfoParse(url.c_str(), &error), PQconninfoFree);
  if (error) PQfreemem(error);
  if (!options) return out;  // the storage reports a bad URL itself when it connects
  std::map<std::string, std::string> values;
  for (const auto* option = options.get(); option->keyword; ++option)
    if (option->val) values[option->keyword] = option->val;
  const auto password = values.find("password");
  if (password == values.end() || password->second.empty()) return out;
  out.url = without_password(url);
  out.password = password->second;
  // A host list ("h1,h2") or a socket folder: any host, the URL names the server already.
  const std::string host =
      values["host"].find_first_of(",/") == std::string::npos ? values["host"] : std::string();
  const std::string port =
      values["port"].find(',') == std::string::npos ? values["port"] : std::string();
  out.pgpass_line = pgpass_field(host) + ":" + pgpass_field(port) + ":" +
                    pgpass_field(values["dbname"]) + ":" + pgpass_field(values["user"]) + ":" +
                    pgpass_field(password->second);
  return out;
}

void write_private_file(const std::filesystem::path& path, const std::string& text) {
  // Created at 0600, and forced to it if it existed wider.
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0600);
  if (fd < 0)
    throw std::runtime_error("cannot write " + path.string() + ": " + std::strerror(errno));
  const bool ok = ::fchmod(fd, 0600) == 0 &&
                  ::write(fd, text.data(), text.size()) == static_cast<ssize_t>(text.size());
  const int saved = errno;
  ::close(fd);
  if (!ok) throw std::runtime_error("cannot write " + path.string() + ": " + std::strerror(saved));
}

}  // namespace slamtune::storage
