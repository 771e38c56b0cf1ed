#include "pipeline/scan_registration/register_pair.hpp"

#include "core/constants.hpp"
#include "core/enum_names.hpp"
#include "core/format.hpp"
#include "core/options.hpp"
#include "io/error.hpp"
#include "io/json_file.hpp"
#include "io/matrix_text.hpp"
#include "io/point_cloud_io.hpp"
#include "io/target_csv.hpp"
#include "pipeline/scan_registration/registration_report.hpp"
#include "registration/targets/target_matching.hpp"

#include <chrono>
#include <cstdio>
#include <memory>
#include <stdexcept>

namespace georeg::pipeline {

namespace {

constexpr EnumName<CoarseStage> kCoarseStageNames[] = {
    {CoarseStage::Features, "fpfh"}, {CoarseStage::Targets, "targets"}, {CoarseStage::None, "none"}};
constexpr EnumName<TargetPairing> kTargetPairingNames[] = {{TargetPairing::ById, "id"},
                                                           {TargetPairing::ByGeometry, "geometry"}};

io::PointCloud load_cloud(const std::string& path, const char* role) {
  io::PointCloud cloud = io::read_point_cloud(path);
  std::size_t finite = 0;
  for (const auto& p : cloud.points) finite += p.allFinite() ? 1 : 0;
  if (finite == 0) {
    throw io::InputError(path, "", std::string(role) + " cloud has no finite points (" +
                                       std::to_string(cloud.size()) + " points read)");
  }
  return cloud;
}

/// The targets of one scan as observations; a line without sigmas gets `default_sigma` per axis.
std::vector<registration::TargetObservation> load_targets(const std::string& path, double default_sigma) {
  std::vector<registration::TargetObservation> out;
  for (const io::TargetRecord& r : io::read_target_csv(path)) {
    registration::TargetObservation o;
    o.id = r.id;
    o.centre = r.position;
    const Eigen::Vector3d sigma = r.has_sigma ? r.sigma : Eigen::Vector3d::Constant(default_sigma);
    o.covariance = sigma.cwiseAbs2().asDiagonal();
    out.push_back(o);
  }
  return out;
}

/// The coarse stage by targets: pairs by id or by distance geometry, then the adjustment.
nlohmann::json coarse_by_targets(const TargetFiles& t, registration::TargetAlignmentResult& result) {
  const auto start = std::chrono::steady_clock::now();
  const auto source = load_targets(t.source_csv, t.default_sigma_m);
  const auto target = load_targets(t.target_csv, t.default_sigma_m);
  const bool by_geometry = t.pairing == TargetPairing::ByGeometry;
  registration::TargetMatchingResult matching;
  std::vector<registration::TargetPair> pairs;
  if (by_geometry) {
    matching = registration::match_targets(source, target);
    if (matching.valid) pairs = matching.pairs;
    else result.message = "target matching failed: " + matching.message;
  } else {
    pairs = registration::pair_by_id(source, target);
  }
  if (!by_geometry || matching.valid) result = registration::align_targets(pairs, t.alignment);
  const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  return targets_coarse_json(result, t.alignment, to_string(t.pairing), by_geometry ? &matching : nullptr, ms);
}

/// result.json of a failed coarse stage: the stage's record and the error, nothing else.
nlohmann::json coarse_failure_json(const RegisterPairJob& job, nlohmann::json coarse, const std::string& why) {
  nlohmann::json j;
  j["coarse"] = std::move(coarse);
  j["error"] = "coarse registration failed: " + why;
  j["source"] = job.source;
  j["target"] = job.target;
  return j;
}

/// Runs the stages the job names; fills `out` (coarse record, fine result) and returns false when
/// the coarse stage failed.
bool run_stages(const RegisterPairJob& job, const io::PointCloud& source, const io::PointCloud& target,
                const Eigen::Isometry3d& init, const registration::TargetAlignmentResult& targets,
                const nlohmann::json& targets_j, RegisterPairOutcome& out, nlohmann::json& coarse_j) {
  if (job.coarse == CoarseStage::Features) {
    registration::CoarseToFineResult ctf = registration::coarse_to_fine(source, target, job.features, job.fine);
    out.coarse_report = ctf.coarse.brief_report();
    coarse_j = coarse_json(ctf.coarse, job.features);
    if (!ctf.coarse.valid) {
      out.json = coarse_failure_json(job, coarse_j, ctf.coarse.message);
      return false;
    }
    out.fine = std::move(ctf.fine);
    return true;
  }
  if (job.coarse == CoarseStage::Targets) {
    out.coarse_report = targets.valid ? targets.brief_report() : targets.message;
    if (!targets.valid) {
      out.json = coarse_failure_json(job, targets_j, targets.message);
      return false;
    }
    for (const auto& x : targets.excluded) out.notes.push_back("excluded " + x.reason);
    coarse_j = targets_j;
    // The fine stage starts from the target transform (its rigid part when a scale was estimated).
    out.fine = registration::register_clouds(source, target, targets.T_target_source, job.fine);
    return true;
  }
  out.fine = registration::register_clouds(source, target, init, job.fine);
  return true;
}

/// Writes the aligned cloud (if asked) and result.json; removes the cloud again if the JSON fails.
void commit_outputs(const RegisterPairJob& job, const io::PointCloud& source, const RegisterPairOutcome& out) {
  if (!job.aligned.empty()) {
    const auto aligned = std::make_unique<io::PointCloud>(source.transformed(out.fine.T_target_source));
    io::write_point_cloud(job.aligned, *aligned);
  }
  try {
    io::write_json_file(job.out, out.json);
  } catch (...) {
    if (!job.aligned.empty()) std::remove(job.aligned.c_str());
    throw;
  }
}

}  // namespace

const char* to_string(CoarseStage stage) { return enum_name(kCoarseStageNames, stage); }
CoarseStage parse_coarse_stage(std::string_view name) { return parse_enum(kCoarseStageNames, name, "method"); }
const char* to_string(TargetPairing pairing) { return enum_name(kTargetPairingNames, pairing); }
TargetPairing parse_target_pairing(std::string_view name) {
  return parse_enum(kTargetPairingNames, name, "target pairing");
}

void RegisterPairJob::validate() const {
  validate_as("options", fine);
  if (coarse == CoarseStage::Targets) {
    if (!(targets.default_sigma_m > 0.0)) throw std::invalid_argument("targets.default_sigma_m must be > 0 [m]");
    validate_as("target options", targets.alignment);
  }
  if (coarse == CoarseStage::Features) validate_as("coarse options", features);
}

RegisterPairOutcome register_pair(const RegisterPairJob& job) {
  job.validate();
  const Eigen::Isometry3d init = job.init.empty() ? Eigen::Isometry3d::Identity() : io::read_transform_text(job.init);
  // Targets first: their files are small, so their errors come before the clouds are read.
  registration::TargetAlignmentResult targets;
  nlohmann::json targets_j;
  if (job.coarse == CoarseStage::Targets) targets_j = coarse_by_targets(job.targets, targets);
  const io::PointCloud source = load_cloud(job.source, "source");
  const io::PointCloud target = load_cloud(job.target, "target");

  RegisterPairOutcome out;
  nlohmann::json coarse_j;
  if (!run_stages(job, source, target, init, targets, targets_j, out, coarse_j)) {
    out.coarse_failed = true;
    io::write_json_file(job.out, out.json);
    return out;
  }
  out.json = registration_json(out.fine, job.fine);
  out.json["source"] = job.source;
  out.json["target"] = job.target;
  if (job.coarse != CoarseStage::None) out.json["coarse"] = coarse_j;
  commit_outputs(job, source, out);
  return out;
}

std::string summary_text(const RegisterPairJob& job, const RegisterPairOutcome& outcome) {
  std::string s;
  if (job.coarse == CoarseStage::Features) s += "georeg register coarse: " + outcome.coarse_report + "\n";
  if (job.coarse == CoarseStage::Targets) s += "georeg register coarse (targets): " + outcome.coarse_report + "\n";
  for (const std::string& note : outcome.notes) s += "  " + note + "\n";
  const registration::RegistrationResult& r = outcome.fine;
  s += "georeg register (" + std::string(registration::to_string(job.fine.method)) + "): " + r.brief_report() + "\n";
  const Eigen::Vector3d t = r.T_target_source.translation();
  const double angle_deg = Eigen::AngleAxisd(r.T_target_source.linear()).angle() * 180.0 / kPi;
  s += format("  T_target_source: rotation %.4f deg, translation (%.4f, %.4f, %.4f) m\n", angle_deg, t.x(), t.y(),
              t.z());
  double total = 0.0;
  for (const auto& stage : r.timing_ms) total += stage.second;
  s += format("  time %.1f ms; wrote %s\n", total, job.out.c_str());
  if (!r.converged) s += "  warning: not converged: " + r.message + "\n";
  return s;
}

}  // namespace georeg::pipeline
