#include "calibrate/problem.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "core/error.hpp"
#include "core/input_file.hpp"

namespace rocklab::calibrate {

double Parameter::FromUnit(double u) const {
  u = std::clamp(u, 0.0, 1.0);
  if (scaling == Scaling::kLog)
    return std::exp(std::log(min) + u * (std::log(max) - std::log(min)));
  return min + u * (max - min);
}

double Parameter::ToUnit(double value) const {
  if (scaling == Scaling::kLog)
    return (std::log(value) - std::log(min)) / (std::log(max) - std::log(min));
  return (value - min) / (max - min);
}

std::string Parameter::Label() const { return relative_to.empty() ? key : key + "/" + relative_to; }

std::vector<Parameter> ParametersOf(const CalibrationConfig& c) {
  std::vector<Parameter> out;
  for (const ParameterOptions& p : c.parameter) {
    Overrides ties;
    for (const TieOptions& t : c.tie) {
      if (t.to == p.key) ties.emplace_back(t.key, t.ratio);
    }
    out.push_back({p.key, p.min, p.max, p.scaling, p.relative_to, p.scales, ties});
  }
  return out;
}

Overrides SceneValues(const std::vector<Parameter>& parameters, const std::vector<double>& values) {
  Overrides out;
  for (std::size_t k = 0; k < parameters.size(); ++k) {
    double v = values[k];
    if (!parameters[k].relative_to.empty()) {
      const auto base = std::find_if(out.begin(), out.end(), [&](const auto& kv) {
        return kv.first == parameters[k].relative_to;
      });
      if (base == out.end())
        throw std::invalid_argument("parameter " + parameters[k].key +
                                    ": relative_to names no earlier parameter");
      v *= base->second;
    }
    out.emplace_back(parameters[k].key, v);
  }
  for (std::size_t k = 0; k < parameters.size(); ++k) {
    for (const auto& [key, ratio] : parameters[k].ties)
      out.emplace_back(key, ratio * out[k].second);
  }
  return out;
}

std::vector<Target> TargetsOf(const CalibrationConfig& c) {
  std::vector<Target> out;
  for (std::size_t k = 0; k < c.target.size(); ++k) {
    const TargetOptions& t = c.target[k];
    Target target;
    target.field = t.field;
    target.scene = t.scene;
    target.name = t.Name();
    target.uncertainty = t.uncertainty;
    target.weight = t.weight;
    if (t.value) {
      target.value = *t.value;
    } else {
      const std::filesystem::path& path = t.summary;
      const std::string field = t.summary_field.empty() ? t.field : t.summary_field;
      std::ifstream in(path);
      if (!in) {
        throw core::InputError(
            core::Error{core::Location{path.string(), 0, 0, fmt::format("target[{}].summary", k)},
                        "cannot open the summary", "a summary.json written by rocklab"});
      }
      nlohmann::json j;
      try {
        in >> j;
      } catch (const nlohmann::json::exception& e) {
        throw core::InputError(core::Error{
            core::Location{path.string(), 0, 0, fmt::format("target[{}].summary", k)},
            fmt::format("not JSON: {}", e.what()), "a summary.json written by rocklab"});
      }
      const nlohmann::json& results = j.contains("results") ? j["results"] : j;
      if (!results.contains(field) || !results[field].is_number()) {
        throw core::InputError(core::Error{
            core::Location{path.string(), 0, 0, fmt::format("target[{}].summary_field", k)},
            fmt::format("no number \"{}\" in its results", field), "a numeric results field"});
      }
      target.value = results[field].get<double>();
    }
    out.push_back(target);
  }
  return out;
}

nlohmann::json ToJson(const Evaluation& e) {
  const auto finite = [](const std::vector<double>& v) {
    nlohmann::json a = nlohmann::json::array();
    for (const double x : v)
      a.push_back(std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(nullptr));
    return a;
  };
  return {
      {"index", e.index},
      {"stage", std::string(core::EnumToString(e.stage))},
      {"unit", e.unit},
      {"values", e.values},
      {"ok", e.ok},
      {"failure", e.failure},
      {"mean", finite(e.mean)},
      {"spread", finite(e.spread)},
      {"objective",
       std::isfinite(e.objective) ? nlohmann::json(e.objective) : nlohmann::json(nullptr)},
      {"scatter", std::isfinite(e.scatter) ? nlohmann::json(e.scatter) : nlohmann::json(nullptr)},
      {"wall_time_s", e.wall_time}};
}

Evaluation EvaluationFromJson(const nlohmann::json& j) {
  const auto numbers = [](const nlohmann::json& a) {
    std::vector<double> v;
    for (const auto& x : a)
      v.push_back(x.is_number() ? x.get<double>() : std::numeric_limits<double>::quiet_NaN());
    return v;
  };
  const auto number = [](const nlohmann::json& x) {
    return x.is_number() ? x.get<double>() : std::numeric_limits<double>::quiet_NaN();
  };
  Evaluation e;
  e.index = j.at("index").get<std::size_t>();
  const std::string stage = j.at("stage").get<std::string>();
  const std::optional<Stage> known = core::EnumFromString<Stage>(stage);
  if (!known) throw std::invalid_argument("an evaluation of the unknown stage '" + stage + "'");
  e.stage = *known;
  e.unit = numbers(j.at("unit"));
  e.values = numbers(j.at("values"));
  e.ok = j.at("ok").get<bool>();
  e.failure = j.at("failure").get<std::string>();
  e.mean = numbers(j.at("mean"));
  e.spread = numbers(j.at("spread"));
  e.objective = number(j.at("objective"));
  e.scatter = number(j.at("scatter"));
  e.wall_time = j.at("wall_time_s").get<double>();
  return e;
}

void Score(const std::vector<Target>& targets, int realisations, Evaluation& e) {
  double j = 0, linear = 0, quadratic = 0;
  for (std::size_t t = 0; t < targets.size(); ++t) {
    const Target& g = targets[t];
    const double r = (e.mean[t] - g.value) / g.uncertainty;
    const double se = (std::isfinite(e.spread[t]) ? e.spread[t] : 0.0) /
                      std::sqrt(static_cast<double>(realisations)) / g.uncertainty;
    j += g.weight * r * r;
    linear += std::pow(2 * g.weight * r * se, 2);
    quadratic += g.weight * se * se;
  }
  e.objective = j;
  e.scatter = std::sqrt(linear) + quadratic;
}

std::vector<std::vector<double>> LatinHypercube(int points, int dims, core::Rng rng) {
  std::vector<std::vector<double>> best;
  double best_gap = -1;
  for (int trial = 0; trial < 32; ++trial) {
    std::vector<std::vector<double>> x(static_cast<std::size_t>(points),
                                       std::vector<double>(static_cast<std::size_t>(dims)));
    for (int d = 0; d < dims; ++d) {
      std::vector<int> perm(static_cast<std::size_t>(points));
      for (int i = 0; i < points; ++i) perm[static_cast<std::size_t>(i)] = i;
      for (int i = points; i > 1; --i)
        std::swap(perm[static_cast<std::size_t>(i - 1)],
                  perm[rng.Below(static_cast<std::uint64_t>(i))]);
      for (int i = 0; i < points; ++i) {
        x[static_cast<std::size_t>(i)][static_cast<std::size_t>(d)] =
            (perm[static_cast<std::size_t>(i)] + rng.Uniform()) / points;
      }
    }
    double gap = std::numeric_limits<double>::infinity();
    for (std::size_t a = 0; a < x.size(); ++a) {
      for (std::size_t b = a + 1; b < x.size(); ++b) {
        double d2 = 0;
        for (int d = 0; d < dims; ++d)
          d2 += std::pow(x[a][static_cast<std::size_t>(d)] - x[b][static_cast<std::size_t>(d)], 2);
        gap = std::min(gap, d2);
      }
    }
    if (gap > best_gap) {
      best_gap = gap;
      best = std::move(x);
    }
  }
  return best;
}

void Journal::Append(const Evaluation& e) const {
  const std::string line = ToJson(e).dump() + "\n";
  const int fd = ::open(path_.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
  if (fd < 0)
    throw core::RuntimeFailure(fmt::format("cannot append to the journal {}", path_.string()));
  const ssize_t written = ::write(fd, line.data(), line.size());
  const bool synced = ::fsync(fd) == 0;
  ::close(fd);
  if (written != static_cast<ssize_t>(line.size()) || !synced) {
    throw core::RuntimeFailure(fmt::format("cannot write the journal {}", path_.string()));
  }
}

namespace {

std::optional<Evaluation> ParseRecord(const std::string& line) {
  try {
    return EvaluationFromJson(nlohmann::json::parse(line));
  } catch (const nlohmann::json::exception&) {
    return std::nullopt;
  } catch (const std::invalid_argument&) {
    return std::nullopt;
  }
}

}  // namespace

std::vector<Evaluation> Journal::Load(std::vector<std::string>* notes) const {
  std::vector<Evaluation> out;
  std::error_code ec;
  if (!std::filesystem::exists(path_, ec)) return out;
  const std::string text = core::ReadInputFile(path_, "calibration journal");
  const auto note = [&](std::string message) {
    if (notes != nullptr) notes->push_back(std::move(message));
  };
  std::size_t start = 0;
  int line_no = 0;
  while (start < text.size()) {
    const std::size_t end = text.find('\n', start);
    ++line_no;
    const std::string line =
        text.substr(start, end == std::string::npos ? std::string::npos : end - start);
    std::optional<Evaluation> e = line.empty() ? std::nullopt : ParseRecord(line);
    if (end == std::string::npos) {
      // The last line has no end: a kill tore it, or (rarely) it lost only its newline.
      RepairTail(start, e.has_value());
      if (!e)
        note(fmt::format("{}:{}: a record torn by a kill was dropped; that evaluation runs again",
                         path_.string(), line_no));
    } else if (!e && !line.empty()) {
      note(fmt::format("{}:{}: not a journal record, skipped; that evaluation runs again",
                       path_.string(), line_no));
    }
    if (e) out.push_back(std::move(*e));
    if (end == std::string::npos) break;
    start = end + 1;
  }
  return out;
}

void Journal::RepairTail(std::size_t offset, bool whole) const {
  if (whole) {
    const int fd = ::open(path_.c_str(), O_WRONLY | O_APPEND | O_CLOEXEC);
    const bool ok = fd >= 0 && ::write(fd, "\n", 1) == 1 && ::fsync(fd) == 0;
    if (fd >= 0) ::close(fd);
    if (!ok)
      throw core::RuntimeFailure(
          fmt::format("cannot end the last line of the journal {}", path_.string()));
    return;
  }
  std::error_code ec;
  std::filesystem::resize_file(path_, offset, ec);
  if (ec)
    throw core::RuntimeFailure(fmt::format("cannot drop the torn line of the journal {}: {}",
                                           path_.string(), ec.message()));
}

}  // namespace rocklab::calibrate
