#pragma once
// The message of the InputError a call throws; fails the test (and returns "") if it throws none.

#include <gtest/gtest.h>

#include <string>
#include <string_view>

#include "input_error.hpp"

namespace orbitctl::testing {

template <typename F>
std::string input_error_of(F&& f, std::string_view input = {}) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no error for:\n" << input;
  return {};
}

}  // namespace orbitctl::testing
