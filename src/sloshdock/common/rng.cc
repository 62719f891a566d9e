#include "sloshdock/common/rng.h"

#include <cstring>
#include <sstream>

#include "sloshdock/common/error.h"

namespace sloshdock {

std::string Rng::SaveState() const {
  std::uint64_t spare_bits = 0;
  std::memcpy(&spare_bits, &spare_, sizeof(spare_bits));
  std::ostringstream out;
  out << engine_ << ' ' << spare_bits << ' ' << (has_spare_ ? 1 : 0);
  return out.str();
}

void Rng::LoadState(const std::string& state) {
  std::istringstream in(state);
  std::mt19937_64 engine;
  std::uint64_t spare_bits = 0;
  int has_spare = -1;
  in >> engine >> spare_bits >> has_spare;
  if (in.fail() || (has_spare != 0 && has_spare != 1)) {
    throw InputError("random generator state is corrupt (expected the text written by "
                     "Rng::SaveState)");
  }
  engine_ = engine;
  std::memcpy(&spare_, &spare_bits, sizeof(spare_bits));
  has_spare_ = has_spare == 1;
}

}  // namespace sloshdock
