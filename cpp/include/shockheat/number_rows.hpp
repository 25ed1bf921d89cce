// The numeric block of a comma-separated table read in one pass: rows of exactly n numbers, each
// read whole by std::from_chars (correctly rounded, as the decimal-to-binary conversion of
// NumPy's and Python's readers is, so the values are the same to the bit).
#pragma once

#include <cstddef>
#include <vector>

namespace shockheat {

// The rows of [begin, end): rows separated by '\n', cells by ',', every row `n_columns` cells,
// every cell a finite decimal number std::from_chars reads to its last character (no blank, no
// '+', no quote); trailing ' ', '\t' and '\n' after the last row are ignored. On success, the
// numbers column by column (`columns[c * rows + r]` is cell c of row r) and true; false, with
// `columns` and `rows` unspecified, when the text is anything else (a comment, a blank line, a
// '\r', another cell count, a cell that is not such a number, NaN or inf, no row at all): the
// caller's general reader then says what is wrong where. `threads` > 1 splits the rows between
// threads; the result does not depend on it.
bool parse_number_rows(const char* begin, const char* end, std::size_t n_columns,
                       std::vector<double>& columns, std::size_t& rows, unsigned threads = 1);

}  // namespace shockheat
