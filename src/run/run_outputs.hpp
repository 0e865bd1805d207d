#pragma once
// Everything a run writes while it runs: timeseries.csv, VTU snapshots with
// their .pvd, the coarse-graining samples (the main window, its blocks and
// the lambda-resolved evolution.csv), results.json.
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "analysis/coarse_grainer.hpp"
#include "analysis/window_series.hpp"
#include "core/data_bundle.hpp"
#include "engine/engine.hpp"
#include "io/csv_writer.hpp"
#include "io/run_directory.hpp"
#include "io/vtu_writer.hpp"
#include "run/analysis_outputs.hpp"
#include "run/model.hpp"

namespace shz::run {

void write_resolved_config(const io::RunDirectory& dir, const SimConfig& c);

class RunOutputs {
 public:
  RunOutputs(const Model& m, const io::RunDirectory& dir);
  ~RunOutputs();
  // Opens the files; on resume drops rows and snapshots newer than t_resume.
  void start(bool resume, double t_resume);
  // Shearing starts: the coarse-graining grid needs the measured filling height.
  void begin_shear(double filling_height);
  void timeseries_row(const Engine& e, double lambda);
  void snapshot(const Engine& e, double lambda);
  // A snapshot in pieces (several MPI ranks, docs/mpi.md): piece k of n is
  // the k-th of n equal slices of the one-process particle order, written by
  // rank k; once every piece is written, rank 0 adds the .pvtu that lists
  // them to snapshots.pvd. `index` is next_snapshot_index() of rank 0.
  std::size_t next_snapshot_index() const;
  void snapshot_piece(const Engine& e, double lambda, std::size_t index, int piece, int pieces) const;
  void add_pieced_snapshot(const Engine& e, std::size_t index, int pieces);
  // Coarse-graining samples, at fixed shear-phase step numbers.
  long steps_to_next_sample(long shear_step) const;
  void maybe_sample(const Engine& e, long shear_step, double lambda);
  // Whether maybe_sample at `lambda` takes a sample (reads the particles).
  bool wants_sample(double lambda) const;
  void merge_results(const nlohmann::json& patch);
  // The run ends on a snapshot of its last state: finish writes it (whole)
  // unless the last one listed is of that time already.
  bool final_snapshot_due(const Engine& e) const;
  void finish(const Engine& e, double lambda, nlohmann::json results);
  void save(DataBundle& b) const;
  void restore(const DataBundle& b);

 private:
  const Model& m_;
  const io::RunDirectory& dir_;
  std::unique_ptr<io::CsvWriter> ts_;
  std::unique_ptr<io::PvdCollection> pvd_;
  void write_evolution() const;

  std::unique_ptr<CoarseGrainer> cg_;
  std::unique_ptr<WindowSeries> blocks_;     // the main window's blocks (error bars)
  std::unique_ptr<WindowSeries> evolution_;  // windows from the start of shearing (steady state)
  AnalysisContext ctx_;
};

}  // namespace shz::run
