// Text formats of the anchor_session command (documented in the README).
//
// Registrations CSV: one accepted registration of base_link to the map per line, map coordinates,
// a header line naming the columns in one of two layouts:
//   t,x,y,z,var_x,var_y,var_z                        [s, m, m^2] diagonal covariance
//   t,x,y,z,cov_xx,cov_xy,cov_xz,cov_yy,cov_yz,cov_zz [s, m, m^2] full covariance (upper triangle)
// Lines starting with '#' and empty lines are skipped.
#pragma once

#include <string>
#include <vector>

#include "asv_map_anchoring/anchor_smoother.h"

namespace asv_map_anchoring {

/// Parses the registrations CSV. Throws std::runtime_error naming the source and line for an
/// unknown header or a malformed line; non-finite values are passed on (the smoother counts and
/// rejects them).
std::vector<Registration> parseRegistrationsCsv(const std::string& text,
                                                const std::string& source_name);
std::vector<Registration> readRegistrationsCsv(const std::string& path);

/// Per grid state: "t,offset_x,offset_y,offset_z,offset_std_x,offset_std_y,offset_std_z,
/// x,y,z,position_std_x,position_std_y,position_std_z,gps_fixes,registrations" [s, m].
std::string toStatesCsv(const SmootherResult& result);

/// Human-readable summary (anchor, its std, residual statistics, counters) in Markdown.
std::string toSummaryMarkdown(const SmootherResult& result);

}  // namespace asv_map_anchoring
