#include "run_log.hpp"

#include <limits>

namespace walkex::harness {

void SensorFaultSchedule::apply(double t, twin::TwinInterface& twin, EstimatorMetrics& metrics) {
  if (f_.gnss_outage.start_s >= 0)
    twin.setGnssOutage(t >= f_.gnss_outage.start_s &&
                       t < f_.gnss_outage.start_s + f_.gnss_outage.duration_s);
  if (f_.gnss_outlier.at_s >= 0 && !outlier_sent_ && t >= f_.gnss_outlier.at_s) {
    twin.injectGnssOutlier(Eigen::Vector3d(f_.gnss_outlier.offset_m, 0.0, 0.0));
    metrics.setOutlier(t);
    outlier_sent_ = true;
  }
}

RunRecorder::RunRecorder(const model::Model& model, const twin::TwinInterface& twin, bool filtered,
                         const Scenario::SensorFaults& faults, const std::string& log_path)
    : twin_(twin),
      filtered_(filtered),
      metrics_(model, &twin.simulation().terrainTruth()),
      columns_(logColumns(model, filtered ? LogGroup::kContacts | LogGroup::kEstimate
                                          : static_cast<unsigned>(LogGroup::kContacts))) {
  if (faults.gnss_outage.start_s >= 0)
    est_metrics_.setOutage(faults.gnss_outage.start_s, faults.gnss_outage.duration_s);
  if (log_path.empty()) return;
  log_ = std::make_unique<StreamedFile>(log_path);
  log_->write(csvHeader(columns_));
}

void RunRecorder::add(double t, const ClosedLoop& loop, const TwinStateSource& source,
                      const control::TsifEstimator& filter, bool reference_running) {
  const interface::Measurement& m = loop.measurement();
  if (filtered_) {
    if (source.filtered())
      est_metrics_.add(t, loop.state(), m.true_q, m.true_u, source.lastUs(),
                       filter.lastStep().gnss_used, filter.lastStep().gnss_rejected);
    else
      est_metrics_.addTime(source.lastUs());
  }
  metrics_.add(m.true_q, m.true_u, loop.referencePoint(), loop.period(),
               loop.controller().timing().total_us, reference_running);
  metrics_.addClearance(twin_.simulation().bodyClearance());
  if (!log_) return;
  row_.clear();
  loop.logCore(row_, t, m.true_q, false);
  for (int l = 0; l < interface::kLegs; ++l) {
    const twin::WheelContact& c = twin_.simulation().wheelContact(l);
    for (double v : {c.normal_force, c.traction, c.shear_limit, c.slip, c.rolling_resistance})
      row_.push(v);
  }
  for (int l = 0; l < interface::kLegs; ++l) {
    const twin::WheelContact& c = twin_.simulation().wheelContact(l);
    row_.push(c.in_contact ? c.point.z() : std::numeric_limits<double>::quiet_NaN());
  }
  for (int l = 0; l < interface::kLegs; ++l) {
    const twin::WheelContact& c = twin_.simulation().wheelContact(l);
    const double nan = std::numeric_limits<double>::quiet_NaN();
    row_.push(c.in_contact ? c.point.x() : nan);
    row_.push(c.in_contact ? c.point.y() : nan);
  }
  if (filtered_) {
    for (int i = 0; i < 9; ++i) row_.push(est_metrics_.last()[i]);
    row_.push(est_metrics_.lastNees());
    for (int b = 0; b < 3; ++b) row_.push(est_metrics_.lastBlockNees(b));
  }
  appendCsvRow(row_, columns_.size(), log_->buffer());
  log_->written();
}

}  // namespace walkex::harness
