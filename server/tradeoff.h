// The work-precision trade-off's transport (the analysis is core/analysis/tradeoff.h): its
// report as the table (CSV with a header), the JSON report, and the work-precision plot (SVG:
// relative error against CPU time, log-log), for `flexmbd tradeoff` and /api/tradeoff.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "analysis/tradeoff.h"

namespace flexmbd::server {

std::string tradeoffCsv(const TradeoffReport& r);
nlohmann::ordered_json tradeoffJson(const TradeoffReport& r);
std::string workPrecisionSvg(const TradeoffReport& r);

}  // namespace flexmbd::server
