#pragma once
// `georeg register` as one call: read two clouds (and, for the target coarse stage, their target
// files), register the source onto the target — fine only from a given start, or coarse first
// from any start (FPFH features or survey targets) — and write result.json (and optionally the
// aligned source). A coarse stage that fails is reported as such (result.json holds "coarse" and
// "error"; no fine result, no aligned cloud), never replaced by an identity start. Every output is
// committed only when everything that can fail has succeeded.

#include "io/point_cloud.hpp"
#include "registration/coarse/coarse_registration.hpp"
#include "registration/fine/registration.hpp"
#include "registration/targets/target_alignment.hpp"

#include <nlohmann/json.hpp>

#include <string>
#include <string_view>
#include <vector>

namespace georeg::pipeline {

/// What runs before the fine stage: nothing (start from `init`), FPFH features, or survey targets.
enum class CoarseStage { None, Features, Targets };
const char* to_string(CoarseStage stage);  ///< "none", "fpfh", "targets"
CoarseStage parse_coarse_stage(std::string_view name);

/// How the targets of the two scans are paired: by their ids, or by their distance geometry.
enum class TargetPairing { ById, ByGeometry };
const char* to_string(TargetPairing pairing);  ///< "id", "geometry"
TargetPairing parse_target_pairing(std::string_view name);

struct TargetFiles {
  std::string source_csv, target_csv;  ///< id,x,y,z[,sigma_x,sigma_y,sigma_z] [m]
  TargetPairing pairing = TargetPairing::ById;
  double default_sigma_m = 0.002;  ///< per axis, for lines without sigmas
  registration::TargetAlignmentOptions alignment;
};

struct RegisterPairJob {
  std::string source, target;  ///< cloud files (any readable format)
  std::string out;             ///< result.json
  std::string init;            ///< optional initial T_target_source, 4x4 row-major text (fine only)
  std::string aligned;         ///< optional: the source moved by the result, format by extension
  registration::RegistrationOptions fine;
  CoarseStage coarse = CoarseStage::None;
  registration::CoarseOptions features = registration::CoarseOptions::for_voxel(0.5);  ///< CoarseStage::Features
  TargetFiles targets;                                                                ///< CoarseStage::Targets

  void validate() const;  ///< throws std::invalid_argument naming the bad field
};

struct RegisterPairOutcome {
  bool coarse_failed = false;       ///< the coarse stage found no valid estimate; nothing but result.json written
  std::string coarse_report;        ///< one line on the coarse stage (empty without one)
  std::vector<std::string> notes;   ///< observations the coarse stage excluded, one line each
  registration::RegistrationResult fine;  ///< the fine result (not run when coarse_failed)
  nlohmann::json json;              ///< what result.json holds
};

/// Runs the job; throws io::InputError for unreadable or empty inputs (naming the file) and
/// std::invalid_argument for bad options, before anything is written.
RegisterPairOutcome register_pair(const RegisterPairJob& job);

/// The summary `georeg register` prints: method and termination, the transform, timing, warnings.
std::string summary_text(const RegisterPairJob& job, const RegisterPairOutcome& outcome);

}  // namespace georeg::pipeline
