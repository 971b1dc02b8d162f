#include <fmt/format.h>

#include "core/error.hpp"
#include "dem/contact.hpp"

namespace rocklab::dem {

std::vector<std::string> ContactLawNames() {
  std::vector<std::string> names;
  std::apply([&names](auto... law) { (names.emplace_back(decltype(law)::kName), ...); },
             ContactLaws{});
  return names;
}

int ContactModelIndex(std::string_view name) {
  const std::vector<std::string> names = ContactLawNames();
  for (std::size_t k = 0; k < names.size(); ++k) {
    if (names[k] == name) return static_cast<int>(k);
  }
  throw core::InputError(
      core::Error{core::Location{{}, 0, 0, "contact.model"},
                  fmt::format("contact.model = \"{}\": no such contact law", name),
                  fmt::format("one of: {}", fmt::join(names, ", "))});
}

}  // namespace rocklab::dem
