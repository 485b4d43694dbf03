#include "render/trace_plot.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <sstream>

#include <opencv2/imgproc.hpp>

#include "render/style.h"
#include "scene/io.h"

namespace holistic::render {
namespace {

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::string cell;
  std::istringstream in(line);
  while (std::getline(in, cell, ',')) out.push_back(cell);
  if (!line.empty() && line.back() == ',') out.emplace_back();
  return out;
}

double number(const std::string& cell, const std::string& file, int line, const std::string& column) {
  const char* s = cell.c_str();
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(s, &end);
  if (end == s || *end != '\0' || errno == ERANGE || !std::isfinite(v))
    throw InputError(file, "line " + std::to_string(line),
                     "column " + column + ": '" + cell + "' is not a finite number");
  return v;
}

const cv::Scalar kInk(60, 60, 60), kAxis(150, 150, 150), kPanel(255, 255, 255), kBack(240, 240, 238);
const Rgb kTermColours[] = {{31, 119, 180}, {214, 39, 40}, {255, 127, 14}, {44, 160, 44},
                            {148, 103, 189}, {140, 86, 75}, {227, 119, 194}, {127, 127, 127}};

std::string fmt(double v) {
  char s[32];
  if (std::fabs(v) < 1e-9) v = 0;  // round-off around a zero term reads as noise
  std::snprintf(s, sizeof s, std::fabs(v) >= 1000 || (std::fabs(v) < 0.01 && v != 0) ? "%.3g" : "%.2f", v);
  return s;
}

// One panel: the series against row index, min/max envelope per pixel column (a trace can
// have far more rows than the panel has pixels), phases shaded, y range labelled.
void panel(cv::Mat& img, const cv::Rect& r, const Trace& trace, int series, const std::string& name, const Rgb& colour) {
  cv::rectangle(img, r, kPanel, cv::FILLED);
  const auto value = [&](const Trace::Row& row) { return series < 0 ? row.total : row.terms[series]; };
  const size_t n = trace.rows.size();
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (const Trace::Row& row : trace.rows) lo = std::min(lo, value(row)), hi = std::max(hi, value(row));
  if (hi - lo < 1e-9 * std::max(1.0, std::fabs(hi))) lo -= 0.5, hi += 0.5;
  const double pad = 0.06 * (hi - lo);
  lo -= pad, hi += pad;
  const int top = r.y + 22, bottom = r.y + r.height - 6, left = r.x + 6, right = r.x + r.width - 6;
  const auto xpx = [&](double i) { return left + (right - left) * (n > 1 ? i / (n - 1) : 0.5); };
  const auto ypx = [&](double v) { return bottom - (bottom - top) * (v - lo) / (hi - lo); };

  // Phase bands, alternately shaded, each named at its start.
  size_t start = 0;
  int band = 0;
  for (size_t i = 1; i <= n; ++i) {
    if (i < n && trace.rows[i].phase == trace.rows[start].phase) continue;
    const int x0 = static_cast<int>(xpx(start)), x1 = static_cast<int>(xpx(i - 1));
    if (band++ % 2) cv::rectangle(img, cv::Rect(x0, top, std::max(1, x1 - x0), bottom - top), cv::Scalar(246, 243, 236), cv::FILLED);
    if (start > 0) cv::line(img, cv::Point(x0, top), cv::Point(x0, bottom), kAxis, 1);
    cv::putText(img, "phase " + std::to_string(trace.rows[start].phase), cv::Point(x0 + 3, top + 12),
                cv::FONT_HERSHEY_SIMPLEX, 0.35, cv::Scalar(130, 130, 130), 1, cv::LINE_AA);
    start = i;
  }
  if (ypx(0) > top && ypx(0) < bottom)
    cv::line(img, cv::Point(left, static_cast<int>(ypx(0))), cv::Point(right, static_cast<int>(ypx(0))), cv::Scalar(215, 215, 215), 1);

  const int cols = std::max(1, right - left);
  std::vector<double> cmin(cols + 1, std::numeric_limits<double>::infinity()), cmax(cols + 1, -std::numeric_limits<double>::infinity());
  for (size_t i = 0; i < n; ++i) {
    const int c = std::clamp(static_cast<int>(std::lround(xpx(static_cast<double>(i)))) - left, 0, cols);
    cmin[c] = std::min(cmin[c], value(trace.rows[i]));
    cmax[c] = std::max(cmax[c], value(trace.rows[i]));
  }
  Vec2 prev(NAN, NAN);
  for (int c = 0; c <= cols; ++c) {
    if (!std::isfinite(cmin[c])) continue;
    const Vec2 a(left + c, ypx(cmax[c])), b(left + c, ypx(cmin[c]));
    if (std::isfinite(prev.x())) draw_line(img, prev, a, colour.bgr(), 1);
    if (cmax[c] > cmin[c]) draw_line(img, a, b, colour.bgr(), 1);
    prev = b;
  }
  if (n == 1) cv::circle(img, cv::Point(static_cast<int>(xpx(0)), static_cast<int>(ypx(value(trace.rows[0])))), 3, colour.bgr(), cv::FILLED);

  cv::rectangle(img, r, kAxis, 1);
  const double first = value(trace.rows.front()), last = value(trace.rows.back());
  cv::putText(img, name + "   " + fmt(first) + " -> " + fmt(last), cv::Point(r.x + 6, r.y + 15), cv::FONT_HERSHEY_SIMPLEX,
              0.45, colour.scaled(0.75).bgr(), 1, cv::LINE_AA);
  const std::string ylo = fmt(lo + pad), yhi = fmt(hi - pad);
  cv::putText(img, yhi, cv::Point(right - 8 * static_cast<int>(yhi.size()), top + 10), cv::FONT_HERSHEY_SIMPLEX, 0.33, kInk, 1, cv::LINE_AA);
  cv::putText(img, ylo, cv::Point(right - 8 * static_cast<int>(ylo.size()), bottom - 3), cv::FONT_HERSHEY_SIMPLEX, 0.33, kInk, 1, cv::LINE_AA);
}

}  // namespace

Trace parse_trace_csv(const std::string& text, const std::string& file) {
  Trace t;
  std::istringstream in(text);
  std::string line;
  int number_of_line = 0;
  size_t columns = 0;
  while (std::getline(in, line)) {
    ++number_of_line;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty()) continue;
    const std::vector<std::string> cells = split(line);
    if (columns == 0) {
      if (cells.size() < 4 || cells[0] != "phase" || cells[1] != "iteration" || cells[2] != "temperature" ||
          cells[3] != "total")
        throw InputError(file, "line " + std::to_string(number_of_line),
                         "not a trace: the header must start with phase,iteration,temperature,total");
      t.terms.assign(cells.begin() + 4, cells.end());
      columns = cells.size();
      continue;
    }
    if (cells.size() != columns)
      throw InputError(file, "line " + std::to_string(number_of_line),
                       std::to_string(cells.size()) + " columns, the header has " + std::to_string(columns));
    Trace::Row row;
    row.phase = static_cast<int>(number(cells[0], file, number_of_line, "phase"));
    row.iteration = static_cast<long long>(number(cells[1], file, number_of_line, "iteration"));
    row.temperature = number(cells[2], file, number_of_line, "temperature");
    row.total = number(cells[3], file, number_of_line, "total");
    for (size_t k = 4; k < cells.size(); ++k) row.terms.push_back(number(cells[k], file, number_of_line, t.terms[k - 4]));
    t.rows.push_back(std::move(row));
  }
  if (columns == 0) throw InputError(file, "", "empty: no trace header");
  return t;
}

cv::Mat render_trace(const Trace& trace, const std::string& title) {
  const int width = 1100, header = 34, gap = 10;
  const int n_terms = static_cast<int>(trace.terms.size());
  const int per_row = 3, term_rows = (n_terms + per_row - 1) / per_row;
  const int total_h = 230, term_h = 170;
  const int height = header + gap + total_h + term_rows * (term_h + gap) + gap + 20;
  cv::Mat img(height, width, CV_8UC3, kBack);
  cv::rectangle(img, cv::Rect(0, 0, width, header), cv::Scalar(62, 58, 54), cv::FILLED);
  std::string head = title.empty() ? std::string("annealing trace") : title;
  head += "   energy after each accepted proposal (" + std::to_string(trace.rows.size()) + ")";
  cv::putText(img, head, cv::Point(10, 22), cv::FONT_HERSHEY_SIMPLEX, 0.55, cv::Scalar(245, 245, 245), 1, cv::LINE_AA);
  if (trace.rows.empty()) {
    cv::putText(img, "the trace has no rows: no proposal was accepted", cv::Point(20, header + 60),
                cv::FONT_HERSHEY_SIMPLEX, 0.6, kInk, 1, cv::LINE_AA);
    return img;
  }
  panel(img, cv::Rect(gap, header + gap, width - 2 * gap, total_h), trace, -1, "total (weighted)", Rgb{30, 30, 30});
  const int pw = (width - (per_row + 1) * gap) / per_row;
  for (int k = 0; k < n_terms; ++k) {
    const int row = k / per_row, col = k % per_row;
    const cv::Rect r(gap + col * (pw + gap), header + 2 * gap + total_h + row * (term_h + gap), pw, term_h);
    panel(img, r, trace, k, trace.terms[k] + " (unweighted)", kTermColours[k % std::size(kTermColours)]);
  }
  cv::putText(img, "x: accepted proposals in order; shaded bands and lines separate the phases", cv::Point(gap, height - 8),
              cv::FONT_HERSHEY_SIMPLEX, 0.4, kInk, 1, cv::LINE_AA);
  return img;
}

}  // namespace holistic::render
