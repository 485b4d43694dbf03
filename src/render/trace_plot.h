// trace.png: the annealing trace of `holistic infer --trace` (the paper's Figure 6), the
// energy after each accepted proposal, per phase.
#pragma once

#include <string>
#include <vector>

#include <opencv2/core.hpp>

namespace holistic::render {

// The CSV of trace_csv(): header `phase,iteration,temperature,total,<term>...`, one row per
// accepted proposal. Terms are whatever columns follow `total`, so a trace from a build
// with other terms still plots.
struct Trace {
  std::vector<std::string> terms;  // column names after `total`
  struct Row {
    int phase = 0;
    long long iteration = 0;
    double temperature = 0, total = 0;
    std::vector<double> terms;  // unweighted, one per name
  };
  std::vector<Row> rows;
};

// Throws InputError("<file>", "line N", reason) for a malformed header or row (wrong
// column count, a number that does not parse or is not finite).
Trace parse_trace_csv(const std::string& text, const std::string& file);

// Panels of the total (weighted) and of each term (unweighted) against the index of the
// accepted proposal, phases shaded and named. An empty trace gives a picture saying so.
cv::Mat render_trace(const Trace& trace, const std::string& title = "");

}  // namespace holistic::render
