#pragma once
/// \file
/// Internal HDF5 helpers of the dataset readers/writers (not a public header).
///
/// - The library's automatic error printing is switched off once (H5Eset_auto); a failed call's
///   error stack is folded into one line ("<file>: <what> (HDF5: <innermost message>)") and
///   thrown as DataError.
/// - Debian's libhdf5 is built without thread safety: every call made through these helpers holds
///   one process-wide recursive mutex (Lock), so readers/writers may live on different threads.
/// - Stored dtypes are queried (class, size, sign) and mapped to the native type of the same
///   kind; readers convert from that, never assuming the on-disk type.

#include <hdf5.h>

#include <cstdint>
#include <mutex>
#include <string>
#include <vector>

namespace the_sean::h5 {

/// Process-wide lock for all HDF5 calls.
std::recursive_mutex& Mutex();
using Lock = std::lock_guard<std::recursive_mutex>;

/// H5open + automatic error printing off (idempotent). Called by every helper below.
void Init();

/// One-line summary of the current HDF5 error stack (innermost description first), then clears it.
std::string TakeErrorStack();
/// Throws DataError "<file>: <what> (HDF5: <stack>)".
[[noreturn]] void Fail(const std::string& file, const std::string& what);

/// Move-only owner of an hid_t with its close function.
class Handle {
 public:
  using CloseFn = herr_t (*)(hid_t);
  Handle() = default;
  Handle(hid_t id, CloseFn close) : id_(id), close_(close) {}
  Handle(Handle&& o) noexcept : id_(o.id_), close_(o.close_) { o.id_ = H5I_INVALID_HID; }
  Handle& operator=(Handle&& o) noexcept;
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  ~Handle() { Reset(); }
  hid_t get() const { return id_; }
  bool valid() const { return id_ >= 0; }
  /// Closes now; returns false if the close failed (e.g. a write-back failure on a file).
  bool Reset();

 private:
  hid_t id_ = H5I_INVALID_HID;
  CloseFn close_ = nullptr;
};

enum class Dtype { kU8, kU16, kU32, kU64, kI8, kI16, kI32, kI64, kF32, kF64 };
const char* DtypeName(Dtype d);
/// Native memory type with the same class, size and sign.
hid_t NativeType(Dtype d);
bool IsInteger(Dtype d);
std::size_t DtypeSize(Dtype d);

/// Opens an existing HDF5 file read-only. IoError if it does not exist, DataError if it is not a
/// readable HDF5 file (names the file; truncation/corruption from HDF5's stack).
Handle OpenFile(const std::string& path);
/// True if every component of `name` ("/events/x") exists as a link.
bool Exists(hid_t file, const std::string& name);
/// Opens a dataset; DataError "missing dataset" if absent, or not a dataset.
/// `chunk_cache_bytes` > 0 sets the raw-data chunk cache of this dataset.
Handle OpenDataset(hid_t file, const std::string& file_path, const std::string& name,
                   std::size_t chunk_cache_bytes = 0);
/// Stored dtype; DataError naming file and dataset for anything that is not a plain
/// integer/float of 1..8 bytes (strings, compounds, enums, ...).
Dtype QueryDtype(hid_t dset, const std::string& file_path, const std::string& name);
/// Dimensions (rank = size()).
std::vector<hsize_t> Dims(hid_t dset, const std::string& file_path, const std::string& name);
/// Chunk dimensions, empty if not chunked.
std::vector<hsize_t> ChunkDims(hid_t dset, const std::string& file_path, const std::string& name);
/// For a chunked dataset: DataError unless every chunk covering its extent is stored (a missing
/// chunk would silently read as fill values: an incomplete or corrupt file).
void CheckChunksComplete(hid_t dset, const std::string& file_path, const std::string& name);
/// Throws DataError if a filter of the dataset's pipeline cannot be loaded; for Blosc (32001)
/// the message names the Debian package hdf5-filter-plugin-blosc-serial.
void CheckFilters(hid_t dset, const std::string& file_path, const std::string& name);
/// Whether HDF5 can load filter `id` now (H5Zfilter_avail, which tries the plugin path).
bool FilterAvailable(int id);
/// The one-line message for a missing Blosc plugin (used by readers and the DSEC writer).
std::string BloscMissingMessage(const std::string& file_path, const std::string& name);

/// Reads the hyperslab start/count (rank = start.size()) into `buf` as `mem_type`.
void ReadSlab(hid_t dset, hid_t mem_type, const std::vector<hsize_t>& start, const std::vector<hsize_t>& count,
              void* buf, const std::string& file_path, const std::string& name);
/// Reads a whole dataset of `n_expected` elements as `mem_type`.
void ReadAll(hid_t dset, hid_t mem_type, void* buf, const std::string& file_path, const std::string& name);
/// Reads a scalar or one-element integer dataset as int64 (range-checked by HDF5 conversion of
/// any stored integer type).
int64_t ReadInt64Scalar(hid_t file, const std::string& file_path, const std::string& name);

// ---- writing ------------------------------------------------------------------------------

/// Creates (truncates) a file. IoError if that fails.
Handle CreateFile(const std::string& path);
/// Creates the groups of `path` ("davis/left") that do not exist.
void MakeGroups(hid_t file, const std::string& file_path, const std::string& group_path);

/// Filter choice for chunked datasets written by us.
struct Compression {
  bool blosc_zstd = false;  ///< HDF5 filter 32001 with cd_values {0,0,0,0,clevel,1 (shuffle),5 (zstd)}
  int clevel = 5;
};

/// A dataset extended along dimension 0 as rows are appended (maxdims[0] unlimited).
///
/// Only whole chunks reach HDF5 before Close(): the rows after the last chunk boundary are staged
/// here (< chunk_rows), so HDF5 never has to complete a chunk it already holds (BM_Write of the
/// MVSEC layout: 90 -> 78 ms per 1 M events).
class AppendableDataset {
 public:
  AppendableDataset() = default;
  /// `row_dims` are the trailing dimensions (empty for 1-D), `chunk_rows` the chunk length.
  AppendableDataset(hid_t file, const std::string& file_path, const std::string& name, hid_t file_type,
                    hid_t mem_type, const std::vector<hsize_t>& row_dims, hsize_t chunk_rows,
                    const Compression& compression);
  /// Appends `rows` rows from `data` (mem_type elements, row-major).
  void Append(const void* data, hsize_t rows);
  /// Rows appended (written or staged).
  hsize_t rows() const { return rows_ + staged_rows_; }
  /// Writes the staged rows (the last, partial chunk) and closes the dataset. IoError on failure.
  void Close();

 private:
  void Write(const unsigned char* data, hsize_t rows);  // extends the dataset by `rows` and writes them

  Handle dset_;
  hid_t mem_type_ = H5I_INVALID_HID;
  std::vector<hsize_t> row_dims_;
  hsize_t rows_ = 0;           // rows handed to HDF5
  hsize_t chunk_rows_ = 1;
  std::size_t row_bytes_ = 0;  // bytes of one row in mem_type
  std::vector<unsigned char> staged_;
  hsize_t staged_rows_ = 0;
  std::string file_path_, name_;
};

/// Writes a whole fixed-size dataset (contiguous, uncompressed).
void WriteArray(hid_t file, const std::string& file_path, const std::string& name, hid_t file_type, hid_t mem_type,
                const std::vector<hsize_t>& dims, const void* data);
/// Writes a scalar int64 dataset.
void WriteInt64Scalar(hid_t file, const std::string& file_path, const std::string& name, int64_t value);

}  // namespace the_sean::h5
