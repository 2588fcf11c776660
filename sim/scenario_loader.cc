#include "sim/scenario_loader.h"

#include <set>

#include "absl/strings/str_cat.h"
#include "base/status_macros.h"
#include "drivers/r2000/scan_settings.h"
#include "proto/config_rules.h"
#include "proto/text_config.h"
#include "sim/geometry.h"

namespace legd::sim {

// Generated from sim/scenarios/*.textproto (sim/CMakeLists.txt).
struct EmbeddedScenario {
  const char* name;
  const char* text;
};
extern const EmbeddedScenario kEmbeddedScenarios[];
extern const int kEmbeddedScenarioCount;

namespace {

Vec2 V(const v1::Point2& p) { return {p.x_m(), p.y_m()}; }

absl::Status Invalid(const std::string& source, const std::string& field, const std::string& what) {
  return absl::InvalidArgumentError(absl::StrCat(source, ": ", field, ": ", what));
}

absl::Status CheckGeometry(const v1::Scenario& s, const std::string& src) {
  for (int i = 0; i < s.walls_size(); ++i) {
    const auto& w = s.walls(i);
    const std::string f = absl::StrCat("walls[", i, "]");
    if (!w.has_from() || !w.has_to()) return Invalid(src, f, "needs from and to");
    if (Norm(V(w.from()) - V(w.to())) < 1e-6) return Invalid(src, f, "has zero length");
  }
  for (int i = 0; i < s.circles_size(); ++i) {
    const auto& c = s.circles(i);
    const std::string f = absl::StrCat("circles[", i, "]");
    if (!c.has_center() || !c.has_radius_m()) return Invalid(src, f, "needs center and radius_m");
  }
  for (int i = 0; i < s.polygons_size(); ++i) {
    const auto& p = s.polygons(i);
    const std::string f = absl::StrCat("polygons[", i, "]");
    if (p.vertices_size() < 3) return Invalid(src, f, "needs at least 3 vertices");
    for (int k = 0; k < p.vertices_size(); ++k) {
      if (Norm(V(p.vertices(k)) - V(p.vertices((k + 1) % p.vertices_size()))) < 1e-6) {
        return Invalid(src, absl::StrCat(f, ".vertices[", k, "]"), "repeats its neighbour");
      }
    }
  }
  std::set<uint32_t> ids;
  for (int i = 0; i < s.people_size(); ++i) {
    const auto& p = s.people(i);
    const std::string f = absl::StrCat("people[", i, "]");
    if (!p.has_id()) return Invalid(src, f, "needs an id");
    if (!ids.insert(p.id()).second)
      return Invalid(src, absl::StrCat(f, ".id"), absl::StrCat("id ", p.id(), " is used twice"));
    if (p.has_path()) {
      const auto& w = p.path().waypoints();
      if (w.size() < 2) return Invalid(src, absl::StrCat(f, ".path"), "needs at least 2 waypoints");
      for (int k = 0; k + 1 < w.size(); ++k) {
        if (Norm(V(w[k]) - V(w[k + 1])) < 1e-6) {
          return Invalid(src, absl::StrCat(f, ".path.waypoints[", k + 1, "]"),
                         "repeats the waypoint before it");
        }
      }
    } else if (p.has_random_walk()) {
      const auto& r = p.random_walk();
      const std::string rf = absl::StrCat(f, ".random_walk");
      if (!r.has_start() || !r.has_area_min() || !r.has_area_max()) {
        return Invalid(src, rf, "needs start, area_min and area_max");
      }
      if (r.area_min().x_m() >= r.area_max().x_m() || r.area_min().y_m() >= r.area_max().y_m()) {
        return Invalid(src, rf, "area_min must be below area_max in x and y");
      }
      if (r.start().x_m() < r.area_min().x_m() || r.start().x_m() > r.area_max().x_m() ||
          r.start().y_m() < r.area_min().y_m() || r.start().y_m() > r.area_max().y_m()) {
        return Invalid(src, absl::StrCat(rf, ".start"), "is outside the area");
      }
    } else {
      return Invalid(src, f, "needs a motion: path or random_walk");
    }
  }
  if (s.target_id() != 0 && ids.count(s.target_id()) == 0) {
    return Invalid(src, "target_id", absl::StrCat("no person has id ", s.target_id()));
  }
  if (auto st = s.lidar().model() == v1::SIM_LIDAR_MODEL_R2000
                    ? r2000::CheckScanSettings(s.lidar().scan_frequency_hz(),
                                               s.lidar().samples_per_scan())
                    : absl::OkStatus();
      !st.ok()) {
    return Invalid(src, "lidar", std::string(st.message()));
  }
  return absl::OkStatus();
}

}  // namespace

absl::Status CheckScenario(const v1::Scenario& s, const std::string& source) {
  if (auto st = ValidateConfig(s); !st.ok()) {
    return absl::InvalidArgumentError(absl::StrCat(source, ": ", st.message()));
  }
  return CheckGeometry(s, source);
}

std::vector<std::string> BuiltInScenarioNames() {
  std::vector<std::string> out;
  for (int i = 0; i < kEmbeddedScenarioCount; ++i) out.emplace_back(kEmbeddedScenarios[i].name);
  return out;
}

absl::StatusOr<v1::Scenario> ParseScenario(const std::string& text, const std::string& source) {
  v1::Scenario s;
  RETURN_IF_ERROR(ParseTextConfig(text, source, &s));
  MaterializeDefaults(&s);
  RETURN_IF_ERROR(CheckScenario(s, source));
  return s;
}

absl::StatusOr<v1::Scenario> LoadScenario(const std::string& name_or_path) {
  for (int i = 0; i < kEmbeddedScenarioCount; ++i) {
    if (name_or_path == kEmbeddedScenarios[i].name) {
      return ParseScenario(kEmbeddedScenarios[i].text,
                           absl::StrCat("<built-in ", name_or_path, ">"));
    }
  }
  if (name_or_path.find('/') == std::string::npos && name_or_path.find('.') == std::string::npos) {
    std::string names;
    for (const auto& n : BuiltInScenarioNames())
      absl::StrAppend(&names, names.empty() ? "" : ", ", n);
    return absl::NotFoundError(absl::StrCat("no built-in scenario '", name_or_path,
                                            "' (built in: ", names, "; or give a path)"));
  }
  v1::Scenario s;
  RETURN_IF_ERROR(LoadTextConfigFile(name_or_path, &s));
  MaterializeDefaults(&s);
  RETURN_IF_ERROR(CheckScenario(s, name_or_path));
  return s;
}

}  // namespace legd::sim
