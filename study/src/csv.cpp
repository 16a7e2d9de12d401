#include "superclothoid/study/csv.h"

#include <cmath>
#include <stdexcept>

namespace sc::study {

CsvWriter::CsvWriter(const std::filesystem::path& file, const std::vector<std::string>& header)
    : out_(file) {
  if (!out_) throw std::runtime_error("cannot write " + file.string());
  out_.precision(8);
  for (const std::string& h : header) *this << h;
  endRow();
}

void CsvWriter::separator() {
  if (rowStarted_) out_ << ',';
  rowStarted_ = true;
}

CsvWriter& CsvWriter::operator<<(const std::string& cell) {
  separator();
  out_ << cell;
  return *this;
}

CsvWriter& CsvWriter::operator<<(double value) {
  separator();
  if (std::isfinite(value)) out_ << value;
  else out_ << "nan";
  return *this;
}

CsvWriter& CsvWriter::operator<<(long long value) {
  separator();
  out_ << value;
  return *this;
}

CsvWriter& CsvWriter::quoted(const std::string& text) {
  separator();
  out_ << '"';
  for (char c : text) {
    if (c == '"') out_ << "\"\"";
    else if (c == '\n' || c == '\r') out_ << ' ';
    else out_ << c;
  }
  out_ << '"';
  return *this;
}

void CsvWriter::endRow() {
  out_ << '\n';
  rowStarted_ = false;
}

}  // namespace sc::study
