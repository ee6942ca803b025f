// formatDouble against glibc's snprintf("%.*g"), the definition it must reproduce byte for byte:
// about 2 million (value, precision) pairs from a fixed seed — random bit patterns over every
// exponent, the ranges the stack writes, every power of ten and power of two with their
// neighbours, exact decimal ties, the extremes — and the ostream / std::string helpers against
// operator<< and snprintf.
#include "asv_common/number_format.h"

#include <gtest/gtest.h>

#include <cfloat>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <functional>
#include <iomanip>
#include <limits>
#include <locale>
#include <random>
#include <sstream>
#include <string>
#include <vector>

namespace asv_common {
namespace {

std::string viaSnprintf(double value, int precision) {
  char buffer[512];
  const int length = std::snprintf(buffer, sizeof buffer, "%.*g", precision, value);
  return std::string(buffer, length);
}

std::string viaFormatDouble(double value, int precision) {
  char buffer[kFormatDoubleMaxChars];
  const char* end = formatDouble(value, precision, buffer);
  return std::string(static_cast<const char*>(buffer), end);
}

std::string bitsOf(double value) {
  std::uint64_t bits;
  std::memcpy(&bits, &value, sizeof bits);
  char text[32];
  std::snprintf(text, sizeof text, "0x%016llx", static_cast<unsigned long long>(bits));
  return text;
}

double fromBits(std::uint64_t bits) {
  double value;
  std::memcpy(&value, &bits, sizeof value);
  return value;
}

// Counts comparisons and reports the first mismatches with the value's bits.
class Checker {
 public:
  void check(double value, int precision) {
    ++checked_;
    const std::string expected = viaSnprintf(value, precision);
    const std::string actual = viaFormatDouble(value, precision);
    if (actual == expected) return;
    if (++mismatches_ <= 20)
      ADD_FAILURE() << "value " << bitsOf(value) << " precision " << precision << ": formatDouble '"
                    << actual << "', snprintf '" << expected << "'";
  }
  void checkAllPrecisions(double value) {
    for (int p = 1; p <= kFormatDoubleMaxPrecision; ++p) check(value, p);
  }
  std::uint64_t checked() const { return checked_; }
  std::uint64_t mismatches() const { return mismatches_; }
  void print(const char* what, std::uint64_t fallbacks) const {
    std::printf("[ counts   ] %s: %llu values compared, %llu through snprintf\n", what,
                static_cast<unsigned long long>(checked_),
                static_cast<unsigned long long>(fallbacks));
  }

 private:
  std::uint64_t checked_ = 0;
  std::uint64_t mismatches_ = 0;
};

int randomPrecision(std::mt19937_64& rng) {
  return std::uniform_int_distribution<int>(1, kFormatDoubleMaxPrecision)(rng);
}

// Whether `value` is an integer whose decimal digits after the first `precision` are 5 and
// then zeros: a tie the fast path hands to snprintf when 10^q is not exact (q < 0).
bool isIntegerTie(double value, int precision) {
  if (value != std::floor(value)) return false;
  char digits[512];
  // "d.ddd...e+XX": digit i (0-based) of the significand at digits[i + (i > 0)]. First the
  // cheap filter: a tie prints its 5 exactly at one digit more than the precision.
  std::snprintf(digits, sizeof digits, "%.*e", precision, std::fabs(value));
  if (digits[precision + 1] != '5') return false;
  // An integer double has at most 309 digits: %.400e is its exact decimal.
  std::snprintf(digits, sizeof digits, "%.400e", std::fabs(value));
  if (digits[precision + 1] != '5') return false;
  for (const char* p = digits + precision + 2; *p != 'e'; ++p)
    if (*p != '0') return false;
  return true;
}

TEST(FormatDouble, RandomBitPatternsOfEveryExponent) {
  std::mt19937_64 rng(20240601);
  Checker c;
  const std::uint64_t before = formatDoubleFallbacks();
  std::uint64_t ties = 0;
  for (int i = 0; i < 700000; ++i) {
    const double value = fromBits(rng());
    if (!std::isfinite(value)) continue;  // ~1 in 2048: the specials have their own test
    const int precision = randomPrecision(rng);
    c.check(value, precision);
    if (isIntegerTie(value, precision)) ++ties;
  }
  // The only fallbacks are the exact ties among the integers of the binade [2^52, 2^53) (odd
  // ones ending in 5): a random mantissa comes within 2^-64 of a tie once in ~2^62 tries.
  const std::uint64_t fallbacks = formatDoubleFallbacks() - before;
  EXPECT_EQ(fallbacks, ties);
  EXPECT_GT(c.checked(), 699000u);
  EXPECT_EQ(c.mismatches(), 0u);
  c.print("random bit patterns", fallbacks);
}

TEST(FormatDouble, ValuesOfTheStacksFiles) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::uniform_real_distribution<double> log_magnitude(-12.0, 12.0);
  Checker c;
  const std::uint64_t before = formatDoubleFallbacks();
  for (int i = 0; i < 200000; ++i) {  // 1e-12 .. 1e12, both signs
    const double magnitude = std::pow(10.0, log_magnitude(rng));
    const bool negative = rng() & 1;  // each draw its own statement: a fixed order
    c.check(negative ? -magnitude : magnitude, randomPrecision(rng));
  }
  for (int i = 0; i < 100000; ++i) {  // Unix stamps (the TUM and CSV time column), 12 and 17
    const double seconds = 1.38e9 + std::floor(unit(rng) * 3e8);
    const double stamp = i % 2 ? seconds + unit(rng) : seconds + 1e-9 * (rng() % 1000000000);
    c.check(stamp, 17);
    c.check(stamp, 12);
    c.check(stamp, randomPrecision(rng));
  }
  for (int i = 0; i < 100000; ++i) {  // positions [m] and quaternion components
    c.check((unit(rng) - 0.5) * 2e4, 17);
    c.check(unit(rng) * 2.0 - 1.0, 17);
    c.check((unit(rng) - 0.5) * 200.0, 12);
  }
  for (int i = 0; i < 100000; ++i) {  // integers up to 2^53
    const int unused_bits = 11 + static_cast<int>(rng() % 53);
    const std::uint64_t n = rng() >> unused_bits;
    c.check(static_cast<double>(n), randomPrecision(rng));
  }
  for (int n = -2000; n <= 2000; ++n) c.check(n, randomPrecision(rng));
  for (int i = 0; i < 100000; ++i) {  // short decimals (0.15, 2.675): close to ties, never on
    const double numerator = static_cast<double>(rng() % 10000000);
    const double decimal = numerator / std::pow(10.0, static_cast<double>(rng() % 12));
    c.check(decimal, randomPrecision(rng));
  }
  for (int i = 0; i < 50000; ++i) {  // floats widened: 24-bit mantissas, many exact decimals
    const float f = static_cast<float>(std::pow(10.0, log_magnitude(rng)));
    c.check(static_cast<double>(f), randomPrecision(rng));
  }
  EXPECT_GT(c.checked(), 1000000u);
  EXPECT_EQ(c.mismatches(), 0u);
  c.print("values of the stack's files", formatDoubleFallbacks() - before);
}

TEST(FormatDouble, PowersOfTenAndTwoWithTheirNeighbours) {
  Checker c;
  for (int k = -320; k <= 308; ++k) {
    const double power = std::strtod(("1e" + std::to_string(k)).c_str(), nullptr);
    for (double v : {power, std::nextafter(power, 0.0), std::nextafter(power, HUGE_VAL)})
      c.checkAllPrecisions(v);
  }
  // Every binary exponent: the lowest and highest mantissa of each binade. This is where an
  // estimate of the decimal exponent that came out too high would show (as fallbacks).
  const std::uint64_t before = formatDoubleFallbacks();
  for (int e = -1074; e <= 1023; ++e) {
    const double power = std::ldexp(1.0, e);
    for (double v : {power, std::nextafter(power, 0.0), std::nextafter(power, HUGE_VAL)})
      c.checkAllPrecisions(v);
  }
  EXPECT_EQ(formatDoubleFallbacks() - before, 0u);
  EXPECT_EQ(c.mismatches(), 0u);
  c.print("powers of ten and two", formatDoubleFallbacks() - before);
}

TEST(FormatDouble, ExactDecimalTiesRoundToEven) {
  Checker c;
  for (double v : {0.5,     1.5,       2.5,       3.5,   0.125, 0.375,  12.5,
                   1.25,    2.675,     0.0625,    9.5,   99.5,  999.5,  12345.0,
                   12355.0, 45.0,      55.0,      650.0, 750.0, 8.5e15, 9007199254740993.0,
                   1e17,    1e17 + 16, 1e17 - 16, 1e22,  1e23,  5e-324, 1.5e300}) {
    c.checkAllPrecisions(v);
    c.checkAllPrecisions(-v);
  }
  std::mt19937_64 rng(11);
  // Dyadic fractions o / 2^t (o odd): their decimals end in 5 at digit t after the point, a tie
  // at one digit less. Here 10^q is exact (q >= 0): decided on all bits, no fallback.
  const std::uint64_t before_dyadic = formatDoubleFallbacks();
  for (int i = 0; i < 10000; ++i) {
    const int unused_bits = 40 + static_cast<int>(rng() % 24);
    const std::uint64_t odd = (rng() >> unused_bits) | 1;
    const double v = std::ldexp(static_cast<double>(odd), -static_cast<int>(1 + rng() % 30));
    c.checkAllPrecisions(v);
  }
  EXPECT_EQ(formatDoubleFallbacks() - before_dyadic, 0u);
  // (10 D + 5) 10^j: an integer tie at the digits of D, where 10^q is not exact (q < 0).
  const std::uint64_t before = formatDoubleFallbacks();
  constexpr int kIntegerTies = 10000;
  for (int i = 0; i < kIntegerTies; ++i) {
    const int digits = 1 + static_cast<int>(rng() % 14);  // 10 D + 5 < 10^15 < 2^53: exact
    std::uint64_t d = 1;
    for (int j = 1; j < digits; ++j) d *= 10;
    d += rng() % (9 * d);
    std::uint64_t tie = 10 * d + 5;
    while (tie < (std::uint64_t{1} << 53) / 10 && rng() % 2) tie *= 10;
    c.checkAllPrecisions(static_cast<double>(tie));
  }
  const std::uint64_t fallbacks = formatDoubleFallbacks() - before;
  // Each tie falls back once, at its own precision (the other 16 are decided): the slow path
  // runs here, and its answers are compared like all others.
  EXPECT_EQ(fallbacks, static_cast<std::uint64_t>(kIntegerTies));
  EXPECT_EQ(c.mismatches(), 0u);
  c.print("decimal ties", fallbacks);
}

TEST(FormatDouble, ExtremesZerosAndNonFinite) {
  Checker c;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (double v :
       {DBL_MIN, DBL_MAX, std::numeric_limits<double>::denorm_min(), std::nextafter(DBL_MIN, 0.0),
        std::nextafter(DBL_MAX, 0.0), 0.0, -0.0, HUGE_VAL, -HUGE_VAL, nan, -nan, 1.0, -1.0, 0.1,
        1e-5, 1e-4, 9.99995e-5, 123456789012345678.0, 0.30000000000000004}) {
    c.checkAllPrecisions(v);
    c.checkAllPrecisions(-v);
    c.check(v, 0);   // C: 0 means 1
    c.check(v, -1);  // C: negative means 6
  }
  EXPECT_EQ(viaFormatDouble(-0.0, 17), "-0");
  EXPECT_EQ(viaFormatDouble(1e100, 17), "1e+100");
  EXPECT_EQ(viaFormatDouble(0.1, 17), "0.10000000000000001");
  EXPECT_EQ(viaFormatDouble(2.5, 1), "2");
  EXPECT_EQ(viaFormatDouble(3.5, 1), "4");
  EXPECT_EQ(viaFormatDouble(12345.0, 4), "1.234e+04");
  EXPECT_EQ(viaFormatDouble(DBL_MAX, 17), "1.7976931348623157e+308");
  EXPECT_EQ(c.mismatches(), 0u);
  char buffer[kFormatDoubleMaxChars];
  EXPECT_THROW(formatDouble(1.0, kFormatDoubleMaxPrecision + 1, buffer), std::invalid_argument);
}

TEST(FormatDouble, StringAppendTakesAnyPrecision) {
  for (int p : {1, 12, 17, 18, 25, 40, 100}) {
    for (double v : {0.1, 1e-300, 1.0 / 3.0, 6.02214076e23, -DBL_MAX, 5e-324}) {
      std::string text = "x=";
      appendDouble(text, v, p);
      EXPECT_EQ(text, "x=" + viaSnprintf(v, p)) << "precision " << p;
    }
  }
}

// A numpunct like a European locale's: decimal comma.
struct CommaPunct : std::numpunct<char> {
  char do_decimal_point() const override { return ','; }
};

TEST(FormatDouble, OstreamHelperWritesWhatOperatorShiftWrites) {
  std::mt19937_64 rng(3);
  auto compare = [](double v, const std::function<void(std::ostream&)>& setup) {
    std::ostringstream expected, actual;
    setup(expected);
    setup(actual);
    expected << v << ';';
    writeDouble(actual, v) << ';';
    EXPECT_EQ(actual.str(), expected.str()) << bitsOf(v);
  };
  std::vector<double> values = {
      0.0,     -0.0,    1.0, 0.1,      1e300,
      -5e-324, 12345.0, 2.5, HUGE_VAL, std::numeric_limits<double>::quiet_NaN()};
  for (int i = 0; i < 2000; ++i) values.push_back(fromBits(rng()));
  for (double v : values) {
    for (int p : {-1, 0, 1, 6, 12, 17, 18, 30})
      compare(v, [p](std::ostream& os) { os.precision(p); });
    compare(v, [](std::ostream& os) { os << std::fixed << std::setprecision(3); });
    compare(v, [](std::ostream& os) { os << std::scientific; });
    compare(v, [](std::ostream& os) { os << std::showpos << std::uppercase; });
    compare(v, [](std::ostream& os) { os << std::showpoint << std::setprecision(12); });
    compare(v, [](std::ostream& os) { os << std::setw(30) << std::setprecision(17); });
    compare(
        v, [](std::ostream& os) { os.imbue(std::locale(std::locale::classic(), new CommaPunct)); });
  }
}

}  // namespace
}  // namespace asv_common
