#include "app/distributed_sweep.hpp"

#include <algorithm>
#include <cstring>
#include <stdexcept>
#include <string>
#include <type_traits>

#include "pendular/errors.hpp"

namespace pendular::cli {
namespace {

/// The bytes of outcomes, field by field (the ranks are one build on one kind of machine).
class Writer {
 public:
  template <class T>
  void put(const T& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    bytes_.append(reinterpret_cast<const char*>(&v), sizeof v);
  }
  void put(const Outcome& o) {
    for (double x : {o.St, o.Ca, o.v0, o.e, o.v_striker_final, o.v_target_final, o.t_final, o.gap_final,
                     o.contact_duration, o.max_overlap, o.closest_gap, o.signed_outcome, o.rtol}) {
      put(x);
    }
    put(o.rebound);
    put(o.energy);
    put(o.stats);
    put(o.events.size());
    for (const EventRecord& ev : o.events) {  // field by field: no padding bytes on the wire
      put(ev.kind);
      put(ev.t);
      put(ev.h);
      put(ev.v);
    }
  }
  [[nodiscard]] const std::string& bytes() const { return bytes_; }

 private:
  std::string bytes_;
};

class Reader {
 public:
  explicit Reader(const std::string& bytes) : bytes_(bytes) {}
  template <class T>
  void get(T& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    if (at_ + sizeof v > bytes_.size()) throw std::runtime_error("distributed sweep: a rank's message is short");
    std::memcpy(&v, bytes_.data() + at_, sizeof v);
    at_ += sizeof v;
  }
  void get(Outcome& o) {
    for (double* x : {&o.St, &o.Ca, &o.v0, &o.e, &o.v_striker_final, &o.v_target_final, &o.t_final, &o.gap_final,
                      &o.contact_duration, &o.max_overlap, &o.closest_gap, &o.signed_outcome, &o.rtol}) {
      get(*x);
    }
    get(o.rebound);
    get(o.energy);
    get(o.stats);
    std::size_t n = 0;
    get(n);
    o.events.resize(n);
    for (EventRecord& ev : o.events) {
      get(ev.kind);
      get(ev.t);
      get(ev.h);
      get(ev.v);
    }
  }
  [[nodiscard]] bool done() const { return at_ == bytes_.size(); }

 private:
  const std::string& bytes_;
  std::size_t at_ = 0;
};

/// A rank's message: 'o' and its outcomes, or 'i' / 'n' / 'x' (input, numerical, other failure),
/// the index of the point that failed and the failure's text.
enum class Status : char { ok = 'o', input = 'i', numerical = 'n', other = 'x' };

[[noreturn]] void raise(Status s, const std::string& message) {
  if (s == Status::input) throw InputError(message);
  if (s == Status::numerical) throw NumericalError(message);
  throw std::runtime_error(message);
}

}  // namespace

std::vector<Outcome> distributed_sweep(const Case& c, const std::vector<double>& speeds, SolverKind solver,
                                       const Progress& progress, const Ranks& ranks) {
  if (ranks.size() == 1) return sweep(c, speeds, solver, progress);
  const auto n = static_cast<std::size_t>(ranks.size()), r = static_cast<std::size_t>(ranks.rank());
  std::string message;  // this rank's status, then its outcomes or its failure
  std::size_t at = r;   // the point being solved
  auto failure = [&](Status status, const char* what) {
    Writer w;
    w.put(status);
    w.put(at);
    message = w.bytes() + what;
  };
  try {
    Writer mine;
    mine.put(Status::ok);
    std::size_t done = 0;
    for (; at < speeds.size(); at += n) {
      mine.put(solve(c, speeds[at], solver));
      ++done;
      if (progress && ranks.root()) progress(std::min(speeds.size(), done * n), speeds.size());
    }
    message = mine.bytes();
  } catch (const InputError& e) {
    failure(Status::input, e.what());
  } catch (const NumericalError& e) {
    failure(Status::numerical, e.what());
  } catch (const std::exception& e) {
    failure(Status::other, e.what());
  }
  const std::vector<std::string> parts = ranks.gather(message);
  // the failure of the lowest failing point (the serial run's), or "o", on every rank
  std::string verdict(1, static_cast<char>(Status::ok));
  std::size_t first_failed = speeds.size();
  for (const std::string& p : parts) {
    if (p.front() == static_cast<char>(Status::ok)) continue;
    Reader in(p);
    Status status{};
    std::size_t index = 0;
    in.get(status);
    in.get(index);
    if (index < first_failed) {
      first_failed = index;
      verdict = static_cast<char>(status) + p.substr(1 + sizeof index);
    }
  }
  verdict = ranks.broadcast(verdict);
  if (verdict.front() != static_cast<char>(Status::ok)) raise(static_cast<Status>(verdict.front()), verdict.substr(1));
  if (!ranks.root()) return {};
  std::vector<Outcome> rows(speeds.size());
  for (std::size_t k = 0; k < n; ++k) {
    const std::string body = parts[k].substr(1);
    Reader in(body);
    for (std::size_t i = k; i < speeds.size(); i += n) in.get(rows[i]);
    if (!in.done()) throw std::runtime_error("distributed sweep: a rank sent more outcomes than its share");
  }
  return rows;
}

}  // namespace pendular::cli
