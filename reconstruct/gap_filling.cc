#include "reconstruct/gap_filling.h"

#include <algorithm>
#include <map>
#include <optional>
#include <sstream>

#include <Eigen/Geometry>

#include "core/error.h"
#include "core/stopwatch.h"

namespace mocap {

namespace {

enum class FillMethod : unsigned char { kNone, kRigid, kSpline };

struct Gap {
  int first = 0, last = 0;  // Inclusive frames.
};

// Runs of missing frames of one marker within frames [first, last].
std::vector<Gap> FindGaps(const MarkerTrajectories& t, int marker, int first, int last) {
  std::vector<Gap> gaps;
  for (int f = first; f <= last; ++f) {
    if (t.At(f, marker)) continue;
    if (!gaps.empty() && gaps.back().last == f - 1) {
      gaps.back().last = f;
    } else {
      gaps.push_back({f, f});
    }
  }
  return gaps;
}

MarkerSample FilledSample(const Eigen::Vector3d& position) {
  MarkerSample s;
  s.position_in_world = position;
  s.cameras = CameraSet{};
  s.filled = true;
  return s;
}

// Where the marker sits in frame `frame` from the rigid motion of `others` between `reference` and `frame`;
// std::nullopt when fewer than min_markers of them are present in both.
// Samples present on input, frame-major: only they serve as references of the rigid fill.
class InputMask {
 public:
  explicit InputMask(const MarkerTrajectories& t) : num_markers_(t.NumMarkers()) {
    present_.resize(static_cast<size_t>(t.NumFrames()) * num_markers_);
    for (int f = 0; f < t.NumFrames(); ++f) {
      for (int m = 0; m < num_markers_; ++m) present_[Index(f, m)] = t.At(f, m).has_value();
    }
  }
  bool operator()(int frame, int marker) const { return present_[Index(frame, marker)]; }

 private:
  size_t Index(int frame, int marker) const { return static_cast<size_t>(frame) * num_markers_ + marker; }
  int num_markers_;
  std::vector<bool> present_;
};

std::optional<Eigen::Vector3d> RigidPlacement(const MarkerTrajectories& t, const InputMask& input, int marker,
                                              const std::vector<int>& others, int reference, int frame,
                                              int min_markers) {
  // Dynamic rows: Eigen::umeyama on 3 x N blocks trips a GCC 12 -Warray-bounds false positive.
  Eigen::MatrixXd from(3, others.size()), to(3, others.size());
  int n = 0;
  for (int o : others) {
    if (!input(reference, o) || !input(frame, o)) continue;
    from.col(n) = t.At(reference, o)->position_in_world;
    to.col(n) = t.At(frame, o)->position_in_world;
    ++n;
  }
  if (n < min_markers) return std::nullopt;
  const Eigen::Matrix4d frame_from_reference = Eigen::umeyama(from.leftCols(n), to.leftCols(n), false);
  const Eigen::Vector3d p = t.At(reference, marker)->position_in_world;
  return frame_from_reference.topLeftCorner<3, 3>() * p + frame_from_reference.topRightCorner<3, 1>();
}

void RigidFill(MarkerTrajectories& t, const InputMask& input, int marker, const std::vector<int>& others,
               const Gap& gap, const GapFillingOptions& options, std::vector<FillMethod>& method) {
  const int before = gap.first - 1, after = gap.last + 1;
  const bool has_before = before >= 0, has_after = after < t.NumFrames();
  // The placements read only samples present on input: the gap's own frames are written after.
  std::vector<std::optional<Eigen::Vector3d>> placed(gap.last - gap.first + 1);
  for (int f = gap.first; f <= gap.last; ++f) {
    std::optional<Eigen::Vector3d> a, b;
    if (has_before) a = RigidPlacement(t, input, marker, others, before, f, options.min_rigid_markers);
    if (has_after) b = RigidPlacement(t, input, marker, others, after, f, options.min_rigid_markers);
    if (a && b) {
      const double w = static_cast<double>(f - before) / (after - before);
      placed[f - gap.first] = (1 - w) * *a + w * *b;
    } else if (a || b) {
      placed[f - gap.first] = a ? *a : *b;
    }
  }
  for (int f = gap.first; f <= gap.last; ++f) {
    if (!placed[f - gap.first]) continue;
    t.Set(f, marker, FilledSample(*placed[f - gap.first]));
    method[f] = FillMethod::kRigid;
  }
}

// Natural cubic spline through (x[i], y[i]) (x increasing), evaluated at xq. Per column of y.
class NaturalSpline {
 public:
  NaturalSpline(std::vector<double> x, std::vector<Eigen::Vector3d> y) : x_(std::move(x)), y_(std::move(y)) {
    const int n = static_cast<int>(x_.size());
    m_.assign(n, Eigen::Vector3d::Zero());  // Second derivatives; zero at both ends.
    if (n < 3) return;
    // Tridiagonal system for the interior second derivatives (Thomas algorithm).
    std::vector<double> diag(n), upper(n);
    std::vector<Eigen::Vector3d> rhs(n);
    for (int i = 1; i < n - 1; ++i) {
      const double h0 = x_[i] - x_[i - 1], h1 = x_[i + 1] - x_[i];
      diag[i] = 2 * (h0 + h1);
      upper[i] = h1;
      rhs[i] = 6 * ((y_[i + 1] - y_[i]) / h1 - (y_[i] - y_[i - 1]) / h0);
      if (i > 1) {
        const double lower = h0, factor = lower / diag[i - 1];
        diag[i] -= factor * upper[i - 1];
        rhs[i] -= factor * rhs[i - 1];
      }
    }
    for (int i = n - 2; i >= 1; --i) {
      Eigen::Vector3d r = rhs[i];
      if (i < n - 2) r -= upper[i] * m_[i + 1];
      m_[i] = r / diag[i];
    }
  }

  Eigen::Vector3d operator()(double xq) const {
    const int i = std::clamp(static_cast<int>(std::upper_bound(x_.begin(), x_.end(), xq) - x_.begin()) - 1, 0,
                             static_cast<int>(x_.size()) - 2);
    const double h = x_[i + 1] - x_[i], a = (x_[i + 1] - xq) / h, b = (xq - x_[i]) / h;
    return a * y_[i] + b * y_[i + 1] + ((a * a * a - a) * m_[i] + (b * b * b - b) * m_[i + 1]) * (h * h) / 6;
  }

 private:
  std::vector<double> x_;
  std::vector<Eigen::Vector3d> y_, m_;
};

void SplineFill(MarkerTrajectories& t, int marker, const Gap& gap, const GapFillingOptions& options,
                std::vector<FillMethod>& method) {
  std::vector<double> x;
  std::vector<Eigen::Vector3d> y;
  int first = gap.first;
  for (int k = 0; k < options.spline_support_frames && first - 1 >= 0 && t.At(first - 1, marker); ++k)
    --first;
  for (int f = first; f < gap.first; ++f) {
    x.push_back(f);
    y.push_back(t.At(f, marker)->position_in_world);
  }
  for (int f = gap.last + 1, k = 0; k < options.spline_support_frames && f < t.NumFrames() && t.At(f, marker);
       ++f, ++k) {
    x.push_back(f);
    y.push_back(t.At(f, marker)->position_in_world);
  }
  const NaturalSpline spline(std::move(x), std::move(y));
  for (int f = gap.first; f <= gap.last; ++f) {
    t.Set(f, marker, FilledSample(spline(f)));
    method[f] = FillMethod::kSpline;
  }
}

void Add(MarkerGapFigures& sum, const MarkerGapFigures& m) {
  sum.gaps_found += m.gaps_found;
  sum.gaps_filled_rigid += m.gaps_filled_rigid;
  sum.gaps_filled_spline += m.gaps_filled_spline;
  sum.gaps_filled_mixed += m.gaps_filled_mixed;
  sum.gaps_left_too_long += m.gaps_left_too_long;
  sum.gaps_left_at_ends += m.gaps_left_at_ends;
  sum.samples_filled_rigid += m.samples_filled_rigid;
  sum.samples_filled_spline += m.samples_filled_spline;
  sum.samples_left += m.samples_left;
}

}  // namespace

std::vector<RigidMarkerGroup> RigidGroupsFromModel(const KinematicModel& model) {
  std::map<int, std::vector<std::string>> by_segment;
  for (const Marker& m : model.markers()) by_segment[m.segment].push_back(m.name);
  std::vector<RigidMarkerGroup> groups;
  for (auto& [segment, names] : by_segment) {
    if (names.size() >= 2) groups.push_back({model.joint(segment).name, std::move(names)});
  }
  return groups;
}

void GapFillingOptions::Check() const {
  MOCAP_CHECK(max_spline_gap_frames >= 0, "max_spline_gap_frames must be >= 0");
  MOCAP_CHECK(spline_support_frames >= 1, "spline_support_frames must be >= 1");
  MOCAP_CHECK(max_rigid_gap_frames >= 0, "max_rigid_gap_frames must be >= 0");
  MOCAP_CHECK(min_rigid_markers >= 3, "min_rigid_markers must be >= 3 (a rigid transform needs 3 points)");
}

std::string GapFillingSummary::BriefReport() const {
  std::ostringstream out;
  out << StageSummary::BriefReport("gap filling") << "\n  " << total.gaps_found
      << " gaps: " << total.gaps_filled_rigid << " filled from rigid segments, " << total.gaps_filled_spline
      << " by spline, " << total.gaps_filled_mixed << " by both; " << total.gaps_left_too_long
      << " left (too long), " << total.gaps_left_at_ends << " left at the ends; "
      << total.samples_filled_rigid + total.samples_filled_spline << " samples filled, " << total.samples_left
      << " missing";
  return out.str();
}

GapFillingSummary FillGaps(MarkerTrajectories& trajectories, const GapFillingOptions& options) {
  options.Check();
  const Stopwatch stopwatch;
  GapFillingSummary summary;
  MarkerTrajectories& t = trajectories;
  // For each marker, the other markers of its rigid groups.
  std::vector<std::vector<int>> rigid_partners(t.NumMarkers());
  for (const RigidMarkerGroup& group : options.rigid_groups) {
    std::vector<int> members;
    for (const std::string& name : group.marker_names) {
      if (const auto i = t.IndexOf(name)) members.push_back(*i);
    }
    for (int m : members) {
      for (int o : members) {
        if (o != m &&
            std::find(rigid_partners[m].begin(), rigid_partners[m].end(), o) == rigid_partners[m].end())
          rigid_partners[m].push_back(o);
      }
    }
  }
  // The rigid placements read samples present on input only: the filled samples of one marker never serve
  // as a reference for another, so the result does not depend on the marker order.
  const InputMask input(t);
  std::vector<FillMethod> method(t.NumFrames());
  for (int m = 0; m < t.NumMarkers(); ++m) {
    MarkerGapFigures figures;
    figures.marker = t.MarkerNames()[m];
    const std::vector<Gap> gaps = FindGaps(t, m, 0, t.NumFrames() - 1);
    figures.gaps_found = static_cast<int>(gaps.size());
    for (const Gap& gap : gaps) {
      std::fill(method.begin() + gap.first, method.begin() + gap.last + 1, FillMethod::kNone);
      const int length = gap.last - gap.first + 1;
      if (options.rigid_fill && rigid_partners[m].size() >= static_cast<size_t>(options.min_rigid_markers) &&
          length <= options.max_rigid_gap_frames && length < t.NumFrames()) {
        RigidFill(t, input, m, rigid_partners[m], gap, options, method);
      }
      // What the rigid fill left: sub-gaps for the spline.
      for (const Gap& rest : FindGaps(t, m, gap.first, gap.last)) {
        const bool at_end = rest.first == 0 || rest.last == t.NumFrames() - 1;
        if (!at_end && rest.last - rest.first + 1 <= options.max_spline_gap_frames) {
          SplineFill(t, m, rest, options, method);
        }
      }
      int rigid = 0, spline = 0;
      for (int f = gap.first; f <= gap.last; ++f) {
        rigid += method[f] == FillMethod::kRigid;
        spline += method[f] == FillMethod::kSpline;
      }
      figures.samples_filled_rigid += rigid;
      figures.samples_filled_spline += spline;
      figures.samples_left += length - rigid - spline;
      if (rigid + spline == length) {
        ++(spline == 0  ? figures.gaps_filled_rigid
           : rigid == 0 ? figures.gaps_filled_spline
                        : figures.gaps_filled_mixed);
      } else if (gap.first == 0 || gap.last == t.NumFrames() - 1) {
        ++figures.gaps_left_at_ends;
      } else {
        ++figures.gaps_left_too_long;
      }
    }
    Add(summary.total, figures);
    summary.markers.push_back(std::move(figures));
  }
  summary.termination = Termination::kConverged;
  summary.elapsed_s = stopwatch.ElapsedS();
  return summary;
}

}  // namespace mocap
