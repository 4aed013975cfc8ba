#pragma once
// report.json: every number the pages show, for scripts (same structure as the model).

#include <nlohmann/json.hpp>

#include "io/report/report_model.hpp"

namespace mv::io::report {

nlohmann::json report_json(const Report& report);

}  // namespace mv::io::report
