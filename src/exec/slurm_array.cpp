#include "exec/slurm_array.hpp"

#include <fmt/format.h>
#include <wordexp.h>

#include <fstream>
#include <iterator>
#include <sstream>
#include <stdexcept>

#include "core/input_error.hpp"
#include "storage/postgres_password.hpp"
#include "target/process.hpp"

namespace slamtune::exec {
namespace {

std::string shell_quote(const std::string& word) {
  std::string out = "'";
  for (const char c : word) {
    if (c == '\'')
      out += "'\\''";
    else
      out += c;
  }
  return out + "'";
}

std::string trim(std::string text) {
  while (!text.empty() && (text.back() == '\n' || text.back() == ' ' || text.back() == '\r'))
    text.pop_back();
  return text;
}

}  // namespace

std::vector<std::string> split_arguments(const std::string& text) {
  std::vector<std::string> words;
  if (text.find_first_not_of(" \t") == std::string::npos) return words;
  wordexp_t expanded{};
  // WRDE_NOCMD: $(...) and backticks are refused, nothing is run.
  const int rc = ::wordexp(text.c_str(), &expanded, WRDE_NOCMD);
  if (rc != 0) {
    if (rc == WRDE_NOSPACE) ::wordfree(&expanded);
    throw InputError("--sbatch-args", 0,
                     fmt::format("cannot split '{}' into arguments ({}); quote it as a shell "
                                 "would, without $(...) or unbalanced quotes",
                                 text,
                                 rc == WRDE_BADCHAR  ? "a character such as | & ; < > needs quotes"
                                 : rc == WRDE_CMDSUB ? "command substitution is not allowed"
                                                     : "syntax error"));
  }
  for (std::size_t i = 0; i < expanded.we_wordc; ++i) words.emplace_back(expanded.we_wordv[i]);
  ::wordfree(&expanded);
  return words;
}

SlurmArray::SlurmArray(SlurmArrayOptions options) : options_(std::move(options)) {
  std::filesystem::create_directories(options_.log_dir);
}

SlurmArray::~SlurmArray() {
  try {
    cancel_all();
  } catch (...) {  // a destructor must not throw; the jobs end at their idle exit anyway
  }
}

std::string SlurmArray::run(const std::vector<std::string>& argv, int* exit_code) {
  target::ProcessOptions process;
  process.argv = argv;
  process.workdir = options_.log_dir;
  process.stdout_file = options_.log_dir / ".slurm-command.out";
  process.stderr_file = options_.log_dir / ".slurm-command.err";
  process.timeout = options_.command_timeout;
  const auto result = target::run_process(process);
  // Each file is read on its own: streaming an empty rdbuf() sets the failbit, and sbatch's
  // stdout is empty exactly when it refuses, so its reason (on stderr) was dropped.
  const auto whole = [](const std::filesystem::path& path) {
    std::ifstream in(path);
    return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  };
  *exit_code = result.termination == target::Termination::exited ? result.exit_code : -1;
  if (result.termination == target::Termination::failed_to_start)
    return argv.front() + ": " + result.start_error;
  return whole(process.stdout_file) + whole(process.stderr_file);
}

std::vector<std::string> SlurmArray::sbatch_argv(int tasks, const std::filesystem::path& script,
                                                 bool test_only) const {
  std::vector<std::string> argv{"sbatch", "--parsable", fmt::format("--array=0-{}", tasks - 1),
                                "--job-name=" + options_.job_name,
                                "--output=" + (options_.log_dir / "slurm-%A_%a.out").string()};
  if (test_only) argv.push_back("--test-only");
  argv.insert(argv.end(), options_.sbatch_args.begin(), options_.sbatch_args.end());
  argv.push_back(script.string());
  return argv;
}

std::filesystem::path SlurmArray::write_script(const std::vector<std::string>& command) {
  // A batch script of its own per submission: the user can read exactly what ran.
  const auto script = options_.log_dir / fmt::format("worker-{}.sbatch", scripts_++);
  std::string text = "#!/bin/sh\n# Written by slamtune study run --executor slurm.\n";
  for (const auto& [name, value] : options_.environment)
    text += "export " + name + "=" + shell_quote(value) + "\n";
  text += "exec";
  for (const auto& word : command) text += ' ' + shell_quote(word);
  storage::write_private_file(script, text + '\n');
  return script;
}

void SlurmArray::check(int tasks, const std::vector<std::string>& command) {
  const auto script = options_.log_dir / "check.sbatch";
  std::string text = "#!/bin/sh\nexec";
  for (const auto& word : command) text += ' ' + shell_quote(word);
  storage::write_private_file(script, text + '\n');
  int code = 0;
  const std::string out = trim(run(sbatch_argv(tasks, script, true), &code));
  std::filesystem::remove(script);
  if (code != 0)
    throw InputError("--sbatch-args", 0,
                     fmt::format("sbatch refuses the workers: {}; fix --sbatch-args (or "
                                 "SLURM_CONF) and run again",
                                 out.empty() ? fmt::format("exit code {}", code) : out));
}

std::string SlurmArray::submit(int tasks, const std::vector<std::string>& command) {
  const auto script = write_script(command);
  int code = 0;
  const std::string out = trim(run(sbatch_argv(tasks, script, false), &code));
  if (code != 0)
    throw std::runtime_error(
        "sbatch refused the workers: " + (out.empty() ? fmt::format("exit code {}", code) : out) +
        "; the study is stored: run the same command with --resume once sbatch accepts them");
  // --parsable prints "JOBID" or "JOBID;CLUSTER".
  const std::string job = out.substr(0, out.find(';'));
  if (job.empty() || job.find_first_not_of("0123456789") != std::string::npos)
    throw std::runtime_error("sbatch answered '" + out + "', not a job id");
  jobs_.push_back(job);
  for (int i = 0; i < tasks; ++i) known_.insert(fmt::format("{}_{}", job, i));
  submitted_tasks_ += tasks;
  return job;
}

void SlurmArray::refresh() {
  if (jobs_.empty()) return;
  std::string list;
  for (const auto& job : jobs_) list += (list.empty() ? "" : ",") + job;
  int code = 0;
  // -r: one line per array task, pending ones included.
  const std::string out = run({"squeue", "-h", "-r", "-j", list, "-o", "%i|%T"}, &code);
  if (code != 0) {
    // squeue exits 1 with "Invalid job id" once every listed job has left the queue.
    if (out.find("Invalid job id") == std::string::npos) return;  // unknown: keep what we had
  }
  std::set<std::string> now;
  std::istringstream lines(code == 0 ? out : "");
  for (std::string line; std::getline(lines, line);) {
    const auto bar = line.find('|');
    if (bar == std::string::npos) continue;
    now.insert(line.substr(0, bar));
  }
  for (auto it = known_.begin(); it != known_.end();) {
    if (now.count(*it)) {
      ++it;
      continue;
    }
    EndedTask ended{*it, ""};
    int sacct_code = 0;
    const std::string state =
        trim(run({"sacct", "-n", "-X", "-P", "-j", *it, "-o", "State"}, &sacct_code));
    // Without accounting sacct prints a sentence instead of a state: keep only a state word.
    if (sacct_code == 0 && !state.empty() &&
        state.find_first_not_of("ABCDEFGHIJKLMNOPQRSTUVWXYZ_+ ") == std::string::npos)
      ended.state = state;
    ended_.push_back(std::move(ended));
    it = known_.erase(it);
  }
  live_ = std::move(now);
}

std::set<std::string> SlurmArray::live() {
  refresh();
  return live_;
}

std::vector<EndedTask> SlurmArray::ended() {
  std::vector<EndedTask> out;
  out.swap(ended_);
  return out;
}

void SlurmArray::cancel_all() {
  if (jobs_.empty()) return;
  std::vector<std::string> argv{"scancel"};
  argv.insert(argv.end(), jobs_.begin(), jobs_.end());
  int code = 0;
  run(argv, &code);
  jobs_.clear();
  known_.clear();
}

}  // namespace slamtune::exec
