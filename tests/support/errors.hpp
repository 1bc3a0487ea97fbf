// Shared helpers of the tests that check error messages: the message of the gouge::Error a call
// throws, and a substring expectation on it.
#pragma once

#include <gtest/gtest.h>

#include <string>

#include "gouge/core/error.hpp"

namespace gouge::test {

// The message of the gouge::Error thrown by `f` (fails the test if none is thrown).
template <typename F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const gouge::Error& e) {
    return e.what();
  }
  ADD_FAILURE() << "expected a gouge::Error";
  return {};
}

}  // namespace gouge::test

#define EXPECT_CONTAINS(text, part) EXPECT_NE(std::string(text).find(part), std::string::npos) << (text)
