// RESULTS.md of `experiment compliance`: the stages, the stiffness per controller (tracked and
// held), the dynamic stiffness, the frontier (table, two numbers per task, log-log figure) and
// the contact forces beside ISO/TS 15066's hand and forearm limits; every number computed from
// the stages' own CSV files. Off-RT.
#pragma once

#include <ostream>
#include <string>
#include <vector>

#include "experiment/compliance_plan.hpp"
#include "experiment/report.hpp"
#include "experiment/runner.hpp"

namespace purkinje::app {

// ISO/TS 15066:2016 Table A.2, quasi-static contact: hand/fingers (back of the hand) 140 N,
// forearm 160 N; transient contact may reach twice those.
inline constexpr double kIsoHandQuasiStaticN = 140.0;
inline constexpr double kIsoForearmQuasiStaticN = 160.0;
inline constexpr double kIsoTransientFactor = 2.0;

// The stiffness, frontier and contact sections under `heading` ("##": their own report; "###":
// the paper's), and <out>/results/compliance_frontier.png; a figure's failure into `warnings`.
void write_compliance_sections(std::ostream& md, const CompliancePlan& plan, const std::string& out_dir,
                               std::vector<std::string>& warnings, const std::string& heading);

// Writes <out>/RESULTS.md and <out>/results/compliance_frontier.png; returns the warnings.
std::vector<std::string> write_compliance_report(const CompliancePlan& plan, const std::vector<StageOutcome>& outcomes,
                                                 const std::string& out_dir, const ReportRun& run);

}  // namespace purkinje::app
