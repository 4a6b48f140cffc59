// Parameterized test names from integrator names: gtest allows only [A-Za-z0-9_].
#pragma once

#include <string>

namespace flexmbd::test {

// "generalized-alpha" -> "generalized_alpha".
inline std::string testName(std::string s) {
  for (char& c : s)
    if (c == '-') c = '_';
  return s;
}

}  // namespace flexmbd::test
