#pragma once
// A CSV file written row by row (the study's tables beside RESULTS.md).

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace sc::study {

class CsvWriter {
 public:
  // Writes the header row. Throws std::runtime_error naming the file when it cannot be opened.
  CsvWriter(const std::filesystem::path& file, const std::vector<std::string>& header);
  CsvWriter& operator<<(const std::string& cell);  // as is: names without commas or quotes
  CsvWriter& operator<<(double value);             // 8 significant digits, "nan" if not finite
  CsvWriter& operator<<(long long value);
  CsvWriter& operator<<(int value) { return *this << static_cast<long long>(value); }
  // Free text (messages): in double quotes, inner quotes doubled (RFC 4180), line breaks
  // replaced by spaces so every row stays one line.
  CsvWriter& quoted(const std::string& text);
  void endRow();

 private:
  void separator();
  std::ofstream out_;
  bool rowStarted_ = false;
};

}  // namespace sc::study
