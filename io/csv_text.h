// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
//
// Private to io/, never installed: the CSV wording every CSV writer of io/ shares.
//   CsvField   a text field, quoted when it holds a comma, a quote or a line break (quotes
//              doubled, line breaks become spaces);
//   CsvNumber  a number with `digits` significant digits (17 reads back bit for bit), empty
//              when not finite;
//   SplitCsvLine  the fields of one line (quoted fields unquoted).
//
// Thread-safety: reentrant.
#pragma once

#include <string>
#include <vector>

namespace ikopt {

std::string CsvField(const std::string& s);
std::string CsvNumber(double x, int digits = 6);
std::vector<std::string> SplitCsvLine(const std::string& line);

}  // namespace ikopt
