// What `walkex run` keeps of each tick: the metrics, the estimator's figures against the truth,
// and the log.csv row (log_schema.hpp's core columns, the twin's wheel contacts and, with the
// two-state filter, the estimate's errors).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "../estimator_metrics.hpp"
#include "../run_metrics.hpp"
#include "../streamed_file.hpp"
#include "walkex/harness/closed_loop.hpp"
#include "walkex/harness/log_schema.hpp"
#include "walkex/harness/scenario.hpp"
#include "walkex/harness/state_sources.hpp"
#include "walkex/twin/twin_interface.hpp"

namespace walkex::harness {

/// The scenario's sensor faults, injected into the twin at their times.
class SensorFaultSchedule {
 public:
  explicit SensorFaultSchedule(const Scenario::SensorFaults& faults) : f_(faults) {}
  /// Before the tick at t.
  void apply(double t, twin::TwinInterface& twin, EstimatorMetrics& metrics);

 private:
  Scenario::SensorFaults f_;
  bool outlier_sent_ = false;
};

class RunRecorder {
 public:
  /// log_path: where log.csv goes, written as the run goes (empty: no log).
  RunRecorder(const model::Model& model, const twin::TwinInterface& twin, bool filtered,
              const Scenario::SensorFaults& faults, const std::string& log_path);
  /// After the tick at t (and its advance): metrics and the log row.
  void add(double t, const ClosedLoop& loop, const TwinStateSource& source,
           const control::TsifEstimator& filter, bool reference_running);
  RunMetrics& metrics() { return metrics_; }
  EstimatorMetrics& estimatorMetrics() { return est_metrics_; }
  /// log.csv complete, under its name.
  void commitLog() {
    if (log_) log_->commit();
  }

 private:
  const twin::TwinInterface& twin_;
  bool filtered_;
  RunMetrics metrics_;
  EstimatorMetrics est_metrics_;
  std::vector<std::string> columns_;
  LogRow row_;
  std::unique_ptr<StreamedFile> log_;
};

}  // namespace walkex::harness
