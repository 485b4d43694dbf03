// The text layout of the shipped tables (data/categories.json, data/hoi_priors.json):
// a value whose one-line form fits in `width` columns at its indentation stays on one
// line ("[0.55, 0.57, 0.85]", a short object), longer arrays and objects are broken one
// member per line with two-space indentation. Keys keep their insertion order, numbers
// their shortest round-trip form, so the same values always give the same bytes.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

namespace holistic {

std::string layout_json(const nlohmann::ordered_json& value, int width = 92);

// x rounded to `decimals` decimal places, correctly (as printf's "%.*f" rounds), so that
// its text is the short decimal a reader expects.
double round_to(double x, int decimals);
// x as "%.*f" text.
std::string fixed_text(double x, int decimals);

}  // namespace holistic
