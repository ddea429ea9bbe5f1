// Binary data helpers for the file formats (VTK XML .vtu today; the Gmsh binary code could reuse them):
// base64 (RFC 4648 alphabet, '=' padding), zlib streams, and VTK's data-array layout with and without
// vtkZLibDataCompressor. Not a public API.
//
//  - Decoding reads from a ByteSource (raw bytes in memory, or base64 text decoded on demand), so a
//    reader never copies more than it asks for and can bound every size by `remaining_bound()` before
//    allocating. Base64 text may contain whitespace and several padded runs one after another (VTK
//    encodes a header and its data separately; meshio encodes them together): both decode to the same
//    bytes.
//  - Every problem is a CodecError whose message says what is wrong with the bytes ("truncated: 12
//    bytes wanted, 7 present"); the format reader adds the file, the line and the array name.
//  - VTK layout (header integers are UInt32 or UInt64, little-endian):
//      uncompressed:  [N] then N bytes of data;
//      zlib:          [number of blocks B, uncompressed block size, uncompressed size of the last block
//                     (0: a full block), compressed size of each of the B blocks] then the B zlib
//                     streams, each inflating to its block.
//    vtk_decode checks the header against the bytes present and refuses a block that claims more than
//    kMaxZlibRatio times its compressed size or an array over kMaxArrayBytes before allocating.
//  - zlib streams are inflated raw (zlib reads the deflate data only) and their 2-byte header and
//    Adler-32 trailer checked here, with zlib's messages: adler32_of is SSE2, 6x zlib's byte loop.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace evomesh::io_detail {

struct CodecError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// The most a zlib stream inflates (deflate's limit is about 1032:1).
constexpr std::uint64_t kMaxZlibRatio = 1032;
/// The largest data array a reader accepts (16 GiB).
constexpr std::uint64_t kMaxArrayBytes = std::uint64_t(1) << 34;
/// The decoded bytes a .vtu's binary arrays may declare in all, per byte of the file: a mesh's
/// arrays (coordinates, connectivity, tags, fields) deflate at most a few times; a file that
/// declares more is refused before anything is inflated. Files up to kMinDecodedLimit decoded are
/// always accepted.
constexpr std::uint64_t kMaxDecodedRatio = 32;
constexpr std::uint64_t kMinDecodedLimit = std::uint64_t(64) << 20;
/// Compressed arrays from this size on are inflated by two threads when their blocks are in place.
constexpr std::uint64_t kParallelInflateBytes = std::uint64_t(4) << 20;

/// Appends the base64 text of `n` bytes (padded with '=').
void append_base64(std::string& out, const void* data, std::size_t n);

/// Bytes read in order; read() throws CodecError when fewer than asked remain.
class ByteSource {
public:
  virtual ~ByteSource() = default;
  virtual void read(void* dst, std::size_t n) = 0;
  /// An upper bound on the bytes that remain.
  virtual std::size_t remaining_bound() const = 0;
  /// Position in the underlying text or bytes (characters for base64), for extents and messages.
  virtual std::size_t position() const = 0;
  /// The next `n` bytes in place, consumed, when the source holds them contiguously (raw bytes);
  /// nullptr (nothing consumed) otherwise or when fewer remain, and the caller falls back to read().
  virtual const unsigned char* take(std::size_t n) { (void)n; return nullptr; }
};

class RawByteSource final : public ByteSource {
public:
  explicit RawByteSource(std::string_view bytes) : s_(bytes) {}
  void read(void* dst, std::size_t n) override;
  std::size_t remaining_bound() const override { return s_.size() - pos_; }
  std::size_t position() const override { return pos_; }
  const unsigned char* take(std::size_t n) override;

private:
  std::string_view s_;
  std::size_t pos_ = 0;
};

/// Base64 text decoded on demand; whitespace is skipped, a padded group ends a run and the next group
/// starts a new one; any other character is a CodecError naming it and its position.
class Base64ByteSource final : public ByteSource {
public:
  explicit Base64ByteSource(std::string_view text) : s_(text) {}
  void read(void* dst, std::size_t n) override;
  std::size_t remaining_bound() const override { return (s_.size() - pos_) / 4 * 3 + 3 + (have_ - used_); }
  std::size_t position() const override { return pos_; }
  /// True when only whitespace remains (and no decoded byte is pending).
  bool at_end();

private:
  bool next_group();  // decodes one group into buf_; false at the end of the text
  std::string_view s_;
  std::size_t pos_ = 0;
  unsigned char buf_[3] = {0, 0, 0};
  std::size_t have_ = 0, used_ = 0;
};

/// The Adler-32 checksum of `n` bytes (zlib's adler32, vectorisable).
std::uint32_t adler32_of(const unsigned char* p, std::size_t n);

/// zlib's default compression level (6).
constexpr int kZlibDefaultLevel = -1;
/// The level evomesh writes .vtu blocks with: level 1 deflates evomesh's arrays (Int32 indices,
/// offsets and tags, Float64 coordinates) about as small as level 6 or 9 (within 1%, often smaller),
/// 2-5x faster, and its streams inflate as fast or faster (runs of equal values 6x faster).
constexpr int kZlibWriteLevel = 1;
/// A zlib stream of `n` bytes at `level` (0 stored .. 9, or -1 for zlib's default).
std::string zlib_compress(const void* data, std::size_t n, int level = kZlibDefaultLevel);
/// Inflates exactly one zlib stream of `n` bytes into exactly `expected` bytes at `dst`; CodecError
/// when the stream is corrupt, shorter or longer, or followed by other bytes.
void zlib_decompress(const void* src, std::size_t n, void* dst, std::size_t expected);

/// Header followed by data in VTK's layout (see above); `header_bytes` is 4 or 8.
std::string vtk_encode(const void* data, std::size_t n, bool compress, int header_bytes,
                       std::size_t block_size = 32768, int level = kZlibDefaultLevel);
/// The header of a compressed array encoded separately from the blocks (as VTK and meshio do in
/// base64): `header` receives the header bytes, `blocks` the concatenated zlib streams.
/// `store_poor_blocks`: a block that deflate does not halve is written as a stored zlib stream
/// (level 0, a valid stream for every reader) instead: inflating it is a copy (~0.3 ns per byte
/// against ~2.7 for deflated Float64 coordinates), for a file that grows by less than the block's
/// deflated size.
void vtk_encode_parts(const void* data, std::size_t n, bool compress, int header_bytes, std::string& header,
                      std::string& body, std::size_t block_size = 32768, int level = kZlibDefaultLevel,
                      bool store_poor_blocks = false);
/// Reads only the header of one array in VTK's layout (with vtk_decode_bytes' checks and messages):
/// the decoded size it declares.
std::uint64_t vtk_declared_bytes(ByteSource& src, bool compressed, int header_bytes);
/// Reads one array in VTK's layout from `src`: the data bytes.
std::vector<unsigned char> vtk_decode(ByteSource& src, bool compressed, int header_bytes);

/// The bytes of one decoded array: in place in the source (uncompressed raw data: no copy), in the
/// caller's storage (a DecodeAllocator) or owned.
struct DecodedBytes {
  const unsigned char* data = nullptr;
  std::size_t size = 0;
  std::unique_ptr<unsigned char[]> owned;  // data == owned.get() when the bytes are neither in place
                                           // nor the caller's (not zero-filled: every byte is
                                           // written before use)
};
/// vtk_decode with the same checks and messages; the bytes stay in place when `src` can `take` them
/// and they are not compressed (they then live as long as the source's bytes). Compressed blocks are
/// inflated straight into one buffer of the total size.
DecodedBytes vtk_decode_bytes(ByteSource& src, bool compressed, int header_bytes);
/// Where vtk_decode_bytes puts bytes that are not in place: `allocate(n)` returns room for n bytes
/// (n > 0), owned by the caller (e.g. the storage of the typed array the reader will keep, so that
/// the data is inflated straight into it); called at most once, after the header checks.
using DecodeAllocator = unsigned char* (*)(void* context, std::size_t n);
DecodedBytes vtk_decode_bytes(ByteSource& src, bool compressed, int header_bytes, DecodeAllocator allocate,
                              void* context);

}  // namespace evomesh::io_detail
