#pragma once
// What to do when libpq cannot connect, from its message: one hint, fit to the cause (a
// server that is not there, a database or role that does not exist, a missing or wrong
// password), and none that repeats what libpq already says.

#include <string>

namespace slamtune::storage {

std::string connection_hint(const std::string& libpq_message);

}  // namespace slamtune::storage
