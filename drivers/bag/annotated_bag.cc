#include "drivers/bag/annotated_bag.h"

#include <algorithm>
#include <cmath>
#include <map>

#include "absl/strings/match.h"
#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_split.h"
#include "absl/strings/strip.h"
#include "base/source_uri.h"
#include "base/status_macros.h"
#include "drivers/bag/bag_reader.h"

namespace legd::bag {
namespace {

struct StampedPose {
  absl::Time stamp;
  Pose2d pose;
};

double WrapAngle(double a) { return std::atan2(std::sin(a), std::cos(a)); }

std::optional<Pose2d> Interpolate(const std::vector<StampedPose>& odom, absl::Time t) {
  if (odom.empty()) return std::nullopt;
  auto it = std::lower_bound(odom.begin(), odom.end(), t,
                             [](const StampedPose& p, absl::Time x) { return p.stamp < x; });
  if (it == odom.begin()) return odom.front().pose;
  if (it == odom.end()) return odom.back().pose;
  const StampedPose& b = *it;
  const StampedPose& a = *(it - 1);
  const double span = absl::ToDoubleSeconds(b.stamp - a.stamp);
  const double u = span > 0 ? absl::ToDoubleSeconds(t - a.stamp) / span : 0.0;
  return Pose2d{a.pose.x + u * (b.pose.x - a.pose.x), a.pose.y + u * (b.pose.y - a.pose.y),
                a.pose.yaw + u * WrapAngle(b.pose.yaw - a.pose.yaw)};
}

Rigid2 Compose(const Pose2d& a, const Pose2d& b) {
  const double c = std::cos(a.yaw), s = std::sin(a.yaw);
  return {a.x + c * b.x - s * b.y, a.y + s * b.x + c * b.y, WrapAngle(a.yaw + b.yaw)};
}

}  // namespace

absl::StatusOr<BagUri> ParseBagUri(const std::string& uri) {
  ASSIGN_OR_RETURN(auto u, ParseSourceUri(uri, "bag"));
  if (u.scheme != "bag") {
    return absl::InvalidArgumentError(absl::StrCat("'", uri, "': only bag:// datasets"));
  }
  return BagUriFrom(u);
}

absl::StatusOr<BagUri> BagUriFrom(const SourceUri& u) {
  if (u.path.empty()) return absl::InvalidArgumentError("bag:// needs a file: bag://PATH");
  RETURN_IF_ERROR(CheckUriKeys(u, {"topic", "rate"}));
  BagUri out;
  out.path = u.path;
  if (auto it = u.params.find("topic"); it != u.params.end()) out.topic = it->second;
  ASSIGN_OR_RETURN(auto rate, PositiveParam(u, "rate", 1.0));
  out.rate = rate;
  return out;
}

absl::StatusOr<AnnotatedDataset> LoadAnnotatedBag(const std::string& path,
                                                  const std::string& scan_topic) {
  AnnotatedDataset ds;
  ds.path = path;
  std::map<std::string, std::vector<ScanFrame>> scans;
  std::map<std::string, std::string> frame_of_topic;
  std::vector<StampedPose> odom;
  std::vector<Transform2d> tfs;
  std::vector<std::pair<absl::Time, PersonRecord>> gt;
  BagVisitor v;
  v.on_scan = [&](const std::string& topic, absl::Time t, const std::string& frame, LaserScan s) {
    ScanFrame f;
    f.scan = std::move(s);
    f.bag_time = t;
    scans[topic].push_back(std::move(f));
    frame_of_topic[topic] = frame;
  };
  v.on_odometry = [&](const std::string&, absl::Time, absl::Time stamp, const Pose2d& p) {
    odom.push_back({stamp, p});
  };
  v.on_transforms = [&](const std::string&, absl::Time, const std::vector<Transform2d>& t) {
    tfs.insert(tfs.end(), t.begin(), t.end());
  };
  v.on_person = [&](const std::string&, absl::Time t, const PersonRecord& p) {
    gt.emplace_back(t, p);
  };
  std::vector<std::string> topics = {"/odom", "/tf", "/tf_static", "/ground_truth_people_tracks"};
  if (scan_topic.empty()) {
    topics.push_back("/scan");
    topics.push_back("/scan_base2");
  } else {
    topics.push_back(scan_topic);
  }
  RETURN_IF_ERROR(ReadBag(path, topics, v));
  if (scans.empty()) {
    return absl::NotFoundError(absl::StrCat(
        path, ": no LaserScan topic found",
        scan_topic.empty() ? " (looked for /scan and /scan_base2; name it with ?topic=)"
                           : absl::StrCat(" on ", scan_topic)));
  }
  if (scans.size() > 1) {
    return absl::InvalidArgumentError(
        absl::StrCat(path, ": several scan topics; pick one with ?topic="));
  }
  ds.scan_topic = scans.begin()->first;
  ds.frame_id = frame_of_topic[ds.scan_topic];
  ds.frames = std::move(scans.begin()->second);

  // Static base -> laser transform (leading slashes differ between tools).
  const auto bare = [](std::string f) { return std::string(absl::StripPrefix(f, "/")); };
  std::optional<Pose2d> base_to_laser;
  for (const auto& t : tfs) {
    if (bare(t.child_frame) == bare(ds.frame_id)) base_to_laser = t.pose;
  }
  std::sort(odom.begin(), odom.end(),
            [](const StampedPose& a, const StampedPose& b) { return a.stamp < b.stamp; });
  ds.has_odometry = !odom.empty();
  if (ds.has_odometry) {
    for (auto& f : ds.frames) {
      const auto base = Interpolate(odom, f.scan.acquisition_time);
      f.sensor_pose = Compose(*base, base_to_laser.value_or(Pose2d{}));
    }
  }

  // Ground truth to the last scan with bag time <= the record's bag time.
  ds.ground_truth_records = static_cast<int>(gt.size());
  // A bag without a single record (a training bag, a plain recording) is
  // not annotated: its tracks are not false positives.
  for (auto& f : ds.frames) f.annotated = !gt.empty();
  for (const auto& [t, p] : gt) {
    auto it = std::upper_bound(ds.frames.begin(), ds.frames.end(), t,
                               [](absl::Time x, const ScanFrame& f) { return x < f.bag_time; });
    if (it == ds.frames.begin()) continue;  // before the first scan: belongs to none
    (it - 1)->ground_truth.push_back({static_cast<int64_t>(p.id), p.x, p.y});
  }
  return ds;
}

}  // namespace legd::bag
