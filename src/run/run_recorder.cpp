// One run, recorded (run_recorder.hpp).
#include "run/run_recorder.hpp"

#include "run/run_state.hpp"

namespace tethys {

RunRecorder::RunRecorder(const Model& model, const OutputTable& table, const SimulationSpec& sim,
                         const std::string& out_dir, const std::string& scenario_label,
                         bool keep_rows, const LoadFunction& loads, const ControlFunction& control)
    : model_(model),
      table_(table),
      sim_(sim),
      scenario_label_(scenario_label),
      keep_rows_(keep_rows),
      writer_(out_dir.empty() ? nullptr
                              : std::make_unique<RunWriter>(out_dir, table.columns(), model, sim,
                                                            scenario_label)),
      stats_(model, table.columns()),
      ws_(model, loads, control) {}

void RunRecorder::changeModel(const ModelChange& change) {
  std::vector<double> before, after;
  if (change.y_before) table_.row(model(), ws_, change.t, change.y_before, before);
  changed_ = std::make_shared<const Model>(*change.model);
  ws_ = Workspace(*changed_, ws_.loadFunction(), ws_.controlFunction());
  if (change.y_after) table_.row(*changed_, ws_, change.t, change.y_after, after);
  stats_.addChange(before, after, change.energy_j, changed_->eci_from_P * change.angular_momentum);
}

void RunRecorder::record(double t, const double* y) {
  const Model& model = this->model();
  table_.row(model, ws_, t, y, row_, &shared_);
  if (writer_) {
    writer_->row(row_);  // throws WriteError: the run ends, its files stay .partial
    writer_->geometry(model, ws_, t, shared_);
  }
  stats_.add(row_);
  if (keep_rows_) rows_.insert(rows_.end(), row_.begin(), row_.end());
}

std::string RunRecorder::finish(const SimulationResult& result, const char* interrupted_by) {
  const std::string summary =
      runSummaryJson(model_, result, stats_, scenario_label_, interrupted_by);
  if (writer_)
    writer_->finish(summary, result.checkpoint && !interrupted_by
                                 ? stateJson(model(), sim_, {*result.checkpoint, rowsAngles()})
                                 : std::string());
  return summary;
}

}  // namespace tethys
