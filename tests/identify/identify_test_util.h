// Helpers shared by the identify/ tests.
#pragma once

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>
#include <vector>

namespace adaptune::identify_testing {

// Expects `f` to throw std::invalid_argument whose message contains every one of `parts`.
template <class F>
void ExpectInvalid(F&& f, const std::vector<std::string>& parts) {
  try {
    f();
    ADD_FAILURE() << "no exception; expected one containing " << parts[0];
  } catch (const std::invalid_argument& e) {
    for (const auto& p : parts)
      EXPECT_NE(std::string(e.what()).find(p), std::string::npos)
          << "message: " << e.what() << "\nmissing: " << p;
  }
}

}  // namespace adaptune::identify_testing
