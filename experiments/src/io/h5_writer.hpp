// Internal: the HDF5 writing conventions shared by every file passivearm writes — atomic
// creation (temporary file, then rename), object time tracking off, plain types, a `units`
// attribute on every dataset, variable-length UTF-8 strings.
#pragma once

#include <H5Cpp.h>

#include <string>
#include <vector>

namespace passivearm::experiments::h5 {

// A new HDF5 file for `path`, built in memory; Commit() writes it through an exclusive
// temporary `<path>.tmp.<pid>.*` renamed to `path` (WriteFileAtomically). Destroyed without
// Commit(), nothing is written. Throws InvalidInput if `path` exists and !overwrite.
// `expected_bytes` (0: unknown) sizes the memory image's first block and its growth steps:
// HDF5 zeroes every block it adds, and a 16 MB block zeroed for a 400 kB result was most of
// a short run's cost.
class AtomicFile {
 public:
  AtomicFile(const std::string& path, bool overwrite, size_t expected_bytes = 0);
  ~AtomicFile();
  H5::H5File& file() { return *file_; }
  H5::Group Root() { return file_->openGroup("/"); }
  H5::Group MakeGroup(const std::string& name);
  // The group `name` ("/" or one level below an existing group), made if it does not exist.
  H5::Group OpenOrMakeGroup(const std::string& name);
  void Commit();

 private:
  std::string path_;
  bool overwrite_ = false;
  H5::H5File* file_ = nullptr;
};

H5::StrType Utf8String();
void StringAttribute(H5::H5Object& loc, const std::string& name, const std::string& value);
void StringListAttribute(H5::H5Object& loc, const std::string& name,
                         const std::vector<std::string>& values);
void NumberAttribute(H5::H5Object& loc, const std::string& name, double value);
void IntAttribute(H5::H5Object& loc, const std::string& name, long long value);
// A rows x cols dataset (cols == 0: a vector of `rows`) in C order, with its units.
H5::DataSet Write(H5::Group& loc, const std::string& name, const H5::PredType& memory,
                  const H5::PredType& file_type, const void* data, hsize_t rows, hsize_t cols,
                  const std::string& units);
H5::DataSet WriteDoubles(H5::Group& loc, const std::string& name, const double* data, hsize_t rows,
                         hsize_t cols, const std::string& units);
// A vector of variable-length UTF-8 strings.
H5::DataSet WriteStrings(H5::Group& loc, const std::string& name,
                         const std::vector<std::string>& values, const std::string& units);
// Always rows x cols (2-D), also when cols is 0.
H5::DataSet WriteMatrix(H5::Group& loc, const std::string& name, const double* data, hsize_t rows,
                        hsize_t cols, const std::string& units);

}  // namespace passivearm::experiments::h5
