#include "io/bundle_h5.hpp"

#include <hdf5.h>

#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <string_view>
#include <filesystem>
#include <mutex>
#include <new>
#include <utility>
#include <vector>

#include "core/hash.hpp"
#include "io/atomic_file.hpp"

namespace shz::io {
namespace {

constexpr const char* kChecksumAttr = "checksum";

// Serialises all HDF5 use here: a distribution's libhdf5 may be built
// without thread safety, and the error-stack setting is per thread in builds
// that have it.
std::mutex& h5_mutex() {
  static std::mutex m;
  return m;
}

// Owns an hid_t and closes it with the matching H5?close.
class Handle {
 public:
  using Closer = herr_t (*)(hid_t);
  Handle() = default;
  Handle(hid_t id, Closer c) : id_(id), close_(c) {}
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  Handle(Handle&& o) noexcept : id_(std::exchange(o.id_, H5I_INVALID_HID)), close_(o.close_) {}
  ~Handle() { reset(); }
  hid_t get() const { return id_; }
  bool valid() const { return id_ >= 0; }
  // Closes now, reporting failure (H5Fclose is where buffered data hits disk).
  herr_t close() {
    herr_t r = 0;
    if (id_ >= 0 && close_) r = close_(id_);
    id_ = H5I_INVALID_HID;
    return r;
  }
  void reset() { (void)close(); }

 private:
  hid_t id_ = H5I_INVALID_HID;
  Closer close_ = nullptr;
};

// The most specific entry of HDF5's error stack (what the failing call
// reported, e.g. "truncated file: eof = ..."), or "" if the stack is empty.
herr_t innermost_error(unsigned n, const H5E_error2_t* e, void* data) {
  if (n == 0 && e && e->desc) *static_cast<std::string*>(data) = e->desc;
  return 0;
}
std::string h5_error_detail() {
  std::string s;
  H5Ewalk2(H5E_DEFAULT, H5E_WALK_UPWARD, innermost_error, &s);
  return s;
}

// Reading and writing share the HDF5 plumbing but fail differently: a write
// failure is an I/O error, a read failure means the file cannot be trusted.
template <class Err>
struct Checker {
  std::string path;
  [[noreturn]] void fail(const std::string& why) const {
    const std::string detail = h5_error_detail();
    throw Err("HDF5 bundle '" + path + "': " + why + (detail.empty() ? "" : " (HDF5: " + detail + ")"));
  }
  hid_t operator()(hid_t id, const std::string& what) const {
    if (id < 0) fail(what + " failed");
    return id;
  }
};

struct EntryRef {
  std::string name;
  char kind;
  const void* data;
  std::size_t count, elem_size;
};

std::vector<EntryRef> sorted_entries(const DataBundle& b) {
  std::vector<EntryRef> es;
  for (const auto& [k, v] : b.f64) es.push_back({k, 'd', v.data(), v.size(), sizeof(double)});
  for (const auto& [k, v] : b.i64) es.push_back({k, 'i', v.data(), v.size(), sizeof(std::int64_t)});
  for (const auto& [k, v] : b.u8) es.push_back({k, 'u', v.data(), v.size(), 1});
  std::sort(es.begin(), es.end(), [](const EntryRef& a, const EntryRef& b) {
    return a.name < b.name;
  });
  return es;
}

void validate_name(const std::string& name, const Checker<std::runtime_error>& ck) {
  if (name.empty()) ck.fail("empty entry name");
  std::size_t start = 0;
  while (true) {
    const auto slash = name.find('/', start);
    const std::string comp = name.substr(start, slash == std::string::npos ? std::string::npos
                                                                           : slash - start);
    if (comp.empty() || comp == "." || comp == "..")
      ck.fail("invalid entry name '" + name + "' (empty, '.' or '..' component)");
    if (slash == std::string::npos) break;
    start = slash + 1;
  }
}

hid_t string_type(std::size_t len) {
  hid_t t = H5Tcopy(H5T_C_S1);
  if (t < 0) return t;
  // NULLPAD with the exact length: values round-trip byte for byte (HDF5
  // fixed strings cannot be 0 bytes long, so "" is stored as one NUL).
  if (H5Tset_size(t, std::max<std::size_t>(len, 1)) < 0 || H5Tset_strpad(t, H5T_STR_NULLPAD) < 0 ||
      H5Tset_cset(t, H5T_CSET_UTF8) < 0) {
    H5Tclose(t);
    return H5I_INVALID_HID;
  }
  return t;
}

void write_string_attr(hid_t obj, const std::string& key, const std::string& value,
                       const Checker<std::runtime_error>& ck) {
  Handle type(ck(string_type(value.size()), "string type for attribute '" + key + "'"), H5Tclose);
  Handle space(ck(H5Screate(H5S_SCALAR), "dataspace"), H5Sclose);
  Handle attr(ck(H5Acreate2(obj, key.c_str(), type.get(), space.get(), H5P_DEFAULT, H5P_DEFAULT),
                 "creating attribute '" + key + "'"),
              H5Aclose);
  std::string buf = value.empty() ? std::string(1, '\0') : value;
  if (H5Awrite(attr.get(), type.get(), buf.data()) < 0) ck.fail("writing attribute '" + key + "'");
}

// The buffer of a file HDF5 builds in memory (the core driver without a
// backing store), taken over when the file is closed: only then does it hold
// the final image. (H5Fget_file_image on the open file gives, for the 1.8
// format in HDF5 1.10, a superblock whose checksum no longer matches.)
struct MemoryImage {
  void* buffer = nullptr;  // the closed file's image, owned
  std::size_t allocated = 0;
  MemoryImage() = default;
  MemoryImage(const MemoryImage&) = delete;
  MemoryImage& operator=(const MemoryImage&) = delete;
  ~MemoryImage() { std::free(buffer); }
};

void* image_malloc(std::size_t n, H5FD_file_image_op_t, void* u) {
  static_cast<MemoryImage*>(u)->allocated = n;
  return std::malloc(n);
}
void* image_memcpy(void* dst, const void* src, std::size_t n, H5FD_file_image_op_t, void*) {
  return std::memcpy(dst, src, n);
}
void* image_realloc(void* p, std::size_t n, H5FD_file_image_op_t, void* u) {
  void* q = std::realloc(p, n);
  if (q) static_cast<MemoryImage*>(u)->allocated = n;
  return q;
}
// H5Fcreate first opens the name without truncating, to compare it with the
// files already open: that probe's buffer is closed first, the file's last.
herr_t image_free(void* p, H5FD_file_image_op_t op, void* u) {
  auto* img = static_cast<MemoryImage*>(u);
  if (op == H5FD_FILE_IMAGE_OP_FILE_CLOSE && p) std::swap(p, img->buffer);
  std::free(p);
  return 0;
}
void* image_udata_copy(void* u) { return u; }
herr_t image_udata_free(void*) { return 0; }

// The file's length: the end-of-file address of its version 2 superblock
// (HDF5 file format spec, "Superblock"; the 1.8 format always writes that
// version). The driver's buffer is longer, by up to one growth step.
std::size_t image_length(const MemoryImage& img, const Checker<std::runtime_error>& ck) {
  const auto* b = static_cast<const unsigned char*>(img.buffer);
  static const unsigned char sig[8] = {0x89, 'H', 'D', 'F', '\r', '\n', 0x1a, '\n'};
  constexpr std::size_t kOffsets = 8, kEofAt = 12 + 2 * kOffsets;
  if (!b || img.allocated < kEofAt + kOffsets || std::memcmp(b, sig, 8) != 0 || (b[8] != 2 && b[8] != 3) ||
      b[9] != kOffsets)
    ck.fail("the file built in memory has no version 2 superblock");
  std::uint64_t eof = 0;
  for (std::size_t i = 0; i < kOffsets; ++i) eof |= std::uint64_t(b[kEofAt + i]) << (8 * i);
  if (eof == 0 || eof > img.allocated) ck.fail("the file built in memory has a bad end-of-file address");
  return static_cast<std::size_t>(eof);
}

// `image`: the file is built in memory, in steps of `core_bytes`.
Handle make_fapl(bool for_write, MemoryImage* image = nullptr, std::size_t core_bytes = 0) {
  Handle fapl(H5Pcreate(H5P_FILE_ACCESS), H5Pclose);
  if (!fapl.valid()) return fapl;
  if (image) {
    H5FD_file_image_callbacks_t cb = {image_malloc, image_memcpy,     image_realloc, image_free,
                                      image_udata_copy, image_udata_free, image};
    if (H5Pset_fapl_core(fapl.get(), core_bytes, 0) < 0 || H5Pset_file_image_callbacks(fapl.get(), &cb) < 0)
      return Handle();
  }
  // STRONG: closing the file closes everything in it, so nothing can keep
  // the temp file open past the rename.
  H5Pset_fclose_degree(fapl.get(), H5F_CLOSE_STRONG);
  // The 1.8 format checksums its metadata, so damage there is detected by
  // HDF5 itself; h5py and any HDF5 >= 1.8 read it.
  if (for_write) H5Pset_libver_bounds(fapl.get(), H5F_LIBVER_V18, H5F_LIBVER_V18);
#if H5_VERSION_GE(1, 10, 7)
  // Files are private to one writer (temp name + rename), so HDF5's own
  // locking adds nothing but failures on filesystems without flock (NFS).
  H5Pset_file_locking(fapl.get(), false, true);
#endif
  return fapl;
}

// Builds the file in memory, into `img`. HDF5 never writes to disk here: a
// failed H5Fclose on a full disk left the library with a file it crashed on
// at exit, and its errors did not carry the OS reason. The bytes go to disk
// through write_file_atomic, which checks every call.
void image_unlocked(const std::string& path, const DataBundle& b, MemoryImage& img) {
  H5Eclear2(H5E_DEFAULT);
  const Checker<std::runtime_error> ck{path};
  const auto entries = sorted_entries(b);
  for (std::size_t i = 0; i < entries.size(); ++i) {
    validate_name(entries[i].name, ck);
    if (i > 0 && entries[i].name == entries[i - 1].name)
      ck.fail("entry name '" + entries[i].name + "' is used by two kinds of array");
  }
  // In sorted order, "a/b" follows "a" (possibly with other names between),
  // so check every later name that begins with "a/".
  for (std::size_t i = 0; i < entries.size(); ++i) {
    const std::string& a = entries[i].name;
    const std::string prefix = a + "/";
    for (std::size_t j = i + 1; j < entries.size() && entries[j].name.starts_with(a); ++j)
      if (entries[j].name.starts_with(prefix))
        ck.fail("entry '" + a + "' is also a group of '" + entries[j].name + "'");
  }
  if (b.attrs.count(kChecksumAttr)) ck.fail("attribute key 'checksum' is reserved");
  for (const auto& [k, v] : b.attrs)
    if (k.empty()) ck.fail("empty attribute key");

  std::size_t data_bytes = 0;
  for (const auto& e : entries) data_bytes += e.count * e.elem_size;
  // Room for the data plus the metadata, so the image rarely grows.
  Handle fapl = make_fapl(true, &img, data_bytes + data_bytes / 16 + (std::size_t(64) << 10));
  ck(fapl.get(), "file access properties");
  // A name no file has, so that the probe above does not read an old one.
  const std::string mem_name = path + ".in-memory";
  Handle file(ck(H5Fcreate(mem_name.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, fapl.get()), "creating the file in memory"),
              H5Fclose);
  Handle lcpl(ck(H5Pcreate(H5P_LINK_CREATE), "link properties"), H5Pclose);
  if (H5Pset_create_intermediate_group(lcpl.get(), 1) < 0) ck.fail("link properties");

  for (const auto& e : entries) {
    hid_t ftype = e.kind == 'd' ? H5T_IEEE_F64LE : e.kind == 'i' ? H5T_STD_I64LE : H5T_STD_U8LE;
    hid_t mtype = e.kind == 'd' ? H5T_NATIVE_DOUBLE : e.kind == 'i' ? H5T_NATIVE_INT64 : H5T_NATIVE_UINT8;
    const hsize_t dims[1] = {static_cast<hsize_t>(e.count)};
    Handle space(ck(H5Screate_simple(1, dims, nullptr), "dataspace for '" + e.name + "'"), H5Sclose);
    Handle dset(ck(H5Dcreate2(file.get(), e.name.c_str(), ftype, space.get(), lcpl.get(),
                              H5P_DEFAULT, H5P_DEFAULT),
                   "creating dataset '" + e.name + "'"),
                H5Dclose);
    if (e.count > 0 &&
        H5Dwrite(dset.get(), mtype, H5S_ALL, H5S_ALL, H5P_DEFAULT, e.data) < 0)
      ck.fail("writing dataset '" + e.name + "'");
  }
  Handle root(ck(H5Gopen2(file.get(), "/", H5P_DEFAULT), "opening root group"), H5Gclose);
  for (const auto& [k, v] : b.attrs) write_string_attr(root.get(), k, v, ck);
  write_string_attr(root.get(), kChecksumAttr, bundle_checksum(b), ck);
  root.reset();
  if (file.close() < 0) ck.fail("closing the file in memory");
}

// ----------------------------------------------------------------- reading

struct ReadState {
  DataBundle* out;
  std::uintmax_t file_size;
  std::string error;  // set by the visitor; HDF5 callbacks must not throw
};

template <class T>
void read_dataset(hid_t dset, hid_t mtype, hsize_t n, std::vector<T>& out) {
  out.resize(n);
  if (n > 0 && H5Dread(dset, mtype, H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data()) < 0)
    throw BundleCorrupt("reading data failed");
}

void read_one(hid_t file, const char* name, ReadState& st) {
  Handle obj(H5Oopen(file, name, H5P_DEFAULT), H5Oclose);
  if (!obj.valid()) throw BundleCorrupt("cannot open object");
  const H5I_type_t it = H5Iget_type(obj.get());
  if (it == H5I_GROUP) return;
  if (it != H5I_DATASET) throw BundleCorrupt("not a dataset or group");
  const hid_t dset = obj.get();
  Handle space(H5Dget_space(dset), H5Sclose);
  if (!space.valid()) throw BundleCorrupt("cannot read dataspace");
  if (H5Sget_simple_extent_type(space.get()) != H5S_SIMPLE ||
      H5Sget_simple_extent_ndims(space.get()) != 1)
    throw BundleCorrupt("not a 1-D dataset");
  hsize_t dims[1] = {0};
  if (H5Sget_simple_extent_dims(space.get(), dims, nullptr) != 1)
    throw BundleCorrupt("cannot read dimensions");
  Handle type(H5Dget_type(dset), H5Tclose);
  if (!type.valid()) throw BundleCorrupt("cannot read datatype");
  const H5T_class_t cls = H5Tget_class(type.get());
  const std::size_t size = H5Tget_size(type.get());
  // Damaged metadata can claim any length; no bundle dataset is larger than
  // the file that holds it, so refuse before allocating.
  if (size == 0 || dims[0] > st.file_size / size) throw BundleCorrupt("dataset larger than the file");
  if (cls == H5T_FLOAT && size == 8) {
    read_dataset(dset, H5T_NATIVE_DOUBLE, dims[0], st.out->f64[name]);
  } else if (cls == H5T_INTEGER && size == 8 && H5Tget_sign(type.get()) == H5T_SGN_2) {
    read_dataset(dset, H5T_NATIVE_INT64, dims[0], st.out->i64[name]);
  } else if (cls == H5T_INTEGER && size == 1 && H5Tget_sign(type.get()) == H5T_SGN_NONE) {
    read_dataset(dset, H5T_NATIVE_UINT8, dims[0], st.out->u8[name]);
  } else {
    throw BundleCorrupt("unsupported datatype (want float64, int64 or uint8)");
  }
}

herr_t visit_link(hid_t group, const char* name, const H5L_info_t* info, void* data) {
  auto& st = *static_cast<ReadState*>(data);
  try {
    if (info->type != H5L_TYPE_HARD) throw BundleCorrupt("soft or external link");
    read_one(group, name, st);
    return 0;
  } catch (const std::bad_alloc&) {
    st.error = std::string("'") + name + "': out of memory";
  } catch (const std::exception& e) {
    st.error = std::string("'") + name + "': " + e.what();
  }
  return -1;
}

std::string read_string_attr(hid_t attr) {
  Handle type(H5Aget_type(attr), H5Tclose);
  if (!type.valid() || H5Tget_class(type.get()) != H5T_STRING)
    throw BundleCorrupt("not a string attribute");
  Handle space(H5Aget_space(attr), H5Sclose);
  if (!space.valid() || H5Sget_simple_extent_npoints(space.get()) != 1)
    throw BundleCorrupt("attribute is not a single string");
  const htri_t vlen = H5Tis_variable_str(type.get());
  if (vlen < 0) throw BundleCorrupt("cannot read string type");
  if (vlen > 0) {  // as written by h5py and other tools
    Handle mtype(H5Tcopy(H5T_C_S1), H5Tclose);
    if (!mtype.valid() || H5Tset_size(mtype.get(), H5T_VARIABLE) < 0)
      throw BundleCorrupt("cannot make string type");
    char* s = nullptr;
    if (H5Aread(attr, mtype.get(), &s) < 0) throw BundleCorrupt("reading attribute failed");
    std::string v = s ? s : "";
    H5free_memory(s);
    return v;
  }
  const std::size_t size = H5Tget_size(type.get());
  if (size == 0 || size > (std::size_t(1) << 31)) throw BundleCorrupt("bad string size");
  std::string buf(size, '\0');
  if (H5Aread(attr, type.get(), buf.data()) < 0) throw BundleCorrupt("reading attribute failed");
  while (!buf.empty() && buf.back() == '\0') buf.pop_back();
  return buf;
}

herr_t visit_attr(hid_t obj, const char* name, const H5A_info_t*, void* data) {
  auto& st = *static_cast<ReadState*>(data);
  try {
    Handle attr(H5Aopen(obj, name, H5P_DEFAULT), H5Aclose);
    if (!attr.valid()) throw BundleCorrupt("cannot open");
    st.out->attrs[name] = read_string_attr(attr.get());
    return 0;
  } catch (const std::bad_alloc&) {
    st.error = std::string("attribute '") + name + "': out of memory";
  } catch (const std::exception& e) {
    st.error = std::string("attribute '") + name + "': " + e.what();
  }
  return -1;
}

DataBundle read_unlocked(const std::string& path, bool verify) {
  H5Eclear2(H5E_DEFAULT);
  const Checker<BundleCorrupt> ck{path};
  std::error_code ec;
  const auto fsize = std::filesystem::file_size(path, ec);
  if (ec) {
    if (!std::filesystem::exists(path, ec))
      throw std::runtime_error("HDF5 bundle '" + path + "': no such file");
    ck.fail("cannot stat: " + ec.message());
  }
  Handle fapl = make_fapl(false);
  ck(fapl.get(), "file access properties");
  Handle file(H5Fopen(path.c_str(), H5F_ACC_RDONLY, fapl.get()), H5Fclose);
  if (!file.valid()) ck.fail("not a readable HDF5 file (truncated or damaged?)");

  DataBundle out;
  ReadState st{&out, fsize, {}};
  // A visitor's own message says more than the stack of the iteration it ended.
  if (H5Lvisit(file.get(), H5_INDEX_NAME, H5_ITER_INC, visit_link, &st) < 0) {
    if (!st.error.empty()) H5Eclear2(H5E_DEFAULT);
    ck.fail(st.error.empty() ? std::string("walking the file failed") : st.error);
  }
  Handle root(H5Gopen2(file.get(), "/", H5P_DEFAULT), H5Gclose);
  if (!root.valid()) ck.fail("cannot open root group");
  hsize_t idx = 0;
  if (H5Aiterate2(root.get(), H5_INDEX_NAME, H5_ITER_INC, &idx, visit_attr, &st) < 0) {
    if (!st.error.empty()) H5Eclear2(H5E_DEFAULT);
    ck.fail(st.error.empty() ? std::string("reading attributes failed") : st.error);
  }
  root.reset();
  if (file.close() < 0) ck.fail("closing failed");

  auto it = out.attrs.find(kChecksumAttr);
  std::string stored;
  if (it != out.attrs.end()) {
    stored = it->second;
    out.attrs.erase(it);
  }
  if (verify) {
    if (stored.empty()) ck.fail("no checksum attribute");
    const std::string actual = bundle_checksum(out);
    if (actual != stored) ck.fail("checksum mismatch (stored " + stored + ", computed " + actual + ")");
  }
  return out;
}

}  // namespace

std::string bundle_checksum(const DataBundle& b) {
  Fnv1a h;
  const char nul = '\0';
  for (const auto& e : sorted_entries(b)) {
    h.add(e.name.data(), e.name.size());
    h.add(&nul, 1);
    h.add(&e.kind, 1);
    h.add_value(static_cast<std::uint64_t>(e.count));
    if (e.count) h.add(e.data, e.count * e.elem_size);
  }
  for (const auto& [k, v] : b.attrs) {
    if (k == kChecksumAttr) continue;
    h.add(k.data(), k.size());
    h.add(&nul, 1);
    h.add_value(static_cast<std::uint64_t>(v.size()));
    h.add(v.data(), v.size());
  }
  return h.hex();
}

void write_bundle_h5(const std::string& path, const DataBundle& b) {
  // The file write stays under the lock too: two threads writing the same
  // path share one temp name.
  std::lock_guard<std::mutex> lock(h5_mutex());
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  MemoryImage img;
  image_unlocked(path, b, img);
  const std::size_t n = image_length(img, Checker<std::runtime_error>{path});
  write_file_atomic(path, std::string_view(static_cast<const char*>(img.buffer), n));
}

DataBundle read_bundle_h5(const std::string& path, bool verify) {
  std::lock_guard<std::mutex> lock(h5_mutex());
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  try {
    return read_unlocked(path, verify);
  } catch (const std::bad_alloc&) {
    throw BundleCorrupt("HDF5 bundle '" + path + "': out of memory while reading (damaged sizes?)");
  }
}

}  // namespace shz::io
