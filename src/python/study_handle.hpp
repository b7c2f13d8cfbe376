#pragma once
// A study in storage as slamtune.Study sees it: opened from a study file or a storage URL, read
// as tables (trials, runs), step summaries, and the answers of the CLI's verbs (recommend,
// importance) as the same JSON objects. Reads release the GIL.

#include <pybind11/pybind11.h>

#include <memory>
#include <optional>
#include <string>

#include "storage/storage.hpp"
#include "studyfile/study_file.hpp"

namespace slamtune::python {

class StudyHandle {
 public:
  // `target`: a study file (YAML) or a storage URL (sqlite:PATH, postgresql://...). `name`
  // picks the study in a storage (needed when it holds several); `storage` overrides a study
  // file's storage: as --storage does.
  static std::shared_ptr<StudyHandle> open(const std::string& target,
                                           const std::optional<std::string>& name,
                                           const std::optional<std::string>& storage_override);

  const std::string& name() const { return info_.name; }
  std::string storage_url() const { return url_; }
  pybind11::object attributes() const;
  // The study file, when the study has one (opened from it, or named in its attributes).
  std::optional<std::string> study_file() const;
  // The objective's alignment (se3 or sim3): the study file's, se3 without one.
  std::string alignment() const { return file_ ? file_->align : "se3"; }

  // {column: values} of every trial, ordered by number (python/slamtune/study.py makes the
  // DataFrame).
  pybind11::dict trials_columns();
  pybind11::dict runs_columns();
  pybind11::list steps();
  pybind11::object recommendation();
  pybind11::object importance(const std::string& step);

 private:
  const studyfile::StudyFile& require_study_file(const std::string& what) const;

  std::string url_;
  std::unique_ptr<storage::Storage> storage_;
  storage::StudyInfo info_;
  std::optional<studyfile::StudyFile> file_;
  std::string no_file_reason_;
};

}  // namespace slamtune::python
