#include "core/network/message_codec.hpp"

#include <cstring>
#include <stdexcept>

namespace cti {

namespace {

class Writer {
 public:
  template <class T>
  void put(T v) {
    const auto* b = reinterpret_cast<const std::uint8_t*>(&v);
    out.insert(out.end(), b, b + sizeof(T));
  }
  std::vector<std::uint8_t> out;
};

class Reader {
 public:
  explicit Reader(const std::vector<std::uint8_t>& b) : b_(b) {}
  template <class T>
  T get() {
    if (at_ + sizeof(T) > b_.size()) throw std::invalid_argument("agreement message too short");
    T v;
    std::memcpy(&v, b_.data() + at_, sizeof(T));
    at_ += sizeof(T);
    return v;
  }
  std::vector<std::uint8_t> bytes(size_t n) {
    if (at_ + n > b_.size()) throw std::invalid_argument("agreement message too short");
    std::vector<std::uint8_t> v(b_.begin() + static_cast<long>(at_), b_.begin() + static_cast<long>(at_ + n));
    at_ += n;
    return v;
  }
  void end() const {
    if (at_ != b_.size()) throw std::invalid_argument("agreement message longer than its contents");
  }

 private:
  const std::vector<std::uint8_t>& b_;
  size_t at_ = 0;
};

constexpr std::uint8_t kGossip = 1, kConsensus = 2;

// A bit per vehicle, after their count.
void put_bits(Writer& w, const std::vector<bool>& bits) {
  w.put(static_cast<std::int32_t>(bits.size()));
  for (size_t i = 0; i < bits.size(); i += 8) {
    std::uint8_t byte = 0;
    for (size_t k = 0; k < 8 && i + k < bits.size(); ++k) byte |= static_cast<std::uint8_t>(bits[i + k]) << k;
    w.put(byte);
  }
}

std::vector<bool> get_bits(Reader& r) {
  const std::int32_t n = r.get<std::int32_t>();
  if (n < 0 || n > 1'000'000) throw std::invalid_argument("agreement message: bad team size");
  std::vector<bool> bits(static_cast<size_t>(n), false);
  for (std::int32_t i = 0; i < n; i += 8) {
    const auto byte = r.get<std::uint8_t>();
    for (std::int32_t k = 0; k < 8 && i + k < n; ++k) bits[static_cast<size_t>(i + k)] = (byte >> k) & 1;
  }
  return bits;
}

}  // namespace

std::vector<std::uint8_t> encode(const GossipMessage& m) {
  Writer w;
  w.put(kGossip);
  w.put(static_cast<std::int32_t>(m.sender));
  put_bits(w, m.holds);
  w.put(static_cast<std::uint8_t>(m.has_theta));
  if (m.has_theta) w.put(m.theta);
  w.put(static_cast<std::int32_t>(m.functions.size()));
  for (const auto& f : m.functions) {
    w.put(static_cast<std::int32_t>(f.size()));
    w.out.insert(w.out.end(), f.begin(), f.end());
  }
  return std::move(w.out);
}

GossipMessage decode_gossip(const std::vector<std::uint8_t>& bytes) {
  Reader r(bytes);
  if (r.get<std::uint8_t>() != kGossip) throw std::invalid_argument("not a gossip message");
  GossipMessage m;
  m.sender = r.get<std::int32_t>();
  m.holds = get_bits(r);
  const auto n = static_cast<std::int32_t>(m.holds.size());
  m.has_theta = r.get<std::uint8_t>() != 0;
  if (m.has_theta) m.theta = r.get<double>();
  const std::int32_t count = r.get<std::int32_t>();
  if (count < 0 || count > n) throw std::invalid_argument("gossip message: bad function count");
  for (std::int32_t i = 0; i < count; ++i) {
    const std::int32_t len = r.get<std::int32_t>();
    if (len < 0) throw std::invalid_argument("gossip message: bad function length");
    m.functions.push_back(r.bytes(static_cast<size_t>(len)));
  }
  r.end();
  return m;
}

std::vector<std::uint8_t> encode(const ConsensusMessage& m) {
  Writer w;
  w.put(kConsensus);
  w.put(static_cast<std::int32_t>(m.sender));
  put_bits(w, m.heard);
  w.put(static_cast<std::int32_t>(m.feasible.size()));
  for (const auto& [lo, hi] : m.feasible) w.put(lo), w.put(hi);
  w.put(static_cast<std::int32_t>(m.entries.size()));
  for (const ConsensusEntry& e : m.entries)
    for (double v : {e.time, e.feasible, e.cost, e.feasible_after, e.a, e.b, e.c, e.weight}) w.put(v);
  return std::move(w.out);
}

ConsensusMessage decode_consensus(const std::vector<std::uint8_t>& bytes) {
  Reader r(bytes);
  if (r.get<std::uint8_t>() != kConsensus) throw std::invalid_argument("not a consensus message");
  ConsensusMessage m;
  m.sender = r.get<std::int32_t>();
  m.heard = get_bits(r);
  const std::int32_t intervals = r.get<std::int32_t>();
  if (intervals < 0 || static_cast<size_t>(intervals) * 16 > bytes.size())
    throw std::invalid_argument("consensus message: bad interval count");
  for (std::int32_t i = 0; i < intervals; ++i) {
    const double lo = r.get<double>();
    m.feasible.emplace_back(lo, r.get<double>());
  }
  const std::int32_t count = r.get<std::int32_t>();
  if (count < 0 || static_cast<size_t>(count) * 64 > bytes.size()) throw std::invalid_argument("consensus message: bad entry count");
  m.entries.resize(static_cast<size_t>(count));
  for (ConsensusEntry& e : m.entries)
    for (double* v : {&e.time, &e.feasible, &e.cost, &e.feasible_after, &e.a, &e.b, &e.c, &e.weight}) *v = r.get<double>();
  r.end();
  return m;
}

// Wire format (little-endian as the host writes it; all vehicles are alike here):
//   int32 vehicle, int32 piece count, float64 t0, then per piece 5 x float64
//   (tot_min, tot_max, a, b, c). An unbounded tot_max is sent as +infinity.
std::vector<std::uint8_t> encode_coordination_function(const CoordinationFunction& f) {
  std::vector<std::uint8_t> out;
  auto put = [&out](const void* p, size_t n) {
    const auto* b = static_cast<const std::uint8_t*>(p);
    out.insert(out.end(), b, b + n);
  };
  const std::int32_t vehicle = f.vehicle();
  const std::int32_t n = static_cast<std::int32_t>(f.pieces().size());
  const double t0 = f.t0();
  put(&vehicle, 4);
  put(&n, 4);
  put(&t0, 8);
  for (const CoordinationPiece& p : f.pieces()) {
    const double v[5] = {p.tot_min, p.tot_max, p.a, p.b, p.c};
    put(v, sizeof v);
  }
  return out;
}

CoordinationFunction decode_coordination_function(const std::vector<std::uint8_t>& bytes) {
  if (bytes.size() < 16) throw std::invalid_argument("coordination message too short");
  std::int32_t vehicle = 0, n = 0;
  double t0 = 0.0;
  std::memcpy(&vehicle, bytes.data(), 4);
  std::memcpy(&n, bytes.data() + 4, 4);
  std::memcpy(&t0, bytes.data() + 8, 8);
  if (n < 0 || bytes.size() != 16 + static_cast<size_t>(n) * 40)
    throw std::invalid_argument("coordination message has the wrong length for its piece count");
  std::vector<CoordinationPiece> pieces(static_cast<size_t>(n));
  for (std::int32_t i = 0; i < n; ++i) {
    double v[5];
    std::memcpy(v, bytes.data() + 16 + 40 * static_cast<size_t>(i), sizeof v);
    pieces[i].tot_min = v[0];
    pieces[i].tot_max = v[1];
    pieces[i].a = v[2];
    pieces[i].b = v[3];
    pieces[i].c = v[4];
  }
  return CoordinationFunction(vehicle, t0, std::move(pieces));
}

}  // namespace cti
