// The MAT 5 (MATLAB 5.0 / 7 "Level 5") file format, read and written without matio.
//
// Layout (MathWorks, "MAT-File Format", Level 5): a 128-byte header (116 bytes of text, an 8-byte
// subsystem-data offset, a 16-bit version 0x0100 and the endian indicator "IM"/"MI"), then data
// elements to the end of the file. Each element has an 8-byte tag (32-bit data type, 32-bit byte
// count) and its payload padded to 8 bytes; a "small" element whose count fits in 16 bits may
// pack type, count and up to 4 bytes of data into the 8 bytes of its tag. A top-level element is
// a variable: miMATRIX (type 14), or miCOMPRESSED (type 15), a zlib stream that inflates to one
// miMATRIX element and is not padded. A miMATRIX holds sub-elements: the array flags (class in
// the low byte, complex 0x800, logical 0x200), the dimensions (miINT32), the name (miINT8), then
// for numeric classes the real part (any numeric data type, which MATLAB narrows, e.g. doubles
// that are integers stored as miUINT8) and the imaginary part, for char the text (miUINT16 or
// miUTF8/16/32).
//
// Reading needs only zlib, so reading the common MATLAB `-v6`/`-v7` files does not load matio
// (whose HDF5 layer pulls a large set of shared libraries into the process, see
// docs/benchmarks.md); it is also thread-safe.
#include <zlib.h>

#include <algorithm>
#include <bit>
#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "data/mat_internal.h"

namespace adaptune::mat_internal {
namespace {

// MAT 5 data types.
constexpr std::uint32_t kMiInt8 = 1;
constexpr std::uint32_t kMiUint8 = 2;
constexpr std::uint32_t kMiInt16 = 3;
constexpr std::uint32_t kMiUint16 = 4;
constexpr std::uint32_t kMiInt32 = 5;
constexpr std::uint32_t kMiUint32 = 6;
constexpr std::uint32_t kMiSingle = 7;
constexpr std::uint32_t kMiDouble = 9;
constexpr std::uint32_t kMiInt64 = 12;
constexpr std::uint32_t kMiUint64 = 13;
constexpr std::uint32_t kMiMatrix = 14;
constexpr std::uint32_t kMiCompressed = 15;
constexpr std::uint32_t kMiUtf8 = 16;
constexpr std::uint32_t kMiUtf16 = 17;
constexpr std::uint32_t kMiUtf32 = 18;

// MAT 5 array classes.
constexpr std::uint32_t kMxChar = 4;
constexpr std::uint32_t kMxDouble = 6;
constexpr std::uint32_t kMxUint64 = 15;  // Numeric classes are kMxDouble..kMxUint64.

constexpr std::uint32_t kFlagComplex = 0x800;

constexpr std::size_t kHeaderSize = 128;

// Byte order of the file.
struct ByteOrder {
  bool swap = false;  // File byte order differs from the host's.

  template <typename T>
  T Load(const unsigned char* p) const {
    T v;
    std::memcpy(&v, p, sizeof(T));
    if (swap && sizeof(T) > 1) {
      unsigned char b[sizeof(T)];
      std::memcpy(b, &v, sizeof(T));
      for (std::size_t i = 0; i < sizeof(T) / 2; ++i) std::swap(b[i], b[sizeof(T) - 1 - i]);
      std::memcpy(&v, b, sizeof(T));
    }
    return v;
  }
  std::uint32_t U32(const unsigned char* p) const { return Load<std::uint32_t>(p); }
};

// Size in bytes of one value of numeric data type `type`; 0 if it is not numeric.
std::size_t NumericSize(std::uint32_t type) {
  switch (type) {
    case kMiInt8:
    case kMiUint8:
      return 1;
    case kMiInt16:
    case kMiUint16:
      return 2;
    case kMiInt32:
    case kMiUint32:
    case kMiSingle:
      return 4;
    case kMiDouble:
    case kMiInt64:
    case kMiUint64:
      return 8;
    default:
      return 0;
  }
}

template <typename T>
void Convert(const ByteOrder& order, const unsigned char* p, std::size_t n, double* out) {
  if constexpr (std::is_same_v<T, double>) {
    if (!order.swap) {
      std::memcpy(out, p, n * sizeof(double));
      return;
    }
  }
  for (std::size_t i = 0; i < n; ++i)
    out[i] = static_cast<double>(order.Load<T>(p + i * sizeof(T)));
}

// Converts `n` values of numeric data type `type` at `p` to doubles.
void ConvertNumeric(const ByteOrder& order, std::uint32_t type, const unsigned char* p,
                    std::size_t n, double* out) {
  switch (type) {
    case kMiInt8:
      return Convert<std::int8_t>(order, p, n, out);
    case kMiUint8:
      return Convert<std::uint8_t>(order, p, n, out);
    case kMiInt16:
      return Convert<std::int16_t>(order, p, n, out);
    case kMiUint16:
      return Convert<std::uint16_t>(order, p, n, out);
    case kMiInt32:
      return Convert<std::int32_t>(order, p, n, out);
    case kMiUint32:
      return Convert<std::uint32_t>(order, p, n, out);
    case kMiSingle:
      return Convert<float>(order, p, n, out);
    case kMiDouble:
      return Convert<double>(order, p, n, out);
    case kMiInt64:
      return Convert<std::int64_t>(order, p, n, out);
    case kMiUint64:
      return Convert<std::uint64_t>(order, p, n, out);
    default:
      throw std::logic_error("ConvertNumeric: not a numeric type");
  }
}

// The bytes of one miMATRIX payload, read front to back: from memory (an uncompressed variable)
// or inflated on the fly (a compressed one), so that a variable's values are inflated straight
// into their final buffer and nothing is kept of the variables that are skipped.
class Source {
 public:
  virtual ~Source() = default;
  // Bytes left in the payload.
  std::size_t remaining() const { return remaining_; }
  // Copies the next `n` bytes (n <= remaining()) to `out`.
  void Read(void* out, std::size_t n) {
    DoRead(static_cast<unsigned char*>(out), n);
    remaining_ -= n;
  }
  // Skips the next min(n, remaining()) bytes.
  void Skip(std::size_t n) {
    unsigned char scratch[256];
    n = std::min(n, remaining_);
    while (n > 0) {
      const std::size_t k = std::min(n, sizeof(scratch));
      Read(scratch, k);
      n -= k;
    }
  }

 protected:
  explicit Source(std::size_t size) : remaining_(size) {}
  void set_remaining(std::size_t n) { remaining_ = n; }
  virtual void DoRead(unsigned char* out, std::size_t n) = 0;

 private:
  std::size_t remaining_;
};

class MemorySource : public Source {
 public:
  MemorySource(const unsigned char* p, std::size_t size) : Source(size), p_(p) {}

 private:
  void DoRead(unsigned char* out, std::size_t n) override {
    if (n == 0) return;
    std::memcpy(out, p_, n);
    p_ += n;
  }
  const unsigned char* p_;
};

// A zlib inflate stream, ended on scope exit (also when a constructor using it throws).
class ZStream {
 public:
  ZStream() = default;
  ZStream(const ZStream&) = delete;
  ZStream& operator=(const ZStream&) = delete;
  ~ZStream() {
    if (started_) inflateEnd(&zs_);
  }
  bool Start() { return started_ = inflateInit(&zs_) == Z_OK; }
  z_stream& operator*() { return zs_; }

 private:
  z_stream zs_{};
  bool started_ = false;
};

// Inflates the miCOMPRESSED payload (`size` bytes at `p`) of variable `index`; its first 8
// inflated bytes are the miMATRIX tag, the rest the payload this source delivers.
class InflateSource : public Source {
 public:
  InflateSource(const std::string& path, std::size_t index, const ByteOrder& order,
                const unsigned char* p, std::size_t size)
      : Source(8), path_(path), index_(index), zs_(*stream_) {
    if (!stream_.Start()) Fail("cannot start zlib");
    zs_.next_in = const_cast<Bytef*>(p);
    zs_.avail_in = static_cast<uInt>(std::min<std::size_t>(size, std::numeric_limits<uInt>::max()));
    unsigned char tag[8];
    Read(tag, sizeof(tag));
    const std::uint32_t type = order.U32(tag);
    const std::size_t nbytes = order.U32(tag + 4);
    if (type != kMiMatrix) {
      Fail("inflates to data type " + std::to_string(type) + "; expected miMATRIX (14)");
    }
    // zlib cannot expand by more than about 1032:1; a larger claim is a corrupt count.
    if (nbytes / 1100 > size) {
      Fail("claims " + std::to_string(nbytes) + " bytes from " + std::to_string(size) +
           " compressed bytes");
    }
    set_remaining(nbytes);
  }

  // Inflates the rest of the stream, which must end there with a valid checksum (the values
  // read so far are only known to be intact then).
  void Finish(const std::string& name) {
    unsigned char scratch[256];
    int rc = Z_OK;
    while (rc == Z_OK) {
      zs_.next_out = scratch;
      zs_.avail_out = sizeof(scratch);
      rc = inflate(&zs_, Z_NO_FLUSH);
    }
    if (rc != Z_STREAM_END) {
      Fail("variable `" + name + "`: the zlib stream is corrupt or cut short" +
           (zs_.msg != nullptr ? std::string(" (zlib: ") + zs_.msg + ")" : std::string()) +
           "; expected a complete stream with a valid checksum");
    }
  }

 private:
  [[noreturn]] void Fail(const std::string& what) const {
    throw std::invalid_argument(path_ + ": corrupt MAT 5 file: compressed variable " +
                                std::to_string(index_) + ": " + what);
  }
  void DoRead(unsigned char* out, std::size_t n) override {
    zs_.next_out = out;
    zs_.avail_out = static_cast<uInt>(n);
    int rc = Z_OK;
    while (zs_.avail_out > 0 && rc == Z_OK) rc = inflate(&zs_, Z_SYNC_FLUSH);
    if (zs_.avail_out != 0) {
      Fail("the zlib stream ends " + std::to_string(zs_.avail_out) +
           " bytes before the variable does" +
           (zs_.msg != nullptr ? std::string(" (zlib: ") + zs_.msg + ")" : std::string()));
    }
  }

  const std::string& path_;
  std::size_t index_;
  ZStream stream_;
  z_stream& zs_;
};

// One sub-element's header; a small element's data (at most 4 bytes) comes with it.
struct Element {
  std::uint32_t type = 0;
  std::size_t nbytes = 0;
  bool small = false;
  unsigned char small_data[4] = {0, 0, 0, 0};
};

// Reads variable number `index` of `path` (one miMATRIX payload from `source`); see the format
// notes at the top.
class MatrixParser {
 public:
  MatrixParser(const std::string& path, std::size_t index, const ByteOrder& order, Source* source,
               const std::vector<std::string>& wanted)
      : path_(path), index_(index), order_(order), source_(*source), wanted_(wanted) {}

  Item Parse() {
    Item item;
    if (source_.remaining() == 0) return item;  // An empty element (no header at all).
    const Element flags = Next("array flags");
    if (flags.type != kMiUint32 || flags.nbytes != 8) {
      Fail("array flags have data type " + std::to_string(flags.type) + " and " +
           std::to_string(flags.nbytes) + " bytes; expected miUINT32 (6) with 8 bytes");
    }
    unsigned char flag_bytes[8];
    Payload(flags, flag_bytes, sizeof(flag_bytes));
    const std::uint32_t word = order_.U32(flag_bytes);
    const std::uint32_t cls = word & 0xFF;
    const bool complex = (word & kFlagComplex) != 0;
    const bool numeric = cls >= kMxDouble && cls <= kMxUint64;
    if (!numeric && cls != kMxChar) return item;  // Cell, struct, sparse, object, opaque, ...
    const Element dims_element = Next("dimensions");
    if (dims_element.type != kMiInt32 || dims_element.nbytes % 4 != 0 || dims_element.nbytes < 8 ||
        dims_element.nbytes > 4 * 64) {
      Fail("dimensions have data type " + std::to_string(dims_element.type) + " and " +
           std::to_string(dims_element.nbytes) +
           " bytes; expected miINT32 (5) with 2 to 64 dimensions");
    }
    unsigned char dim_bytes[4 * 64];
    Payload(dims_element, dim_bytes, dims_element.nbytes);
    std::vector<std::size_t> dims(dims_element.nbytes / 4);
    std::size_t count = 1;
    for (std::size_t i = 0; i < dims.size(); ++i) {
      const std::int32_t d = order_.Load<std::int32_t>(dim_bytes + 4 * i);
      if (d < 0) {
        Fail("dimension " + std::to_string(i + 1) + " is " + std::to_string(d) + "; expected >= 0");
      }
      dims[i] = static_cast<std::size_t>(d);
      if (dims[i] != 0 && count > std::numeric_limits<std::uint32_t>::max() / dims[i]) {
        Fail("the dimensions give more elements than a MAT 5 variable can hold");
      }
      count *= dims[i];
    }
    const Element name = Next("name");
    if (name.type != kMiInt8 && name.type != kMiUint8) {
      Fail("name has data type " + std::to_string(name.type) + "; expected miINT8 (1)");
    }
    item.name.resize(name.nbytes);
    Payload(name, item.name.data(), name.nbytes);
    name_ = item.name;
    item.role = Classify(item.name, numeric ? Kind::kNumeric : Kind::kChar, complex, dims);
    if (item.role == Role::kChannel && !IsWanted(wanted_, item.name)) item.role = Role::kSkip;
    if (item.role == Role::kSkip) return item;

    const Element real = Next(numeric ? "real part" : "text");
    if (numeric) {
      const std::size_t size = NumericSize(real.type);
      if (size == 0) {
        Fail("real part has data type " + std::to_string(real.type) +
             "; expected a numeric type (miINT8..miUINT64, miSINGLE, miDOUBLE)");
      }
      if (real.nbytes != count * size) {
        Fail("real part holds " + std::to_string(real.nbytes) + " bytes; expected " +
             std::to_string(count * size) + " (" + std::to_string(count) + " values of " +
             std::to_string(size) + " bytes)");
      }
      ReadValues(real, count, size, &item.values);
      return item;
    }
    // The units text.
    std::vector<unsigned char> raw(real.nbytes);
    Payload(real, raw.data(), raw.size());
    switch (real.type) {
      case kMiUint8:
      case kMiInt8:
      case kMiUtf8:
        item.text.assign(raw.begin(), raw.end());
        break;
      case kMiUint16:
      case kMiInt16:
      case kMiUtf16: {
        std::vector<std::uint16_t> units(raw.size() / 2);
        for (std::size_t i = 0; i < units.size(); ++i) {
          units[i] = order_.Load<std::uint16_t>(raw.data() + 2 * i);
        }
        item.text = Utf16ToUtf8(units.data(), units.size());
        break;
      }
      case kMiUint32:
      case kMiInt32:
      case kMiUtf32:
        for (std::size_t i = 0; i + 4 <= raw.size(); i += 4) {
          const std::uint32_t cp = order_.U32(raw.data() + i);
          AppendUtf8(cp <= 0x10FFFF ? static_cast<char32_t>(cp) : char32_t{0xFFFD}, &item.text);
        }
        break;
      default:
        Fail("text has data type " + std::to_string(real.type) +
             "; expected a UTF-8/UTF-16 char row");
    }
    return item;
  }

 private:
  [[noreturn]] void Fail(const std::string& what) const {
    throw std::invalid_argument(path_ + ": corrupt MAT 5 file: variable " + std::to_string(index_) +
                                (name_.empty() ? std::string() : " (`" + name_ + "`)") + ": " +
                                what);
  }

  // The header of the next sub-element (`what` names it in errors).
  Element Next(const char* what) {
    if (source_.remaining() < 8) Fail(std::string("missing the ") + what);
    unsigned char tag[8];
    source_.Read(tag, sizeof(tag));
    Element e;
    const std::uint32_t first = order_.U32(tag);
    if ((first >> 16) != 0) {  // Small data element.
      e.type = first & 0xFFFF;
      e.nbytes = first >> 16;
      e.small = true;
      if (e.nbytes > 4)
        Fail(std::string("the ") + what + " is a small element of more than 4 bytes");
      std::memcpy(e.small_data, tag + 4, 4);
      return e;
    }
    e.type = first;
    e.nbytes = order_.U32(tag + 4);
    if (e.nbytes > source_.remaining()) {
      Fail(std::string("the ") + what + " needs " + std::to_string(e.nbytes) +
           " bytes but the variable has only " + std::to_string(source_.remaining()) + " left");
    }
    return e;
  }

  // The `count` values (`size` bytes each) of numeric element `e` as doubles. The buffer grows
  // as the data arrive, so a corrupt count in a small compressed file fails on the missing data
  // instead of allocating first.
  void ReadValues(const Element& e, std::size_t count, std::size_t size, std::vector<double>* out) {
    out->clear();
    if (e.small) {
      out->resize(count);
      ConvertNumeric(order_, e.type, e.small_data, count, out->data());
      return;
    }
    constexpr std::size_t kChunk = std::size_t{1} << 17;  // values per step (1 MB of doubles)
    const bool direct = e.type == kMiDouble && !order_.swap;
    std::vector<unsigned char> raw;
    for (std::size_t done = 0; done < count;) {
      const std::size_t k = std::min(kChunk, count - done);
      out->resize(done + k);
      if (direct) {
        source_.Read(out->data() + done, k * size);
      } else {
        raw.resize(k * size);
        source_.Read(raw.data(), raw.size());
        ConvertNumeric(order_, e.type, raw.data(), k, out->data() + done);
      }
      done += k;
    }
    source_.Skip((8 - e.nbytes % 8) % 8);
  }

  // Copies the data of `e` (`n` == e.nbytes bytes) to `out` and skips its padding.
  void Payload(const Element& e, void* out, std::size_t n) {
    if (e.small) {
      std::memcpy(out, e.small_data, std::min<std::size_t>(n, sizeof(e.small_data)));
      return;
    }
    source_.Read(out, n);
    source_.Skip((8 - n % 8) % 8);
  }

  const std::string& path_;
  std::size_t index_;
  ByteOrder order_;
  Source& source_;
  const std::vector<std::string>& wanted_;
  std::string name_;
};

}  // namespace

std::vector<Item> ReadMat5(const std::string& path, const unsigned char* bytes, std::size_t size,
                           const std::vector<std::string>& wanted) {
  if (size < kHeaderSize) {
    throw std::invalid_argument(path + ": truncated MAT 5 header; expected at least 128 bytes");
  }
  ByteOrder order;
  const bool file_little = bytes[126] == 'I' && bytes[127] == 'M';
  order.swap = file_little != (std::endian::native == std::endian::little);
  // Offset of the subsystem-data element (MATLAB objects), 0 when there is none.
  // Writers mark "none" with 8 zero bytes or 8 blanks; any other value is an offset (which may
  // well consist of 0x00 and 0x20 bytes, e.g. 0x2000).
  std::uint64_t subsys = 0;
  bool all_zero = true, all_blank = true;
  for (int i = 0; i < 8; ++i) {
    const unsigned char b = bytes[116 + i];
    all_zero = all_zero && b == 0;
    all_blank = all_blank && b == ' ';
    subsys |= std::uint64_t{b} << (8 * (file_little ? i : 7 - i));
  }
  if (all_zero || all_blank) subsys = 0;

  std::vector<Item> items;
  std::size_t count = 0;
  std::size_t pos = kHeaderSize;
  while (pos < size) {
    if (size - pos < 8) {
      // Up to 7 zero bytes of padding after the last variable are harmless (matio accepts them).
      if (std::all_of(bytes + pos, bytes + size, [](unsigned char b) { return b == 0; })) break;
      throw std::invalid_argument(
          path + ": truncated or corrupt MAT 5 file: " + std::to_string(size - pos) +
          " stray byte(s) at offset " + std::to_string(pos) + " after variable " +
          std::to_string(count) + "; expected another variable");
    }
    const std::uint32_t type = order.U32(bytes + pos);
    const std::size_t nbytes = order.U32(bytes + pos + 4);
    if (type != kMiMatrix && type != kMiCompressed) {
      throw std::invalid_argument(path + ": corrupt MAT 5 file: element " +
                                  std::to_string(count + 1) + " at offset " + std::to_string(pos) +
                                  " has data type " + std::to_string(type) +
                                  "; expected a variable (miMATRIX or miCOMPRESSED)");
    }
    if (nbytes > size - pos - 8) {
      throw std::invalid_argument(
          path + ": truncated MAT 5 file: variable " + std::to_string(count + 1) + " at offset " +
          std::to_string(pos) + " needs " + std::to_string(nbytes) + " bytes but only " +
          std::to_string(size - pos - 8) + " remain; expected the complete file");
    }
    const std::size_t element = pos;
    pos += 8 + nbytes;
    if (type == kMiMatrix) pos = (pos + 7) / 8 * 8;
    if (element == subsys) continue;
    ++count;
    if (type == kMiCompressed) {
      InflateSource source(path, count, order, bytes + element + 8, nbytes);
      items.push_back(MatrixParser(path, count, order, &source, wanted).Parse());
      if (items.back().role != Role::kSkip) source.Finish(items.back().name);
    } else {
      MemorySource source(bytes + element + 8, nbytes);
      items.push_back(MatrixParser(path, count, order, &source, wanted).Parse());
    }
  }
  return items;
}

namespace {

// Appends values in the host's byte order (the file's, see the header in WriteMat5).
class Buffer {
 public:
  void U32(std::uint32_t v) { Raw(&v, 4); }
  void I32(std::int32_t v) { Raw(&v, 4); }
  void Raw(const void* p, std::size_t n) {
    const auto* b = static_cast<const unsigned char*>(p);
    bytes_.insert(bytes_.end(), b, b + n);
  }
  void Pad8() { bytes_.resize((bytes_.size() + 7) / 8 * 8, 0); }
  // A data element of `type` with `n` bytes at `p`, padded (small format when n <= 4).
  void Element(std::uint32_t type, const void* p, std::size_t n) {
    if (n <= 4) {
      U32(static_cast<std::uint32_t>(n << 16) | type);
      Raw(p, n);
      bytes_.resize(bytes_.size() + (4 - n), 0);
      return;
    }
    U32(type);
    U32(static_cast<std::uint32_t>(n));
    Raw(p, n);
    Pad8();
  }
  std::vector<unsigned char>& bytes() { return bytes_; }

 private:
  std::vector<unsigned char> bytes_;
};

// One miMATRIX element (tag included) of class `cls` with rows×cols values of data type `type`.
std::vector<unsigned char> MatrixElement(const std::string& name, std::uint32_t cls,
                                         std::uint32_t type, std::size_t rows, std::size_t cols,
                                         const void* data, std::size_t nbytes) {
  Buffer b;
  b.U32(kMiMatrix);
  b.U32(0);  // Patched below.
  b.U32(kMiUint32);
  b.U32(8);
  b.U32(cls);
  b.U32(0);
  b.U32(kMiInt32);
  b.U32(8);
  b.I32(static_cast<std::int32_t>(rows));
  b.I32(static_cast<std::int32_t>(cols));
  b.Element(kMiInt8, name.data(), name.size());
  b.Element(type, data, nbytes);
  std::vector<unsigned char>& bytes = b.bytes();
  const std::uint32_t payload = static_cast<std::uint32_t>(bytes.size() - 8);
  std::memcpy(bytes.data() + 4, &payload, 4);
  return std::move(bytes);
}

}  // namespace

void WriteMat5(const LoggedRun& run, const std::u16string& units, bool compress,
               const std::string& path, const std::string& tmp_path) {
  const std::size_t limit = std::numeric_limits<std::int32_t>::max();
  for (const Channel& c : run.channels) {
    if (c.values.size() > limit / 8) {
      throw std::invalid_argument(path + ": channel `" + c.name + "` has " +
                                  std::to_string(c.values.size()) +
                                  " samples; a MAT 5 variable holds at most 2^31 bytes (use a "
                                  "MAT 7.3 file)");
    }
  }
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> f(std::fopen(tmp_path.c_str(), "wb"),
                                                    std::fclose);
  if (f == nullptr) {
    throw std::runtime_error(path + ": cannot create temporary file `" + tmp_path +
                             "`: " + std::strerror(errno));
  }
  auto put = [&](const void* p, std::size_t n) {
    if (std::fwrite(p, 1, n, f.get()) != n) {
      throw std::runtime_error(path + ": cannot write to `" + tmp_path +
                               "`: " + std::strerror(errno));
    }
  };
  // The header: no creation time, so the same run gives the same bytes.
  unsigned char header[kHeaderSize];
  std::memset(header, ' ', 116);
  static constexpr char kText[] = "MATLAB 5.0 MAT-file, Platform: GLNXA64, Created by: adaptune";
  std::memcpy(header, kText, sizeof(kText) - 1);
  std::memset(header + 116, 0, 8);
  // Version 0x0100 and the endian indicator "MI" as 16-bit values in the host's byte order, like
  // every tag and value that follows: "IM" on little-endian hosts.
  const std::uint16_t version = 0x0100, endian = ('M' << 8) | 'I';
  std::memcpy(header + 124, &version, 2);
  std::memcpy(header + 126, &endian, 2);
  put(header, sizeof(header));

  auto write_element = [&](std::vector<unsigned char> element) {
    if (!compress) return put(element.data(), element.size());
    uLongf length = compressBound(static_cast<uLong>(element.size()));
    std::vector<unsigned char> packed(8 + length);
    if (compress2(packed.data() + 8, &length, element.data(), static_cast<uLong>(element.size()),
                  Z_DEFAULT_COMPRESSION) != Z_OK) {
      throw std::runtime_error(path + ": zlib cannot compress a variable");
    }
    const std::uint32_t tag[2] = {kMiCompressed, static_cast<std::uint32_t>(length)};
    std::memcpy(packed.data(), tag, 8);
    put(packed.data(), 8 + length);
  };
  for (const Channel& c : run.channels) {
    write_element(MatrixElement(c.name, kMxDouble, kMiDouble, c.values.size(), 1, c.values.data(),
                                c.values.size() * sizeof(double)));
  }
  for (const auto& [name, value] : run.scalars) {
    write_element(MatrixElement(name, kMxDouble, kMiDouble, 1, 1, &value, sizeof(double)));
  }
  if (!units.empty()) {
    write_element(MatrixElement(kMatUnitsVariable, kMxChar, kMiUint16, 1, units.size(),
                                units.data(), units.size() * sizeof(char16_t)));
  }
  if (std::fflush(f.get()) != 0) {
    throw std::runtime_error(path + ": cannot write to `" + tmp_path +
                             "`: " + std::strerror(errno));
  }
  if (std::fclose(f.release()) != 0) {
    throw std::runtime_error(path + ": cannot finish `" + tmp_path + "`: " + std::strerror(errno));
  }
}

}  // namespace adaptune::mat_internal
