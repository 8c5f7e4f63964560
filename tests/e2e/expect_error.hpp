#pragma once
// The contract of every failure: exactly one "error:" line on stderr (and
// nothing else there), the expected exit code, no crash.
#include "run_program.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <string>

namespace throng::test {

inline void expect_one_error(const RunResult& r, int code, const std::string& fragment) {
  EXPECT_EQ(r.signal, 0);
  EXPECT_EQ(r.exit_code, code) << r.err;
  EXPECT_EQ(r.error_lines(), 1) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_NE(r.err.find(fragment), std::string::npos) << r.err;
}

}  // namespace throng::test
