#include "h5_writer.hpp"

#include <algorithm>
#include <filesystem>
#include <memory>
#include <stdexcept>
#include <string_view>

#include "passivearm/experiments/io/atomic_write.hpp"
#include "passivearm/experiments/io/io_error.hpp"
#include "passivearm/model/error.hpp"

namespace passivearm::experiments::h5 {

namespace fs = std::filesystem;

AtomicFile::AtomicFile(const std::string& path, bool overwrite, size_t expected_bytes)
    : path_(path), overwrite_(overwrite) {
  RequireNewOrOverwrite(path, overwrite);  // before any work
  H5::Exception::dontPrint();
  hid_t fcpl = H5Pcreate(H5P_FILE_CREATE);
  H5Pset_obj_track_times(fcpl, false);
  H5::FileCreatPropList fcp(fcpl);
  // The file is built in memory (HDF5's core driver, no backing store) and written out in one
  // piece at Commit(): a full disk or a failing device is then an ordinary write error, never
  // an HDF5 flush that fails inside a close (HDF5 1.10 crashes closing such a file again).
  // Blocks of the expected size and a quarter (the metadata and attributes on top of the
  // payload), at least 64 kB; 16 MB when the size is not known.
  constexpr size_t kMinimum = size_t{64} << 10, kUnknown = size_t{16} << 20;
  const size_t block =
      expected_bytes == 0 ? kUnknown : std::max(kMinimum, expected_bytes + expected_bytes / 4);
  H5::FileAccPropList fap;
  fap.setCore(block, false);
  file_ = new H5::H5File(path, H5F_ACC_TRUNC, fcp, fap);
}

AtomicFile::~AtomicFile() { delete file_; }

H5::Group AtomicFile::MakeGroup(const std::string& name) {
  hid_t gcpl = H5Pcreate(H5P_GROUP_CREATE);
  H5Pset_obj_track_times(gcpl, false);
  hid_t g = H5Gcreate2(file_->getId(), name.c_str(), H5P_DEFAULT, gcpl, H5P_DEFAULT);
  H5Pclose(gcpl);
  if (g < 0) throw std::runtime_error("HDF5: cannot create group " + name);
  // Close the C handle and reopen through the C++ API, which then owns the only reference
  // (wrapping the hid_t would add a reference and leave the file open).
  H5Gclose(g);
  return file_->openGroup(name);
}

H5::Group AtomicFile::OpenOrMakeGroup(const std::string& name) {
  if (name == "/" || H5Lexists(file_->getId(), name.c_str(), H5P_DEFAULT) > 0)
    return file_->openGroup(name);
  return MakeGroup(name);
}

void AtomicFile::Commit() {
  // Left uninitialised: HDF5 writes every byte (zeroing it first took 4% of a short run's file).
  std::unique_ptr<char[]> image;
  ssize_t size = 0;
  try {
    file_->flush(H5F_SCOPE_GLOBAL);
    size = H5Fget_file_image(file_->getId(), nullptr, 0);
    if (size < 0) throw IoError(path_ + ": HDF5 could not give the file's image");
    image.reset(new char[static_cast<size_t>(size)]);
    if (H5Fget_file_image(file_->getId(), image.get(), static_cast<size_t>(size)) != size)
      throw IoError(path_ + ": HDF5 could not give the file's image");
    file_->close();
  } catch (const H5::Exception& e) {
    throw IoError(path_ + ": HDF5 failed while finishing the file: " + e.getDetailMsg());
  }
  delete file_;
  file_ = nullptr;
  // An exclusive temporary in the target folder (never through a planted link), then a rename.
  WriteFileAtomically(path_, std::string_view(image.get(), static_cast<size_t>(size)), overwrite_);
}

H5::StrType Utf8String() {
  H5::StrType t(H5::PredType::C_S1, H5T_VARIABLE);
  t.setCset(H5T_CSET_UTF8);
  return t;
}

namespace {

// Made once and shared by every file, never destroyed (HDF5 closes its identifiers at exit,
// and a static destroyed after that would close one twice): each was a copy of a class's
// properties or a type per dataset and attribute, a ninth of the instructions of a short run's
// file.
const H5::StrType& SharedUtf8String() {
  static const H5::StrType* const t = new H5::StrType(Utf8String());
  return *t;
}

const H5::DataSpace& Scalar() {
  static const H5::DataSpace* const s = new H5::DataSpace(H5S_SCALAR);
  return *s;
}

const H5::DSetCreatPropList& UntimedDataset() {
  static const H5::DSetCreatPropList* const p = [] {
    auto* props = new H5::DSetCreatPropList;
    H5Pset_obj_track_times(props->getId(), false);
    return props;
  }();
  return *p;
}

}  // namespace

void StringAttribute(H5::H5Object& loc, const std::string& name, const std::string& value) {
  const H5::StrType& t = SharedUtf8String();
  H5::Attribute a = loc.createAttribute(name, t, Scalar());
  a.write(t, value);
}

void StringListAttribute(H5::H5Object& loc, const std::string& name,
                         const std::vector<std::string>& values) {
  const H5::StrType& t = SharedUtf8String();
  hsize_t dims[1] = {values.size()};
  H5::Attribute a = loc.createAttribute(name, t, H5::DataSpace(1, dims));
  std::vector<const char*> ptrs;
  for (const auto& v : values) ptrs.push_back(v.c_str());
  if (!ptrs.empty()) a.write(t, ptrs.data());
}

void NumberAttribute(H5::H5Object& loc, const std::string& name, double value) {
  H5::Attribute a = loc.createAttribute(name, H5::PredType::NATIVE_DOUBLE, Scalar());
  a.write(H5::PredType::NATIVE_DOUBLE, &value);
}

void IntAttribute(H5::H5Object& loc, const std::string& name, long long value) {
  H5::Attribute a = loc.createAttribute(name, H5::PredType::NATIVE_LLONG, Scalar());
  a.write(H5::PredType::NATIVE_LLONG, &value);
}

H5::DataSet Write(H5::Group& loc, const std::string& name, const H5::PredType& memory,
                  const H5::PredType& file_type, const void* data, hsize_t rows, hsize_t cols,
                  const std::string& units) {
  hsize_t dims[2] = {rows, cols};
  H5::DataSpace space(cols == 0 ? 1 : 2, dims);
  H5::DataSet ds = loc.createDataSet(name, file_type, space, UntimedDataset());
  if (rows > 0 && (cols > 0 || space.getSimpleExtentNdims() == 1)) ds.write(data, memory);
  StringAttribute(ds, "units", units);
  return ds;
}

H5::DataSet WriteStrings(H5::Group& loc, const std::string& name,
                         const std::vector<std::string>& values, const std::string& units) {
  const H5::StrType& t = SharedUtf8String();
  hsize_t dims[1] = {values.size()};
  H5::DataSpace space(1, dims);
  H5::DataSet ds = loc.createDataSet(name, t, space, UntimedDataset());
  std::vector<const char*> ptrs;
  for (const auto& v : values) ptrs.push_back(v.c_str());
  // A conversion buffer of this write's size: HDF5's default (1 MB, zeroed per write) cost more
  // than the rest of a short run's file.
  H5::DSetMemXferPropList xfer;
  xfer.setBuffer(std::max<size_t>(1024, 32 * values.size()), nullptr, nullptr);
  if (!ptrs.empty()) ds.write(ptrs.data(), t, H5::DataSpace::ALL, H5::DataSpace::ALL, xfer);
  StringAttribute(ds, "units", units);
  return ds;
}

H5::DataSet WriteMatrix(H5::Group& loc, const std::string& name, const double* data, hsize_t rows,
                        hsize_t cols, const std::string& units) {
  hsize_t dims[2] = {rows, cols};
  H5::DataSpace space(2, dims);
  H5::DataSet ds = loc.createDataSet(name, H5::PredType::IEEE_F64LE, space, UntimedDataset());
  if (rows * cols > 0) ds.write(data, H5::PredType::NATIVE_DOUBLE);
  StringAttribute(ds, "units", units);
  return ds;
}

H5::DataSet WriteDoubles(H5::Group& loc, const std::string& name, const double* data, hsize_t rows,
                         hsize_t cols, const std::string& units) {
  return Write(loc, name, H5::PredType::NATIVE_DOUBLE, H5::PredType::IEEE_F64LE, data, rows, cols,
               units);
}

}  // namespace passivearm::experiments::h5
