#include "replay/rig_log.h"

#include <fcntl.h>
#include <fmt/format.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <optional>
#include <system_error>

#include "io/atomic_file.h"
#include "io/input_file.h"

namespace obsverify {
namespace {

// Per-sample tolerance on the time step, relative to sample_period: loose enough for a time
// column printed with 6 decimals at 500 Hz (error <= 5e-7 s = 2.5e-4 dt), tight enough to
// refuse a dropped or duplicated sample.
constexpr double kTimeStepTolerance = 1e-3;

// The shortest sample period a log may declare (1 MHz), and the longest latency in samples.
constexpr double kMinSamplePeriod = 1e-6;
constexpr double kMaxLatencySamples = 1e6;

[[noreturn]] void Fail(std::string_view name, long line, const std::string& what) {
  if (line > 0) throw RigLogError(fmt::format("{}:{}: {}", name, line, what), line);
  throw RigLogError(fmt::format("{}: {}", name, what), line);
}

// Every line's length is checked before it is split or stored, so that no single line (a
// metadata value, the header, a row) costs more than kMaxRigLogLineBytes.
void CheckLineLength(std::string_view name, long line_no, std::string_view line) {
  if (line.size() > kMaxRigLogLineBytes)
    Fail(name, line_no,
         fmt::format("line of {} bytes, longer than the limit of {}", line.size(),
                     kMaxRigLogLineBytes));
}

std::string_view Trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r'))
    s.remove_suffix(1);
  return s;
}

// Strict number: the whole cell, finite. A leading '+' is accepted (from_chars refuses it).
enum class NumberStatus { kOk, kNotNumber, kNotFinite };

NumberStatus ParseDouble(std::string_view s, double* out) {
  const char* first = s.data();
  const char* last = s.data() + s.size();
  if (first != last && *first == '+') {
    ++first;
    if (first != last && *first == '-') return NumberStatus::kNotNumber;
  }
  if (first == last) return NumberStatus::kNotNumber;
  const auto [ptr, ec] = std::from_chars(first, last, *out);
  if (ec == std::errc::result_out_of_range) return NumberStatus::kNotFinite;
  if (ec != std::errc() || ptr != last) return NumberStatus::kNotNumber;
  if (!std::isfinite(*out)) return NumberStatus::kNotFinite;
  return NumberStatus::kOk;
}

// Counts become doubles (CountsToRadians), which hold every integer up to 2^53 exactly and
// round beyond it: a larger count is refused rather than silently moved.
constexpr std::int64_t kMaxExactCount = std::int64_t{1} << 53;

bool ExactCount(std::int64_t k) { return k >= -kMaxExactCount && k <= kMaxExactCount; }

enum class IntStatus { kOk, kNotInteger, kTooLarge };

// The whole cell as an integer count; a run of digits too large for int64 or beyond 2^53 is
// kTooLarge (judged on the text, never on a value already rounded to a double).
IntStatus ParseCount(std::string_view s, std::int64_t* out) {
  const char* first = s.data();
  const char* last = s.data() + s.size();
  if (first != last && *first == '+') {
    ++first;
    if (first != last && *first == '-') return IntStatus::kNotInteger;
  }
  if (first == last) return IntStatus::kNotInteger;
  const auto [ptr, ec] = std::from_chars(first, last, *out);
  if (ptr != last) return IntStatus::kNotInteger;
  if (ec == std::errc::result_out_of_range) return IntStatus::kTooLarge;
  if (ec != std::errc()) return IntStatus::kNotInteger;
  return ExactCount(*out) ? IntStatus::kOk : IntStatus::kTooLarge;
}

bool IsKeyStart(char c) { return std::isalpha(static_cast<unsigned char>(c)) || c == '_'; }
bool IsKeyChar(char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; }

// "# key: value" -> (key, value); anything else after '#' is a free comment.
bool SplitMetadata(std::string_view line, std::string_view* key, std::string_view* value) {
  std::string_view s = Trim(line.substr(1));
  if (s.empty() || !IsKeyStart(s.front())) return false;
  std::size_t i = 1;
  while (i < s.size() && IsKeyChar(s[i])) ++i;
  std::size_t j = i;
  while (j < s.size() && (s[j] == ' ' || s[j] == '\t')) ++j;
  if (j >= s.size() || s[j] != ':') return false;
  *key = s.substr(0, i);
  *value = Trim(s.substr(j + 1));
  return true;
}

class MetaParser {
 public:
  MetaParser(std::string_view name, const RigLogMetaEntry& e) : name_(name), e_(e) {}

  double Number() const {
    double x = 0;
    switch (ParseDouble(e_.value, &x)) {
      case NumberStatus::kOk:
        return x;
      case NumberStatus::kNotFinite:
        Fail(name_, e_.line, fmt::format("metadata {}: '{}' is not finite", e_.key, e_.value));
      case NumberStatus::kNotNumber:
        break;
    }
    Fail(name_, e_.line, fmt::format("metadata {}: '{}' is not a number", e_.key, e_.value));
  }
  double Positive() const {
    const double x = Number();
    if (!(x > 0)) Fail(name_, e_.line, fmt::format("metadata {} must be > 0 (got {})", e_.key, x));
    return x;
  }
  double NonNegative() const {
    const double x = Number();
    if (!(x >= 0))
      Fail(name_, e_.line, fmt::format("metadata {} must be >= 0 (got {})", e_.key, x));
    return x;
  }
  std::array<double, 2> Pair() const {
    const std::size_t comma = e_.value.find(',');
    double a = 0, b = 0;
    if (comma == std::string::npos ||
        ParseDouble(Trim(std::string_view(e_.value).substr(0, comma)), &a) != NumberStatus::kOk ||
        ParseDouble(Trim(std::string_view(e_.value).substr(comma + 1)), &b) != NumberStatus::kOk)
      Fail(name_, e_.line,
           fmt::format("metadata {}: '{}' is not two finite numbers a,b", e_.key, e_.value));
    return {a, b};
  }
  [[noreturn]] void Unknown(std::string_view known) const {
    Fail(name_, e_.line,
         fmt::format("metadata {}: unknown value '{}' ({})", e_.key, e_.value, known));
  }

 private:
  std::string_view name_;
  const RigLogMetaEntry& e_;
};

// Sets the field of a known key from its entry (an unknown key is kept as written only).
void ParseKnownEntry(std::string_view name, const RigLogMetaEntry& e, RigLogMetadata& m) {
  const MetaParser p(name, e);
  const std::string& k = e.key;
  if (k == "sample_period") {
    m.sample_period = p.Positive();
  } else if (k == "counts_per_rev") {
    m.counts_per_rev = p.Positive();
  } else if (k == "latency") {
    m.latency = p.NonNegative();
  } else if (k == "experiment") {
    if (e.value != "identification" && e.value != "tracking") p.Unknown("identification, tracking");
    m.experiment = e.value;
  } else if (k == "phase_b_start") {
    m.phase_b_start = p.Number();
  } else if (k == "J") {
    m.J = p.Positive();
  } else if (k == "b") {
    m.b = p.NonNegative();
  } else if (k == "c") {
    m.c = p.NonNegative();
  } else if (k == "vt") {
    m.vt = p.Positive();
  } else if (k == "scheme") {
    m.scheme = ParseScheme(e.value);
    if (!m.scheme) p.Unknown("ii, sta-sign, sta-bl");
  } else if (k == "reference") {
    m.reference = ParseReferenceKind(e.value);
    if (!m.reference) p.Unknown("paper, multisine");
  } else if (k == "kp") {
    m.kp = p.Number();
  } else if (k == "kv") {
    m.kv = p.Number();
  } else if (k == "L") {
    m.L = p.Positive();
  } else if (k == "nu") {
    m.nu = p.Positive();
  } else if (k == "k1") {
    m.k1 = p.Positive();
  } else if (k == "gamma") {
    m.gamma = p.Pair();
  } else if (k == "thh_0") {
    m.thh_0 = p.Pair();
  } else if (k == "prior") {
    m.prior = p.Pair();
  }
}

// The checks that need every entry: the required keys, and a latency that a sample grid of
// sample_period can hold. A key's own line is named when it has one, else the header's.
void CheckSampling(std::string_view name, const std::vector<RigLogMetaEntry>& entries,
                   long header_line, const RigLogMetadata& m) {
  auto line_of = [&](std::string_view key) {
    for (const RigLogMetaEntry& e : entries)
      if (e.key == key) return e.line;
    return header_line;
  };
  if (m.sample_period == 0)
    Fail(name, header_line, "no '# sample_period: <s>' metadata line before the header");
  if (m.counts_per_rev == 0)
    Fail(name, header_line, "no '# counts_per_rev: <n>' metadata line before the header");
  if (m.sample_period < kMinSamplePeriod)
    Fail(name, line_of("sample_period"),
         fmt::format("metadata sample_period {} s is below {} s (a 1 MHz rig)", m.sample_period,
                     kMinSamplePeriod));
  const double samples = m.latency / m.sample_period;
  // latency_samples() rounds to a long: a held input delayed by more than kMaxLatencySamples is
  // no latency a rig has, and beyond it the count would not be representable.
  if (!(samples <= kMaxLatencySamples))
    Fail(name, line_of("latency"),
         fmt::format("metadata latency {} s is more than {} sample periods", m.latency,
                     kMaxLatencySamples));
  if (std::abs(samples - std::round(samples)) > 1e-6 * std::max(1.0, samples))
    Fail(name, line_of("latency"),
         fmt::format("metadata latency {} is not a whole number of sample periods {}", m.latency,
                     m.sample_period));
}

enum class Kind : unsigned char { kTime, kCounts, kExtra };

// Sizes a column of n values. A large one is first offered transparent huge pages, before it
// is touched: one page fault per 2 MB instead of per 4 kB (the faults are most of the cost of
// an hour-long log on a virtual machine; madvise is a no-op where THP is off).
template <class T>
void SizeColumn(std::vector<T>& v, std::size_t n) {
  v.reserve(n);
  constexpr std::uintptr_t kHuge = std::uintptr_t{2} << 20;
  const std::uintptr_t begin = reinterpret_cast<std::uintptr_t>(v.data());
  const std::uintptr_t first = (begin + kHuge - 1) & ~(kHuge - 1);
  const std::uintptr_t last = (begin + n * sizeof(T)) & ~(kHuge - 1);
  if (last > first) ::madvise(reinterpret_cast<void*>(first), last - first, MADV_HUGEPAGE);
  v.resize(n);
}

// Fast path of a cell: a number starting at p (an optional '+'), finite; returns where it
// ends, or nullptr (the slow path then says what is wrong).
const char* FinitePrefix(const char* p, const char* end, double* out) {
  if (p < end && *p == '+') {
    ++p;
    if (p < end && *p == '-') return nullptr;
  }
  const auto [ptr, ec] = std::from_chars(p, end, *out);
  if (ec != std::errc() || !std::isfinite(*out)) return nullptr;
  return ptr;
}

const char* IntPrefix(const char* p, const char* end, std::int64_t* out) {
  if (p < end && *p == '+') {
    ++p;
    if (p < end && *p == '-') return nullptr;
  }
  const auto [ptr, ec] = std::from_chars(p, end, *out);
  if (ec != std::errc() || !ExactCount(*out)) return nullptr;
  return ptr;
}

// Splits one row at the commas into at most cells.size() cells; returns the number of cells.
std::size_t SplitRow(std::string_view line, std::string_view* cells, std::size_t max_cells) {
  std::size_t n = 0;
  const char* p = line.data();
  const char* end = line.data() + line.size();
  while (true) {
    const char* comma = static_cast<const char*>(std::memchr(p, ',', end - p));
    const char* stop = comma ? comma : end;
    if (n < max_cells) cells[n] = Trim(std::string_view(p, stop - p));
    ++n;
    if (!comma) break;
    p = comma + 1;
  }
  return n;
}

// The slow path for a row the fast path refused: which cell, and why.
[[noreturn]] void RowError(std::string_view name, long line_no, std::string_view line,
                           const std::vector<std::string>& columns, int i_counts) {
  const std::size_t ncol = columns.size();
  std::vector<std::string_view> cells(ncol);
  const std::size_t n = SplitRow(line, cells.data(), ncol);
  if (n != ncol) Fail(name, line_no, fmt::format("{} cells, the header has {} columns", n, ncol));
  for (std::size_t c = 0; c < ncol; ++c) {
    const std::string_view cell = cells[c];
    double x = 0;
    const NumberStatus s = ParseDouble(cell, &x);
    if (static_cast<int>(c) == i_counts) {
      std::int64_t k = 0;
      const IntStatus is = ParseCount(cell, &k);
      if (is == IntStatus::kOk) continue;
      if (is == IntStatus::kTooLarge)
        Fail(name, line_no,
             fmt::format("column 'counts': '{}' is beyond +-2^53 = {}, the largest count a "
                         "double holds exactly",
                         cell, kMaxExactCount));
      Fail(name, line_no,
           s == NumberStatus::kOk
               ? fmt::format("column 'counts': '{}' is not an integer encoder count", cell)
               : fmt::format("column 'counts': '{}' is not {}", cell,
                             s == NumberStatus::kNotFinite ? "finite" : "a number"));
    }
    if (s != NumberStatus::kOk)
      Fail(name, line_no,
           fmt::format("column '{}': '{}' is not {}", columns[c], cell,
                       s == NumberStatus::kNotFinite ? "finite" : "a number"));
  }
  Fail(name, line_no, "malformed row");
}

// The physical lines of a text without their terminators (LF or CRLF), numbered from 1.
class LineReader {
 public:
  explicit LineReader(std::string_view text) : text_(text) {}

  // The next line; false at the end of the text.
  bool Next(std::string_view* line) {
    if (pos_ >= text_.size()) return false;
    const char* start = text_.data() + pos_;
    const void* nl = std::memchr(start, '\n', text_.size() - pos_);
    const std::size_t len = nl ? static_cast<const char*>(nl) - start : text_.size() - pos_;
    *line = std::string_view(start, len);
    if (!line->empty() && line->back() == '\r') line->remove_suffix(1);
    pos_ += len + 1;
    ++line_no_;
    return true;
  }
  long line_no() const { return line_no_; }  // of the last line read, 0 before the first
  bool AtEnd() const { return pos_ >= text_.size(); }
  std::string_view Rest() const { return text_.substr(std::min(pos_, text_.size())); }

 private:
  std::string_view text_;
  std::size_t pos_ = 0;
  long line_no_ = 0;
};

// Reads the metadata and comment lines before the header row, which it leaves in *header.
std::vector<RigLogMetaEntry> ReadMetadata(LineReader& lines, std::string_view name,
                                          std::string_view* header) {
  std::vector<RigLogMetaEntry> entries;
  std::string_view line;
  while (lines.Next(&line)) {
    if (!line.empty() && line.front() == '#') {
      std::string_view key, value;
      CheckLineLength(name, lines.line_no(), line);
      if (SplitMetadata(line, &key, &value)) {
        if (entries.size() == kMaxRigLogMetadata)
          Fail(name, lines.line_no(),
               fmt::format("more than {} metadata lines before the header", kMaxRigLogMetadata));
        entries.push_back({std::string(key), std::string(value), lines.line_no()});
      }
      continue;
    }
    if (Trim(line).empty()) Fail(name, lines.line_no(), "empty line before the header row");
    *header = line;
    return entries;
  }
  Fail(name, lines.line_no(), "no header row (expected t,counts,duty[,ref])");
}

// The header row: the column names, and the index among them of t, counts, duty and ref (-1
// when the optional ref is absent).
struct Header {
  std::vector<std::string> columns;
  int t = -1, counts = -1, duty = -1, ref = -1;
  int IndexOf(std::string_view col) const {
    for (std::size_t i = 0; i < columns.size(); ++i)
      if (columns[i] == col) return static_cast<int>(i);
    return -1;
  }
};

// The column names of the header row: bounded in length and number, none empty or repeated.
std::vector<std::string> SplitHeader(std::string_view line, std::string_view name,
                                     long header_line) {
  CheckLineLength(name, header_line, line);
  if (const auto n = std::count(line.begin(), line.end(), ',') + 1;
      n > static_cast<long>(kMaxRigLogColumns))
    Fail(name, header_line,
         fmt::format("header has {} columns, more than the limit of {}", n, kMaxRigLogColumns));
  std::vector<std::string> columns;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = line.find(',', start);
    const std::string_view cell = Trim(line.substr(
        start, comma == std::string_view::npos ? std::string_view::npos : comma - start));
    if (cell.empty()) Fail(name, header_line, "header has an empty column name");
    for (const std::string& c : columns)
      if (c == cell) Fail(name, header_line, fmt::format("header names column '{}' twice", c));
    columns.emplace_back(cell);
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  return columns;
}

// Header: column names; t, counts, duty required, ref optional, others kept.
Header ParseHeader(std::string_view line, std::string_view name, long header_line) {
  Header h;
  h.columns = SplitHeader(line, name, header_line);
  h.t = h.IndexOf("t");
  h.counts = h.IndexOf("counts");
  h.duty = h.IndexOf("duty");
  h.ref = h.IndexOf("ref");
  for (const char* required : {"t", "counts", "duty"}) {
    if (h.IndexOf(required) < 0) {
      std::string have;
      for (const std::string& c : h.columns) have += (have.empty() ? "" : ", ") + c;
      Fail(name, header_line,
           fmt::format("header has no column '{}' (columns: {}; need t, counts, duty)", required,
                       have));
    }
  }
  return h;
}

// Adds a column to log.extra for each header column that is not t, counts, duty or ref, in
// order; returns each header column's index in log.extra (-1 for the named ones).
std::vector<int> AddExtraColumns(const Header& h, RigLog& log) {
  std::vector<int> extra_of_column(h.columns.size(), -1);
  for (std::size_t i = 0; i < h.columns.size(); ++i) {
    const int ii = static_cast<int>(i);
    if (ii != h.t && ii != h.counts && ii != h.duty && ii != h.ref) {
      extra_of_column[i] = static_cast<int>(log.extra.size());
      log.extra.push_back({h.columns[i], {}});
    }
  }
  return extra_of_column;
}

// The most rows the rest of the text can hold. One memchr pass counts its lines, so every
// column is sized once; and a row of ncol cells takes at least 2 ncol bytes (a digit and a comma
// or newline each), so at most rest / (2 ncol) + 1 rows fit: the columns never take more than
// ~4 bytes per byte of the file, however many empty lines follow a wide header.
std::size_t MaxRows(std::string_view rest, std::size_t ncol) {
  const char* end = rest.data() + rest.size();
  std::size_t max_rows = 1;
  for (const char* p = rest.data(); p < end; ++max_rows) {
    p = static_cast<const char*>(std::memchr(p, '\n', end - p));
    if (p == nullptr) break;
    ++p;
  }
  return std::min(max_rows, rest.size() / (2 * ncol) + 1);
}

// Where the fast path puts each cell of a row: the counts column, or a column of doubles.
struct RowLayout {
  std::vector<Kind> kind;
  std::vector<double*> dest;
};

// Sizes every column of the log for max_rows rows and lays out where each cell goes.
RowLayout SizeColumns(const Header& h, const std::vector<int>& extra_of_column,
                      std::size_t max_rows, RigLog& log) {
  const std::size_t ncol = h.columns.size();
  RowLayout layout{std::vector<Kind>(ncol, Kind::kExtra), std::vector<double*>(ncol, nullptr)};
  SizeColumn(log.t, max_rows);
  SizeColumn(log.counts, max_rows);
  SizeColumn(log.duty, max_rows);
  if (h.ref >= 0) SizeColumn(log.ref, max_rows);
  for (RigLogColumn& c : log.extra) SizeColumn(c.values, max_rows);
  for (std::size_t c = 0; c < ncol; ++c) {
    const int ci = static_cast<int>(c);
    if (ci == h.t) {
      layout.kind[c] = Kind::kTime;
      layout.dest[c] = log.t.data();
    } else if (ci == h.counts) {
      layout.kind[c] = Kind::kCounts;
    } else if (ci == h.duty) {
      layout.dest[c] = log.duty.data();
    } else if (ci == h.ref) {
      layout.dest[c] = log.ref.data();
    } else {
      layout.dest[c] = log.extra[extra_of_column[c]].values.data();
    }
  }
  return layout;
}

// The fast path of a row: its cells parsed in place (from_chars stops at the comma) into index
// row of each column, *count for the counts. False when a cell fails; RowError then splits the
// row again to say exactly what is wrong with it.
bool ParseRowInPlace(std::string_view line, const RowLayout& layout, std::size_t row,
                     std::int64_t* count) {
  const std::size_t ncol = layout.kind.size();
  const char* p = line.data();
  const char* end = line.data() + line.size();
  for (std::size_t c = 0; c < ncol; ++c) {
    while (p < end && (*p == ' ' || *p == '\t')) ++p;
    const char* q = layout.kind[c] == Kind::kCounts ? IntPrefix(p, end, count)
                                                    : FinitePrefix(p, end, &layout.dest[c][row]);
    if (q == nullptr) return false;
    while (q < end && (*q == ' ' || *q == '\t')) ++q;
    if (!(c + 1 < ncol ? (q < end && *q == ',') : q == end)) return false;
    p = q + 1;
  }
  return true;
}

// Time must increase by sample_period from one row to the next (within kTimeStepTolerance).
void CheckTimeStep(std::string_view name, long line_no, double prev, double x, double dt) {
  if (!(x > prev))
    Fail(name, line_no, fmt::format("time does not increase: t = {} after {}", x, prev));
  const double step = x - prev;
  if (std::abs(step - dt) > kTimeStepTolerance * dt)
    Fail(name, line_no,
         fmt::format("irregular time: step {} s after t = {}, sample_period is {} s", step, prev,
                     dt));
}

// Reads the data rows into the columns SizeColumns made; returns how many there were.
std::size_t ReadRows(LineReader& lines, std::string_view name, const Header& h,
                     const RowLayout& layout, std::size_t max_rows, RigLog& log) {
  const double dt = log.meta.sample_period;
  std::size_t row = 0;
  std::string_view line;
  while (lines.Next(&line)) {
    if (line.empty() || Trim(line).empty()) {
      // Only a final newline may end the data; an empty line inside it is an error.
      if (lines.AtEnd() && Trim(line).empty()) break;
      Fail(name, lines.line_no(), "empty line in the data");
    }
    if (line.front() == '#')
      Fail(name, lines.line_no(), "comment or metadata line after the header");
    CheckLineLength(name, lines.line_no(), line);
    // Cannot be reached by a well-formed row (MaxRows); a malformed one fails below.
    if (row == max_rows) RowError(name, lines.line_no(), line, h.columns, h.counts);
    if (!ParseRowInPlace(line, layout, row, &log.counts[row]))
      RowError(name, lines.line_no(), line, h.columns, h.counts);
    if (row > 0) CheckTimeStep(name, lines.line_no(), log.t[row - 1], log.t[row], dt);
    ++row;
  }
  return row;
}

}  // namespace

const std::string* RigLogMetadata::Find(std::string_view key) const {
  for (const RigLogMetaEntry& e : entries)
    if (e.key == key) return &e.value;
  return nullptr;
}

long RigLogMetadata::latency_samples() const { return std::lround(latency / sample_period); }

RigLogMetadata RigLogMetadata::FromEntries(std::vector<RigLogMetaEntry> entries,
                                           std::string_view name, long header_line) {
  RigLogMetadata m;
  for (std::size_t i = 0; i < entries.size(); ++i) {
    const RigLogMetaEntry& e = entries[i];
    for (std::size_t j = 0; j < i; ++j)
      if (entries[j].key == e.key)
        Fail(name, e.line,
             fmt::format("metadata {} given twice (first on line {})", e.key, entries[j].line));
    if (e.value.empty()) Fail(name, e.line, fmt::format("metadata {} has no value", e.key));
    ParseKnownEntry(name, e, m);
  }
  CheckSampling(name, entries, header_line, m);
  m.entries = std::move(entries);
  return m;
}

double RigLog::radians_per_count() const { return 2.0 * std::numbers::pi / meta.counts_per_rev; }

std::vector<double> RigLog::PositionRad() const {
  std::vector<double> q(counts.size());
  for (std::size_t i = 0; i < counts.size(); ++i)
    q[i] = CountsToRadians(counts[i], meta.counts_per_rev);
  return q;
}

RigLog ParseRigLog(std::string_view text, std::string_view name) {
  if (text.find_first_not_of(" \t\r\n") == std::string_view::npos) Fail(name, 1, "empty file");
  LineReader lines(text);
  std::string_view header_text;
  std::vector<RigLogMetaEntry> entries = ReadMetadata(lines, name, &header_text);
  const long header_line = lines.line_no();

  RigLog log;
  log.meta = RigLogMetadata::FromEntries(std::move(entries), name, header_line);
  const Header header = ParseHeader(header_text, name, header_line);
  const std::vector<int> extra_of_column = AddExtraColumns(header, log);
  const std::size_t max_rows = MaxRows(lines.Rest(), header.columns.size());
  const RowLayout layout = SizeColumns(header, extra_of_column, max_rows, log);
  const std::size_t rows = ReadRows(lines, name, header, layout, max_rows, log);
  if (rows < 2)
    Fail(name, lines.line_no(),
         fmt::format("{} sample rows after the header; a log needs at least 2", rows));
  log.t.resize(rows);
  log.counts.resize(rows);
  log.duty.resize(rows);
  if (header.ref >= 0) log.ref.resize(rows);
  for (RigLogColumn& c : log.extra) c.values.resize(rows);
  return log;
}

// The file is mapped rather than copied: an hour at 500 Hz is ~100 MB, and copying it into a
// string costs a page fault per 4 kB on top of the copy (MAP_POPULATE maps it in one go).
// InputFile refuses anything but a regular file of at most kMaxRigLogBytes first.
RigLog ReadRigLog(const std::string& path) {
  std::optional<InputFile> file;
  try {
    file.emplace(path, kMaxRigLogBytes);
  } catch (const InputFileError& e) {
    throw RigLogError(e.what(), 0);
  }
  const std::size_t size = file->size();
  if (size == 0) return ParseRigLog({}, path);
  void* map = ::mmap(nullptr, size, PROT_READ, MAP_PRIVATE | MAP_POPULATE, file->fd(), 0);
  const int mmap_errno = errno;  // (the close may set errno)
  file.reset();
  if (map == MAP_FAILED) Fail(path, 0, fmt::format("cannot read: {}", std::strerror(mmap_errno)));
  struct Unmap {
    void* p;
    std::size_t n;
    ~Unmap() { ::munmap(p, n); }
  } unmap{map, size};
  return ParseRigLog(std::string_view(static_cast<const char*>(map), size), path);
}

std::string FormatRigLog(const RigLog& log) {
  fmt::memory_buffer out;
  auto it = std::back_inserter(out);
  for (const RigLogMetaEntry& e : log.meta.entries)
    fmt::format_to(it, "# {}: {}\n", e.key, e.value);
  fmt::format_to(it, "t,counts,duty");
  if (log.has_ref()) fmt::format_to(it, ",ref");
  for (const RigLogColumn& c : log.extra) fmt::format_to(it, ",{}", c.name);
  fmt::format_to(it, "\n");
  for (std::size_t k = 0; k < log.size(); ++k) {
    fmt::format_to(it, "{},{},{}", log.t[k], log.counts[k], log.duty[k]);
    if (log.has_ref()) fmt::format_to(it, ",{}", log.ref[k]);
    for (const RigLogColumn& c : log.extra) fmt::format_to(it, ",{}", c.values[k]);
    fmt::format_to(it, "\n");
  }
  return fmt::to_string(out);
}

void WriteRigLog(const RigLog& log, const std::string& path) {
  WriteFileAtomically(path, FormatRigLog(log));
}

}  // namespace obsverify
