#include "experiments/replay/track_codec.hpp"

#include <stdexcept>

namespace cti {

namespace {

void put_varint(int64_t v, std::string& out) {
  uint64_t z = (static_cast<uint64_t>(v) << 1) ^ static_cast<uint64_t>(v >> 63);  // zigzag
  while (z >= 0x80) {
    out.push_back(static_cast<char>((z & 0x7f) | 0x80));
    z >>= 7;
  }
  out.push_back(static_cast<char>(z));
}

int64_t get_varint(const std::string& in, size_t& pos) {
  uint64_t z = 0;
  for (int shift = 0; shift < 64; shift += 7) {
    if (pos >= in.size()) throw std::invalid_argument("track stream: truncated varint");
    const auto b = static_cast<unsigned char>(in[pos++]);
    z |= static_cast<uint64_t>(b & 0x7f) << shift;
    if (!(b & 0x80)) return static_cast<int64_t>(z >> 1) ^ -static_cast<int64_t>(z & 1);
  }
  throw std::invalid_argument("track stream: varint longer than 64 bits");
}

constexpr char kAlphabet[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";

}  // namespace

void append_track_run(const std::vector<int64_t>& xy, std::string& bytes) {
  if (xy.size() % 2 != 0) throw std::invalid_argument("track run: odd number of coordinates");
  const size_t n = xy.size() / 2;
  for (size_t k = 0; k < n; ++k)
    for (size_t c = 0; c < 2; ++c) {
      const int64_t v = xy[2 * k + c];
      if (k == 0) put_varint(v, bytes);
      else if (k == 1) put_varint(v - xy[c], bytes);
      else put_varint((v - xy[2 * (k - 1) + c]) - (xy[2 * (k - 1) + c] - xy[2 * (k - 2) + c]), bytes);
    }
}

std::vector<int64_t> decode_track_run(const std::string& bytes, size_t& pos, size_t count) {
  std::vector<int64_t> xy(2 * count);
  for (size_t k = 0; k < count; ++k)
    for (size_t c = 0; c < 2; ++c) {
      const int64_t d = get_varint(bytes, pos);
      if (k == 0) xy[c] = d;
      else if (k == 1) xy[2 + c] = xy[c] + d;
      else xy[2 * k + c] = 2 * xy[2 * (k - 1) + c] - xy[2 * (k - 2) + c] + d;
    }
  return xy;
}

std::string base64_encode(const std::string& bytes) {
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  size_t i = 0;
  for (; i + 2 < bytes.size(); i += 3) {
    const uint32_t v = (static_cast<unsigned char>(bytes[i]) << 16) | (static_cast<unsigned char>(bytes[i + 1]) << 8) |
                       static_cast<unsigned char>(bytes[i + 2]);
    for (int s = 18; s >= 0; s -= 6) out.push_back(kAlphabet[(v >> s) & 63]);
  }
  if (i < bytes.size()) {
    uint32_t v = static_cast<unsigned char>(bytes[i]) << 16;
    if (i + 1 < bytes.size()) v |= static_cast<unsigned char>(bytes[i + 1]) << 8;
    out.push_back(kAlphabet[(v >> 18) & 63]);
    out.push_back(kAlphabet[(v >> 12) & 63]);
    out.push_back(i + 1 < bytes.size() ? kAlphabet[(v >> 6) & 63] : '=');
    out.push_back('=');
  }
  return out;
}

std::string base64_decode(const std::string& text) {
  auto value = [](char ch) -> int {
    if (ch >= 'A' && ch <= 'Z') return ch - 'A';
    if (ch >= 'a' && ch <= 'z') return ch - 'a' + 26;
    if (ch >= '0' && ch <= '9') return ch - '0' + 52;
    if (ch == '+') return 62;
    if (ch == '/') return 63;
    return -1;
  };
  if (text.size() % 4 != 0) throw std::invalid_argument("base64: length not a multiple of 4");
  std::string out;
  out.reserve(text.size() / 4 * 3);
  for (size_t i = 0; i < text.size(); i += 4) {
    int v[4];
    int pad = 0;
    for (int k = 0; k < 4; ++k) {
      const char ch = text[i + k];
      if (ch == '=' && i + 4 == text.size() && k >= 2) { v[k] = 0; ++pad; continue; }
      if (pad > 0 || (v[k] = value(ch)) < 0) throw std::invalid_argument("base64: bad character");
    }
    const uint32_t w = (v[0] << 18) | (v[1] << 12) | (v[2] << 6) | v[3];
    out.push_back(static_cast<char>((w >> 16) & 0xff));
    if (pad < 2) out.push_back(static_cast<char>((w >> 8) & 0xff));
    if (pad < 1) out.push_back(static_cast<char>(w & 0xff));
  }
  return out;
}

}  // namespace cti
