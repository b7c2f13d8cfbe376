#pragma once
// Whether a target's program can be started at all, asked once before any run: a program that
// is not there is bad input (exit 2), not a study full of "crashed" runs.
//
// The rule of a target file's `executable:` (docs/usage/run.md): a value with a '/' is a path,
// relative to the target file's folder; a bare name is a program on PATH, as a shell finds it.

#include <cstddef>
#include <string>

#include "target/target_spec.hpp"

namespace slamtune::target {

// Throws InputError(source, line, ...) naming the program and what to change when
// `spec.executable` is not an executable file (a path) or is on no PATH folder (a bare name).
void require_startable_program(const TargetSpec& spec, const std::string& source, std::size_t line);

}  // namespace slamtune::target
