#include "shockheat/number_rows.hpp"

#include <algorithm>
#include <atomic>
#include <charconv>
#include <cmath>
#include <cstring>
#include <system_error>
#include <thread>

namespace shockheat {

namespace {

// Rows [first_row, ...) starting at `p`, up to `end` (the end of a row); false at the first text
// that is not a row of n numbers.
bool parse_rows(const char* p, const char* end, std::size_t n_columns, std::size_t rows,
                std::size_t first_row, double* columns) {
  std::size_t row = first_row;
  while (p < end) {
    if (row >= rows) return false;
    for (std::size_t c = 0; c < n_columns; ++c) {
      double value = 0.0;
      const auto [next, error] = std::from_chars(p, end, value, std::chars_format::general);
      if (error != std::errc() || next == p || !std::isfinite(value)) return false;
      const char separator = c + 1 < n_columns ? ',' : '\n';
      if (next < end && *next != separator) return false;
      if (next == end && c + 1 < n_columns) return false;
      columns[c * rows + row] = value;
      p = next + 1;
    }
    ++row;
  }
  return true;
}

}  // namespace

bool parse_number_rows(const char* begin, const char* end, std::size_t n_columns,
                       std::vector<double>& columns, std::size_t& rows, unsigned threads) {
  while (end > begin && (end[-1] == ' ' || end[-1] == '\t' || end[-1] == '\n')) --end;
  if (n_columns == 0 || begin == end) return false;
  // '\r' and '#' are left to the general reader; from_chars refuses them, but a '#' at a row's
  // start would otherwise be read as a bad cell rather than a comment.
  if (std::memchr(begin, '\r', static_cast<std::size_t>(end - begin)) != nullptr) return false;
  if (std::memchr(begin, '#', static_cast<std::size_t>(end - begin)) != nullptr) return false;
  rows = static_cast<std::size_t>(std::count(begin, end, '\n')) + 1;
  columns.assign(n_columns * rows, 0.0);
  threads = static_cast<unsigned>(std::max<std::size_t>(1, std::min<std::size_t>(threads, rows / 4096)));
  if (threads == 1) return parse_rows(begin, end, n_columns, rows, 0, columns.data());
  // Split at the line ends nearest to equal shares of the bytes; each part knows its first row.
  std::vector<const char*> starts{begin};
  std::vector<std::size_t> first_rows{0};
  for (unsigned t = 1; t < threads; ++t) {
    const char* split = begin + (end - begin) * static_cast<std::ptrdiff_t>(t) / threads;
    split = std::max(split, starts.back());
    const char* line_end = std::find(split, end, '\n');
    if (line_end == end) break;
    first_rows.push_back(first_rows.back() + static_cast<std::size_t>(std::count(starts.back(), line_end + 1, '\n')));
    starts.push_back(line_end + 1);
  }
  starts.push_back(end);
  std::atomic<bool> ok{true};
  std::vector<std::thread> pool;
  for (std::size_t t = 0; t + 1 < starts.size(); ++t)
    pool.emplace_back([&, t] {
      if (!parse_rows(starts[t], starts[t + 1], n_columns, rows, first_rows[t], columns.data())) ok = false;
    });
  for (auto& thread : pool) thread.join();
  return ok;
}

}  // namespace shockheat
