#pragma once
// Synchronisation of a stream to given epochs (docs/design.md: synchronisation is explicit):
//  - interpolate(): linear for vectors, SLERP for attitude quaternions (shortest path,
//    Shoemake 1985, "Animating rotation with quaternion curves", SIGGRAPH), with explicit policies
//    for epochs outside the stream's span and inside gaps longer than a limit;
//  - resample(): the same on an equidistant grid of a given rate;
//  - align_nearest(): event alignment, the nearest sample within a tolerance (no interpolation:
//    for discrete events such as a scanner trigger or a camera frame).
//
// The stream must have strictly increasing times (require_monotonic; the error names the first
// bad record). Epochs may come in any order: sorted epochs are walked with a moving cursor in
// O(n + m) for n samples and m epochs, unsorted ones fall back to binary search, O(m log n).
//
// Precision: the interpolation weight is (e - t0) / (t1 - t0) in double, so at UNIX times
// (~1.7e9 s, ulp 0.24 us) the weight is good to ~1e-6 of a 0.1 s step; on GPS seconds of week or
// relative times it is good to ~1e-12.

#include "trajectory/time/time_series.hpp"

#include <cstddef>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

namespace georeg::trajectory {

/// What to do with an epoch that cannot be interpolated.
enum class RefusePolicy {
  Throw,    ///< std::invalid_argument naming the stream, the epoch and why
  MarkNaN,  ///< value NaN and the reason in the per-epoch status
};

enum class EpochStatus : std::uint8_t {
  Ok,       ///< interpolated between two samples (or exactly on one)
  Outside,  ///< before the first or after the last sample
  InGap,    ///< between two samples farther apart than max_gap_s
};

struct InterpolationOptions {
  RefusePolicy outside = RefusePolicy::Throw;
  /// Longest step [s] across which interpolation is trusted; an epoch strictly inside a longer
  /// step is refused (an epoch exactly on a sample is always fine). Infinity: never refuse.
  double max_gap_s = std::numeric_limits<double>::infinity();
  /// Gaps are expected in real logs, so the default reports them per epoch instead of stopping.
  RefusePolicy in_gap = RefusePolicy::MarkNaN;

  /// Throws std::invalid_argument naming the bad field.
  void validate() const;
};

/// Where an epoch falls in the stream: value = (1 - weight) * v[i0] + weight * v[i0 + 1].
struct Bracket {
  std::size_t i0 = 0;
  double weight = 0.0;
  EpochStatus status = EpochStatus::Ok;
};

/// Brackets of all epochs (the non-template core of interpolate, exposed for callers that
/// interpolate several streams sharing one time vector). Throws for non-monotonic stream times,
/// an empty stream, a NaN epoch, or a refused epoch under RefusePolicy::Throw.
std::vector<Bracket> bracket_epochs(const std::vector<double>& t_s, const std::string& name,
                                    const std::vector<double>& epochs_s,
                                    const InterpolationOptions& options = {});

/// Shortest-path SLERP between unit quaternions: weight 0 gives q0, 1 gives q1 (or -q1, the same
/// rotation). Uses the relative rotation's angle from atan2, exact to rounding for any angle
/// (acos-based forms lose digits near 0).
Eigen::Quaterniond slerp_shortest(const Eigen::Quaterniond& q0, const Eigen::Quaterniond& q1,
                                  double weight);

/// An interpolated stream and what happened at each epoch.
template <class Value>
struct Interpolated {
  Series<Value> series;              ///< name and time scale of the input; t_s = the epochs
  std::vector<EpochStatus> status;   ///< one per epoch
  std::size_t num_outside = 0;
  std::size_t num_in_gap = 0;

  bool all_ok() const { return num_outside == 0 && num_in_gap == 0; }
};

namespace detail {
template <class Value, class Blend>
Interpolated<Value> interpolate_with(const Series<Value>& s, const std::vector<double>& epochs_s,
                                     const InterpolationOptions& options, const Value& nan_value,
                                     Blend blend) {
  const std::vector<Bracket> brackets = bracket_epochs(s.t_s, s.name, epochs_s, options);
  Interpolated<Value> out;
  out.series.name = s.name;
  out.series.time_scale = s.time_scale;
  out.series.t_s = epochs_s;
  out.series.values.reserve(epochs_s.size());
  out.status.reserve(epochs_s.size());
  for (const Bracket& b : brackets) {
    out.status.push_back(b.status);
    if (b.status == EpochStatus::Ok) {
      out.series.values.push_back(b.weight == 0.0 ? s.values[b.i0]
                                                  : blend(s.values[b.i0], s.values[b.i0 + 1], b.weight));
    } else {
      out.series.values.push_back(nan_value);
      ++(b.status == EpochStatus::Outside ? out.num_outside : out.num_in_gap);
    }
  }
  return out;
}
}  // namespace detail

/// Linear interpolation of a vector stream at `epochs_s` (same time scale as the stream).
template <int N>
Interpolated<Eigen::Matrix<double, N, 1>> interpolate(const TimeSeries<N>& s,
                                                      const std::vector<double>& epochs_s,
                                                      const InterpolationOptions& options = {}) {
  using V = Eigen::Matrix<double, N, 1>;
  const Eigen::Index dim = N != Eigen::Dynamic ? N : s.values.empty() ? 0 : s.values.front().size();
  const V nan_value = V::Constant(dim, std::numeric_limits<double>::quiet_NaN());
  return detail::interpolate_with(s, epochs_s, options, nan_value,
                                  [](const V& a, const V& b, double w) -> V { return a + w * (b - a); });
}

/// SLERP of an attitude stream at `epochs_s`.
Interpolated<Eigen::Quaterniond> interpolate(const AttitudeSeries& s,
                                             const std::vector<double>& epochs_s,
                                             const InterpolationOptions& options = {});

/// Epochs start_s + k / rate_hz for k = 0, 1, ... up to end_s (inclusive within 1e-9 of a period:
/// a span of exactly 10 s at 10 Hz gives 101 epochs). Computed from k, not accumulated, so the
/// grid does not drift. Throws for rate_hz <= 0, non-finite bounds or end_s < start_s.
std::vector<double> equidistant_epochs(double start_s, double end_s, double rate_hz);

/// A stream interpolated on the equidistant grid of `rate_hz` from its first to its last sample.
template <class Value>
Interpolated<Value> resample(const Series<Value>& s, double rate_hz,
                             const InterpolationOptions& options = {}) {
  if (s.empty()) bracket_epochs(s.t_s, s.name, {}, options);  // throws the empty-stream error
  return interpolate(s, equidistant_epochs(s.start_s(), s.end_s(), rate_hz), options);
}

/// Event alignment result: per event, the nearest sample within the tolerance.
struct EventMatch {
  std::vector<std::ptrdiff_t> index;  ///< sample index, or -1 when none lies within tolerance
  std::vector<double> dt_s;           ///< t_sample - t_event [s], NaN when unmatched
  std::size_t num_matched = 0;
};

/// For each event time, the nearest sample with |t_sample - t_event| <= tolerance_s (ties: the
/// earlier sample). Throws for non-monotonic stream times, NaN events or a negative tolerance.
EventMatch align_nearest(const std::vector<double>& t_s, const std::string& name,
                         const std::vector<double>& events_s, double tolerance_s);
template <class Value>
EventMatch align_nearest(const Series<Value>& s, const std::vector<double>& events_s,
                         double tolerance_s) {
  return align_nearest(s.t_s, s.name, events_s, tolerance_s);
}

}  // namespace georeg::trajectory
