#include "walkex/harness/field_loop.hpp"

#include <stdexcept>

namespace walkex::harness {
const char* toString(StopReason r) {
  switch (r) {
    case StopReason::kNone:
      return "none";
    case StopReason::kPlanEnd:
      return "plan_end";
    case StopReason::kOperatorStop:
      return "operator_stop";
    case StopReason::kEstop:
      return "estop";
    case StopReason::kEstimatorFailure:
      return "estimator_failure";
    case StopReason::kWatchdog:
      return "watchdog";
  }
  return "?";
}

FieldLoop::FieldLoop(const model::Model& model, can::CanInterface& bus,
                     control::TsifEstimator& estimator, control::Controller& controller,
                     const interface::Reference& reference, SpscRing<LogRow>& log,
                     FieldLoopOptions options)
    : bus_(bus),
      ring_(log),
      source_(estimator, options.max_position_sigma_m),
      loop_(model, bus, source_, controller, reference, options.pace, options.period_s,
            reference.startTime()),
      columns_(columns(model).size()) {
  if (columns_ > static_cast<size_t>(LogRow::kMaxColumns))
    throw std::logic_error("LogRow: too many columns");
}

std::vector<std::string> FieldLoop::columns(const model::Model& model) {
  return logColumns(model, static_cast<unsigned>(LogGroup::kRealtime));
}

StopReason FieldLoop::tick(double t, double now, double late_s, bool stop_signal) {
  // No controller tick on a state that is not there; the runner stops the machine next.
  const bool usable = loop_.tick(t, now);
  if (usable) controller_us_ = loop_.controller().timing().total_us;
  log(t, now, late_s, source_.lastUs(), false);
  if (!usable) return StopReason::kEstimatorFailure;
  if (stop_signal) return StopReason::kOperatorStop;
  if (bus_.estopPressed()) return StopReason::kEstop;
  if (bus_.link() == can::LinkState::kSafeStop) return StopReason::kWatchdog;
  if (loop_.clock().finished()) return StopReason::kPlanEnd;
  return StopReason::kNone;
}

void FieldLoop::holdTick(double t, double now, double late_s) {
  bus_.requestSafeStop();
  loop_.holdTick();  // the held command is replaced by the interface's safe hold
  log(t, now, late_s, 0.0, true);
}

void FieldLoop::log(double t, double now, double late_s, double est_us, bool hold) {
  row_.clear();
  loop_.logCore(row_, t, loop_.estimatedQ(), hold);  // no truth on the machine: the estimate
  row_.push(now);
  row_.push(est_us);
  row_.push(1e6 * late_s);
  row_.push(positionSigma(loop_.state()));
  row_.push(static_cast<double>(static_cast<int>(bus_.link())));
  row_.push(hold ? 1.0 : 0.0);
  ring_.push(row_);
}

}  // namespace walkex::harness
