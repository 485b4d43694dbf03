// The action labels of the scene format. Interactions pair a person with an object of
// certain categories; the other labels are poses without an object.
#pragma once

#include <array>
#include <optional>
#include <string_view>

namespace holistic {

enum Action : int {
  kSit = 0, kSitAt, kRead, kCall, kHold, kUseLaptop,  // interactions
  kStand, kWalk, kBend, kLie,                         // poses
  kNumActions
};
constexpr int kNumInteractions = kUseLaptop + 1;

inline constexpr std::array<std::string_view, kNumActions> kActionNames = {
    "sit", "sit_at", "read", "call", "hold", "use_laptop", "stand", "walk", "bend", "lie"};

inline std::optional<Action> parse_action(std::string_view name) {
  for (int a = 0; a < kNumActions; ++a)
    if (kActionNames[a] == name) return static_cast<Action>(a);
  return std::nullopt;
}
inline std::string_view action_name(int a) { return kActionNames[a]; }
inline bool is_interaction(int a) { return a < kNumInteractions; }

}  // namespace holistic
