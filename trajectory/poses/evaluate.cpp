#include "trajectory/poses/evaluate.hpp"

#include "core/constants.hpp"
#include "core/enum_names.hpp"
#include "trajectory/time/interpolation.hpp"
#include "trajectory/poses/navigation_solution.hpp"

#include <Eigen/SVD>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <stdexcept>

namespace georeg::trajectory {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

double wrap_pi(double a) {
  a = std::remainder(a, 2 * kPi);  // [-pi, pi]
  return a;
}

/// RMS, mean, median and max of a list of values (NaN for an empty list).
struct Stats {
  double rms = kNaN, mean = kNaN, median = kNaN, max_abs = kNaN;
};
Stats stats(std::vector<double> v) {
  Stats s;
  if (v.empty()) return s;
  double sum = 0, sum2 = 0, mx = 0;
  for (double x : v) {
    sum += x;
    sum2 += x * x;
    mx = std::max(mx, std::abs(x));
  }
  const double n = double(v.size());
  s.rms = std::sqrt(sum2 / n);
  s.mean = sum / n;
  s.max_abs = mx;
  const std::size_t mid = v.size() / 2;
  std::nth_element(v.begin(), v.begin() + std::ptrdiff_t(mid), v.end());
  s.median = v[mid];
  if (v.size() % 2 == 0) s.median = 0.5 * (s.median + *std::max_element(v.begin(), v.begin() + std::ptrdiff_t(mid)));
  return s;
}

std::string fmt(double v, int decimals = 3) {
  if (!std::isfinite(v)) return "n/a";
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}

std::string span(const PoseTrajectory& t, double offset) {
  std::ostringstream s;
  s.precision(15);
  s << "[" << t.t_s.front() + offset << ", " << t.t_s.back() + offset << "] s (" << to_string(t.time_scale) << ")";
  return s.str();
}

/// The common Cartesian frame (evaluate.hpp step 1).
WorldFrame common_frame(const PoseTrajectory& est, const PoseTrajectory& ref, std::vector<std::string>& warnings) {
  using K = WorldFrame::Kind;
  if (ref.world.kind == K::Unspecified && est.world.kind != K::Unspecified)
    warnings.push_back("reference '" + ref.name + "' has no stated world frame; taken to be the estimate's (" +
                       world_frame_string(est.world) + ")");
  if (est.world.kind == K::Unspecified && ref.world.kind != K::Unspecified)
    warnings.push_back("estimate '" + est.name + "' has no stated world frame; taken to be the reference's (" +
                       world_frame_string(ref.world) + ")");
  const WorldFrame& r = ref.world.kind != K::Unspecified ? ref.world : est.world;
  if (r.kind != K::Ecef) return r;  // LocalEnu, Utm, or both Unspecified
  WorldFrame w;  // Ecef: horizontal and up need a tangent plane; the reference's start is one
  w.kind = K::LocalEnu;
  w.origin = ecef_to_geodetic(Ecef{ref.T_world_body.front().translation()});
  return w;
}

/// `t` in `frame`; a trajectory without a frame is relabelled (it is taken to be in it already).
PoseTrajectory in_frame(const PoseTrajectory& t, const WorldFrame& frame, const WorldFrame& unspecified_means) {
  if (t.world.kind == WorldFrame::Kind::Unspecified) {
    PoseTrajectory out = t;
    out.world = unspecified_means;
    return to_world_frame(out, frame);
  }
  return to_world_frame(t, frame);
}

void require_consistent(const PoseTrajectory& t, const char* role) {
  if (t.t_s.size() != t.T_world_body.size())
    throw std::invalid_argument(std::string(role) + " '" + t.name + "': " + std::to_string(t.t_s.size()) +
                                " times but " + std::to_string(t.T_world_body.size()) + " poses");
  if (t.empty()) throw std::invalid_argument(std::string(role) + " '" + t.name + "' is empty");
}

/// The result's header: options, names, sizes, and a warning when the two time scales differ.
MetricsResult start_result(const PoseTrajectory& estimate, const PoseTrajectory& reference, const EvaluateOptions& o) {
  MetricsResult r;
  r.options = o;
  r.estimate_name = estimate.name;
  r.reference_name = reference.name;
  r.num_estimate = estimate.size();
  r.num_reference = reference.size();
  if (estimate.time_scale != reference.time_scale && estimate.time_scale != TimeScale::Relative &&
      reference.time_scale != TimeScale::Relative) {
    r.warnings.push_back(std::string("time scales differ: estimate ") + to_string(estimate.time_scale) +
                         ", reference " + to_string(reference.time_scale) + " (only time_offset_s relates them)");
  }
  return r;
}

/// Moves the estimate's poses to the reference's body (EvaluateOptions.T_est_ref_body). Without
/// attitude only a pure rotation can be honoured: it leaves positions as they are.
void to_reference_body(PoseTrajectory& est, const Eigen::Isometry3d& T_est_ref_body, const std::string& name) {
  if (est.has_attitude) {
    for (Eigen::Isometry3d& T : est.T_world_body) T = T * T_est_ref_body;
  } else if (!T_est_ref_body.translation().isZero(0.0)) {
    throw std::invalid_argument("estimate '" + name + "' has no attitude: a lever arm to the reference's "
                                "body (EvaluateOptions.T_est_ref_body) cannot be applied");
  }
}

/// An estimate epoch associated with the reference.
struct Match {
  std::size_t est_index;
  Eigen::Isometry3d T_ref;    // interpolated reference pose
  Eigen::Vector2d track_dir;  // horizontal unit direction of travel, or NaN
};

/// The reference pose at a bracketed epoch: linear in position, slerp in attitude.
Eigen::Isometry3d interpolated_pose(const PoseTrajectory& ref, const Bracket& b) {
  const std::size_t i0 = b.i0;
  const bool has_next = i0 + 1 < ref.size();
  const Eigen::Isometry3d& A = ref.T_world_body[i0];
  Eigen::Isometry3d T = A;
  if (b.weight != 0.0 && has_next) {
    const Eigen::Isometry3d& B = ref.T_world_body[i0 + 1];
    T.translation() = (1 - b.weight) * A.translation() + b.weight * B.translation();
    T.linear() = slerp_shortest(Eigen::Quaterniond(A.linear()), Eigen::Quaterniond(B.linear()), b.weight)
                     .toRotationMatrix();
  }
  return T;
}

/// Direction of travel from the reference step the epoch falls in (the last sample: the step
/// before it); NaN where the reference moves slower than `min_speed_mps`.
Eigen::Vector2d track_direction(const PoseTrajectory& ref, std::size_t i0, double min_speed_mps) {
  const bool has_next = i0 + 1 < ref.size();
  Eigen::Vector2d dir = Eigen::Vector2d::Constant(kNaN);
  const std::size_t s0 = has_next ? i0 : (i0 > 0 ? i0 - 1 : i0);
  if (s0 + 1 < ref.size()) {
    const Eigen::Vector3d d = ref.T_world_body[s0 + 1].translation() - ref.T_world_body[s0].translation();
    const double dt = ref.t_s[s0 + 1] - ref.t_s[s0];
    const double h = d.head<2>().norm();
    if (h / dt >= min_speed_mps) dir = d.head<2>() / h;
  }
  return dir;
}

/// The estimate's epochs inside the window, looked up in the reference; counts the epochs left
/// out in `r`.
std::vector<Match> associate(const PoseTrajectory& est, const PoseTrajectory& ref, const EvaluateOptions& o,
                             MetricsResult& r) {
  std::vector<std::size_t> idx;  // estimate indices in the window
  std::vector<double> epochs;    // their times on the reference axis
  for (std::size_t i = 0; i < est.size(); ++i) {
    const double t = est.t_s[i] + o.time_offset_s;
    if (t < o.window_start_s || t > o.window_end_s) {
      ++r.num_outside_window;
      continue;
    }
    idx.push_back(i);
    epochs.push_back(t);
  }
  InterpolationOptions interp;
  interp.outside = RefusePolicy::MarkNaN;
  interp.in_gap = RefusePolicy::MarkNaN;
  interp.max_gap_s = o.max_gap_s;
  const std::vector<Bracket> brackets = bracket_epochs(ref.t_s, ref.name, epochs, interp);

  std::vector<Match> m;
  m.reserve(brackets.size());
  for (std::size_t k = 0; k < brackets.size(); ++k) {
    const Bracket& b = brackets[k];
    if (b.status == EpochStatus::Outside) {
      ++r.num_outside_reference;
      continue;
    }
    if (b.status == EpochStatus::InGap) {
      ++r.num_in_gap;
      continue;
    }
    m.push_back({idx[k], interpolated_pose(ref, b), track_direction(ref, b.i0, o.min_track_speed_mps)});
  }
  return m;
}

/// Refuses an evaluation without a single associated epoch, with what the two spans were.
void require_matches(const std::vector<Match>& m, const PoseTrajectory& estimate, const PoseTrajectory& reference,
                     const EvaluateOptions& o, const MetricsResult& r) {
  if (m.empty()) {
    throw std::invalid_argument("no estimate epoch could be associated with the reference: estimate '" +
                                estimate.name + "' spans " + span(estimate, o.time_offset_s) +
                                " (with the time offset), reference '" + reference.name + "' spans " +
                                span(reference, 0.0) + ", " + std::to_string(r.num_outside_window) +
                                " epochs outside the window, " + std::to_string(r.num_in_gap) +
                                " in reference gaps; check time scales, the time offset and the window");
  }
}

/// SE(3)/Sim(3) alignment of the estimate's positions to the reference's (Umeyama 1991).
void umeyama_alignment(const PoseTrajectory& est, const std::vector<Match>& m, Alignment alignment, MetricsResult& r) {
  if (m.size() < 3) {
    throw std::invalid_argument("alignment " + std::string(to_string(alignment)) +
                                " needs >= 3 associated epochs, got " + std::to_string(m.size()));
  }
  Eigen::Matrix3Xd src(3, m.size()), dst(3, m.size());
  for (std::size_t k = 0; k < m.size(); ++k) {
    src.col(Eigen::Index(k)) = est.T_world_body[m[k].est_index].translation();
    dst.col(Eigen::Index(k)) = m[k].T_ref.translation();
  }
  // Collinear points (a straight drive) leave the rotation about the line free: say so.
  const Eigen::Matrix3Xd centred = src.colwise() - src.rowwise().mean();
  const Eigen::Vector3d sv = Eigen::JacobiSVD<Eigen::Matrix3Xd>(centred).singularValues();
  if (!(sv(1) > 1e-6 * sv(0)))
    r.warnings.push_back("alignment: the estimate's positions are (nearly) collinear; the rotation about their line is undetermined");
  const Eigen::Matrix4d S = Eigen::umeyama(src, dst, alignment == Alignment::Sim3);
  r.scale = alignment == Alignment::Sim3 ? std::cbrt(S.topLeftCorner<3, 3>().determinant()) : 1.0;
  r.T_ref_est.linear() = S.topLeftCorner<3, 3>() / r.scale;
  r.T_ref_est.translation() = S.topRightCorner<3, 1>();
}

/// The alignment into r.T_ref_est and r.scale; Alignment::None leaves the identity.
void align(const PoseTrajectory& est, const std::vector<Match>& m, Alignment alignment, bool attitude,
           MetricsResult& r) {
  if (alignment == Alignment::Se3 || alignment == Alignment::Sim3) {
    umeyama_alignment(est, m, alignment, r);
  } else if (alignment == Alignment::Origin) {
    const Eigen::Isometry3d& P0 = est.T_world_body[m.front().est_index];
    const Eigen::Isometry3d& Q0 = m.front().T_ref;
    if (attitude) {
      r.T_ref_est = Q0 * P0.inverse();
    } else {
      r.T_ref_est.translation() = Q0.translation() - P0.translation();
    }
  }
}

/// An estimate pose moved by the alignment found.
Eigen::Isometry3d aligned(const Eigen::Isometry3d& P, const MetricsResult& r) {
  Eigen::Isometry3d A = Eigen::Isometry3d::Identity();
  A.translation() = r.scale * (r.T_ref_est.linear() * P.translation()) + r.T_ref_est.translation();
  A.linear() = r.T_ref_est.linear() * P.linear();
  return A;
}

/// The absolute errors of all matches, one list per component (attitude and track ones only where
/// they exist), and the aligned estimate poses, which the relative errors reuse.
struct AbsoluteErrors {
  std::vector<double> e3, eh, eu, along, cross, dh, droll, dpitch;
  std::vector<Eigen::Isometry3d> P;
};

/// The absolute errors; the per-epoch ones also go into `r`.
AbsoluteErrors absolute_errors(const PoseTrajectory& est, const std::vector<Match>& m, const WorldFrame& frame,
                               bool attitude, MetricsResult& r) {
  AbsoluteErrors e;
  std::vector<Eigen::Isometry3d>& P = e.P;
  P.resize(m.size());
  for (std::size_t k = 0; k < m.size(); ++k) {
    P[k] = aligned(est.T_world_body[m[k].est_index], r);
    const Eigen::Vector3d d = P[k].translation() - m[k].T_ref.translation();
    r.t_s.push_back(est.t_s[m[k].est_index]);
    r.error_m.push_back(d);
    e.e3.push_back(d.norm());
    e.eh.push_back(d.head<2>().norm());
    e.eu.push_back(d.z());
    if (m[k].track_dir.allFinite()) {
      const Eigen::Vector2d u = m[k].track_dir;
      e.along.push_back(d.head<2>().dot(u));
      e.cross.push_back(Eigen::Vector2d(-u.y(), u.x()).dot(d.head<2>()));  // up x u: left of track
    }
    double heading_err = kNaN;
    if (attitude) {
      // Both in the level frame at the reference position: the difference "at the same place"
      // (an estimate 2 m off would otherwise add the meridian convergence across those 2 m,
      // 1e-5 deg, and a wild estimate might not even lie in the UTM zone).
      const Eigen::Matrix3d R_level_world = R_world_level(frame, m[k].T_ref.translation()).transpose();
      const Eigen::Vector3d a = rph_from_R_level_body(R_level_world * P[k].linear());
      const Eigen::Vector3d b = rph_from_R_level_body(R_level_world * m[k].T_ref.linear());
      heading_err = wrap_pi(a.z() - b.z()) * kDegPerRad;
      e.dh.push_back(heading_err);
      e.droll.push_back(wrap_pi(a.x() - b.x()) * kDegPerRad);
      e.dpitch.push_back(wrap_pi(a.y() - b.y()) * kDegPerRad);
    }
    r.heading_error_deg.push_back(heading_err);
  }
  return e;
}

/// The ATE figures of the result from the per-epoch errors.
void summarise_absolute_errors(const AbsoluteErrors& e, MetricsResult& r) {
  r.num_attitude = e.dh.size();
  r.num_track = e.along.size();
  const Stats s3 = stats(e.e3), sh = stats(e.eh), su = stats(e.eu), sa = stats(e.along), sc = stats(e.cross),
              sd = stats(e.dh);
  r.ate_3d_rms_m = s3.rms;
  r.ate_3d_mean_m = s3.mean;
  r.ate_3d_median_m = s3.median;
  r.max_3d_error_m = s3.max_abs;
  r.ate_h_rms_m = sh.rms;
  r.ate_h_mean_m = sh.mean;
  r.ate_h_median_m = sh.median;
  r.max_h_error_m = sh.max_abs;
  r.ate_up_rms_m = su.rms;
  r.ate_up_mean_m = su.mean;
  r.along_track_rms_m = sa.rms;
  r.along_track_mean_m = sa.mean;
  r.cross_track_rms_m = sc.rms;
  r.cross_track_mean_m = sc.mean;
  r.heading_rms_deg = sd.rms;
  r.heading_mean_deg = sd.mean;
  r.max_heading_error_deg = sd.max_abs;
  r.roll_rms_deg = stats(e.droll).rms;
  r.pitch_rms_deg = stats(e.dpitch).rms;
}

/// Relative errors (Sturm et al. 2012 eq. (1)-(2)) over overlapping pairs (i, j) rpe_delta apart;
/// P holds the aligned estimate poses of the matches.
void relative_errors(const PoseTrajectory& est, const std::vector<Match>& m, const std::vector<Eigen::Isometry3d>& P,
                     bool attitude, const EvaluateOptions& o, MetricsResult& r) {
  std::vector<double> along_path(m.size(), 0.0);  // reference path length at each match [m]
  for (std::size_t k = 1; k < m.size(); ++k)
    along_path[k] = along_path[k - 1] + (m[k].T_ref.translation() - m[k - 1].T_ref.translation()).norm();
  auto key = [&](std::size_t k) {
    return o.rpe_unit == DeltaUnit::Seconds ? est.t_s[m[k].est_index] : along_path[k];
  };
  auto pose = [&](const Eigen::Isometry3d& T) {
    if (attitude) return T;
    Eigen::Isometry3d U = Eigen::Isometry3d::Identity();  // positions only: world displacements
    U.translation() = T.translation();
    return U;
  };
  std::vector<double> et, er;
  std::size_t j = 1;
  for (std::size_t i = 0; i + 1 < m.size(); ++i) {
    j = std::max(j, i + 1);
    while (j < m.size() && key(j) - key(i) < o.rpe_delta) ++j;
    if (j >= m.size()) break;
    const Eigen::Isometry3d Q = pose(m[i].T_ref).inverse() * pose(m[j].T_ref);
    const Eigen::Isometry3d Pe = pose(P[i]).inverse() * pose(P[j]);
    const Eigen::Isometry3d E = Q.inverse() * Pe;
    et.push_back(E.translation().norm());
    if (attitude) er.push_back(Eigen::AngleAxisd(E.linear()).angle() * kDegPerRad);
  }
  r.rpe_num_pairs = et.size();
  const Stats st = stats(et), sr = stats(er);
  r.rpe_trans_rms_m = st.rms;
  r.rpe_trans_mean_m = st.mean;
  r.rpe_trans_max_m = st.max_abs;
  r.rpe_rot_rms_deg = sr.rms;
  r.rpe_rot_mean_deg = sr.mean;
  if (et.empty()) r.warnings.push_back("RPE: no pair of associated epochs is rpe_delta apart");
}

}  // namespace

namespace {
constexpr EnumName<Alignment> kAlignmentNames[] = {
    {Alignment::None, "none"},
    {Alignment::Se3, "se3"},
    {Alignment::Sim3, "sim3"},
    {Alignment::Origin, "origin"},
};
}  // namespace

const char* to_string(Alignment value) { return enum_name(kAlignmentNames, value); }
Alignment parse_alignment(std::string_view name) { return parse_enum(kAlignmentNames, name, "alignment"); }

void EvaluateOptions::validate() const {
  auto bad = [](const std::string& field, double v, const char* expected) {
    std::ostringstream s;
    s << "EvaluateOptions." << field << " = " << v << ": expected " << expected;
    throw std::invalid_argument(s.str());
  };
  if (!std::isfinite(time_offset_s)) bad("time_offset_s", time_offset_s, "a finite offset in s");
  if (!(max_gap_s > 0)) bad("max_gap_s", max_gap_s, "a gap > 0 s (infinity: no limit)");
  if (std::isnan(window_start_s)) bad("window_start_s", window_start_s, "a time in s or -infinity");
  if (std::isnan(window_end_s)) bad("window_end_s", window_end_s, "a time in s or +infinity");
  if (!(window_end_s >= window_start_s)) bad("window_end_s", window_end_s, "a time >= window_start_s");
  if (rpe && !(rpe_delta > 0 && std::isfinite(rpe_delta))) bad("rpe_delta", rpe_delta, "a finite delta > 0");
  if (!(min_track_speed_mps > 0)) bad("min_track_speed_mps", min_track_speed_mps, "a speed > 0 m/s");
  const Eigen::Matrix3d R = T_est_ref_body.linear();
  if (!T_est_ref_body.matrix().allFinite() || (R.transpose() * R - Eigen::Matrix3d::Identity()).norm() > 1e-9 ||
      R.determinant() < 0)
    throw std::invalid_argument("EvaluateOptions.T_est_ref_body: expected a finite rigid transform (orthonormal "
                                "rotation, determinant +1)");
}

MetricsResult evaluate(const PoseTrajectory& estimate, const PoseTrajectory& reference, const EvaluateOptions& o) {
  o.validate();
  require_consistent(estimate, "estimate");
  require_consistent(reference, "reference");
  MetricsResult r = start_result(estimate, reference, o);

  // 1. One Cartesian frame.
  const WorldFrame frame = common_frame(estimate, reference, r.warnings);
  r.frame = world_frame_string(frame);
  PoseTrajectory est = in_frame(estimate, frame, reference.world);
  const PoseTrajectory ref = in_frame(reference, frame, estimate.world);
  to_reference_body(est, o.T_est_ref_body, estimate.name);
  const bool attitude = est.has_attitude && ref.has_attitude;

  // 2. Association: the estimate's epochs inside the window, looked up in the reference.
  const std::vector<Match> m = associate(est, ref, o, r);
  r.num_matched = m.size();
  require_matches(m, estimate, reference, o, r);

  // 3. Alignment (Umeyama 1991 for SE(3)/Sim(3)).
  align(est, m, o.alignment, attitude, r);

  // 4. Absolute errors.
  const AbsoluteErrors e = absolute_errors(est, m, frame, attitude, r);
  summarise_absolute_errors(e, r);

  // 5. Relative errors (Sturm et al. 2012 eq. (1)-(2)) over overlapping pairs (i, j).
  if (o.rpe && m.size() >= 2) relative_errors(est, m, e.P, attitude, o, r);
  return r;
}

std::string MetricsResult::brief_report() const {
  std::ostringstream s;
  s << num_matched << " of " << num_estimate << " estimate epochs matched (" << num_outside_window
    << " outside the window, " << num_outside_reference << " outside the reference, " << num_in_gap
    << " in reference gaps); frame " << frame << ", alignment " << to_string(options.alignment);
  if (options.time_offset_s != 0.0) s << ", time offset " << options.time_offset_s << " s";
  s << "\n  ATE horizontal RMS " << fmt(ate_h_rms_m) << " m (mean " << fmt(ate_h_mean_m) << ", max "
    << fmt(max_h_error_m) << "), 3-D RMS " << fmt(ate_3d_rms_m) << " m, up RMS " << fmt(ate_up_rms_m)
    << " m (mean " << fmt(ate_up_mean_m) << "); along-track RMS " << fmt(along_track_rms_m) << " m (mean "
    << fmt(along_track_mean_m) << "), cross-track RMS " << fmt(cross_track_rms_m) << " m";
  s << "\n  heading RMS " << fmt(heading_rms_deg) << " deg, roll RMS " << fmt(roll_rms_deg) << " deg, pitch RMS "
    << fmt(pitch_rms_deg) << " deg (" << num_attitude << " epochs with attitude)";
  if (options.rpe) {
    s << "\n  RPE over " << options.rpe_delta << (options.rpe_unit == DeltaUnit::Seconds ? " s" : " m") << ": "
      << rpe_num_pairs << " pairs, translation RMS " << fmt(rpe_trans_rms_m) << " m, rotation RMS "
      << fmt(rpe_rot_rms_deg) << " deg";
  }
  for (const std::string& w : warnings) s << "\n  warning: " << w;
  return s.str();
}

}  // namespace georeg::trajectory
