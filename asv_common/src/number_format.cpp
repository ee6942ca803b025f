#include "asv_common/number_format.h"

#include <locale.h>  // newlocale, uselocale (POSIX 2008): snprintf in the C locale

#include <atomic>
#include <cstdio>
#include <cstring>
#include <locale>
#include <stdexcept>
#include <vector>

// How the fast path works (the function toDecimal below).
//
// A finite non-zero double is v = m * 2^e with an integer m in [2^52, 2^53) (subnormals are
// shifted up to that range). %.Pg needs the P-digit decimal D nearest to v * 10^q for
// q = P - 1 - k, k = floor(log10 v), ties to the even D (glibc rounds the exact binary value
// in the default rounding mode), and the exponent k of the rounded value.
//
// 10^q is kept as T * 2^s with T = floor(10^q / 2^s) a 128-bit integer in [2^127, 2^128),
// q in [-308, 340], computed once with exact big-integer arithmetic. Then
//   A = m * T * 2^s * 2^e     (the 181-bit product m * T, split at bit sh = -(e + s))
// is the scaled value with a one-sided error: 0 <= v * 10^q - A < m * 2^-sh, as T is 10^q / 2^s
// truncated (less than one unit below it). When A's integer part is below 10^P <= 10^17 < 2^57,
// sh > 179 - 57 (m * T >= 2^179), so the error is below 2^53 * 2^-122 < 2^-66 of a unit of D.
// With F the 64 bits of A's fraction below the point (F / 2^64 <= fraction < (F + 1) / 2^64):
//   F <= 2^63 - 2: v * 10^q < A's integer + 1/2 - 2^-64 + 2^-66: D = A's integer;
//   F >= 2^63:     v * 10^q > A >= integer + 1/2: D = integer + 1 (also when v * 10^q reached the
//                  next integer: it is then less than 2^-66 above it);
//   F == 2^63 - 1: v * 10^q may lie on either side of the half, or on it: snprintf decides.
// Where T is exact (0 <= q <= 55: 5^q fits in 128 bits), A is v * 10^q itself and the half,
// ties included, is decided on all the bits. A decimal tie with an inexact T (12345 at
// precision 4: v * 10^-1) always lands in the third case, the only one that costs a printf.
//
// k is estimated from the binary exponent: floor(e2 log10 2) for e2 = e + 52; log10 v lies in
// [e2 log10 2, (e2 + 1) log10 2), so the true k is the estimate or one more. One more shows as
// A's integer reaching 10^P, and the product is taken again with q - 1. A D that rounds up to
// 10^P is 10^(P-1) with k + 1. An estimate that were off otherwise would show as A below
// 10^(P-1) or still above 10^P after the retry and go to snprintf, never to a wrong text.

namespace asv_common {
namespace {

// --- exact big integers, only to build the table ------------------------------------------

// A natural number in little-endian 32-bit words, top word non-zero.
class BigNatural {
 public:
  explicit BigNatural(std::uint32_t value) : words_(1, value) {}

  void multiplyBy(std::uint32_t factor) {
    std::uint64_t carry = 0;
    for (std::uint32_t& w : words_) {
      const std::uint64_t product = static_cast<std::uint64_t>(w) * factor + carry;
      w = static_cast<std::uint32_t>(product);
      carry = product >> 32;
    }
    if (carry != 0) words_.push_back(static_cast<std::uint32_t>(carry));
  }

  int bitLength() const {
    return 32 * static_cast<int>(words_.size() - 1) + 32 - __builtin_clz(words_.back());
  }

  bool bit(int index) const {
    if (index < 0 || index >= 32 * static_cast<int>(words_.size())) return false;
    return (words_[index / 32] >> (index % 32)) & 1u;
  }

  const std::vector<std::uint32_t>& words() const { return words_; }

 private:
  std::vector<std::uint32_t> words_;
};

// 10^q = (hi * 2^64 + lo) * 2^binary_exponent, the mantissa truncated, in [2^127, 2^128).
struct PowerOfTen {
  std::uint64_t hi;
  std::uint64_t lo;
  int binary_exponent;
  bool exact;  // nothing was truncated
};

// q = P - 1 - k over P in 1..17 and k from floor(log10 denorm_min) = -324 to
// floor(log10 DBL_MAX) = 308 (the estimate never exceeds 307 + 1).
constexpr int kMinDecimalPower = -308;
constexpr int kMaxDecimalPower = 340;

// The 128 bits of `n` from bit `from` up (bits below 0 read as 0).
void take128Bits(const BigNatural& n, int from, PowerOfTen* p) {
  p->hi = 0;
  p->lo = 0;
  for (int i = 0; i < 64; ++i) {
    p->lo |= static_cast<std::uint64_t>(n.bit(from + i)) << i;
    p->hi |= static_cast<std::uint64_t>(n.bit(from + 64 + i)) << i;
  }
}

// The mantissa of 5^-n (n >= 1): floor(2^(b + 127) / 5^n), b the bit length of 5^n, so in
// [2^127, 2^128). Binary long division, one bit at a time (built once; speed does not matter).
void reciprocalOfPowerOfFive(const BigNatural& divisor, PowerOfTen* p) {
  const std::vector<std::uint32_t>& d = divisor.words();
  const std::size_t size = d.size() + 1;  // the remainder is below 2 * divisor
  const int b = divisor.bitLength();
  std::vector<std::uint32_t> remainder(size, 0);
  remainder[b / 32] = 1u << (b % 32);
  auto subtractDivisor = [&]() {
    std::int64_t borrow = 0;
    for (std::size_t i = 0; i < size; ++i) {
      std::int64_t diff = static_cast<std::int64_t>(remainder[i]) -
                          (i < d.size() ? static_cast<std::int64_t>(d[i]) : 0) - borrow;
      borrow = diff < 0 ? 1 : 0;
      if (diff < 0) diff += static_cast<std::int64_t>(1) << 32;
      remainder[i] = static_cast<std::uint32_t>(diff);
    }
  };
  auto atLeastDivisor = [&]() {
    for (std::size_t i = size; i-- > 0;) {
      const std::uint32_t w = i < d.size() ? d[i] : 0;
      if (remainder[i] != w) return remainder[i] > w;
    }
    return true;
  };
  p->hi = 0;
  p->lo = 0;
  for (int i = 127; i >= 0; --i) {
    if (i != 127) {  // remainder *= 2
      for (std::size_t j = size; j-- > 0;)
        remainder[j] = (remainder[j] << 1) | (j > 0 ? remainder[j - 1] >> 31 : 0);
    }
    if (atLeastDivisor()) {
      subtractDivisor();
      if (i >= 64)
        p->hi |= std::uint64_t{1} << (i - 64);
      else
        p->lo |= std::uint64_t{1} << i;
    }
  }
}

class PowerTable {
 public:
  PowerTable() : powers_(kMaxDecimalPower - kMinDecimalPower + 1) {
    // 10^q = 5^q * 2^q: the powers of five carry all the digits.
    BigNatural five_power(1);
    for (int q = 0; q <= kMaxDecimalPower; ++q) {
      PowerOfTen& p = powers_[q - kMinDecimalPower];
      const int b = five_power.bitLength();
      take128Bits(five_power, b - 128, &p);
      p.binary_exponent = q + b - 128;
      p.exact = b <= 128;  // 5^q is odd: any truncated bit is a lost 1
      five_power.multiplyBy(5);
    }
    // 10^-n = 2^-n / 5^n.
    five_power = BigNatural(5);
    for (int n = 1; n <= -kMinDecimalPower; ++n) {
      PowerOfTen& p = powers_[-n - kMinDecimalPower];
      reciprocalOfPowerOfFive(five_power, &p);
      p.binary_exponent = -n - five_power.bitLength() - 127;
      p.exact = false;
      five_power.multiplyBy(5);
    }
  }

  const PowerOfTen& operator[](int q) const { return powers_[q - kMinDecimalPower]; }

 private:
  std::vector<PowerOfTen> powers_;
};

const PowerTable& powerTable() {
  static const PowerTable table;  // built on first use (thread-safe), about a millisecond
  return table;
}

// --- the fast path ------------------------------------------------------------------------

constexpr std::uint64_t kPowersOfTen[] = {1ull,
                                          10ull,
                                          100ull,
                                          1000ull,
                                          10000ull,
                                          100000ull,
                                          1000000ull,
                                          10000000ull,
                                          100000000ull,
                                          1000000000ull,
                                          10000000000ull,
                                          100000000000ull,
                                          1000000000000ull,
                                          10000000000000ull,
                                          100000000000000ull,
                                          1000000000000000ull,
                                          10000000000000000ull,
                                          100000000000000000ull};

// floor(e2 * log10(2)) for the e2 of doubles, -1126..1023: 315653 / 2^20 exceeds log10(2) by
// 1.64e-7, which moves e2 * log10(2) by at most 1.9e-4, while for e2 != 0 in that range the
// product stays at least 4.5e-4 from an integer (closest at e2 = -485: -146.00045). Floor
// division written out: >> of a negative number is implementation-defined before C++20.
int floorLog10OfPowerOfTwo(int e2) {
  const int scaled = e2 * 315653;
  return scaled >= 0 ? scaled >> 20 : -((-scaled + (1 << 20) - 1) >> 20);
}

// The 192-bit product m * T in little-endian 64-bit words.
void multiply(std::uint64_t m, const PowerOfTen& t, std::uint64_t product[3]) {
#if defined(__SIZEOF_INT128__) && !defined(ASV_NUMBER_FORMAT_PORTABLE_MULTIPLY)
  __extension__ typedef unsigned __int128 Wide;
  const Wide low = static_cast<Wide>(m) * t.lo;
  const Wide high = static_cast<Wide>(m) * t.hi + static_cast<std::uint64_t>(low >> 64);
  product[0] = static_cast<std::uint64_t>(low);
  product[1] = static_cast<std::uint64_t>(high);
  product[2] = static_cast<std::uint64_t>(high >> 64);
#else
  // Without a 128-bit type (32-bit ARM): each 64 x 64 product from four 32 x 32 ones.
  auto multiply64 = [](std::uint64_t a, std::uint64_t b, std::uint64_t* hi) {
    const std::uint64_t a0 = a & 0xffffffffu, a1 = a >> 32, b0 = b & 0xffffffffu, b1 = b >> 32;
    const std::uint64_t p00 = a0 * b0, p01 = a0 * b1, p10 = a1 * b0, p11 = a1 * b1;
    const std::uint64_t middle = (p00 >> 32) + (p10 & 0xffffffffu) + p01;  // < 2^64
    *hi = p11 + (p10 >> 32) + (middle >> 32);
    return (middle << 32) | (p00 & 0xffffffffu);
  };
  std::uint64_t low_hi, high_hi;
  const std::uint64_t low_lo = multiply64(m, t.lo, &low_hi);
  const std::uint64_t high_lo = multiply64(m, t.hi, &high_hi);
  product[0] = low_lo;
  product[1] = high_lo + low_hi;
  product[2] = high_hi + (product[1] < low_hi ? 1 : 0);
#endif
}

// Bits [from, from + 64) of a 192-bit number, from in [0, 191].
std::uint64_t bitsFrom(const std::uint64_t words[3], int from) {
  const int word = from / 64, offset = from % 64;
  std::uint64_t bits = words[word] >> offset;
  if (offset != 0 && word < 2) bits |= words[word + 1] << (64 - offset);
  return bits;
}

// Whether any of bits [0, end) of a 192-bit number is set, end in [0, 191].
bool anyBitBelow(const std::uint64_t words[3], int end) {
  const int word = end / 64, offset = end % 64;
  for (int i = 0; i < word; ++i)
    if (words[i] != 0) return true;
  return offset != 0 && (words[word] & ((std::uint64_t{1} << offset) - 1)) != 0;
}

struct Decimal {
  std::uint64_t digits;  // exactly `precision` digits
  int exponent;          // decimal exponent of the first digit
};

// The correctly rounded `precision`-digit decimal of m * 2^e, m in [2^52, 2^53); false when the
// rounding cannot be proved (the caller asks snprintf). See the comment at the top.
bool toDecimal(std::uint64_t m, int e, int precision, Decimal* result) {
  const PowerTable& table = powerTable();
  int exponent = floorLog10OfPowerOfTwo(e + 52);
  for (int attempt = 0; attempt < 2; ++attempt, ++exponent) {
    const int q = precision - 1 - exponent;
    if (q < kMinDecimalPower || q > kMaxDecimalPower) return false;  // not for a double
    const PowerOfTen& power = table[q];
    std::uint64_t product[3];
    multiply(m, power, product);
    const int shift = -(e + power.binary_exponent);
    // The error bound needs shift >= 119 (m * 2^-shift < 2^-66) and the integer part within
    // 64 bits; both hold for doubles (A < 10^18), checked rather than trusted.
    if (shift < 119 || shift > 191) return false;
    const std::uint64_t integer = bitsFrom(product, shift);
    if (integer >= kPowersOfTen[precision]) continue;  // k was one more than the estimate
    const std::uint64_t fraction = bitsFrom(product, shift - 64);
    // With the estimate not above k, v * 10^q >= 10^(P-1): A's integer is at least that, or one
    // less with A within 2^-66 of it (v a power of ten, T inexact). Anything else would mean
    // an estimate too high: snprintf's, not a guess.
    if (integer < kPowersOfTen[precision - 1] &&
        (integer + 1 != kPowersOfTen[precision - 1] || fraction != ~std::uint64_t{0}))
      return false;
    constexpr std::uint64_t kHalf = std::uint64_t{1} << 63;
    bool round_up;
    if (power.exact) {  // A is the value: a half with nothing below it is a tie, to even
      if (fraction != kHalf)
        round_up = fraction > kHalf;
      else
        round_up = anyBitBelow(product, shift - 64) || (integer & 1) != 0;
    } else {
      if (fraction == kHalf - 1) return false;  // within 2^-64 below the half: undecided
      round_up = fraction >= kHalf;
    }
    std::uint64_t digits = integer + (round_up ? 1 : 0);
    if (digits == kPowersOfTen[precision]) {
      digits = kPowersOfTen[precision - 1];
      ++exponent;
    }
    result->digits = digits;
    result->exponent = exponent;
    return true;
  }
  return false;
}

// --- text ---------------------------------------------------------------------------------

constexpr char kDigitPairs[] =
    "00010203040506070809101112131415161718192021222324252627282930313233343536373839"
    "40414243444546474849505152535455565758596061626364656667686970717273747576777879"
    "8081828384858687888990919293949596979899";

// The 8 digits of value < 10^8 at `out`: two independent halves of 4, 32-bit arithmetic only.
void writeEightDigits(std::uint32_t value, char* out) {
  const std::uint32_t high = value / 10000, low = value % 10000;
  std::memcpy(out, kDigitPairs + 2 * (high / 100), 2);
  std::memcpy(out + 2, kDigitPairs + 2 * (high % 100), 2);
  std::memcpy(out + 4, kDigitPairs + 2 * (low / 100), 2);
  std::memcpy(out + 6, kDigitPairs + 2 * (low % 100), 2);
}

// Exactly `count` decimal digits of `value` (leading zeros included) at `out`. Blocks of 8
// from the right keep the long chain of 64-bit divisions short (at most two for 17 digits).
void writeDigits(std::uint64_t value, int count, char* out) {
  char* p = out + count;
  while (p - out > 8) {
    p -= 8;
    writeEightDigits(static_cast<std::uint32_t>(value % 100000000), p);
    value /= 100000000;
  }
  std::uint32_t rest = static_cast<std::uint32_t>(value);  // < 10^8
  while (p - out >= 2) {
    p -= 2;
    std::memcpy(p, kDigitPairs + 2 * (rest % 100), 2);
    rest /= 100;
  }
  if (p != out) *--p = static_cast<char>('0' + rest);
}

// %g's layout of the decimal: exponent form when the exponent is below -4 or not below the
// precision, else fixed; trailing zeros of the fraction and a bare '.' dropped (no '#' flag).
char* writeLayout(const Decimal& d, int precision, char* out) {
  char text[kFormatDoubleMaxPrecision];
  writeDigits(d.digits, precision, text);
  int significant = precision;
  while (significant > 1 && text[significant - 1] == '0') --significant;
  if (d.exponent < -4 || d.exponent >= precision) {
    *out++ = text[0];
    if (significant > 1) {
      *out++ = '.';
      std::memcpy(out, text + 1, significant - 1);
      out += significant - 1;
    }
    *out++ = 'e';
    *out++ = d.exponent < 0 ? '-' : '+';
    int magnitude = d.exponent < 0 ? -d.exponent : d.exponent;  // at least two digits
    if (magnitude >= 100) {
      *out++ = static_cast<char>('0' + magnitude / 100);
      magnitude %= 100;
    }
    std::memcpy(out, kDigitPairs + 2 * magnitude, 2);
    return out + 2;
  }
  if (d.exponent >= 0) {
    const int integer_digits = d.exponent + 1;  // <= precision: the zeros are in `text`
    std::memcpy(out, text, integer_digits);
    out += integer_digits;
    if (significant > integer_digits) {
      *out++ = '.';
      std::memcpy(out, text + integer_digits, significant - integer_digits);
      out += significant - integer_digits;
    }
    return out;
  }
  *out++ = '0';
  *out++ = '.';
  for (int zeros = -d.exponent - 1; zeros > 0; --zeros) *out++ = '0';
  std::memcpy(out, text, significant);
  return out + significant;
}

// snprintf with the C locale's '.' whatever setlocale() the process made (num_put does the same).
int snprintfInCLocale(char* buffer, std::size_t size, int precision, double value) {
  static const locale_t c_locale = newlocale(LC_ALL_MASK, "C", static_cast<locale_t>(0));
  const locale_t previous = c_locale ? uselocale(c_locale) : static_cast<locale_t>(0);
  const int length = std::snprintf(buffer, size, "%.*g", precision, value);
  if (c_locale) uselocale(previous);
  return length;
}

char* formatWithSnprintf(double value, int precision, char* out) {
  char buffer[kFormatDoubleMaxChars];
  const int length = snprintfInCLocale(buffer, sizeof buffer, precision, value);
  std::memcpy(out, buffer, length);
  return out + length;
}

std::atomic<std::uint64_t> undecided_roundings{0};

}  // namespace

char* formatDouble(double value, int precision, char* out) {
  if (precision < 0) precision = 6;  // C: a negative precision is taken as omitted
  if (precision == 0) precision = 1;
  if (precision > kFormatDoubleMaxPrecision)
    throw std::invalid_argument("formatDouble: precision " + std::to_string(precision) + " above " +
                                std::to_string(kFormatDoubleMaxPrecision));
  std::uint64_t bits;
  std::memcpy(&bits, &value, sizeof bits);
  const int biased_exponent = static_cast<int>((bits >> 52) & 0x7ff);
  const std::uint64_t fraction = bits & ((std::uint64_t{1} << 52) - 1);
  if (biased_exponent == 0x7ff) return formatWithSnprintf(value, precision, out);  // inf, nan
  char* const start = out;
  if (bits >> 63) *out++ = '-';  // -0 too, as printf
  if (biased_exponent == 0 && fraction == 0) {
    *out++ = '0';
    return out;
  }
  std::uint64_t m;
  int e;
  if (biased_exponent == 0) {  // subnormal: shift the leading 1 up to bit 52
    const int shift = __builtin_clzll(fraction) - 11;
    m = fraction << shift;
    e = -1074 - shift;
  } else {
    m = fraction | (std::uint64_t{1} << 52);
    e = biased_exponent - 1075;
  }
  Decimal decimal;
  if (!toDecimal(m, e, precision, &decimal)) {
    undecided_roundings.fetch_add(1, std::memory_order_relaxed);
    return formatWithSnprintf(value, precision, start);
  }
  return writeLayout(decimal, precision, out);
}

void appendDouble(std::string& text, double value, int precision) {
  if (precision <= kFormatDoubleMaxPrecision) {
    char buffer[kFormatDoubleMaxChars];
    const char* end = formatDouble(value, precision, buffer);
    text.append(buffer, static_cast<std::size_t>(end - buffer));
    return;
  }
  const int length = snprintfInCLocale(nullptr, 0, precision, value);
  const std::size_t old_size = text.size();
  text.resize(old_size + length + 1);  // room for snprintf's '\0'
  snprintfInCLocale(&text[old_size], length + 1, precision, value);
  text.resize(old_size + length);
}

std::ostream& writeDouble(std::ostream& os, double value) {
  const std::ios_base::fmtflags kChangesText = std::ios_base::floatfield | std::ios_base::showpos |
                                               std::ios_base::showpoint | std::ios_base::uppercase;
  const std::streamsize precision = os.precision();
  if ((os.flags() & kChangesText) != 0 || os.width() != 0 || precision > kFormatDoubleMaxPrecision)
    return os << value;
  const std::numpunct<char>& punct = std::use_facet<std::numpunct<char>>(os.getloc());
  if (punct.decimal_point() != '.' || !punct.grouping().empty()) return os << value;
  char buffer[kFormatDoubleMaxChars];
  // libstdc++ passes a negative precision as 6, 0 as 0 (%.0g: one digit), as formatDouble takes.
  const char* end = formatDouble(value, precision < 0 ? 6 : static_cast<int>(precision), buffer);
  return os.write(buffer, end - buffer);
}

std::uint64_t formatDoubleFallbacks() {
  return undecided_roundings.load(std::memory_order_relaxed);
}

}  // namespace asv_common
