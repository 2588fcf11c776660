#include "client/track_region.h"

#include <cmath>
#include <string>
#include <vector>

#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_split.h"

namespace legd::client {

absl::StatusOr<v1::TrackRegion> ParseTrackRegion(absl::string_view text) {
  const std::vector<absl::string_view> parts = absl::StrSplit(text, ',');
  const auto wrong = [&](absl::string_view why) {
    return absl::InvalidArgumentError(absl::StrCat(
        "--region must be XMIN,XMAX,YMIN,YMAX in metres, e.g. 0,3,-1,1; '", text, "' ", why));
  };
  if (parts.size() != 4) return wrong(absl::StrCat("has ", parts.size(), " values"));
  double v[4];
  for (size_t i = 0; i < 4; ++i) {
    if (!absl::SimpleAtod(parts[i], &v[i]) || !std::isfinite(v[i])) {
      return wrong(absl::StrCat("has '", parts[i], "', not a number"));
    }
  }
  v1::TrackRegion r;
  r.set_x_min_m(v[0]);
  r.set_x_max_m(v[1]);
  r.set_y_min_m(v[2]);
  r.set_y_max_m(v[3]);
  return r;
}

}  // namespace legd::client
