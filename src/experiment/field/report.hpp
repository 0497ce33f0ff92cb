#pragma once
// The reports of a battery (report.cpp): runs.csv, field.md and field.json from its judged runs.
#include "coxswain/experiment/field.hpp"

namespace coxswain::detail {

/// Fills r.csv, r.markdown and r.json from r.cases and r.runs (docs/field.md, "Outputs").
void field_report(FieldResult& r);

}  // namespace coxswain::detail
