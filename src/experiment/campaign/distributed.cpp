// The engine over the ranks of a CampaignTransport (distributed.hpp).
#include "distributed.hpp"

#include <bit>
#include <exception>
#include <limits>
#include <stdexcept>

#include "coxswain/experiment/output.hpp"
#include "coxswain/scenario/diagnostics.hpp"

namespace coxswain::detail {

// ---------------------------------------------------------------- packing

Pack& Pack::put(const std::string& s) {
  put(static_cast<std::uint64_t>(s.size()));
  data_ += s;
  return *this;
}

Pack& Pack::put(std::uint64_t v) {
  for (int i = 0; i < 8; ++i) data_.push_back(static_cast<char>((v >> (8 * i)) & 0xff));
  return *this;
}

std::uint64_t Unpack::u64() {
  if (pos_ + 8 > d_.size()) throw std::runtime_error("campaign: truncated message");
  std::uint64_t v = 0;
  for (int i = 0; i < 8; ++i)
    v |= static_cast<std::uint64_t>(static_cast<unsigned char>(d_[pos_ + i])) << (8 * i);
  pos_ += 8;
  return v;
}

std::string Unpack::str() {
  const std::uint64_t n = u64();
  if (n > d_.size() - pos_) throw std::runtime_error("campaign: truncated message");
  std::string s = d_.substr(pos_, n);
  pos_ += n;
  return s;
}

void pack_row(Pack& p, const EvaluationRow& row) {
  p.put(static_cast<std::uint64_t>(row.status)).put(row.message);
  p.put(static_cast<std::uint64_t>(row.metrics.size()));
  for (const double m : row.metrics) p.put(std::bit_cast<std::uint64_t>(m));  // bit for bit
  p.put(row.fault_periods).put(static_cast<std::uint64_t>(row.warnings.size()));
  for (const auto& w : row.warnings) p.put(w);
  p.put(row.controller);
  p.put(static_cast<std::uint64_t>(row.warning_kinds.size()));
  for (const auto& k : row.warning_kinds) p.put(k);
  p.put(std::bit_cast<std::uint64_t>(row.first_fault_t));
}

EvaluationRow unpack_row(Unpack& u) {
  EvaluationRow row;
  row.status = static_cast<EvaluationStatus>(u.u64());
  row.message = u.str();
  row.metrics.resize(u.u64());
  for (double& m : row.metrics) m = std::bit_cast<double>(u.u64());
  row.fault_periods = u.u64();
  row.warnings.resize(u.u64());
  for (auto& w : row.warnings) w = u.str();
  row.controller = u.str();
  row.warning_kinds.resize(u.u64());
  for (auto& k : row.warning_kinds) k = u.str();
  row.first_fault_t = std::bit_cast<double>(u.u64());
  return row;
}

// ---------------------------------------------------------------- steps together

void on_rank0(CampaignTransport& t, const std::function<void()>& step) {
  // 'k' ok, 's' ScenarioError, 'o' OutputError, 'x' anything else.
  char kind = 'k';
  std::string message;
  std::exception_ptr mine;
  if (t.rank() == 0) {
    try {
      step();
    } catch (const ScenarioError& e) {
      kind = 's', message = e.what(), mine = std::current_exception();
    } catch (const OutputError& e) {
      kind = 'o', message = e.what(), mine = std::current_exception();
    } catch (...) {
      kind = 'x', message = "rank 0 failed", mine = std::current_exception();
    }
  }
  Pack p;
  p.put(std::string(1, kind)).put(message);
  t.broadcast(p.data());
  Unpack u(p.data());
  kind = u.str()[0];
  message = u.str();
  if (kind == 'k') return;
  if (mine) std::rethrow_exception(mine);
  if (kind == 's') throw ScenarioError({{"", 0, 0, "", message}});
  if (kind == 'o') throw OutputError(message);
  throw std::runtime_error(message);
}

void drain(CampaignTransport& t) {
  CampaignMessage m;
  while (t.try_receive(0, m)) {
  }
}

// ---------------------------------------------------------------- the engine on ranks

namespace {

/// A rank other than 0: its share, every row sent to rank 0.
void work_for_rank0(std::uint64_t count, const Evaluator& evaluate, const EngineOptions& opt) {
  CampaignTransport& t = *opt.transport;
  const auto K = static_cast<std::uint64_t>(t.size());
  WorkerPool pool(evaluate, count, static_cast<std::uint64_t>(t.rank()), K, opt.threads,
                  std::numeric_limits<std::uint64_t>::max(), kWindow, opt.start_limit, opt.cancel);
  std::vector<Completed> batch;
  CampaignMessage m;
  for (;;) {
    const bool more = pool.take(batch, false);
    for (auto& c : batch) {
      Pack p;
      pack_row(p, c.row);
      m.kind = CampaignMessage::Kind::row;
      m.position = c.position;
      m.payload = std::move(p.data());
      t.send(0, m);
    }
    const bool sent = !batch.empty();
    batch.clear();
    while (t.try_receive(0, m))
      if (m.kind == CampaignMessage::Kind::stop) pool.stop();
    if (!more) break;
    if (!sent) t.idle();
  }
  m.kind = CampaignMessage::Kind::done;
  m.position = 0;
  m.payload = "ok";
  t.send(0, m);
}

/// Rank 0: its own share, and the others' rows, in order into the sink.
void gather(std::uint64_t count, const Evaluator& evaluate, RowSink& sink,
            const EngineOptions& opt) {
  CampaignTransport& t = *opt.transport;
  const int size = t.size();
  const auto K = static_cast<std::uint64_t>(size);
  ReorderBuffer order(sink);
  {
    WorkerPool pool(evaluate, count, 0, K, opt.threads, kWindow, kWindow, opt.start_limit,
                    opt.cancel);
    std::vector<bool> remote_done(K, false);
    remote_done[0] = true;
    std::uint64_t remote_active = K - 1;
    bool stopping = false;
    std::vector<Completed> batch;
    CampaignMessage m;
    for (;;) {
      const bool more = pool.take(batch, false);
      bool progressed = !batch.empty();
      for (auto& c : batch) order.deliver(c.position, std::move(c.row));
      batch.clear();
      for (;;) {
        int source = -1;
        if (!stopping && order.pending() >= kWindow && order.cursor() < count) {
          // Full: take only the row the sink waits for (its sender blocks until then).
          source = static_cast<int>(order.cursor() % K);
          if (source == 0) break;
        }
        if (!t.try_receive(source, m)) break;
        progressed = true;
        if (m.kind == CampaignMessage::Kind::row) {
          Unpack u(m.payload);
          order.deliver(m.position, unpack_row(u));
        } else if (m.kind == CampaignMessage::Kind::done) {
          if (!remote_done[m.source]) --remote_active;
          remote_done[m.source] = true;
        }
      }
      const bool cancelled = opt.cancel && opt.cancel->load();
      if (cancelled && !stopping) {
        stopping = true;
        m.kind = CampaignMessage::Kind::stop;
        m.payload.clear();
        for (int r = 1; r < size; ++r)
          if (!remote_done[r]) t.send(r, m);
        pool.wake();
      }
      sink.batch_end();
      pool.set_cursor(order.cursor());
      if (!more && remote_active == 0) break;
      if (!progressed) t.idle();
    }
  }
  order.flush_out_of_order();
  sink.batch_end();
}

}  // namespace

void run_engine_on_ranks(std::uint64_t count, const Evaluator& evaluate, RowSink& sink,
                         const EngineOptions& opt) {
  if (opt.transport->rank() == 0)
    gather(count, evaluate, sink, opt);
  else
    work_for_rank0(count, evaluate, opt);
}

}  // namespace coxswain::detail
