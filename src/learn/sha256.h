// SHA-256 of a byte string, as lower-case hex: the tables record the digest of every
// input file they were derived from, so a reader can check (sha256sum) which data made
// them.
#pragma once

#include <string>
#include <string_view>

namespace holistic {

std::string sha256_hex(std::string_view bytes);

}  // namespace holistic
