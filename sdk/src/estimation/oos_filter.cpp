#include "mcdt/estimation/oos_filter.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "mcdt/estimation/box_update.hpp"
#include "mcdt/estimation/covariance.hpp"
#include "mcdt/estimation/kalman.hpp"

namespace mcdt::estimation {

OutOfSequenceFilter::OutOfSequenceFilter(ExponentialDecelerationModel model, PersonState initial,
                                         OosFilterOptions options)
    : model_(std::move(model)), options_(options), base_(std::move(initial)) {
  options_.capacity = std::max<std::size_t>(options_.capacity, 1);
  if (options_.gate_probability) {
    auto g = ChiSquareGate::make(3, *options_.gate_probability);
    if (g) gate_ = *g;
  }
}

Result<OutOfSequenceFilter> OutOfSequenceFilter::create(ExponentialDecelerationModel model,
                                                        PersonState initial,
                                                        OosFilterOptions options) {
  if (options.capacity == 0) return InvalidArgument("OutOfSequenceFilter: capacity must be >= 1");
  if (options.gate_probability) {
    auto g = ChiSquareGate::make(3, *options.gate_probability);
    if (!g) return g.status().with_context("OutOfSequenceFilter");
  }
  if (!std::isfinite(initial.time) || !initial.mean.allFinite()) {
    return InvalidArgument("OutOfSequenceFilter: initial state has a NaN/inf entry");
  }
  MCDT_RETURN_IF_ERROR(check_covariance(initial.covariance, "OutOfSequenceFilter: initial covariance"));
  return OutOfSequenceFilter(std::move(model), std::move(initial), options);
}

const PersonState& OutOfSequenceFilter::latest() const {
  return entries_.empty() ? base_ : entries_.back().posterior;
}

Result<PersonState> OutOfSequenceFilter::predicted(double t) const {
  PersonState s = latest();
  MCDT_RETURN_IF_ERROR(model_.predict(s, t));
  return s;
}

void OutOfSequenceFilter::reset(const PersonState& initial) {
  base_ = initial;
  entries_.clear();
  evicted_rejected_ = 0;
}

std::size_t OutOfSequenceFilter::gated_out() const {
  std::size_t n = evicted_rejected_;
  for (const auto& e : entries_) n += e.accepted ? 0 : 1;
  return n;
}

Status OutOfSequenceFilter::process(const PersonState& prior, Entry& e) const {
  PersonState s = prior;
  MCDT_RETURN_IF_ERROR(model_.predict(s, e.m.time));
  const ChiSquareGate* gate = gate_ ? &*gate_ : nullptr;
  Result<UpdateReport<3>> rep = InvalidArgument("no update");
  if (options_.box_updates && e.m.box) {
    PersonState b = s;
    rep = update_with_box(b, *e.m.box, gate);
    if (rep) {
      s = b;
      ++box_updates_;
    } else if (rep.status().code() == StatusCode::kOutOfRange) {
      ++box_fallbacks_;  // the state does not project into this camera: use z, R
      rep = update_position(s, e.m.z, e.m.R, gate);
    }
  } else {
    rep = update_position(s, e.m.z, e.m.R, gate);
  }
  if (!rep) return rep.status();
  e.accepted = rep->accepted;
  e.posterior = s;
  return OkStatus();
}

Result<InsertOutcome> OutOfSequenceFilter::insert(const PositionMeasurement& m) {
  if (!std::isfinite(m.time) || !m.z.allFinite()) {
    return InvalidArgument("OutOfSequenceFilter::insert: time or z has a NaN/inf entry");
  }
  MCDT_RETURN_IF_ERROR(check_covariance(m.R, "OutOfSequenceFilter::insert: R"));
  if (m.time < base_.time) {
    ++dropped_;
    return InsertOutcome::kDroppedTooOld;
  }
  // First entry with time > m.time: equal times keep arrival order.
  auto pos = std::upper_bound(entries_.begin(), entries_.end(), m.time,
                              [](double t, const Entry& e) { return t < e.m.time; });
  const bool late = pos != entries_.end();
  const std::size_t idx = std::size_t(pos - entries_.begin());
  Entry e;
  e.m = m;
  MCDT_RETURN_IF_ERROR(process(idx == 0 ? base_ : entries_[idx - 1].posterior, e));
  if (!late) {
    entries_.push_back(std::move(e));
  } else {
    // Re-filter a copy first so a failure leaves the filter unchanged.
    std::deque<Entry> redo(entries_.begin() + long(idx), entries_.end());
    const PersonState* prior = &e.posterior;
    for (auto& r : redo) {
      MCDT_RETURN_IF_ERROR(process(*prior, r));
      prior = &r.posterior;
    }
    entries_.erase(entries_.begin() + long(idx), entries_.end());
    entries_.push_back(std::move(e));
    for (auto& r : redo) entries_.push_back(std::move(r));
    ++reordered_;
  }
  while (entries_.size() > options_.capacity) {
    base_ = entries_.front().posterior;
    if (!entries_.front().accepted) ++evicted_rejected_;
    entries_.pop_front();
  }
  return late ? InsertOutcome::kReordered : InsertOutcome::kAppended;
}

}  // namespace mcdt::estimation
