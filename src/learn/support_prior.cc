#include "learn/support_prior.h"

#include <algorithm>
#include <map>
#include <stdexcept>

#include "learn/json_layout.h"

namespace holistic {

std::string normalise_category_name(const std::string& name) {
  const auto space = [](char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\f' || c == '\v'; };
  size_t a = 0, b = name.size();
  while (a < b && space(name[a])) ++a;
  while (b > a && space(name[b - 1])) --b;
  std::string out;
  for (size_t i = a; i < b; ++i) {
    char c = name[i];
    if (c >= 'A' && c <= 'Z') c = static_cast<char>(c - 'A' + 'a');
    if (c == ' ' || c == '-') c = '_';
    out.push_back(c);
  }
  return out;
}

std::vector<DerivedSupport> derive_support_priors(const std::vector<SupportCategory>& categories,
                                                  const nlohmann::json& counts) {
  if (!counts.is_object()) throw std::runtime_error("support counts: expected an object of object -> {supporter -> count}");
  std::map<std::string, std::string> names = {{"floor", "floor"}, {"wall", "wall"}};
  for (const SupportCategory& c : categories) {
    std::vector<std::string> spellings = {c.name};
    spellings.insert(spellings.end(), c.aliases.begin(), c.aliases.end());
    for (const std::string& n : spellings) {
      const std::string key = normalise_category_name(n);
      const auto it = names.find(key);
      if (it != names.end() && it->second != c.name)
        throw std::runtime_error("'" + n + "' names both " + it->second + " and " + c.name);
      names[key] = c.name;
    }
  }
  const auto category_of = [&](const std::string& n) -> const std::string* {
    const auto it = names.find(normalise_category_name(n));
    return it == names.end() ? nullptr : &it->second;
  };
  // nlohmann::json keeps object keys sorted by bytes: the children come out sorted.
  for (const auto& [child, supporters] : counts.items()) {
    if (!supporters.is_object()) throw std::runtime_error("support counts: /" + child + ": expected an object");
    for (const auto& [s, n] : supporters.items())
      if (!n.is_number_integer() || n.get<long long>() < 0)
        throw std::runtime_error("support counts: /" + child + "/" + s + ": expected a non-negative integer");
  }

  std::vector<DerivedSupport> out;
  for (const SupportCategory& c : categories) {
    const bool is_unknown = c.name == "unknown";
    std::vector<std::string> children;
    for (const auto& [child, supporters] : counts.items()) {
      const std::string* cat = category_of(child);
      if (is_unknown || (cat && *cat == c.name)) children.push_back(child);
    }
    std::map<std::string, long long> parent_counts;
    long long dropped = 0;
    for (const std::string& child : children)
      for (const auto& [supporter, n] : counts[child].items()) {
        const std::string* parent = category_of(supporter);
        if (parent) parent_counts[*parent] += n.get<long long>();
        else dropped += n.get<long long>();
      }
    long long total = 0;
    for (const auto& [p, n] : parent_counts) total += n;
    DerivedSupport d;
    if (total == 0) {
      d.prior = c.small ? std::vector<std::pair<std::string, double>>{{"table", 0.45}, {"desk", 0.45}, {"floor", 0.1}}
                        : std::vector<std::pair<std::string, double>>{{"floor", 0.9}, {"wall", 0.1}};
      std::string searched = c.name;
      for (const std::string& a : c.aliases) searched += ", " + a;
      d.from["method"] = "fallback";
      d.from["reason"] = "no SUN RGB-D support counts for " + searched;
      d.from["fallback"] = c.small ? "hand-held objects" : "furniture";
    } else {
      const double k = static_cast<double>(parent_counts.size());
      for (const auto& [p, n] : parent_counts)
        d.prior.emplace_back(p, round_to((static_cast<double>(n) + 1.0) / (static_cast<double>(total) + k), 6));
      d.from["method"] = "derived";
      if (is_unknown) d.from["children"] = "all";
      else d.from["children"] = children;
      d.from["counted"] = total;
      d.from["dropped_unmapped_supporters"] = dropped;
      if (is_unknown) d.from["children_count"] = children.size();
    }
    std::stable_sort(d.prior.begin(), d.prior.end(), [](const auto& a, const auto& b) {
      return a.second != b.second ? a.second > b.second : a.first < b.first;
    });
    out.push_back(std::move(d));
  }
  return out;
}

}  // namespace holistic
