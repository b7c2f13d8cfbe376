#include "method/train_trial_reader.hpp"

#include <fmt/format.h>
#include <simdjson.h>

#include <stdexcept>

namespace slamtune::method {

namespace od = simdjson::ondemand;

struct TrainTrialReader::Parser {
  od::parser parser;
  std::string buffer;  // the document with simdjson's padding after it

  od::document iterate(std::string_view text) {
    buffer.assign(text);
    buffer.resize(text.size() + simdjson::SIMDJSON_PADDING, ' ');
    return parser.iterate(buffer.data(), text.size(), buffer.size());
  }
};

namespace {

double number(od::value value) {
  return value.get_number().value().as_double();
}

std::int64_t integer(od::value value) {
  const auto n = value.get_number().value();
  if (n.is_int64()) return n.get_int64();
  if (n.is_uint64()) return static_cast<std::int64_t>(n.get_uint64());
  return static_cast<std::int64_t>(n.get_double());
}

ParamValue param_value(od::value value, std::string_view name) {
  switch (value.type().value()) {
    case od::json_type::boolean:
      return value.get_bool().value();
    case od::json_type::number: {
      const auto n = value.get_number().value();
      if (n.is_int64()) return n.get_int64();
      if (n.is_uint64()) return static_cast<std::int64_t>(n.get_uint64());
      return n.get_double();
    }
    case od::json_type::string:
      return std::string(value.get_string().value());
    default:
      throw std::invalid_argument(
          fmt::format("parameter '{}' must be a bool, number or string", name));
  }
}

TrialRunSummary summary_of(od::object object) {
  TrialRunSummary s;
  for (auto field : object) {
    const std::string_view key = field.unescaped_key().value();
    od::value value = field.value();
    if (key == "runs") {
      s.runs = static_cast<std::size_t>(integer(value));
    } else if (key == "run_seconds") {
      s.run_seconds = number(value);
    } else if (key == "started_at") {
      s.started_at = number(value);
    } else if (key == "finished_at") {
      s.finished_at = number(value);
    } else if (key == "failure") {
      s.failure = std::string(value.get_string().value());
    } else if (key == "cpu_seconds") {
      s.cpu_seconds = number(value);
    } else if (key == "frames") {
      s.frames = integer(value);
    } else if (key == "peak_rss_kb") {
      s.peak_rss_kb = integer(value);
    } else if (key == "sequence_means") {
      for (auto mean : value.get_object()) {
        std::string sequence(mean.unescaped_key().value());
        od::value m = mean.value();
        s.sequence_means[std::move(sequence)] =
            m.is_null().value() ? std::nullopt : std::optional<double>(number(m));
      }
    }
  }
  return s;
}

}  // namespace

TrainTrialReader::TrainTrialReader() : parser_(std::make_unique<Parser>()) {}
TrainTrialReader::~TrainTrialReader() = default;

ReadTrainTrial TrainTrialReader::read(const storage::StoredTrial& row) {
  ReadTrainTrial out;
  TrainTrialView& view = out.view;
  try {
    {
      auto doc = parser_->iterate(row.config);
      for (auto field : doc.get_object()) {
        const std::string_view name = field.unescaped_key().value();
        view.config.emplace(std::string(name), param_value(field.value(), name));
      }
    }
    view.optimizer_id = -1;
    // A trial written with {} attributes stores null (parse_json_column reads both as {}).
    if (!row.attributes.empty() && row.attributes != "null") {
      auto doc = parser_->iterate(row.attributes);
      for (auto field : doc.get_object()) {
        const std::string_view key = field.unescaped_key().value();
        od::value value = field.value();
        if (key == "optimizer_id") {
          view.optimizer_id = integer(value);
        } else if (key == "frames_fraction") {
          view.frames_fraction = number(value);
        } else if (key == "repeats") {
          view.repeats = integer(value);
        } else if (key == "group") {
          view.group = static_cast<int>(integer(value));
        } else if (key == "stage") {
          view.stage = static_cast<int>(integer(value));
        } else if (key == "confirms") {
          view.confirms = value.get_bool().value();
        } else if (key == kRunsSummaryAttribute) {
          out.summary = summary_of(value.get_object().value());
        }
      }
    }
  } catch (const simdjson::simdjson_error& e) {
    throw std::invalid_argument(
        fmt::format("trial '{}' (number {}): unreadable JSON ({})", row.key, row.number, e.what()));
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(
        fmt::format("trial '{}' (number {}): {}", row.key, row.number, e.what()));
  }
  view.finished =
      row.state == storage::TrialState::complete || row.state == storage::TrialState::failed;
  view.objective = row.state == storage::TrialState::complete ? row.objective : std::nullopt;
  return out;
}

void apply_summary(TrainTrialView& view, TrialRunSummary&& summary,
                   const std::vector<std::string>& sequences, std::optional<double>* means) {
  view.runs = summary.runs;
  view.run_seconds = summary.run_seconds;
  view.finished_at = summary.finished_at;
  view.cpu_seconds_per_frame = summary.cpu_seconds_per_frame();
  view.cpu_seconds = summary.cpu_seconds;
  view.frames = summary.frames;
  view.peak_rss_kb = summary.peak_rss_kb;
  view.failure = std::move(summary.failure);
  // nullopt for a training sequence the stored means lack (the study file gained one); a mean
  // of a sequence the file no longer trains on is not read.
  for (std::size_t s = 0; s < sequences.size(); ++s) {
    const auto it = summary.sequence_means.find(sequences[s]);
    means[s] = it == summary.sequence_means.end() ? std::nullopt : it->second;
  }
}

}  // namespace slamtune::method
