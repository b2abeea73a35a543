// Shared helpers of the models tests.
#pragma once

#include <gtest/gtest.h>

#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

namespace adaptune::test {

// Succeeds when fn throws std::invalid_argument whose message contains every string of
// `expected`.
inline testing::AssertionResult ThrowsInvalid(const std::function<void()>& fn,
                                              const std::vector<std::string>& expected) {
  try {
    fn();
  } catch (const std::invalid_argument& e) {
    const std::string msg = e.what();
    for (const auto& s : expected) {
      if (msg.find(s) == std::string::npos)
        return testing::AssertionFailure() << "message \"" << msg << "\" lacks \"" << s << "\"";
    }
    return testing::AssertionSuccess();
  } catch (...) {
    return testing::AssertionFailure() << "threw something other than std::invalid_argument";
  }
  return testing::AssertionFailure() << "did not throw";
}

}  // namespace adaptune::test
