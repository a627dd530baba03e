#include "hdf5_util.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <numeric>

#include "the_sean/util/error.hpp"
#include "the_sean/util/fs.hpp"

namespace the_sean::h5 {

namespace {

constexpr int kBloscFilterId = 32001;
constexpr std::size_t kMaxChunkBytes = std::size_t{64} << 20;

struct StackEntry {
  std::string func, desc;
};

herr_t CollectEntry(unsigned /*n*/, const H5E_error2_t* err, void* data) {
  auto* v = static_cast<std::vector<StackEntry>*>(data);
  v->push_back({err->func_name != nullptr ? err->func_name : "", err->desc != nullptr ? err->desc : ""});
  return 0;
}

/// Describes a stored type for messages ("string", "compound", "24-byte integer").
std::string DescribeType(hid_t type) {
  switch (H5Tget_class(type)) {
    case H5T_INTEGER: return fmt::format("{}-byte integer", H5Tget_size(type));
    case H5T_FLOAT: return fmt::format("{}-byte float", H5Tget_size(type));
    case H5T_STRING: return "string";
    case H5T_COMPOUND: return "compound";
    case H5T_ENUM: return "enum";
    case H5T_BITFIELD: return "bitfield";
    case H5T_OPAQUE: return "opaque";
    case H5T_REFERENCE: return "reference";
    case H5T_ARRAY: return "array";
    case H5T_VLEN: return "variable-length";
    case H5T_TIME: return "time";
    default: return "unknown type";
  }
}

}  // namespace

std::recursive_mutex& Mutex() {
  static std::recursive_mutex m;
  return m;
}

void Init() {
  static std::once_flag once;
  std::call_once(once, [] {
    Lock lock(Mutex());
    H5open();
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  });
}

std::string TakeErrorStack() {
  Lock lock(Mutex());
  std::vector<StackEntry> entries;
  H5Ewalk2(H5E_DEFAULT, H5E_WALK_DOWNWARD, CollectEntry, &entries);
  H5Eclear2(H5E_DEFAULT);
  if (entries.empty()) return "no details";
  // Innermost description is the most specific ("truncated file: eof = ...", "required filter
  // 'blosc' is not registered"); the outermost says which operation failed.
  std::string s = entries.back().desc;
  if (entries.size() > 1 && entries.front().desc != s) s += fmt::format(" <- {}", entries.front().desc);
  std::replace(s.begin(), s.end(), '\n', ' ');
  return s;
}

void Fail(const std::string& file, const std::string& what) {
  const std::string stack = TakeErrorStack();
  TSB_THROW(DataError, "{}: {} (HDF5: {})", file, what, stack);
}

Handle& Handle::operator=(Handle&& o) noexcept {
  if (this != &o) {
    Reset();
    id_ = o.id_;
    close_ = o.close_;
    o.id_ = H5I_INVALID_HID;
  }
  return *this;
}

bool Handle::Reset() {
  bool ok = true;
  if (id_ >= 0 && close_ != nullptr) {
    Lock lock(Mutex());
    ok = close_(id_) >= 0;
    if (!ok) H5Eclear2(H5E_DEFAULT);
  }
  id_ = H5I_INVALID_HID;
  return ok;
}

const char* DtypeName(Dtype d) {
  switch (d) {
    case Dtype::kU8: return "uint8";
    case Dtype::kU16: return "uint16";
    case Dtype::kU32: return "uint32";
    case Dtype::kU64: return "uint64";
    case Dtype::kI8: return "int8";
    case Dtype::kI16: return "int16";
    case Dtype::kI32: return "int32";
    case Dtype::kI64: return "int64";
    case Dtype::kF32: return "float32";
    case Dtype::kF64: return "float64";
  }
  return "?";
}

hid_t NativeType(Dtype d) {
  Init();
  switch (d) {
    case Dtype::kU8: return H5T_NATIVE_UINT8;
    case Dtype::kU16: return H5T_NATIVE_UINT16;
    case Dtype::kU32: return H5T_NATIVE_UINT32;
    case Dtype::kU64: return H5T_NATIVE_UINT64;
    case Dtype::kI8: return H5T_NATIVE_INT8;
    case Dtype::kI16: return H5T_NATIVE_INT16;
    case Dtype::kI32: return H5T_NATIVE_INT32;
    case Dtype::kI64: return H5T_NATIVE_INT64;
    case Dtype::kF32: return H5T_NATIVE_FLOAT;
    case Dtype::kF64: return H5T_NATIVE_DOUBLE;
  }
  return H5I_INVALID_HID;
}

bool IsInteger(Dtype d) { return d != Dtype::kF32 && d != Dtype::kF64; }

std::size_t DtypeSize(Dtype d) {
  switch (d) {
    case Dtype::kU8:
    case Dtype::kI8: return 1;
    case Dtype::kU16:
    case Dtype::kI16: return 2;
    case Dtype::kU32:
    case Dtype::kI32:
    case Dtype::kF32: return 4;
    default: return 8;
  }
}

Handle OpenFile(const std::string& path) {
  Init();
  if (!FileExists(path)) TSB_THROW(IoError, "{}: file not found", path);
  Lock lock(Mutex());
  const htri_t is_h5 = H5Fis_hdf5(path.c_str());
  if (is_h5 < 0) Fail(path, "cannot read file (truncated or corrupt HDF5?)");
  if (is_h5 == 0) {
    H5Eclear2(H5E_DEFAULT);
    TSB_THROW(DataError, "{}: not an HDF5 file (no HDF5 signature; corrupt or wrong file)", path);
  }
  const hid_t id = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (id < 0) Fail(path, "cannot open HDF5 file (truncated or corrupt?)");
  return Handle(id, H5Fclose);
}

bool Exists(hid_t file, const std::string& name) {
  Init();
  Lock lock(Mutex());
  std::size_t pos = 0;
  while (pos < name.size()) {
    std::size_t next = name.find('/', pos + 1);
    if (next == std::string::npos) next = name.size();
    const std::string prefix = name.substr(0, next);
    if (prefix != "/" && !prefix.empty()) {
      const htri_t e = H5Lexists(file, prefix.c_str(), H5P_DEFAULT);
      if (e <= 0) {
        H5Eclear2(H5E_DEFAULT);
        return false;
      }
    }
    pos = next;
  }
  return true;
}

Handle OpenDataset(hid_t file, const std::string& file_path, const std::string& name, std::size_t chunk_cache_bytes) {
  Init();
  Lock lock(Mutex());
  if (!Exists(file, name)) TSB_THROW(DataError, "{}: missing dataset '{}'", file_path, name);
  H5O_info_t info;
  if (H5Oget_info_by_name(file, name.c_str(), &info, H5P_DEFAULT) < 0) Fail(file_path, fmt::format("cannot inspect '{}'", name));
  if (info.type != H5O_TYPE_DATASET) TSB_THROW(DataError, "{}: '{}' is not a dataset", file_path, name);
  Handle dapl;
  hid_t dapl_id = H5P_DEFAULT;
  if (chunk_cache_bytes > 0) {
    dapl = Handle(H5Pcreate(H5P_DATASET_ACCESS), H5Pclose);
    H5Pset_chunk_cache(dapl.get(), 521, chunk_cache_bytes, 1.0);
    dapl_id = dapl.get();
  }
  const hid_t id = H5Dopen2(file, name.c_str(), dapl_id);
  if (id < 0) Fail(file_path, fmt::format("cannot open dataset '{}' (corrupt file?)", name));
  Handle d(id, H5Dclose);
  // HDF5 materialises a whole chunk to read one element of it: an absurd chunk size (a corrupt
  // layout message) would mean gigabytes of allocation per read.
  const std::vector<hsize_t> chunk = ChunkDims(d.get(), file_path, name);
  if (!chunk.empty()) {
    Handle type(H5Dget_type(d.get()), H5Tclose);
    const double bytes = std::accumulate(chunk.begin(), chunk.end(), 1.0, std::multiplies<double>()) *
                         static_cast<double>(type.valid() ? H5Tget_size(type.get()) : 1);
    if (bytes > static_cast<double>(kMaxChunkBytes)) {
      TSB_THROW(DataError, "{}: dataset '{}' has chunks of {:.0f} bytes (corrupt file? chunks above {} MiB are not supported)",
                file_path, name, bytes, kMaxChunkBytes >> 20);
    }
  }
  return d;
}

Dtype QueryDtype(hid_t dset, const std::string& file_path, const std::string& name) {
  Lock lock(Mutex());
  Handle type(H5Dget_type(dset), H5Tclose);
  if (!type.valid()) Fail(file_path, fmt::format("cannot read the type of '{}'", name));
  const H5T_class_t cls = H5Tget_class(type.get());
  const std::size_t size = H5Tget_size(type.get());
  if (cls == H5T_INTEGER) {
    const bool is_signed = H5Tget_sign(type.get()) == H5T_SGN_2;
    switch (size) {
      case 1: return is_signed ? Dtype::kI8 : Dtype::kU8;
      case 2: return is_signed ? Dtype::kI16 : Dtype::kU16;
      case 4: return is_signed ? Dtype::kI32 : Dtype::kU32;
      case 8: return is_signed ? Dtype::kI64 : Dtype::kU64;
      default: break;
    }
  } else if (cls == H5T_FLOAT) {
    if (size == 4) return Dtype::kF32;
    if (size == 8) return Dtype::kF64;
  }
  TSB_THROW(DataError, "{}: dataset '{}' has unsupported dtype {} (expected a plain integer or float)", file_path, name,
            DescribeType(type.get()));
}

std::vector<hsize_t> Dims(hid_t dset, const std::string& file_path, const std::string& name) {
  Lock lock(Mutex());
  Handle space(H5Dget_space(dset), H5Sclose);
  if (!space.valid()) Fail(file_path, fmt::format("cannot read the shape of '{}'", name));
  const int rank = H5Sget_simple_extent_ndims(space.get());
  if (rank < 0) Fail(file_path, fmt::format("cannot read the shape of '{}'", name));
  std::vector<hsize_t> dims(static_cast<std::size_t>(rank));
  if (rank > 0) H5Sget_simple_extent_dims(space.get(), dims.data(), nullptr);
  return dims;
}

std::vector<hsize_t> ChunkDims(hid_t dset, const std::string& file_path, const std::string& name) {
  Lock lock(Mutex());
  Handle dcpl(H5Dget_create_plist(dset), H5Pclose);
  if (!dcpl.valid()) Fail(file_path, fmt::format("cannot read the creation properties of '{}'", name));
  if (H5Pget_layout(dcpl.get()) != H5D_CHUNKED) return {};
  const int rank = H5Pget_chunk(dcpl.get(), 0, nullptr);
  if (rank <= 0) return {};
  std::vector<hsize_t> dims(static_cast<std::size_t>(rank));
  H5Pget_chunk(dcpl.get(), rank, dims.data());
  return dims;
}

void CheckChunksComplete(hid_t dset, const std::string& file_path, const std::string& name) {
  Lock lock(Mutex());
  const std::vector<hsize_t> chunk = ChunkDims(dset, file_path, name);
  if (chunk.empty()) return;
  const std::vector<hsize_t> dims = Dims(dset, file_path, name);
  if (dims.size() != chunk.size()) return;
  hsize_t expected = 1;
  for (std::size_t i = 0; i < dims.size(); ++i) expected *= (dims[i] + chunk[i] - 1) / std::max<hsize_t>(1, chunk[i]);
  hsize_t stored = 0;
  Handle space(H5Dget_space(dset), H5Sclose);
  if (!space.valid() || H5Dget_num_chunks(dset, space.get(), &stored) < 0) {
    Fail(file_path, fmt::format("cannot index the chunks of '{}'", name));
  }
  if (stored < expected) {
    TSB_THROW(DataError, "{}: dataset '{}' has {} of its {} chunks stored (incomplete or corrupt file)", file_path, name,
              stored, expected);
  }
}

bool FilterAvailable(int id) {
  Init();
  Lock lock(Mutex());
  const htri_t a = H5Zfilter_avail(static_cast<H5Z_filter_t>(id));
  if (a < 0) H5Eclear2(H5E_DEFAULT);
  return a > 0;
}

std::string BloscMissingMessage(const std::string& file_path, const std::string& name) {
  return fmt::format(
      "{}: dataset '{}' needs the HDF5 Blosc filter (id 32001, used by DSEC with zstd), which is not available; "
      "install Debian package hdf5-filter-plugin-blosc-serial (or set HDF5_PLUGIN_PATH to a directory holding "
      "libH5Zblosc.so)",
      file_path, name);
}

void CheckFilters(hid_t dset, const std::string& file_path, const std::string& name) {
  Lock lock(Mutex());
  Handle dcpl(H5Dget_create_plist(dset), H5Pclose);
  if (!dcpl.valid()) Fail(file_path, fmt::format("cannot read the creation properties of '{}'", name));
  const int n = H5Pget_nfilters(dcpl.get());
  for (int i = 0; i < n; ++i) {
    unsigned flags = 0;
    std::size_t n_cd = 0;
    char fname[128] = {0};
    unsigned config = 0;
    const H5Z_filter_t id =
        H5Pget_filter2(dcpl.get(), static_cast<unsigned>(i), &flags, &n_cd, nullptr, sizeof(fname), fname, &config);
    if (id < 0) Fail(file_path, fmt::format("cannot read the filter pipeline of '{}'", name));
    if (FilterAvailable(id)) continue;
    if (id == kBloscFilterId) TSB_THROW(DataError, "{}", BloscMissingMessage(file_path, name));
    TSB_THROW(DataError, "{}: dataset '{}' needs HDF5 filter {} ('{}'), which is not available (install its plugin)",
              file_path, name, id, fname);
  }
}

void ReadSlab(hid_t dset, hid_t mem_type, const std::vector<hsize_t>& start, const std::vector<hsize_t>& count,
              void* buf, const std::string& file_path, const std::string& name) {
  Lock lock(Mutex());
  const hsize_t total = std::accumulate(count.begin(), count.end(), hsize_t{1}, std::multiplies<hsize_t>());
  if (total == 0) return;
  Handle fspace(H5Dget_space(dset), H5Sclose);
  if (!fspace.valid() ||
      H5Sselect_hyperslab(fspace.get(), H5S_SELECT_SET, start.data(), nullptr, count.data(), nullptr) < 0) {
    Fail(file_path, fmt::format("cannot select rows of '{}'", name));
  }
  Handle mspace(H5Screate_simple(static_cast<int>(count.size()), count.data(), nullptr), H5Sclose);
  if (H5Dread(dset, mem_type, mspace.get(), fspace.get(), H5P_DEFAULT, buf) < 0) {
    Fail(file_path, fmt::format("cannot read '{}' at element {} (truncated or corrupt file?)", name,
                                start.empty() ? 0 : start[0]));
  }
}

void ReadAll(hid_t dset, hid_t mem_type, void* buf, const std::string& file_path, const std::string& name) {
  Lock lock(Mutex());
  if (H5Dread(dset, mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, buf) < 0) {
    Fail(file_path, fmt::format("cannot read '{}' (truncated or corrupt file?)", name));
  }
}

int64_t ReadInt64Scalar(hid_t file, const std::string& file_path, const std::string& name) {
  Lock lock(Mutex());
  Handle d = OpenDataset(file, file_path, name);
  const Dtype t = QueryDtype(d.get(), file_path, name);
  if (!IsInteger(t)) TSB_THROW(DataError, "{}: dataset '{}' has dtype {}, expected an integer", file_path, name, DtypeName(t));
  const std::vector<hsize_t> dims = Dims(d.get(), file_path, name);
  const bool one = dims.empty() || (dims.size() == 1 && dims[0] == 1);
  if (!one) {
    TSB_THROW(DataError, "{}: dataset '{}' must be a scalar (or shape (1,)), got rank {} with {} elements", file_path,
              name, dims.size(), dims.empty() ? 1 : dims[0]);
  }
  int64_t v = 0;
  ReadAll(d.get(), H5T_NATIVE_INT64, &v, file_path, name);
  return v;
}

Handle CreateFile(const std::string& path) {
  Init();
  Lock lock(Mutex());
  // File format of HDF5 1.10 (h5py and every HDF5 since 2016 read it): a chunked dataset with one
  // unlimited dimension then indexes its chunks with an extensible array. With the 1.8 format's
  // version-1 B-tree, HDF5's heap grew with the number of chunks written (~0.5 MB per simulated
  // second of a DSEC twin, freed only when the file closed); test H5Append.HeapDoesNotGrowWithTheChunkCount.
  Handle fapl(H5Pcreate(H5P_FILE_ACCESS), H5Pclose);
  if (!fapl.valid() || H5Pset_libver_bounds(fapl.get(), H5F_LIBVER_V110, H5F_LIBVER_LATEST) < 0) {
    Fail(path, "cannot set the file format bounds");
  }
  const hid_t id = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, fapl.get());
  if (id < 0) {
    const std::string stack = TakeErrorStack();
    TSB_THROW(IoError, "{}: cannot create HDF5 file (HDF5: {})", path, stack);
  }
  return Handle(id, H5Fclose);
}

void MakeGroups(hid_t file, const std::string& file_path, const std::string& group_path) {
  Lock lock(Mutex());
  std::size_t pos = 0;
  while (pos < group_path.size()) {
    std::size_t next = group_path.find('/', pos + 1);
    if (next == std::string::npos) next = group_path.size();
    const std::string prefix = group_path.substr(0, next);
    pos = next;
    if (prefix.empty() || prefix == "/") continue;
    if (H5Lexists(file, prefix.c_str(), H5P_DEFAULT) > 0) continue;
    H5Eclear2(H5E_DEFAULT);
    Handle g(H5Gcreate2(file, prefix.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Gclose);
    if (!g.valid()) Fail(file_path, fmt::format("cannot create group '{}'", prefix));
  }
}

AppendableDataset::AppendableDataset(hid_t file, const std::string& file_path, const std::string& name,
                                     hid_t file_type, hid_t mem_type, const std::vector<hsize_t>& row_dims,
                                     hsize_t chunk_rows, const Compression& compression)
    : mem_type_(mem_type), row_dims_(row_dims), chunk_rows_(std::max<hsize_t>(1, chunk_rows)), file_path_(file_path),
      name_(name) {
  Lock lock(Mutex());
  row_bytes_ = H5Tget_size(mem_type);
  for (hsize_t d : row_dims) row_bytes_ *= d;
  const std::size_t slash = name.rfind('/');
  if (slash != std::string::npos && slash > 0) MakeGroups(file, file_path, name.substr(0, slash));
  std::vector<hsize_t> dims{0}, maxdims{H5S_UNLIMITED}, chunk{chunk_rows_};
  for (hsize_t d : row_dims) {
    dims.push_back(d);
    maxdims.push_back(d);
    chunk.push_back(d);
  }
  Handle space(H5Screate_simple(static_cast<int>(dims.size()), dims.data(), maxdims.data()), H5Sclose);
  Handle dcpl(H5Pcreate(H5P_DATASET_CREATE), H5Pclose);
  if (H5Pset_chunk(dcpl.get(), static_cast<int>(chunk.size()), chunk.data()) < 0) {
    Fail(file_path, fmt::format("cannot set chunking of '{}'", name));
  }
  if (compression.blosc_zstd) {
    if (!FilterAvailable(kBloscFilterId)) TSB_THROW(IoError, "{}", BloscMissingMessage(file_path, name));
    // cd_values as DSEC's writer (hdf5plugin.Blosc(cname='zstd', clevel, shuffle=BYTE)): the first
    // four are filled by the filter's set_local (filter version, blosc version, typesize, chunk bytes).
    const unsigned cd[7] = {0, 0, 0, 0, static_cast<unsigned>(compression.clevel), 1, 5};
    if (H5Pset_filter(dcpl.get(), kBloscFilterId, H5Z_FLAG_OPTIONAL, 7, cd) < 0) {
      Fail(file_path, fmt::format("cannot set the Blosc filter on '{}'", name));
    }
  }
  dset_ = Handle(H5Dcreate2(file, name.c_str(), file_type, space.get(), H5P_DEFAULT, dcpl.get(), H5P_DEFAULT), H5Dclose);
  if (!dset_.valid()) Fail(file_path, fmt::format("cannot create dataset '{}'", name));
}

void AppendableDataset::Append(const void* data, hsize_t rows) {
  if (rows == 0) return;
  const auto* src = static_cast<const unsigned char*>(data);
  Lock lock(Mutex());
  if (staged_rows_ > 0) {
    const hsize_t take = std::min(rows, chunk_rows_ - staged_rows_);
    staged_.insert(staged_.end(), src, src + take * row_bytes_);
    staged_rows_ += take;
    src += take * row_bytes_;
    rows -= take;
    if (staged_rows_ < chunk_rows_) return;
    Write(staged_.data(), staged_rows_);
    staged_.clear();
    staged_rows_ = 0;
  }
  const hsize_t whole = rows / chunk_rows_ * chunk_rows_;
  if (whole > 0) Write(src, whole);
  src += whole * row_bytes_;
  rows -= whole;
  staged_.assign(src, src + rows * row_bytes_);
  staged_rows_ = rows;
}

void AppendableDataset::Close() {
  Lock lock(Mutex());
  if (dset_.valid() && staged_rows_ > 0) {
    Write(staged_.data(), staged_rows_);
    staged_.clear();
    staged_rows_ = 0;
  }
  dset_.Reset();
}

void AppendableDataset::Write(const unsigned char* data, hsize_t rows) {
  std::vector<hsize_t> new_dims{rows_ + rows}, start{rows_}, count{rows};
  for (hsize_t d : row_dims_) {
    new_dims.push_back(d);
    start.push_back(0);
    count.push_back(d);
  }
  if (H5Dset_extent(dset_.get(), new_dims.data()) < 0) Fail(file_path_, fmt::format("cannot extend '{}'", name_));
  Handle fspace(H5Dget_space(dset_.get()), H5Sclose);
  H5Sselect_hyperslab(fspace.get(), H5S_SELECT_SET, start.data(), nullptr, count.data(), nullptr);
  Handle mspace(H5Screate_simple(static_cast<int>(count.size()), count.data(), nullptr), H5Sclose);
  if (H5Dwrite(dset_.get(), mem_type_, mspace.get(), fspace.get(), H5P_DEFAULT, data) < 0) {
    const std::string stack = TakeErrorStack();
    TSB_THROW(IoError, "{}: cannot write '{}' (disk full?) (HDF5: {})", file_path_, name_, stack);
  }
  rows_ += rows;
}

void WriteArray(hid_t file, const std::string& file_path, const std::string& name, hid_t file_type, hid_t mem_type,
                const std::vector<hsize_t>& dims, const void* data) {
  Lock lock(Mutex());
  const std::size_t slash = name.rfind('/');
  if (slash != std::string::npos && slash > 0) MakeGroups(file, file_path, name.substr(0, slash));
  Handle space(dims.empty() ? H5Screate(H5S_SCALAR) : H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr),
               H5Sclose);
  Handle d(H5Dcreate2(file, name.c_str(), file_type, space.get(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Dclose);
  if (!d.valid()) Fail(file_path, fmt::format("cannot create dataset '{}'", name));
  const hsize_t total = std::accumulate(dims.begin(), dims.end(), hsize_t{1}, std::multiplies<hsize_t>());
  if (total > 0 && H5Dwrite(d.get(), mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data) < 0) {
    const std::string stack = TakeErrorStack();
    TSB_THROW(IoError, "{}: cannot write '{}' (HDF5: {})", file_path, name, stack);
  }
}

void WriteInt64Scalar(hid_t file, const std::string& file_path, const std::string& name, int64_t value) {
  WriteArray(file, file_path, name, H5T_STD_I64LE, H5T_NATIVE_INT64, {}, &value);
}

}  // namespace the_sean::h5
