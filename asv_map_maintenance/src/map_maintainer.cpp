#include "asv_map_maintenance/map_maintainer.h"

#include "asv_map_maintenance/map_io.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace asv_map_maintenance {

const char* modeName(Mode mode) {
  return mode == Mode::kMapping ? "mapping" : "localization";
}

bool parseMode(const std::string& name, Mode* mode) {
  if (name == "mapping") {
    *mode = Mode::kMapping;
    return true;
  }
  if (name == "localization") {
    *mode = Mode::kLocalization;
    return true;
  }
  return false;
}

namespace {
Matrix6 absoluteCovariance(const PoseSourceParams& s) {
  Matrix6 c = Matrix6::Zero();
  c.diagonal().head<3>().setConstant(s.translation_sigma_m * s.translation_sigma_m);
  c.diagonal().tail<3>().setConstant(s.rotation_sigma_rad * s.rotation_sigma_rad);
  return c;
}

// The symmetric part of `block` with its eigenvalues clamped to [floor, cap].
Eigen::Matrix3d clampEigenvalues(const Eigen::Matrix3d& block, double floor, double cap) {
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(0.5 * (block + block.transpose()));
  const Eigen::Vector3d clamped = eig.eigenvalues().cwiseMax(floor).cwiseMin(cap);
  return eig.eigenvectors() * clamped.asDiagonal() * eig.eigenvectors().transpose();
}

MapMetadata metadataFromParams(const MapFrameParams& f) {
  MapMetadata md;
  md.frame_id = f.frame_id;
  md.datum_latitude_deg = f.datum_latitude_deg;
  md.datum_longitude_deg = f.datum_longitude_deg;
  md.datum_altitude_m = f.datum_altitude_m;
  return md;
}
}  // namespace

MapMaintainer::MapMaintainer(const MapMaintenanceParams& params)
    : params_(params),
      map_(new PointMap(params.map, params.map_filters)),
      icp_(params.reading_filters, params.icp),
      dynamic_(params.dynamic) {
  map_->metadata() = metadataFromParams(params.frame);
}

void MapMaintainer::reset() {
  map_.reset(new PointMap(params_.map, params_.map_filters));
  map_->metadata() = metadataFromParams(params_.frame);
  correction_.setIdentity();
  correction_covariance_.setZero();  // the map will be built at this session's priors
  correction_stamp_s_ = -1e300;
  last_stamp_s_ = -1e300;
  session_counted_ = false;
  localized_ = true;  // an empty map is built at the priors of this session
  last_relocalization_s_ = -1e300;
  last_accepted_s_ = -1e300;
  held_.clear();
  window_start_map_.reset();
}

void MapMaintainer::correctPose(const Eigen::Isometry3d& pose,
                                const Eigen::Isometry3d& prior_pose) {
  if (!pose.matrix().allFinite() || !prior_pose.matrix().allFinite()) {
    throw std::invalid_argument("correctPose: non-finite pose");
  }
  // A rotation from a non-unit quaternion scales: every later sweep would be stretched by it.
  for (const Eigen::Isometry3d* T : {&pose, &prior_pose}) {
    const Eigen::Matrix3d R = T->linear();
    if (!(R * R.transpose()).isApprox(Eigen::Matrix3d::Identity(), 1e-6) || R.determinant() < 0.0) {
      throw std::invalid_argument(
          "correctPose: the rotation is not orthonormal (a quaternion that is not of unit norm?)");
    }
  }
  correction_ = pose * prior_pose.inverse();
}

void MapMaintainer::correctPoseByOffset(const Eigen::Vector3d& offset_m,
                                        const Eigen::Isometry3d& prior_pose) {
  Eigen::Isometry3d in_map = prior_pose;
  in_map.translation() += offset_m;
  correctPose(in_map, prior_pose);
}

void MapMaintainer::saveMap(const std::string& path) const {
  asv_map_maintenance::saveMap(*map_, path);
}

void MapMaintainer::loadMap(const std::string& path) {
  const MapMetadata expected = metadataFromParams(params_.frame);
  // A user's own cloud (PCL, a survey) carries no frame or datum: it is taken to be in the
  // configured ones, every point unknown until this session sees it.
  std::unique_ptr<PointMap> loaded =
      isForeignPointCloud(path)
          ? importPointCloud(path, params_.map, params_.map_filters, expected,
                             params_.dynamic.prior_dynamic)
          : asv_map_maintenance::loadMap(path, params_.map, params_.map_filters, &expected);
  map_ = std::move(loaded);
  session_counted_ = false;
  last_stamp_s_ = -1e300;  // a new session may replay older recordings
  localized_ = map_->size() == 0;
  // Another session's map: the correction is the difference of two sessions' GPS errors.
  correction_covariance_ = absoluteCovariance(params_.pose_graph.source);
  correction_stamp_s_ = -1e300;
  last_relocalization_s_ = -1e300;
  last_accepted_s_ = -1e300;
  held_.clear();
  window_start_map_.reset();
}

bool MapMaintainer::relocalize(const std::vector<Eigen::Vector3f>& points,
                               const Eigen::Isometry3d& guess, const Eigen::Isometry3d& prior_pose,
                               const RegistrationResult& from_prior, RegistrationResult* found,
                               std::string* why) {
  const RelocalizationParams& r = params_.relocalization;
  const int steps = static_cast<int>(std::floor(r.search_radius_m / r.grid_step_m + 1e-9));
  // Every tried place: an accepted one must also fit better than all the others, including those
  // rejected (a place that fits best but is unconstrained, next to an alias that passes).
  std::vector<RegistrationResult, Eigen::aligned_allocator<RegistrationResult>> tried_results;
  tried_results.push_back(from_prior);  // the unshifted prior, registered already
  // The prior stays the unshifted guess, as uncertain as the pose source allows: a shift only
  // starts ICP in another basin.
  const Eigen::Vector3d about_m = (guess * prior_pose).translation();
  const RegistrationPrior prior = registrationPrior(0.0, about_m, true);
  std::size_t tried = 1;
  for (int i = -steps; i <= steps; ++i) {
    for (int j = -steps; j <= steps; ++j) {
      const Eigen::Vector3d shift(i * r.grid_step_m, j * r.grid_step_m, 0.0);
      if ((i == 0 && j == 0) || shift.norm() > r.search_radius_m + 1e-9) continue;  // 0: tried
      const Eigen::Isometry3d shifted = Eigen::Translation3d(shift) * guess;
      ++tried;
      tried_results.push_back(icp_.registerPoints(points, *map_, shifted, prior, about_m));
    }
  }
  // Where ICP itself took base_link (before the fusion with the prior, which differs between
  // the tried places only through their starts): places are compared by it.
  const auto place = [&](const RegistrationResult& x) {
    return Eigen::Vector3d((x.solution * prior_pose).translation());
  };
  std::size_t best = tried_results.size();
  for (std::size_t k = 0; k < tried_results.size(); ++k) {
    const RegistrationResult& x = tried_results[k];
    if (!x.accepted) continue;
    if (x.unconstrained_directions > r.max_unconstrained_directions) continue;
    const bool first = best == tried_results.size();
    const bool more = !first && x.overlap_ratio > tried_results[best].overlap_ratio;
    const bool tie = !first && x.overlap_ratio == tried_results[best].overlap_ratio &&
                     x.residual_rms_m < tried_results[best].residual_rms_m;
    if (first || more || tie) best = k;
  }
  if (best == tried_results.size()) {
    ++counters_.relocalizations_failed;
    *why = "none of " + std::to_string(tried) + " priors shifted by up to " +
           std::to_string(r.search_radius_m) + " m registers";
    return false;
  }
  const RegistrationResult& chosen = tried_results[best];
  for (const RegistrationResult& other : tried_results) {
    // ICP's solution even when rejected (`solution`), the place it slid to from its shift.
    const double apart_m = (place(other) - place(chosen)).norm();
    if (apart_m <= r.distinct_solution_m) continue;  // the same place, reached from another shift
    // A place that is not pinned (rejected, unconverged, or accepted with free directions)
    // competes only when it fits about as well: its solution along the directions it cannot pin
    // is arbitrary, so many such places fit the bank of a shore alike, a little worse than the
    // place the boathouse pins.
    const bool pinned =
        other.accepted && other.unconstrained_directions <= r.max_unconstrained_directions;
    const double margin = pinned ? r.min_overlap_margin : 0.25 * r.min_overlap_margin;
    if (other.overlap_ratio > chosen.overlap_ratio - margin) {
      ++counters_.relocalizations_ambiguous;
      *why = "ambiguous: places " + std::to_string(apart_m) + " m apart fit with overlap " +
             std::to_string(chosen.overlap_ratio) + " and " + std::to_string(other.overlap_ratio) +
             (pinned ? "" : " (not pinned there)");
      return false;
    }
  }
  ++counters_.relocalizations;
  *found = chosen;
  return true;
}

RegistrationPrior MapMaintainer::registrationPrior(double stamp_s, const Eigen::Vector3d& about_m,
                                                   bool relocalizing) const {
  const PoseSourceParams& s = params_.pose_graph.source;
  RegistrationPrior prior;
  prior.transform = correction_;
  if (relocalizing) {
    prior.covariance = absoluteCovariance(s);
    return prior;
  }
  // The correction's rotation uncertainty moves its translation uncertainty with the lever.
  Matrix6 c = correction_covariance_;
  const Matrix6 J = rereferenceJacobian(correction_about_m_, about_m);
  c = J * c * J.transpose();
  const double dt_s =
      correction_stamp_s_ > -1e299 ? std::max(0.0, stamp_s - correction_stamp_s_) : 0.0;
  c.diagonal().head<3>().array() +=
      s.walk_translation_m_per_sqrt_s * s.walk_translation_m_per_sqrt_s * dt_s;
  c.diagonal().tail<3>().array() +=
      s.walk_rotation_rad_per_sqrt_s * s.walk_rotation_rad_per_sqrt_s * dt_s;
  // Never less than the walk over a second (a proper Gaussian), never more than the absolute error.
  const Eigen::Matrix3d t =
      clampEigenvalues(c.topLeftCorner<3, 3>(), std::pow(s.walk_translation_m_per_sqrt_s, 2),
                       std::pow(s.translation_sigma_m, 2));
  const Eigen::Matrix3d w =
      clampEigenvalues(c.bottomRightCorner<3, 3>(), std::pow(s.walk_rotation_rad_per_sqrt_s, 2),
                       std::pow(s.rotation_sigma_rad, 2));
  const bool clamped =
      !t.isApprox(c.topLeftCorner<3, 3>(), 1e-9) || !w.isApprox(c.bottomRightCorner<3, 3>(), 1e-9);
  if (clamped) c.setZero();  // the cross terms of a clamped block are no longer consistent
  c.topLeftCorner<3, 3>() = t;
  c.bottomRightCorner<3, 3>() = w;
  prior.covariance = c;
  return prior;
}

void MapMaintainer::setCorrectionKnown(const Matrix6& covariance, const Eigen::Vector3d& about_m,
                                       double stamp_s) {
  correction_covariance_ = covariance;
  correction_about_m_ = about_m;
  correction_stamp_s_ = stamp_s;
}

SweepOutcome MapMaintainer::processSweep(Sweep sweep, const Eigen::Isometry3d& prior_pose) {
  SweepOutcome out = processSweepOnline(std::move(sweep), prior_pose);
  if (holdingSweeps() && out.processed) finishHeld(out, prior_pose);
  return out;
}

SweepOutcome MapMaintainer::processSweepOnline(Sweep sweep, const Eigen::Isometry3d& prior_pose) {
  SweepOutcome out;
  ++counters_.sweeps;
  out.corrected_pose = prior_pose;
  const auto refuse = [&](const std::string& why) {
    ++counters_.refused_sweeps;
    out.error = why;
    return out;
  };
  if (!std::isfinite(sweep.stamp_s)) return refuse("sweep stamp is not finite");
  if (sweep.stamp_s <= last_stamp_s_) {
    return refuse(sweep.stamp_s == last_stamp_s_ ? "duplicate sweep stamp"
                                                 : "sweep stamp older than the previous one");
  }
  if (!prior_pose.matrix().allFinite()) return refuse("prior pose is not finite");
  try {
    out.rejected_points = sanitizeSweep(&sweep, params_.reading_filters.min_range_m,
                                        params_.reading_filters.max_range_m);
  } catch (const std::invalid_argument& e) {
    return refuse(e.what());
  }
  if (sweep.points.empty()) return refuse("sweep has no valid point");
  last_stamp_s_ = sweep.stamp_s;
  out.processed = true;
  if (holdingSweeps()) holdSweep(sweep, prior_pose);  // sanitised, before the map changes

  if (mode_ == Mode::kMapping && !session_counted_) {
    ++map_->metadata().sessions_seen;
    map_->beginSession();
    session_counted_ = true;
  }
  // A map too small to register against (a first sweep that saw little shore) is built up at the
  // prior pose; otherwise every later sweep would fail the overlap check and the map never grow.
  if (map_->size() <
      static_cast<std::size_t>(std::max<std::int64_t>(1, params_.map.bootstrap_points))) {
    if (mode_ != Mode::kMapping) {
      out.processed = false;
      return refuse("localization mode with an empty map");
    }
    const Eigen::Isometry3f T = correction_.cast<float>();
    for (auto& p : sweep.points) p = T * p;
    out.added = map_->addPoints(sweep.points, sweep.stamp_s, params_.dynamic.prior_dynamic);
    map_->rebuildIndex();
    out.index_rebuilt = true;
    out.map_initialised = true;
    out.registration.accepted = true;
    last_accepted_s_ = sweep.stamp_s;
    setCorrectionKnown(Matrix6::Zero(), prior_pose.translation(), sweep.stamp_s);
    out.registration.transform = correction_;
    out.corrected_pose = correction_ * prior_pose;
    return out;
  }

  const Eigen::Isometry3d guess = correction_;
  const RelocalizationParams& reloc = params_.relocalization;
  const bool stale = reloc.lost_after_s > 0.0 && last_accepted_s_ > -1e299 &&
                     sweep.stamp_s - last_accepted_s_ > reloc.lost_after_s;
  const Eigen::Vector3d about_m = (guess * prior_pose).translation();
  const bool searching = !localized_ || stale;
  out.registration = icp_.registerPoints(
      sweep.points, *map_, guess, registrationPrior(sweep.stamp_s, about_m, searching), about_m);
  if (searching && reloc.enabled) {
    // An earlier session's map, or a correction gone stale: the fit from the prior is only one
    // candidate of the search, accepted when no other place fits about as well (an alias along
    // the bank fits the prior's own fit within the 2 m bound).
    const RegistrationResult from_prior = out.registration;
    out.registration.accepted = false;
    out.registration.transform = guess;
    if (sweep.stamp_s - last_relocalization_s_ >= reloc.retry_period_s) {
      last_relocalization_s_ = sweep.stamp_s;
      RegistrationResult relocalized;
      std::string why;
      if (relocalize(sweep.points, guess, prior_pose, from_prior, &relocalized, &why)) {
        out.registration = relocalized;
        out.relocalized = true;
      } else {
        out.registration.reason = (from_prior.accepted ? std::string() : from_prior.reason + "; ") +
                                  "relocalization: " + why;
      }
    } else {
      out.registration.reason = "relocalising: waiting for the next search (retry_period_s)";
    }
  } else if (searching && out.registration.accepted &&
             out.registration.unconstrained_directions > reloc.max_unconstrained_directions) {
    // With the prior as loose as the pose source's absolute error, a partly constrained fit may
    // be any of the places along the free directions: not a place found.
    out.registration.accepted = false;
    out.registration.transform = guess;
    out.registration.reason =
        "relocalising: " + std::to_string(out.registration.unconstrained_directions) +
        " directions free (a place must be pinned, at most " +
        std::to_string(reloc.max_unconstrained_directions) + ")";
  }
  if (out.registration.accepted) {
    localized_ = true;
    last_accepted_s_ = sweep.stamp_s;
  }
  if (!out.registration.accepted) {
    ++counters_.registrations_rejected;
    out.corrected_pose = guess * prior_pose;
    // Until this session has found an earlier session's map, "unexplored" may only mean that the
    // prior is metres off: its points at the prior would start a second, shifted shore, which
    // the next sweeps would then register to.
    if (mode_ == Mode::kMapping && params_.map.extend_unexplored && out.registration.unexplored &&
        localized_) {
      // The sweep looks mostly at shore the map has not seen: without it the map would never
      // follow the boat. Its points enter at the prior pose (no dynamic update: nothing to
      // compare with); any other rejection keeps a misregistered sweep out of the map.
      const Eigen::Isometry3f T = guess.cast<float>();
      for (auto& p : sweep.points) p = T * p;
      out.added = map_->addPoints(sweep.points, sweep.stamp_s, params_.dynamic.prior_dynamic);
      out.index_rebuilt = map_->rebuildIndexIfStale();
      out.extended_unregistered = true;
    }
    return out;
  }
  ++counters_.registrations_accepted;
  correction_ = out.registration.transform;
  setCorrectionKnown(out.registration.posterior_covariance, about_m, sweep.stamp_s);
  out.corrected_pose = correction_ * prior_pose;
  // The registration covariance is about the prior base_link position (guess applied).

  out.inserted =
      out.registration.unconstrained_directions <= params_.map.insert_max_unconstrained_directions;
  if (mode_ == Mode::kMapping && out.inserted) {
    transformSweep(correction_, &sweep);
    insertSweep(&sweep, &out);
  }
  return out;
}

void MapMaintainer::insertSweep(Sweep* sweep, SweepOutcome* out) {
  if (map_->size() <
      static_cast<std::size_t>(std::max<std::int64_t>(1, params_.map.bootstrap_points))) {
    out->added = map_->addPoints(sweep->points, sweep->stamp_s, params_.dynamic.prior_dynamic);
    map_->rebuildIndex();
    out->index_rebuilt = true;
    return;
  }
  if (params_.dynamic.use_no_return_rays && !sweep->no_return_ends.empty()) {
    // The rays join the readings of the update only; the map grows from the points alone.
    out->dynamic = dynamic_.update(withNoReturnReadings(*sweep, params_.dynamic.no_return_range_m),
                                   map_.get());
    out->no_return_rays = sweep->no_return_ends.size();
  } else {
    out->dynamic = dynamic_.update(*sweep, map_.get());
  }
  out->added = map_->addPoints(sweep->points, sweep->stamp_s, params_.dynamic.prior_dynamic);
  out->index_rebuilt = map_->rebuildIndexIfStale();
}

void MapMaintainer::holdSweep(const Sweep& sweep, const Eigen::Isometry3d& prior_pose) {
  if (held_.empty() && !map_->empty()) window_start_map_.reset(new PointMap(*map_));
  HeldSweep held;
  held.sweep = sweep;
  held.prior_pose = prior_pose;
  held_.push_back(std::move(held));
}

void MapMaintainer::finishHeld(const SweepOutcome& out, const Eigen::Isometry3d& prior_pose) {
  held_.back().online_correction = out.corrected_pose * prior_pose.inverse();
  held_.back().online_accepted = out.registration.accepted;
  using Entry = HeldSweep::Entry;
  held_.back().online_entry = out.inserted || out.map_initialised ? Entry::kInserted
                              : out.extended_unregistered         ? Entry::kExtended
                                                                  : Entry::kNone;
  if (held_.size() >= static_cast<std::size_t>(params_.pose_graph_max_sweeps)) optimiseSession();
}

std::vector<GraphRegistration> MapMaintainer::graphRegistrations(
    const std::vector<GraphNode>& nodes, SessionOptimisation* report) const {
  std::vector<GraphRegistration> regs;
  // Partly constrained registrations count (a straight bank): their free directions carry no
  // information (ICP's covariance), so the other factors decide there.
  IcpParams graph_params = params_.icp;
  graph_params.max_unconstrained_directions = 5;
  const IcpRegistration graph_icp(params_.reading_filters, graph_params);
  std::vector<std::vector<Eigen::Vector3f>> readings(held_.size());
  for (std::size_t i = 0; i < held_.size(); ++i)
    readings[i] = icp_.filterReading(held_[i].sweep.points);
  // To the map as it was before the window (an earlier session's, fixed): absolute fixes. Sweeps
  // that did not register online start from the nearest one in time that did.
  if (window_start_map_ && window_start_map_->indexedCount() > 0) {
    std::vector<int> accepted;
    for (std::size_t i = 0; i < held_.size(); ++i)
      if (held_[i].online_accepted) accepted.push_back(static_cast<int>(i));
    for (std::size_t i = 0; i < held_.size(); ++i) {
      int from = static_cast<int>(i);  // no accepted sweep at all: its own online correction
      int best_gap = std::numeric_limits<int>::max();
      for (int a : accepted) {
        const int gap = std::abs(a - static_cast<int>(i));
        if (gap < best_gap) {
          best_gap = gap;
          from = a;
        }
      }
      const Eigen::Isometry3d guess = held_[from].online_correction;
      const RegistrationResult r =
          graph_icp.registerPoints(readings[i], *window_start_map_, guess,
                                   (guess * held_[i].prior_pose).translation(), false);
      if (!r.accepted) continue;
      GraphRegistration g;
      g.node = static_cast<int>(i);
      g.measured = correctionVector(r.transform, nodes[i].position_m);
      g.covariance = r.covariance;
      regs.push_back(g);
      ++report->map_registrations;
    }
  }
  // Sweep to sweep, both as assembled.
  const int neighbours = params_.pose_graph.sweep_neighbours;
  std::vector<std::unique_ptr<PointMap>> targets(held_.size());
  for (std::size_t j = 0; j < held_.size(); ++j) {
    for (int k = 1; k <= neighbours && k <= static_cast<int>(j); ++k) {
      const std::size_t i = j - static_cast<std::size_t>(k);
      if (!targets[i]) {
        targets[i].reset(new PointMap(params_.map, params_.map_filters));
        targets[i]->addPoints(readings[i], held_[i].sweep.stamp_s, params_.dynamic.prior_dynamic);
        targets[i]->rebuildIndex();
      }
      const RegistrationResult r = graph_icp.registerPoints(
          readings[j], *targets[i], Eigen::Isometry3d::Identity(), nodes[j].position_m, false);
      if (!r.accepted) continue;
      GraphRegistration g;
      g.from = static_cast<int>(i);
      g.node = static_cast<int>(j);
      g.measured = correctionVector(r.transform, nodes[j].position_m);
      g.covariance = r.covariance;
      regs.push_back(g);
      ++report->sweep_registrations;
    }
    if (j >= static_cast<std::size_t>(neighbours)) targets[j - neighbours].reset();
  }
  return regs;
}

void MapMaintainer::rebuildFromHeld(const PoseGraphSolution& solution,
                                    const std::vector<GraphNode>& nodes) {
  // Assigned in place: references to map() stay valid (the node and process_bag hold them).
  const MapMetadata metadata = map_->metadata();
  *map_ = window_start_map_ ? *window_start_map_ : PointMap(params_.map, params_.map_filters);
  map_->metadata() = metadata;
  for (std::size_t i = 0; i < held_.size(); ++i) {
    // The online rules decide what enters (see HeldSweep::Entry): re-inserting every sweep put
    // the points and see-throughs of a session that never found the earlier map into it at the
    // pose source's poses (SA 81-84 % in the chains of the seeds table).
    if (held_[i].online_entry == HeldSweep::Entry::kNone) continue;
    const Eigen::Isometry3d T = correctionTransform(solution.corrections[i], nodes[i].position_m);
    transformSweep(T, &held_[i].sweep);
    if (held_[i].online_entry == HeldSweep::Entry::kExtended) {
      map_->addPoints(held_[i].sweep.points, held_[i].sweep.stamp_s, params_.dynamic.prior_dynamic);
      map_->rebuildIndexIfStale();
      continue;
    }
    SweepOutcome ignored;
    insertSweep(&held_[i].sweep, &ignored);
  }
  map_->rebuildIndex();
  correction_ = correctionTransform(solution.corrections.back(), nodes.back().position_m);
}

SessionOptimisation MapMaintainer::optimiseSession() {
  SessionOptimisation report;
  if (!params_.pose_graph.enabled) {
    report.error = "pose_graph.enabled is false";
    return report;
  }
  if (held_.empty()) {
    report.error = "no sweep mapped since the last optimisation";
    return report;
  }
  std::vector<GraphNode> nodes(held_.size());
  for (std::size_t i = 0; i < held_.size(); ++i) {
    nodes[i].stamp_s = held_[i].sweep.stamp_s;
    nodes[i].position_m = held_[i].prior_pose.translation();
  }
  report.sweeps = nodes.size();
  PoseGraphSolution solution;
  try {
    const std::vector<GraphRegistration> regs = graphRegistrations(nodes, &report);
    solution = solvePoseGraph(nodes, regs, params_.pose_graph);
    for (std::size_t k = 0; k < regs.size(); ++k) {
      if (!solution.registration_kept[k]) continue;
      ++(regs[k].from < 0 ? report.map_registrations_kept : report.sweep_registrations_kept);
    }
  } catch (const std::invalid_argument& e) {
    report.error = e.what();
  }
  if (!solution.solved) {
    if (report.error.empty()) report.error = "the pose graph is singular; the online map is kept";
    held_.clear();
    window_start_map_.reset();
    return report;
  }
  std::vector<double> changes;
  for (std::size_t i = 0; i < held_.size(); ++i) {
    const Eigen::Isometry3d T = correctionTransform(solution.corrections[i], nodes[i].position_m);
    const Eigen::Vector3d p = nodes[i].position_m;
    changes.push_back((T * p - held_[i].online_correction * p).norm());
    report.stamps_s.push_back(nodes[i].stamp_s);
    report.corrected_poses.push_back(T * held_[i].prior_pose);
  }
  std::sort(changes.begin(), changes.end());
  report.median_change_m = changes[changes.size() / 2];
  report.max_change_m = changes.back();
  rebuildFromHeld(solution, nodes);
  held_.clear();
  window_start_map_.reset();
  report.optimised = true;
  return report;
}

}  // namespace asv_map_maintenance
