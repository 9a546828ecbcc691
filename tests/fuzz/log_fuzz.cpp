// Fuzz target: an HDF5 log as `fit` reads it, built from the input's bytes as a structure (which
// datasets exist, their rank, shape, type and values; the schema attribute), written with the
// HDF5 library and then read and converted like a log. Byte-level corruption of the file itself
// is left out on purpose: HDF5 1.10's own readers can loop for ever on a crafted file (a first
// run of a byte-level target found one in its global-heap reader), which no caller can prevent;
// the corpus (tests/experiments/corpus/logs.txt) checks truncated and foreign files.
#include <hdf5.h>

#include <cstring>
#include <vector>

#include "fuzz_support.hpp"
#include "passivearm/experiments/io/result_file.hpp"
#include "passivearm/experiments/log_conversion.hpp"

namespace {

// Reads the input front to back; past its end every value is 0.
class Bytes {
 public:
  Bytes(const uint8_t* data, size_t size) : data_(data), size_(size) {}
  uint8_t Byte() { return at_ < size_ ? data_[at_++] : 0; }
  double Double() {
    uint8_t b[8];
    for (uint8_t& x : b) x = Byte();
    double v;
    std::memcpy(&v, b, sizeof v);
    return v;
  }

 private:
  const uint8_t* data_;
  size_t size_, at_ = 0;
};

void WriteDataset(hid_t file, const char* path, Bytes& in) {
  const int rank = in.Byte() % 4;  // 0 (scalar) .. 3
  hsize_t dims[3] = {1, 1, 1};
  hsize_t count = 1;
  for (int d = 0; d < rank; ++d) {
    dims[d] = in.Byte() % 48;
    count *= dims[d];
  }
  const uint8_t kind = in.Byte() % 5;
  hid_t type = kind == 0   ? H5T_NATIVE_DOUBLE
               : kind == 1 ? H5T_NATIVE_FLOAT
               : kind == 2 ? H5T_NATIVE_INT
               : kind == 3 ? H5T_NATIVE_UINT8
                           : H5T_C_S1;
  std::vector<double> values(count);
  // Mostly small numbers (a plausible log), sometimes raw bit patterns (NaN, Inf, huge).
  for (double& v : values) v = in.Byte() < 200 ? 0.01 * in.Byte() * values.size() : in.Double();
  hid_t space = rank == 0 ? H5Screate(H5S_SCALAR) : H5Screate_simple(rank, dims, nullptr);
  hid_t string_type = -1;
  if (kind == 4) {
    string_type = H5Tcopy(H5T_C_S1);
    H5Tset_size(string_type, 8);
    type = string_type;
  }
  hid_t ds = H5Dcreate2(file, path, type, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  if (ds >= 0 && count > 0) {
    if (kind == 4) {
      std::vector<char> text(count * 8, 'x');
      H5Dwrite(ds, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, text.data());
    } else {
      H5Dwrite(ds, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data());
    }
  }
  if (ds >= 0) H5Dclose(ds);
  if (string_type >= 0) H5Tclose(string_type);
  H5Sclose(space);
}

void WriteStringAttribute(hid_t file, const char* name, const char* value) {
  hid_t type = H5Tcopy(H5T_C_S1);
  H5Tset_size(type, H5T_VARIABLE);
  hid_t space = H5Screate(H5S_SCALAR);
  hid_t a = H5Acreate2(file, name, type, space, H5P_DEFAULT, H5P_DEFAULT);
  H5Awrite(a, type, &value);
  H5Aclose(a);
  H5Sclose(space);
  H5Tclose(type);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace passivearm;
  static const bool quiet = (H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr), true);
  (void)quiet;
  Bytes in(data, size);
  const std::string path = (fuzz::WorkDir() / "log.h5").string();
  hid_t file = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  if (file < 0) std::abort();
  const uint8_t flags = in.Byte();
  WriteStringAttribute(file, "schema", flags & 1 ? "passivearm/1" : "other/2");
  for (const char* group : {"/measured", "/control", "/operational", "/metrics"}) {
    hid_t g = H5Gcreate2(file, group, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    H5Gclose(g);
  }
  const char* datasets[] = {"/time",      "/measured/q",   "/control/tau",        "/control/brake",
                            "/segment",   "/measured/tau", "/measured/qd",        "/operational/p",
                            "/metrics/x", "/state_q",      "/control/tau_applied"};
  const uint8_t present = in.Byte(), more = in.Byte();
  for (int k = 0; k < 11; ++k) {
    const bool required = k < 4;
    const bool wanted = required ? (present >> k & 1) == 0 || (flags & 2) : (more >> (k - 4)) & 1;
    if (wanted) WriteDataset(file, datasets[k], in);
  }
  H5Fclose(file);
  return fuzz::ExpectOnlyDocumentedErrors([&] {
    const experiments::LogData log = experiments::ReadLog(path);
    experiments::ToIdentificationLog(log, "fuzz").Validate(static_cast<int>(log.tau.cols()));
  });
}
