// Base64, zlib and VTK's data-array layout: see binary_codec.h.
#include "io/binary_codec.h"

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <exception>
#include <functional>
#include <limits>
#include <system_error>
#include <thread>

#include <zlib.h>
#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace evomesh::io_detail {

namespace {

const char kAlphabet[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";

int base64_value(unsigned char c) {
  if (c >= 'A' && c <= 'Z') return c - 'A';
  if (c >= 'a' && c <= 'z') return c - 'a' + 26;
  if (c >= '0' && c <= '9') return c - '0' + 52;
  if (c == '+') return 62;
  if (c == '/') return 63;
  return -1;
}

bool is_space(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\f' || c == '\v'; }

std::string char_text(unsigned char c) {
  if (c >= 0x21 && c < 0x7f) return std::string("'") + static_cast<char>(c) + "'";
  const char* hex = "0123456789abcdef";
  return std::string("byte 0x") + hex[c >> 4] + hex[c & 15];
}

void put_uint(std::string& out, std::uint64_t v, int bytes) {
  for (int i = 0; i < bytes; ++i) out += static_cast<char>((v >> (8 * i)) & 0xff);
}

std::uint64_t get_uint(ByteSource& src, int bytes) {
  unsigned char b[8] = {0, 0, 0, 0, 0, 0, 0, 0};
  src.read(b, static_cast<std::size_t>(bytes));
  std::uint64_t v = 0;
  for (int i = bytes - 1; i >= 0; --i) v = (v << 8) | b[i];
  return v;
}

}  // namespace

void append_base64(std::string& out, const void* data, std::size_t n) {
  const auto* p = static_cast<const unsigned char*>(data);
  out.reserve(out.size() + (n + 2) / 3 * 4);
  std::size_t i = 0;
  for (; i + 3 <= n; i += 3) {
    const std::uint32_t v = (std::uint32_t(p[i]) << 16) | (std::uint32_t(p[i + 1]) << 8) | p[i + 2];
    out += kAlphabet[(v >> 18) & 63];
    out += kAlphabet[(v >> 12) & 63];
    out += kAlphabet[(v >> 6) & 63];
    out += kAlphabet[v & 63];
  }
  if (i < n) {
    const std::uint32_t v = (std::uint32_t(p[i]) << 16) | (i + 1 < n ? std::uint32_t(p[i + 1]) << 8 : 0);
    out += kAlphabet[(v >> 18) & 63];
    out += kAlphabet[(v >> 12) & 63];
    out += i + 1 < n ? kAlphabet[(v >> 6) & 63] : '=';
    out += '=';
  }
}

void RawByteSource::read(void* dst, std::size_t n) {
  if (n > s_.size() - pos_)
    throw CodecError("truncated data: " + std::to_string(n) + " bytes wanted at byte " + std::to_string(pos_) + ", " +
                     std::to_string(s_.size() - pos_) + " present");
  if (n > 0) std::memcpy(dst, s_.data() + pos_, n);
  pos_ += n;
}

const unsigned char* RawByteSource::take(std::size_t n) {
  if (n > s_.size() - pos_) return nullptr;
  const auto* p = reinterpret_cast<const unsigned char*>(s_.data()) + pos_;
  pos_ += n;
  return p;
}

bool Base64ByteSource::next_group() {
  int vals[4] = {0, 0, 0, 0};
  int got = 0, pads = 0;
  std::size_t first = std::string::npos;
  while (got + pads < 4) {
    while (pos_ < s_.size() && is_space(s_[pos_])) ++pos_;
    if (pos_ >= s_.size()) break;
    const auto c = static_cast<unsigned char>(s_[pos_]);
    if (first == std::string::npos) first = pos_;
    if (c == '=') {
      if (got < 2) throw CodecError("invalid base64: misplaced '=' at character " + std::to_string(pos_));
      ++pads;
      ++pos_;
      continue;
    }
    const int v = base64_value(c);
    if (v < 0) throw CodecError("invalid base64: " + char_text(c) + " at character " + std::to_string(pos_));
    if (pads > 0) throw CodecError("invalid base64: data after '=' padding at character " + std::to_string(pos_));
    vals[got++] = v;
    ++pos_;
  }
  if (got + pads == 0) return false;
  if (got + pads < 4 && got < 2)
    throw CodecError("truncated base64: a lone character at the end (character " + std::to_string(first) + ")");
  // An unpadded last group of 2 or 3 characters is accepted.
  const std::uint32_t v = (std::uint32_t(vals[0]) << 18) | (std::uint32_t(vals[1]) << 12) | (std::uint32_t(vals[2]) << 6) |
                          std::uint32_t(vals[3]);
  buf_[0] = static_cast<unsigned char>(v >> 16);
  buf_[1] = static_cast<unsigned char>(v >> 8);
  buf_[2] = static_cast<unsigned char>(v);
  have_ = static_cast<std::size_t>(got - 1);
  used_ = 0;
  return true;
}

void Base64ByteSource::read(void* dst, std::size_t n) {
  auto* out = static_cast<unsigned char*>(dst);
  std::size_t done = 0;
  while (done < n) {
    if (used_ == have_) {
      // Fast path: whole groups of four plain characters straight into dst.
      while (n - done >= 3 && pos_ + 4 <= s_.size()) {
        const int a = base64_value(static_cast<unsigned char>(s_[pos_])), b = base64_value(static_cast<unsigned char>(s_[pos_ + 1])),
                  c = base64_value(static_cast<unsigned char>(s_[pos_ + 2])), d = base64_value(static_cast<unsigned char>(s_[pos_ + 3]));
        if ((a | b | c | d) < 0) break;
        const std::uint32_t v = (std::uint32_t(a) << 18) | (std::uint32_t(b) << 12) | (std::uint32_t(c) << 6) | std::uint32_t(d);
        out[done] = static_cast<unsigned char>(v >> 16);
        out[done + 1] = static_cast<unsigned char>(v >> 8);
        out[done + 2] = static_cast<unsigned char>(v);
        done += 3;
        pos_ += 4;
      }
      if (done == n) break;
      if (!next_group())
        throw CodecError("truncated base64 data: " + std::to_string(n) + " bytes wanted, " + std::to_string(done) +
                         " present");
      continue;
    }
    out[done++] = buf_[used_++];
  }
}

bool Base64ByteSource::at_end() {
  if (used_ < have_) return false;
  while (pos_ < s_.size() && is_space(s_[pos_])) ++pos_;
  return pos_ >= s_.size();
}

std::string zlib_compress(const void* data, std::size_t n, int level) {
  uLongf len = compressBound(static_cast<uLong>(n));
  std::string out(len, '\0');
  const int rc = compress2(reinterpret_cast<Bytef*>(out.data()), &len, static_cast<const Bytef*>(data), static_cast<uLong>(n),
                           level);
  if (rc != Z_OK) throw CodecError("zlib compression failed (code " + std::to_string(rc) + ")");
  out.resize(len);
  return out;
}

std::uint32_t adler32_of(const unsigned char* p, std::size_t n) {
  // zlib's adler32 is byte-serial: it was a quarter of the inflate time of stored blocks and an
  // eighth of that of deflated ones. Here runs of K blocks of 16 bytes (16 K <= 5552, zlib's NMAX:
  // no overflow) go through SSE2 (every x86-64): per block k of bytes x_j, a gains X_k = sum x_j and
  // b gains 16 a + sum (16 - j) x_j, i.e. over the run b += 16 K a0 + 16 sum_k (X_0 + .. + X_{k-1})
  // + sum_k sum_j (16 - j) x_j.
  constexpr std::uint32_t kMod = 65521;
  constexpr std::size_t kRun = 5552 / 16;
  std::uint32_t a = 1, b = 0;
#if defined(__SSE2__)
  const __m128i zero = _mm_setzero_si128();
  const __m128i w_lo = _mm_setr_epi16(16, 15, 14, 13, 12, 11, 10, 9), w_hi = _mm_setr_epi16(8, 7, 6, 5, 4, 3, 2, 1);
  while (n >= 16) {
    const std::size_t k_blocks = std::min(n / 16, kRun);
    __m128i va = zero, vprefix = zero, vw = zero;
    for (std::size_t k = 0; k < k_blocks; ++k, p += 16) {
      const __m128i x = _mm_loadu_si128(reinterpret_cast<const __m128i*>(p));
      vprefix = _mm_add_epi64(vprefix, va);
      va = _mm_add_epi64(va, _mm_sad_epu8(x, zero));
      vw = _mm_add_epi32(vw, _mm_madd_epi16(_mm_unpacklo_epi8(x, zero), w_lo));
      vw = _mm_add_epi32(vw, _mm_madd_epi16(_mm_unpackhi_epi8(x, zero), w_hi));
    }
    alignas(16) std::uint64_t sa[2], sp[2];
    alignas(16) std::uint32_t sw[4];
    _mm_store_si128(reinterpret_cast<__m128i*>(sa), va);
    _mm_store_si128(reinterpret_cast<__m128i*>(sp), vprefix);
    _mm_store_si128(reinterpret_cast<__m128i*>(sw), vw);
    const std::uint64_t len = 16 * k_blocks;
    const std::uint64_t weighted = std::uint64_t(sw[0]) + sw[1] + sw[2] + sw[3];
    b = static_cast<std::uint32_t>((b + len * a + 16 * (sp[0] + sp[1]) + weighted) % kMod);
    a = static_cast<std::uint32_t>((a + sa[0] + sa[1]) % kMod);
    n -= len;
  }
#endif
  while (n > 0) {
    const std::size_t len = std::min(n, std::size_t(5552));
    for (std::size_t i = 0; i < len; ++i) {
      a += p[i];
      b += a;
    }
    a %= kMod;
    b %= kMod;
    p += len;
    n -= len;
  }
  return (b << 16) | a;
}

void zlib_decompress(const void* src, std::size_t n, void* dst, std::size_t expected) {
  // The zlib wrapper is read here and the deflate data inflated raw, so that the Adler-32 of the
  // output is computed by adler32_of, not by zlib's byte-serial loop; the checks and messages are
  // zlib's.
  const auto* in = static_cast<const unsigned char*>(src);
  if (n < 2) throw CodecError("truncated zlib data: the block ends after 0 of " + std::to_string(expected) + " bytes");
  const unsigned cmf = in[0], flg = in[1];
  if (((cmf << 8) | flg) % 31 != 0) throw CodecError("corrupt zlib data: incorrect header check");
  if ((cmf & 0x0f) != Z_DEFLATED) throw CodecError("corrupt zlib data: unknown compression method");
  if ((cmf >> 4) + 8 > 15) throw CodecError("corrupt zlib data: invalid window size");
  if (flg & 0x20) throw CodecError("corrupt zlib data: a preset dictionary is needed");
  z_stream z;
  std::memset(&z, 0, sizeof z);
  if (inflateInit2(&z, -static_cast<int>((cmf >> 4) + 8)) != Z_OK) throw CodecError("zlib initialisation failed");
  unsigned char spare = 0;
  z.next_in = const_cast<Bytef*>(in + 2);
  z.avail_in = static_cast<uInt>(n - 2);
  z.next_out = expected > 0 ? static_cast<Bytef*>(dst) : &spare;
  z.avail_out = static_cast<uInt>(expected > 0 ? expected : 0);
  int rc = inflate(&z, Z_FINISH);
  // An output too short leaves Z_BUF_ERROR with input left; try one more byte to tell "longer".
  std::size_t produced = expected - z.avail_out;
  bool longer = false;
  if (rc == Z_BUF_ERROR && z.avail_out == 0 && z.avail_in > 0) {
    z.next_out = &spare;
    z.avail_out = 1;
    rc = inflate(&z, Z_FINISH);
    longer = z.avail_out == 0;
  }
  std::size_t left_in = z.avail_in;
  const unsigned char* trailer = z.next_in;
  const char* msg = z.msg;
  const std::string detail = msg ? std::string(": ") + msg : std::string();
  inflateEnd(&z);
  if (longer) throw CodecError("compressed block inflates to more than the " + std::to_string(expected) + " bytes its header says");
  if (rc == Z_DATA_ERROR || rc == Z_NEED_DICT || rc == Z_STREAM_ERROR || rc == Z_MEM_ERROR)
    throw CodecError("corrupt zlib data" + detail);
  if (rc != Z_STREAM_END) {
    if (produced < expected && left_in == 0)
      throw CodecError("truncated zlib data: the block ends after " + std::to_string(produced) + " of " +
                       std::to_string(expected) + " bytes");
    throw CodecError("corrupt zlib data" + detail);
  }
  if (produced != expected)
    throw CodecError("compressed block inflates to " + std::to_string(produced) + " bytes, its header says " +
                     std::to_string(expected));
  if (left_in < 4) throw CodecError("truncated zlib data: the block ends before its Adler-32 check value");
  const std::uint32_t check = (std::uint32_t(trailer[0]) << 24) | (std::uint32_t(trailer[1]) << 16) |
                              (std::uint32_t(trailer[2]) << 8) | trailer[3];
  if (check != adler32_of(static_cast<const unsigned char*>(dst), expected))
    throw CodecError("corrupt zlib data: incorrect data check");
  left_in -= 4;
  if (left_in != 0) throw CodecError(std::to_string(left_in) + " bytes after the end of a zlib block");
}

void vtk_encode_parts(const void* data, std::size_t n, bool compress, int header_bytes, std::string& header,
                      std::string& body, std::size_t block_size, int level, bool store_poor_blocks) {
  header.clear();
  body.clear();
  const auto* p = static_cast<const unsigned char*>(data);
  if (!compress) {
    put_uint(header, n, header_bytes);
    body.assign(reinterpret_cast<const char*>(p), n);
    return;
  }
  const std::size_t nb = n == 0 ? 0 : (n + block_size - 1) / block_size;
  const std::size_t last = n == 0 ? 0 : n - (nb - 1) * block_size;
  put_uint(header, nb, header_bytes);
  put_uint(header, block_size, header_bytes);
  put_uint(header, last == block_size ? 0 : last, header_bytes);
  for (std::size_t b = 0; b < nb; ++b) {
    const std::size_t len = b + 1 == nb ? last : block_size;
    std::string z = zlib_compress(p + b * block_size, len, level);
    if (store_poor_blocks && level != 0 && z.size() * 2 > len) z = zlib_compress(p + b * block_size, len, 0);
    put_uint(header, z.size(), header_bytes);
    body += z;
  }
}

std::string vtk_encode(const void* data, std::size_t n, bool compress, int header_bytes, std::size_t block_size,
                       int level) {
  std::string header, body;
  vtk_encode_parts(data, n, compress, header_bytes, header, body, block_size, level);
  return header + body;
}

DecodedBytes vtk_decode_bytes(ByteSource& src, bool compressed, int header_bytes) {
  return vtk_decode_bytes(src, compressed, header_bytes, nullptr, nullptr);
}

namespace {

// A VTK data-array header, checked against the bytes that remain: the decoded size and, compressed,
// the blocks.
struct VtkHeader {
  std::uint64_t size = 0;
  std::uint64_t nb = 0, block = 0, last = 0;
  std::vector<std::uint64_t> csize;
};

VtkHeader read_vtk_header(ByteSource& src, bool compressed, int header_bytes) {
  const auto h = static_cast<std::uint64_t>(header_bytes);
  VtkHeader hd;
  if (!compressed) {
    const std::uint64_t n = get_uint(src, header_bytes);
    if (n > src.remaining_bound())
      throw CodecError("the header claims " + std::to_string(n) + " bytes of data, only " +
                       std::to_string(src.remaining_bound()) + " are present");
    if (n > kMaxArrayBytes) throw CodecError("the header claims " + std::to_string(n) + " bytes (more than evomesh accepts)");
    hd.size = n;
    return hd;
  }
  const std::uint64_t nb = get_uint(src, header_bytes);
  if (nb > src.remaining_bound() / h)
    throw CodecError("the compression header claims " + std::to_string(nb) + " blocks, more than the " +
                     std::to_string(src.remaining_bound()) + " bytes present can hold");
  const std::uint64_t block = get_uint(src, header_bytes);
  const std::uint64_t last_raw = get_uint(src, header_bytes);
  hd.nb = nb;
  hd.csize.resize(static_cast<std::size_t>(nb));
  for (auto& c : hd.csize) c = get_uint(src, header_bytes);
  if (nb == 0) return hd;
  if (last_raw > block)
    throw CodecError("the compression header says the last block has " + std::to_string(last_raw) +
                     " bytes, more than the block size " + std::to_string(block));
  if (block == 0) throw CodecError("the compression header says the block size is 0");
  if (block > kMaxArrayBytes) throw CodecError("the compression header claims blocks of " + std::to_string(block) + " bytes");
  const std::uint64_t last = last_raw == 0 ? block : last_raw;
  std::uint64_t total_c = 0;
  for (std::uint64_t c : hd.csize) {
    total_c += c;
    if (c > kMaxArrayBytes || total_c > src.remaining_bound())
      throw CodecError("the compression header claims " + std::to_string(total_c) + "+ compressed bytes, only " +
                       std::to_string(src.remaining_bound()) + " are present");
  }
  if ((nb - 1) > kMaxArrayBytes / block) throw CodecError("the compression header claims too much data");
  const std::uint64_t total = (nb - 1) * block + last;
  if (total > kMaxArrayBytes) throw CodecError("the compression header claims " + std::to_string(total) + " bytes (more than evomesh accepts)");
  for (std::size_t b = 0; b < hd.csize.size(); ++b) {
    const std::uint64_t raw = b + 1 == hd.csize.size() ? last : block;
    if (hd.csize[b] > std::numeric_limits<uInt>::max() || raw > std::numeric_limits<uInt>::max())
      throw CodecError("compressed block " + std::to_string(b) + " is too large (" + std::to_string(hd.csize[b]) + " -> " +
                       std::to_string(raw) + " bytes)");
    if (raw > hd.csize[b] * kMaxZlibRatio)
      throw CodecError("compressed block " + std::to_string(b) + " claims " + std::to_string(raw) + " bytes from " +
                       std::to_string(hd.csize[b]) + " compressed bytes (more than zlib can produce)");
  }
  hd.block = block;
  hd.last = last;
  hd.size = total;
  return hd;
}

}  // namespace

std::uint64_t vtk_declared_bytes(ByteSource& src, bool compressed, int header_bytes) {
  return read_vtk_header(src, compressed, header_bytes).size;
}

DecodedBytes vtk_decode_bytes(ByteSource& src, bool compressed, int header_bytes, DecodeAllocator allocate,
                              void* context) {
  // The destination of bytes that are not in place: the caller's, or owned.
  auto room = [&](DecodedBytes& d) {
    if (allocate && d.size > 0) {
      d.data = allocate(context, d.size);
    } else {
      d.owned.reset(new unsigned char[d.size > 0 ? d.size : 1]);
      d.data = d.owned.get();
    }
    return const_cast<unsigned char*>(d.data);
  };
  DecodedBytes d;
  VtkHeader hd = read_vtk_header(src, compressed, header_bytes);
  if (!compressed) {
    d.size = static_cast<std::size_t>(hd.size);
    if (const unsigned char* p = src.take(d.size)) {
      d.data = p;
      return d;
    }
    src.read(room(d), d.size);
    return d;
  }
  if (hd.nb == 0) return d;
  const std::uint64_t nb = hd.nb, block = hd.block, last = hd.last, total = hd.size;
  const std::vector<std::uint64_t>& csize = hd.csize;
  // Every block is bounded above by its compressed size, and the compressed sizes by the bytes
  // present, so the total is safe to allocate at once.
  d.size = static_cast<std::size_t>(total);
  unsigned char* const out = room(d);
  // Blocks in place (raw bytes) and a large array: inflated by two threads, each a contiguous half
  // of the blocks; the error of the first failing block wins, as in the sequential loop.
  if (total >= kParallelInflateBytes && csize.size() >= 8) {
    std::vector<const unsigned char*> in(csize.size());
    in[0] = src.take(static_cast<std::size_t>(csize[0]));
    if (in[0]) {
      for (std::size_t b = 1; b < csize.size(); ++b)
        if (!(in[b] = src.take(static_cast<std::size_t>(csize[b])))) {
          std::vector<unsigned char> rest(static_cast<std::size_t>(csize[b]));
          src.read(rest.data(), rest.size());  // the truncation error (the header check excludes it)
        }
      struct Failure {
        std::size_t block = SIZE_MAX;
        std::string what;
        std::exception_ptr other;  // not a CodecError (bad_alloc): rethrown as it is
      };
      auto inflate_range = [&](std::size_t b0, std::size_t b1, Failure& f) {
        for (std::size_t b = b0; b < b1; ++b) {
          const auto raw = static_cast<std::size_t>(b + 1 == csize.size() ? last : block);
          try {
            zlib_decompress(in[b], static_cast<std::size_t>(csize[b]), out + b * static_cast<std::size_t>(block), raw);
          } catch (const CodecError& e) {
            f.block = b;
            f.what = e.what();
            return;
          } catch (...) {
            f.block = b;
            f.other = std::current_exception();
            return;
          }
        }
      };
      const std::size_t half = csize.size() / 2;
      Failure f0, f1;
      bool threaded = true;
      std::thread worker;
      try {
        worker = std::thread(inflate_range, half, csize.size(), std::ref(f1));
      } catch (const std::system_error&) {
        threaded = false;  // no thread: the second half here too
      }
      inflate_range(0, half, f0);
      if (threaded) worker.join();
      else if (f0.block == SIZE_MAX) inflate_range(half, csize.size(), f1);
      const Failure& f = f0.block != SIZE_MAX ? f0 : f1;
      if (f.other) std::rethrow_exception(f.other);
      if (f.block != SIZE_MAX) throw CodecError("block " + std::to_string(f.block) + " of " + std::to_string(nb) + ": " + f.what);
      return d;
    }
  }
  std::vector<unsigned char> cbuf;
  std::size_t at = 0;
  for (std::size_t b = 0; b < csize.size(); ++b) {
    const auto raw = static_cast<std::size_t>(b + 1 == csize.size() ? last : block);
    const auto n = static_cast<std::size_t>(csize[b]);
    const unsigned char* in = src.take(n);
    if (!in) {
      cbuf.resize(n);
      src.read(cbuf.data(), cbuf.size());
      in = cbuf.data();
    }
    try {
      zlib_decompress(in, n, out + at, raw);
    } catch (const CodecError& e) {
      throw CodecError("block " + std::to_string(b) + " of " + std::to_string(nb) + ": " + e.what());
    }
    at += raw;
  }
  return d;
}

std::vector<unsigned char> vtk_decode(ByteSource& src, bool compressed, int header_bytes) {
  const DecodedBytes d = vtk_decode_bytes(src, compressed, header_bytes);
  return std::vector<unsigned char>(d.data, d.data + d.size);
}

}  // namespace evomesh::io_detail
