// Fast decimal text of doubles for the stack's large outputs (trajectories, metrics CSVs):
// byte for byte what std::snprintf(buf, n, "%.*g", precision, value) writes in the C locale, and
// therefore what `os << std::setprecision(p) << value` writes on a stream in the classic locale
// with the default floatfield, at a fraction of glibc's cost (no multi-precision arithmetic, no
// format parsing, no num_put). The files are diffed by users and promised to be the same bytes
// on every run, so the output never differs from printf's: whenever the fast arithmetic cannot
// prove the rounding, the value goes through snprintf instead (see number_format.cpp).
//
// Assumes the default floating-point rounding mode (round to nearest), the one printf rounds
// its decimals in; nothing in the stack changes it.
#pragma once

#include <cstddef>
#include <cstdint>
#include <ostream>
#include <string>

namespace asv_common {

/// Room formatDouble needs at `out`: the longest text of precision <= 17 is 24 characters
/// ("-1.2345678901234567e-308", "-0.00012345678901234567").
constexpr std::size_t kFormatDoubleMaxChars = 32;
/// The largest precision formatDouble takes (all a double's digits: 17 round-trip any value).
constexpr int kFormatDoubleMaxPrecision = 17;

/// Writes `value` at `out` as std::snprintf(out, 32, "%.*g", precision, value) does in the C
/// locale, without the terminating '\0', and returns one past the last character written.
/// `out` must have kFormatDoubleMaxChars of room. As in C, a negative precision means 6 and 0
/// means 1. inf, -inf and nan are written by snprintf itself. Throws std::invalid_argument for
/// a precision above kFormatDoubleMaxPrecision (the text could outgrow `out`).
char* formatDouble(double value, int precision, char* out);

/// Appends the same text to `text`; any precision (above 17 through snprintf).
void appendDouble(std::string& text, double value, int precision);

/// Writes `value` as `os << value` would: with the stream's precision (negative: 6, as
/// libstdc++), through formatDouble when the stream formats like C (default floatfield, no
/// showpos / showpoint / uppercase, width 0, a numpunct with '.' and no grouping, precision
/// <= 17), else through operator<< itself.
std::ostream& writeDouble(std::ostream& os, double value);

/// How many formatDouble calls of this process (all threads) had a rounding the fast
/// arithmetic could not decide (a decimal tie or within 2^-66 of one) and went to snprintf.
/// Non-finite values are not counted. For tests and benchmarks.
std::uint64_t formatDoubleFallbacks();

}  // namespace asv_common
